// DART's collision detection (FCL with primitive shapes) on a URDF loaded by DART's own loader: the
// reference the self-collision tests and benchmark compare mimic's checker with. Only the link
// pairs mimic tests are enabled in DART (every other pair is black-listed), so both answer the same
// question. Header-only; only targets whose name contains "dart" or "self_collision" link DART.
#pragma once

#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <dart/collision/CollisionFilter.hpp>
#include <dart/collision/CollisionGroup.hpp>
#include <dart/collision/CollisionObject.hpp>
#include <dart/collision/fcl/FCLCollisionDetector.hpp>
#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/Joint.hpp>
#include <dart/dynamics/ShapeNode.hpp>
#include <dart/dynamics/Skeleton.hpp>
#include <dart/utils/urdf/DartLoader.hpp>

#include "src/robot/robot_model.hpp"

namespace mimic::test {

class DartSelfCollision {
public:
    struct Answer {
        bool colliding = false;
        double max_depth_m = 0.0;  // FCL's deepest contact
        std::set<std::pair<std::string, std::string>> pairs;  // sorted (a < b) names of touching links
    };

    DartSelfCollision(const std::string& urdf_path, const robot::RobotModel& model,
                      const std::vector<std::pair<std::string, std::string>>& tested_pairs) {
        dart::utils::DartLoader loader;
        skeleton_ = loader.parseSkeleton(dart::common::Uri::createFromPath(urdf_path));
        if (!skeleton_) throw std::runtime_error(urdf_path + ": DART cannot load it");
        skeleton_->enableSelfCollisionCheck();
        skeleton_->enableAdjacentBodyCheck();  // the black list alone decides
        for (const robot::Joint& j : model.joints) {
            dart::dynamics::Joint* dj = skeleton_->getJoint(j.name);
            if (!dj) throw std::runtime_error(urdf_path + ": DART has no joint " + j.name);
            joints_.emplace_back(dj, j.iq);
        }
        std::set<std::pair<std::string, std::string>> tested;
        for (const auto& [a, b] : tested_pairs) tested.insert(a < b ? std::make_pair(a, b) : std::make_pair(b, a));
        auto filter = std::make_shared<dart::collision::BodyNodeCollisionFilter>();
        std::vector<dart::dynamics::BodyNode*> with_shapes;
        for (std::size_t i = 0; i < skeleton_->getNumBodyNodes(); ++i) {
            dart::dynamics::BodyNode* body = skeleton_->getBodyNode(i);
            if (body->getNumShapeNodesWith<dart::dynamics::CollisionAspect>() > 0) with_shapes.push_back(body);
        }
        for (std::size_t i = 0; i < with_shapes.size(); ++i)
            for (std::size_t k = i + 1; k < with_shapes.size(); ++k) {
                std::string a = with_shapes[i]->getName(), b = with_shapes[k]->getName();
                if (b < a) std::swap(a, b);
                if (!tested.count({a, b})) filter->addBodyNodePairToBlackList(with_shapes[i], with_shapes[k]);
            }
        detector_ = dart::collision::FCLCollisionDetector::create();
        detector_->setPrimitiveShapeType(dart::collision::FCLCollisionDetector::PRIMITIVE);
        group_ = detector_->createCollisionGroup(skeleton_.get());
        option_.enableContact = true;
        option_.maxNumContacts = 1000;
        option_.collisionFilter = filter;
        fast_option_ = option_;
        fast_option_.enableContact = false;
        fast_option_.maxNumContacts = 1;
    }

    void set_posture(const Eigen::VectorXd& q) {
        // mimic's base stays at the identity in these comparisons, as does DART's free root joint.
        for (const auto& [joint, iq] : joints_) joint->setPosition(0, q[iq]);
    }

    // Yes/no only (the benchmark's baseline: what a self-collision metric needs).
    bool collides(const Eigen::VectorXd& q) {
        set_posture(q);
        return group_->collide(fast_option_, nullptr);
    }

    Answer answer(const Eigen::VectorXd& q) {
        set_posture(q);
        dart::collision::CollisionResult result;
        Answer out;
        out.colliding = group_->collide(option_, &result);
        for (std::size_t k = 0; k < result.getNumContacts(); ++k) {
            const dart::collision::Contact& c = result.getContact(k);
            out.max_depth_m = std::max(out.max_depth_m, c.penetrationDepth);
            std::string a = c.collisionObject1->getShapeFrame()->asShapeNode()->getBodyNodePtr()->getName();
            std::string b = c.collisionObject2->getShapeFrame()->asShapeNode()->getBodyNodePtr()->getName();
            if (b < a) std::swap(a, b);
            out.pairs.insert({a, b});
        }
        return out;
    }

private:
    dart::dynamics::SkeletonPtr skeleton_;
    std::vector<std::pair<dart::dynamics::Joint*, int>> joints_;
    std::shared_ptr<dart::collision::FCLCollisionDetector> detector_;
    std::unique_ptr<dart::collision::CollisionGroup> group_;
    dart::collision::CollisionOption option_, fast_option_;
};

}  // namespace mimic::test
