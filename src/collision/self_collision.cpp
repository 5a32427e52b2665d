#include "src/collision/self_collision.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "formats/format_error.hpp"
#include "src/collision/penetration.hpp"
#include "src/robot/forward_kinematics.hpp"

namespace mimic::collision {

SelfCollisionChecker::SelfCollisionChecker(const robot::RobotModel& model, const Eigen::VectorXd& reference_q,
                                           SelfCollisionOptions options)
    : options_(options), collision_(build_collision_model(model)) {
    if (reference_q.size() != model.nq)
        throw FormatError(model.source, "self-collision reference posture has " + std::to_string(reference_q.size()) +
                                            " values, the robot has nq = " + std::to_string(model.nq));
    if (!std::isfinite(options_.margin_m) || options_.margin_m < 0.0 || !std::isfinite(options_.reference_clearance_m) ||
        options_.reference_clearance_m < 0.0)
        throw FormatError(model.source, "self-collision margin and reference clearance must be finite and >= 0");
    world_.resize(collision_.shapes.size());
    bound_.resize(collision_.shapes.size());
    for (std::size_t i = 0; i < collision_.shapes.size(); ++i) bound_[i] = collision_.shapes[i].shape.bounding_radius();

    robot::RobotData reference(model);
    robot::forward_kinematics(model, reference, reference_q);
    place_all(reference);
    pairs_ = classify_link_pairs(model, collision_, world_, options_.margin_m + options_.reference_clearance_m);

    std::size_t longest_name = 0;
    for (const CollisionLink& link : collision_.links) longest_name = std::max(longest_name, link.name.size());
    std::vector<int> tested_index(pairs_.size(), -1);
    const int nl = static_cast<int>(collision_.links.size());
    std::vector<int> pair_of(static_cast<std::size_t>(nl * nl), -1);
    for (const LinkPair& p : pairs_) {
        if (p.rule != PairRule::Tested) continue;
        pair_of[static_cast<std::size_t>(p.a * nl + p.b)] = static_cast<int>(tested_.size());
        tested_.push_back(p);
    }
    for (std::size_t i = 0; i < collision_.shapes.size(); ++i) {
        for (std::size_t j = i + 1; j < collision_.shapes.size(); ++j) {
            int la = collision_.shapes[i].link, lb = collision_.shapes[j].link;
            int si = static_cast<int>(i), sj = static_cast<int>(j);
            if (la > lb) {
                std::swap(la, lb);
                std::swap(si, sj);
            }
            if (la == lb) continue;
            const int k = pair_of[static_cast<std::size_t>(la * nl + lb)];
            if (k >= 0) shape_pairs_.push_back(ShapePair{si, sj, k});
        }
    }
    pair_depth_.assign(tested_.size(), 0.0);
    // Names are copied into these each frame: reserved so the copy never allocates.
    result_.link_a.reserve(longest_name);
    result_.link_b.reserve(longest_name);
}

void SelfCollisionChecker::place_all(const robot::RobotData& data) {
    for (std::size_t i = 0; i < collision_.shapes.size(); ++i) {
        const LinkShape& s = collision_.shapes[i];
        place(s, data.oMf[static_cast<std::size_t>(s.frame)], world_[i]);
    }
}

const SelfCollisionResult& SelfCollisionChecker::check(const robot::RobotData& data) {
    place_all(data);
    const double lowest = -std::numeric_limits<double>::infinity();
    std::fill(pair_depth_.begin(), pair_depth_.end(), lowest);
    const double margin = options_.margin_m;
    for (const ShapePair& sp : shape_pairs_) {
        const auto ia = static_cast<std::size_t>(sp.a), ib = static_cast<std::size_t>(sp.b);
        const double reach = bound_[ia] + bound_[ib] + margin;
        if ((world_[ia].p - world_[ib].p).squaredNorm() > reach * reach) continue;  // bounding spheres apart
        double& depth = pair_depth_[static_cast<std::size_t>(sp.pair)];
        depth = std::max(depth, penetration_depth(world_[ia], world_[ib], margin));
    }
    result_.colliding = false;
    result_.max_depth_m = 0.0;
    result_.pairs_in_contact = 0;
    int deepest = -1;
    for (std::size_t k = 0; k < pair_depth_.size(); ++k) {
        if (!(pair_depth_[k] > 0.0)) continue;
        ++result_.pairs_in_contact;
        if (pair_depth_[k] > result_.max_depth_m) {
            result_.max_depth_m = pair_depth_[k];
            deepest = static_cast<int>(k);
        }
    }
    if (deepest >= 0) {
        const LinkPair& p = tested_[static_cast<std::size_t>(deepest)];
        result_.colliding = true;
        result_.link_a = collision_.links[static_cast<std::size_t>(p.a)].name;
        result_.link_b = collision_.links[static_cast<std::size_t>(p.b)].name;
    } else {
        result_.link_a.clear();
        result_.link_b.clear();
    }
    return result_;
}

std::vector<std::pair<std::string, std::string>> SelfCollisionChecker::tested_pair_names() const {
    std::vector<std::pair<std::string, std::string>> out;
    for (const LinkPair& p : tested_)
        out.emplace_back(collision_.links[static_cast<std::size_t>(p.a)].name,
                         collision_.links[static_cast<std::size_t>(p.b)].name);
    return out;
}

}  // namespace mimic::collision
