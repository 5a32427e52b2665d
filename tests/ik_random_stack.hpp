#pragma once
// Random prioritized problems for the IK solver's tests and benchmark: dense Gaussian stacks, and
// stacks with the sparsity of a humanoid's task Jacobians (each task touches the floating base
// and the joints of its own chains), shaped like the thesis stack on HRP-2 and the same stack on
// Unitree G1. Seeded std::mt19937_64: the same seed gives the same problems.
#include <random>
#include <vector>

#include <Eigen/Core>

#include "src/ik/task_level.hpp"

namespace mimic::test {

struct StackShape {
    int n = 0;                              // variables: 6 base + joints
    std::vector<int> rows;                  // rows per level, highest priority first
    std::vector<std::vector<int>> columns;  // per level, the variables it touches (empty: all)
    int total_rows() const {
        int s = 0;
        for (int r : rows) s += r;
        return s;
    }
};

inline StackShape dense_shape(int n, std::vector<int> rows) {
    StackShape s;
    s.n = n;
    s.rows = std::move(rows);
    s.columns.assign(s.rows.size(), {});
    return s;
}

namespace detail {
inline std::vector<int> span_of(std::initializer_list<std::pair<int, int>> ranges) {
    std::vector<int> cols;
    for (auto [first, count] : ranges)
        for (int c = first; c < first + count; ++c) cols.push_back(c);
    return cols;
}
}  // namespace detail

// HRP-2, 30 joints after the base (REFERENCE.md §9): legs 2x6, chest 2, head 2, arms 2x6 + hands
// 2x1. Thesis stack (REFERENCE.md §3): feet 6D x2, CoM (x, y), head position, left wrist 6D,
// right wrist 6D, chest, waist and head orientation vectors.
inline StackShape hrp2_shape() {
    using detail::span_of;
    const int base = 0, rleg = 6, lleg = 12, chest = 18, head = 20, rarm = 22, larm = 29;
    StackShape s;
    s.n = 36;
    s.rows = {12, 2, 3, 6, 6, 3, 3, 3};
    s.columns = {span_of({{base, 6}, {rleg, 6}, {lleg, 6}}),
                 {},
                 span_of({{base, 6}, {chest, 2}, {head, 2}}),
                 span_of({{base, 6}, {chest, 2}, {larm, 6}}),
                 span_of({{base, 6}, {chest, 2}, {rarm, 6}}),
                 span_of({{base, 6}, {chest, 2}}),
                 span_of({{base, 6}}),
                 span_of({{base, 6}, {chest, 2}, {head, 2}})};
    return s;
}

// Unitree G1 29 DoF: legs 2x6, waist 3, arms 2x7; no neck, so the head follows the torso.
inline StackShape g1_shape() {
    using detail::span_of;
    const int base = 0, lleg = 6, rleg = 12, waist = 18, larm = 21, rarm = 28;
    StackShape s;
    s.n = 35;
    s.rows = {12, 2, 3, 6, 6, 3, 3, 3};
    s.columns = {span_of({{base, 6}, {lleg, 6}, {rleg, 6}}),
                 {},
                 span_of({{base, 6}, {waist, 3}}),
                 span_of({{base, 6}, {waist, 3}, {larm, 7}}),
                 span_of({{base, 6}, {waist, 3}, {rarm, 7}}),
                 span_of({{base, 6}, {waist, 3}}),
                 span_of({{base, 6}}),
                 span_of({{base, 6}, {waist, 3}})};
    return s;
}

/// Refills p with the shape's levels: N(0, 1) Jacobian entries on the touched columns, N(0,
/// target_scale) targets, unit weights, unbounded variables.
inline void fill_stack(mimic::ik::PrioritizedProblem& p, const StackShape& shape,
                       std::mt19937_64& rng, double target_scale) {
    std::normal_distribution<double> gauss(0.0, 1.0);
    p.clear();
    for (std::size_t i = 0; i < shape.rows.size(); ++i) {
        const int level = p.add_level(shape.rows[i]);
        auto jac = p.jacobian(level);
        if (shape.columns[i].empty()) {
            for (int c = 0; c < shape.n; ++c)
                for (int r = 0; r < jac.rows(); ++r) jac(r, c) = gauss(rng);
        } else {
            for (int c : shape.columns[i])
                for (int r = 0; r < jac.rows(); ++r) jac(r, c) = gauss(rng);
        }
        for (int r = 0; r < jac.rows(); ++r) p.target(level)[r] = target_scale * gauss(rng);
    }
}

/// Joint bounds of one step of dt: ranges [-U(0.3, 2), U(0.3, 2)] rad, q uniform in (a bit
/// beyond) the range, velocity limits U(2, 10) rad/s; base unbounded.
inline void fill_joint_bounds(mimic::ik::PrioritizedProblem& p, std::mt19937_64& rng, double dt,
                              double outside_fraction = 0.0) {
    const int joints = p.n_variables() - 6;
    std::uniform_real_distribution<double> range(0.3, 2.0), speed(2.0, 10.0), unit(0.0, 1.0);
    Eigen::VectorXd q(joints), q_min(joints), q_max(joints), v_max(joints);
    for (int j = 0; j < joints; ++j) {
        q_min[j] = -range(rng);
        q_max[j] = range(rng);
        v_max[j] = speed(rng);
        const double u = unit(rng);
        q[j] = q_min[j] + u * (q_max[j] - q_min[j]);
        if (unit(rng) < outside_fraction) q[j] = (u < 0.5 ? q_min[j] - 0.5 * u : q_max[j] + 0.5 * u);
    }
    mimic::ik::set_step_bounds(p, q, q_min, q_max, v_max, dt);
}

}  // namespace mimic::test
