// The strict-priority IK solver on plain matrices: priority, exactness, bounds, singularities,
// agreement with the textbook recursion, determinism and no allocation per call.
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "src/ik/prioritized_solver.hpp"
#include "src/ik/task_level.hpp"
#include "tests/ik_random_stack.hpp"
#include "tests/ik_reference_solver.hpp"

// ---- Allocation counting: every operator new, and (outside ASan, which owns malloc) every
// malloc-family call, since Eigen allocates through std::malloc rather than operator new.
namespace {
std::atomic<long> g_new_calls{0};
std::atomic<long> g_malloc_calls{0};
}  // namespace

// These replacements pair malloc with free on purpose; GCC's heuristic sees "new" paired with free.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
    ++g_new_calls;
    if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
    ++g_new_calls;
    if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
    throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

#if !defined(__SANITIZE_ADDRESS__)
#define MIMIC_COUNTS_MALLOC 1
extern "C" {
void* __libc_malloc(std::size_t);
void __libc_free(void*);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* malloc(std::size_t size) noexcept {
    ++g_malloc_calls;
    return __libc_malloc(size);
}
void free(void* p) noexcept { __libc_free(p); }
void* calloc(std::size_t count, std::size_t size) noexcept {
    ++g_malloc_calls;
    return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) noexcept {
    ++g_malloc_calls;
    return __libc_realloc(p, size);
}
void* memalign(std::size_t align, std::size_t size) noexcept {
    ++g_malloc_calls;
    return __libc_memalign(align, size);
}
void* aligned_alloc(std::size_t align, std::size_t size) noexcept {
    ++g_malloc_calls;
    return __libc_memalign(align, size);
}
int posix_memalign(void** out, std::size_t align, std::size_t size) noexcept {
    ++g_malloc_calls;
    void* p = __libc_memalign(align, size);
    if (p == nullptr) return ENOMEM;
    *out = p;
    return 0;
}
}
#endif

namespace {

using mimic::ik::PrioritizedProblem;
using mimic::ik::PrioritizedSolver;
using mimic::ik::SolverSettings;
using mimic::ik::SolveStatus;
using mimic::test::dense_shape;
using mimic::test::fill_joint_bounds;
using mimic::test::fill_stack;
using mimic::test::StackShape;

const std::vector<int> kHumanoidLevels = {12, 2, 3, 6, 6, 2, 2, 2};  // 35 rows on 36 variables

Eigen::VectorXd level_residual(const PrioritizedProblem& p, int i, const Eigen::VectorXd& dq) {
    return p.target(i) - p.jacobian(i) * dq;
}

// q <- levels [0, count) of p, same bounds.
void copy_prefix(const PrioritizedProblem& p, int count, PrioritizedProblem& q) {
    q.clear();
    for (int i = 0; i < count; ++i) {
        const int l = q.add_level(p.level(i).rows);
        q.jacobian(l) = p.jacobian(i);
        q.target(l) = p.target(i);
        q.weights(l) = p.weights(i);
    }
    q.step_min() = p.step_min();
    q.step_max() = p.step_max();
}

bool within_bounds(const PrioritizedProblem& p, const Eigen::VectorXd& dq) {
    for (int j = 0; j < p.n_variables(); ++j)
        if (!(dq[j] >= p.step_min()[j] && dq[j] <= p.step_max()[j])) return false;
    return true;
}

// Largest gap between a level's residual in the full stack and in the stack cut below it.
double priority_violation(const PrioritizedProblem& p, PrioritizedSolver& full, PrioritizedSolver& cut,
                          PrioritizedProblem& prefix) {
    full.solve(p);
    const Eigen::VectorXd dq = full.step();
    double worst = 0.0;
    for (int i = 0; i < p.n_levels(); ++i) {
        copy_prefix(p, i + 1, prefix);
        cut.solve(prefix);
        worst = std::max(worst, (level_residual(p, i, dq) - level_residual(p, i, cut.step())).norm());
    }
    return worst;
}

// ---- (a) strict priority

TEST(PrioritizedSolver, LowerLevelsNeverChangeAHigherLevelsResult) {
    const StackShape shape = dense_shape(36, kHumanoidLevels);
    PrioritizedProblem p(36, 40, 10), prefix(36, 40, 10);
    PrioritizedSolver full(36, 40, 10), cut(36, 40, 10);
    std::mt19937_64 rng(20261214);
    int used = 0, used_limited = 0, clamps = 0;
    double worst = 0.0, worst_limited = 0.0;
    for (int trial = 0; trial < 400; ++trial) {
        fill_stack(p, shape, rng, 0.3);
        const bool bounded = trial % 2 == 1;
        if (bounded) fill_joint_bounds(p, rng, 0.02);
        full.solve(p);
        if (full.report().damped_levels > 0) continue;  // the exact statement needs no damping
        const double v = priority_violation(p, full, cut, prefix);
        if (bounded) {
            worst_limited = std::max(worst_limited, v);
            ++used_limited;
            clamps += full.report().clamped_variables;
        } else {
            worst = std::max(worst, v);
            ++used;
        }
    }
    EXPECT_GT(used, 150);
    EXPECT_GT(used_limited, 150);
    EXPECT_GT(clamps, 5 * used_limited);  // the bounds really acted on the bounded half
    EXPECT_LE(worst, 1e-9);
    EXPECT_LE(worst_limited, 1e-9);  // also with bounds: a level's clamps never reach higher levels
    std::printf("strict priority: %d unbounded stacks, worst %.3g; %d bounded (%.1f clamps each), worst %.3g\n",
                used, worst, used_limited, static_cast<double>(clamps) / used_limited, worst_limited);
}

// The same statement, and the box, on stacks with the thesis stack's sparsity on HRP-2 and G1:
// each level touches only its chain and the base, the case the solver's first-level reordering
// and its products over the moved variables are for (the dense stacks above never take them).
TEST(PrioritizedSolver, HumanoidShapedStacksKeepPriorityAndBounds) {
    for (const StackShape& shape : {mimic::test::hrp2_shape(), mimic::test::g1_shape()}) {
        const int n = shape.n;
        PrioritizedProblem p(n, 40, 10), prefix(n, 40, 10);
        // No damping (lambda_max = 0): the last levels are rank-deficient here (38 rows on 35 or
        // 36 variables), and the exact statement is about the undamped hierarchy.
        const mimic::ik::SolverSettings exact{0.05, 0.0};
        PrioritizedSolver full(n, 40, 10, exact), cut(n, 40, 10, exact);
        std::mt19937_64 rng(777 + n);
        int used = 0, clamps = 0, releases = 0, outside = 0, nonfinite = 0;
        double worst = 0.0;
        for (int trial = 0; trial < 600; ++trial) {
            const bool unreachable = trial % 10 == 0;
            fill_stack(p, shape, rng, unreachable ? 1e6 : 0.3);
            if (trial % 2 == 1) fill_joint_bounds(p, rng, 0.02, 0.05);
            full.solve(p);
            clamps += full.report().clamped_variables;
            releases += full.report().released_variables;
            if (!within_bounds(p, full.step())) ++outside;
            if (!full.step().allFinite()) ++nonfinite;
            if (unreachable || full.report().damped_levels > 0) continue;
            worst = std::max(worst, priority_violation(p, full, cut, prefix));
            ++used;
        }
        EXPECT_EQ(outside, 0);
        EXPECT_EQ(nonfinite, 0);
        EXPECT_GT(used, 400);
        EXPECT_GT(clamps, 600);  // the bounds acted: on the first level too
        EXPECT_LE(worst, 1e-9);
        std::printf("n = %d humanoid-shaped: %d undamped stacks, worst priority gap %.3g; %d clamps, %d releases, "
                    "%d outside the box\n", n, used, worst, clamps, releases, outside);
    }
}

// With damping active, level 1 hands its damped directions (sigma < epsilon) to the lower levels
// with weight sqrt(1 - sigma^2/(sigma^2 + lambda^2)) so the step stays continuous through the
// singularity. What the comparison then means: a lower level may change level 1's residual, but
// only inside the span of level 1's damped left singular vectors, and by at most epsilon times
// the extra motion.
TEST(PrioritizedSolver, WithDampingLowerLevelsMoveOnlyTheDampedDirections) {
    const int n = 36;
    std::mt19937_64 rng(7);
    PrioritizedProblem p(n, 40, 10), prefix(n, 40, 10);
    PrioritizedSolver full(n, 40, 10), cut(n, 40, 10);
    const SolverSettings s = full.settings();
    int checked = 0;
    double worst_outside = 0.0, worst_ratio = 0.0, largest_change = 0.0;
    for (int trial = 0; trial < 50; ++trial) {
        fill_stack(p, dense_shape(n, {6, 6, 6}), rng, 0.3);
        // Make level 1 nearly singular: its last row approaches its first one.
        auto j1 = p.jacobian(0);
        j1.row(5) = j1.row(0) + 1e-3 * (trial + 1) * j1.row(5) / j1.row(5).norm();
        full.solve(p);
        ASSERT_EQ(full.report().status, SolveStatus::singular);
        copy_prefix(p, 1, prefix);
        cut.solve(prefix);
        const Eigen::VectorXd change = level_residual(p, 0, full.step()) - level_residual(p, 0, cut.step());
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(j1), Eigen::ComputeThinU);
        Eigen::VectorXd outside = change;
        for (int c = 0; c < svd.singularValues().size(); ++c)
            if (svd.singularValues()[c] < s.epsilon)
                outside -= svd.matrixU().col(c) * svd.matrixU().col(c).dot(change);
        worst_outside = std::max(worst_outside, outside.norm());
        worst_ratio = std::max(worst_ratio, change.norm() / (full.step() - cut.step()).norm());
        largest_change = std::max(largest_change, change.norm());
        ++checked;
    }
    EXPECT_EQ(checked, 50);
    EXPECT_LE(worst_outside, 1e-9);
    EXPECT_LE(worst_ratio, s.epsilon);
    EXPECT_GT(largest_change, 1e-6);  // the effect is real, not a rounding artefact
    std::printf("damped: change outside damped span %.3g, |change|/|extra motion| <= %.3g, largest change %.3g\n",
                worst_outside, worst_ratio, largest_change);
}

// ---- (b) the top level is solved exactly when it can be

TEST(PrioritizedSolver, SolvesTheTopLevelExactlyWhenFeasible) {
    const int n = 36;
    std::mt19937_64 rng(11);
    PrioritizedProblem p(n, 40, 10);
    PrioritizedSolver solver(n, 40, 10);
    double worst_free = 0.0, worst_bounded = 0.0;
    int bounded_with_clamps = 0;
    for (int trial = 0; trial < 200; ++trial) {
        fill_stack(p, dense_shape(n, kHumanoidLevels), rng, 1.0);
        solver.solve(p);
        ASSERT_NE(solver.report().status, SolveStatus::invalid_problem);
        worst_free = std::max(worst_free, solver.residual_norm(0) / p.target(0).norm());

        // A target reached by some dq* inside the box, while the minimum-norm answer leaves it.
        fill_joint_bounds(p, rng, 0.02);
        Eigen::VectorXd inside(n);
        std::uniform_real_distribution<double> unit(0.1, 0.9);
        for (int j = 0; j < n; ++j) {
            const double lo = std::max(p.step_min()[j], -1.0), hi = std::min(p.step_max()[j], 1.0);
            inside[j] = lo + unit(rng) * (hi - lo);
        }
        p.target(0) = p.jacobian(0) * inside;
        solver.solve(p);
        ASSERT_TRUE(within_bounds(p, solver.step()));
        if (solver.report().clamped_variables > 0) ++bounded_with_clamps;
        worst_bounded = std::max(worst_bounded, solver.residual_norm(0) / p.target(0).norm());
    }
    EXPECT_LE(worst_free, 1e-12);
    EXPECT_LE(worst_bounded, 1e-9);
    EXPECT_GT(bounded_with_clamps, 150);
    std::printf("top level relative residual: free %.3g, bounded %.3g (%d of 200 clamped)\n", worst_free,
                worst_bounded, bounded_with_clamps);
}

// ---- (c) the bounds are never exceeded

TEST(PrioritizedSolver, NeverLeavesTheBoundsOverHundredThousandStacks) {
    const int n = 36;
    PrioritizedProblem p(n, 48, 10);
    PrioritizedSolver solver(n, 48, 10);
    std::mt19937_64 rng(424242);
    std::uniform_int_distribution<int> rows(0, 8), levels(1, 8), pick(0, 9);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    long outside = 0, nonfinite = 0, clamped = 0, singular = 0;
#if defined(__SANITIZE_ADDRESS__)
    const int trials = 10000;  // ASan/UBSan builds run ten times slower: a tenth of the stacks
#else
    const int trials = 100000;
#endif
    for (int trial = 0; trial < trials; ++trial) {
        std::vector<int> sizes(static_cast<std::size_t>(levels(rng)));
        int total = 0;
        for (int& s : sizes) total += (s = std::min(rows(rng), 48 - total));
        const int kind = pick(rng);
        const double scale = kind == 0 ? 1e6 : (kind == 1 ? 1e-9 : 0.5);  // unreachable, tiny, usual
        fill_stack(p, dense_shape(n, sizes), rng, scale);
        for (int i = 0; i < p.n_levels(); ++i) {
            auto jac = p.jacobian(i);
            if (jac.rows() >= 2 && pick(rng) == 0) jac.row(1) = jac.row(0);                // parallel rows
            if (jac.rows() >= 1 && pick(rng) == 0) p.weights(i)[0] = 0.0;                  // ignored row
            if (pick(rng) == 0) jac.leftCols(6).setZero();                                 // no base
        }
        fill_joint_bounds(p, rng, 0.01 + 0.1 * unit(rng), 0.1);
        for (int j = 6; j < n; ++j) {
            if (pick(rng) == 0) p.step_min()[j] = p.step_max()[j];  // empty range
            if (pick(rng) == 0 && p.step_max()[j] >= 0.0) p.step_min()[j] = 0.0;  // on a bound
        }
        const auto& report = solver.solve(p);
        if (!solver.step().allFinite()) ++nonfinite;
        if (!within_bounds(p, solver.step())) ++outside;
        ASSERT_NE(report.status, SolveStatus::invalid_problem) << "trial " << trial;
        clamped += report.clamped_variables > 0;
        singular += report.status == SolveStatus::singular;
    }
    EXPECT_EQ(outside, 0);
    EXPECT_EQ(nonfinite, 0);
    EXPECT_GT(clamped, trials / 2);
    std::printf("%d stacks: %ld outside the box, %ld clamped, %ld singular\n", trials, outside, clamped, singular);
}

// Box-constrained least squares min ||A x - b||, lo <= x <= hi, A of full column rank: the
// unique optimum by cyclic coordinate descent (exact minimisation along each coordinate, then the
// clamp), which converges for a strictly convex quadratic (Luo & Tseng 1992).
Eigen::VectorXd box_least_squares(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                  const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
    const Eigen::MatrixXd h = a.transpose() * a;
    const Eigen::VectorXd c = a.transpose() * b;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(a.cols()).cwiseMax(lo).cwiseMin(hi);
    for (int sweep = 0; sweep < 20000; ++sweep) {
        double moved = 0.0;
        for (int j = 0; j < a.cols(); ++j) {
            const double g = h.row(j).dot(x) - c[j];
            const double next = std::clamp(x[j] - g / h(j, j), lo[j], hi[j]);
            moved = std::max(moved, std::abs(next - x[j]));
            x[j] = next;
        }
        if (moved < 1e-15) break;
    }
    return x;
}

// A level whose step first runs into a bound that its optimum does not touch: the ratio test
// fixes that variable, and only a release (the bound's multiplier has the wrong sign) lets the
// level reach its optimum. Without releases the level stopped short on 202 of these 2,000 (up to 0.35 in residual).
TEST(PrioritizedSolver, OneLevelReachesTheBoxConstrainedOptimum) {
    const int n = 8, m = 12;
    PrioritizedProblem p(n, m, 1);
    PrioritizedSolver solver(n, m, 1, SolverSettings{1e-6, 0.0});
    std::mt19937_64 rng(2024);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::uniform_real_distribution<double> width(0.05, 0.6);
    int short_of_optimum = 0, released = 0;
    double worst = 0.0;
    const int trials = 2000;
    for (int trial = 0; trial < trials; ++trial) {
        p.clear();
        const int l = p.add_level(m);
        for (int r = 0; r < m; ++r) {
            for (int c = 0; c < n; ++c) p.jacobian(l)(r, c) = gauss(rng);
            p.target(l)[r] = gauss(rng);
        }
        for (int j = 0; j < n; ++j) {
            p.step_min()[j] = -width(rng);
            p.step_max()[j] = width(rng);
        }
        solver.solve(p);
        const Eigen::VectorXd ref = box_least_squares(p.jacobian(l), p.target(l), p.step_min(), p.step_max());
        const double gap = (p.target(l) - p.jacobian(l) * solver.step()).norm() -
                           (p.target(l) - p.jacobian(l) * ref).norm();
        worst = std::max(worst, std::abs(gap));
        short_of_optimum += gap > 1e-9;
        released += solver.report().released_variables > 0;
        ASSERT_TRUE(within_bounds(p, solver.step()));
    }
    EXPECT_EQ(short_of_optimum, 0) << "worst residual gap " << worst;
    EXPECT_LT(worst, 1e-9);
    EXPECT_GT(released, trials / 20);  // the case is common, not a corner
    std::printf("%d one-level boxes: %d needed a release, worst gap to the optimum %.2g\n", trials, released, worst);
}

// ---- (d) singularities: bounded, continuous steps

// Bound on the step of an unbounded stack: level i moves at most G ||W^1/2 (dx_i - J_i dq_{i-1})||
// with G = max_level_gain (the free basis has norm <= 1), so by induction
// ||dq_i|| <= ||dq_{i-1}|| + G (||W^1/2 dx_i|| + ||W^1/2 J_i|| ||dq_{i-1}||).
double step_bound(const PrioritizedProblem& p, const SolverSettings& s) {
    const double gain = PrioritizedSolver::max_level_gain(s);
    double bound = 0.0;
    for (int i = 0; i < p.n_levels(); ++i) {
        const Eigen::VectorXd w = p.weights(i).cwiseSqrt();
        const double jnorm = Eigen::JacobiSVD<Eigen::MatrixXd>(w.asDiagonal() * p.jacobian(i)).singularValues()[0];
        bound += gain * ((w.asDiagonal() * p.target(i)).norm() + jnorm * bound);
    }
    return bound;
}

TEST(PrioritizedSolver, MaxLevelGainMatchesTheDampingCurve) {
    const SolverSettings s;
    double sup = 0.0;
    for (int i = 1; i <= 200000; ++i) {
        const double sigma = 1e-6 * i;  // 0 .. 0.2, across epsilon = 0.05
        double g = 1.0 / sigma;
        if (sigma < s.epsilon) {
            const double lam2 = (1.0 - std::pow(sigma / s.epsilon, 2)) * s.lambda_max * s.lambda_max;
            g = sigma / (sigma * sigma + lam2);
        }
        sup = std::max(sup, g);
    }
    const double gain = PrioritizedSolver::max_level_gain(s);
    EXPECT_NEAR(sup, gain, 1e-6 * gain);
    EXPECT_NEAR(gain, 27.277236, 1e-5);  // 1 / (2 * 0.02 * sqrt(1 - 0.16))
}

TEST(PrioritizedSolver, RankDeficientAndParallelRowsGiveBoundedSteps) {
    const int n = 36;
    std::mt19937_64 rng(5);
    std::normal_distribution<double> gauss(0.0, 1.0);
    PrioritizedProblem p(n, 40, 10);
    PrioritizedSolver solver(n, 40, 10);
    for (int trial = 0; trial < 100; ++trial) {
        fill_stack(p, dense_shape(n, {6, 3, 6}), rng, 0.5);
        // Level 1: rank 3 (6 rows from 3), level 2: two parallel rows asking for opposite motions.
        Eigen::MatrixXd a = Eigen::MatrixXd::NullaryExpr(6, 3, [&] { return gauss(rng); });
        Eigen::MatrixXd b = Eigen::MatrixXd::NullaryExpr(3, n, [&] { return gauss(rng); });
        p.jacobian(0) = a * b;
        p.jacobian(1).row(1) = p.jacobian(1).row(0);
        p.target(1)[1] = -p.target(1)[0];
        solver.solve(p);
        EXPECT_EQ(solver.report().status, SolveStatus::singular);
        EXPECT_GE(solver.report().damped_levels, 2);
        ASSERT_TRUE(solver.step().allFinite());
        EXPECT_LE(solver.step().norm(), step_bound(p, solver.settings()));
        // The parallel rows are met half way (their least-squares optimum): j dq = 0, residuals
        // equal and opposite; level 3 cannot change that, the direction is locked.
        const Eigen::VectorXd r1 = level_residual(p, 1, solver.step());
        EXPECT_NEAR(r1[0] + r1[1], 0.0, 1e-9);
    }
}

// J(t): rows a and a cos t + b sin t (a, b orthonormal), singular at t = 0 where the two rows
// want opposite motions; sigma_min = sqrt(1 - cos t) ~ |t| / sqrt(2). Sweeping t through 0:
// the damped step stays below its bound and moves continuously. Jump bound: the damped gain
// g(sigma) = sigma / (sigma^2 + lambda^2(sigma)) has |g'| <= 1/lambda_max^2 and ||dJ/dt|| = 1,
// so a step of dt in t moves dq by about ||e|| dt / lambda_max^2 at most (times 2 for the
// rotation of the singular vectors).
TEST(PrioritizedSolver, StepIsBoundedAndContinuousThroughASingularity) {
    const int n = 36;
    std::mt19937_64 rng(99);
    PrioritizedProblem p(n, 40, 10);
    PrioritizedSolver solver(n, 40, 10);
    fill_stack(p, dense_shape(n, {2, 4}), rng, 0.5);
    Eigen::MatrixXd ab = Eigen::MatrixXd::Random(n, 2);
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(ab);
    const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(n, 2);
    const Eigen::RowVectorXd a = q.col(0).transpose(), b = q.col(1).transpose();
    p.target(0) << 0.1, -0.1;
    const SolverSettings s = solver.settings();
    const double dt = 1e-4;
    const double jump_bound = 2.0 * p.target(0).norm() * dt / (s.lambda_max * s.lambda_max);
    Eigen::VectorXd previous;
    double max_jump = 0.0, max_step = 0.0, max_reference_step = 0.0, worst_margin = 0.0;
    for (int i = -2000; i <= 2000; ++i) {
        const double t = i * dt;
        p.jacobian(0).row(0) = a;
        p.jacobian(0).row(1) = a * std::cos(t) + b * std::sin(t);
        solver.solve(p);
        const Eigen::VectorXd dq = solver.step();
        ASSERT_TRUE(dq.allFinite());
        worst_margin = std::max(worst_margin, dq.norm() / step_bound(p, s));
        if (i > -2000) max_jump = std::max(max_jump, (dq - previous).norm());
        previous = dq;
        max_step = std::max(max_step, dq.norm());
        if (i != 0) max_reference_step = std::max(max_reference_step, mimic::test::reference_prioritized_step(p).norm());
    }
    EXPECT_LE(worst_margin, 1.0);
    EXPECT_LE(max_jump, jump_bound);
    EXPECT_GT(max_reference_step, 100.0 * max_step);  // the undamped recursion blows up here
    std::printf("through the singularity: max |dq| %.3g, max jump %.3g (bound %.3g), undamped max |dq| %.3g\n",
                max_step, max_jump, jump_bound, max_reference_step);
}

// ---- (e) agreement with the textbook recursion on unbounded problems

TEST(PrioritizedSolver, MatchesTheNaiveSvdRecursionOnUnboundedProblems) {
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> weight(0.2, 3.0);
    double worst = 0.0;
    int compared = 0;
    for (const StackShape& shape : {dense_shape(36, kHumanoidLevels), mimic::test::hrp2_shape(),
                                    mimic::test::g1_shape(), dense_shape(20, {4, 30, 3})}) {
        PrioritizedProblem p(shape.n, 48, 10);
        PrioritizedSolver solver(shape.n, 48, 10);
        for (int trial = 0; trial < 100; ++trial) {
            fill_stack(p, shape, rng, 0.3);
            if (trial % 2 == 0)
                for (int i = 0; i < p.n_levels(); ++i)
                    for (int r = 0; r < p.level(i).rows; ++r) p.weights(i)[r] = weight(rng);
            solver.solve(p);
            if (solver.report().damped_levels > 0) continue;
            const Eigen::VectorXd reference = mimic::test::reference_prioritized_step(p);
            const double gap = (solver.step() - reference).norm() / std::max(1.0, reference.norm());
            if (gap > 1e-9) std::printf("shape n=%d trial %d gap %.3g\n", shape.n, trial, gap);
            worst = std::max(worst, gap);
            ++compared;
        }
    }
    EXPECT_GT(compared, 200);
    EXPECT_LE(worst, 1e-9);
    std::printf("vs naive SVD recursion: %d problems, worst relative gap %.3g\n", compared, worst);
}

TEST(PrioritizedSolver, MatchesTheDampedPseudoInverseOnOneLevel) {
    const int n = 36;
    std::mt19937_64 rng(31);
    PrioritizedProblem p(n, 40, 10);
    PrioritizedSolver solver(n, 40, 10);
    double worst = 0.0;
    for (int trial = 0; trial < 100; ++trial) {
        fill_stack(p, dense_shape(n, {6}), rng, 0.3);
        p.jacobian(0).row(5) = p.jacobian(0).row(4) + 0.001 * trial * p.jacobian(0).row(5);
        solver.solve(p);
        const Eigen::VectorXd reference = mimic::test::reference_prioritized_step(p, solver.settings());
        worst = std::max(worst, (solver.step() - reference).norm());
    }
    EXPECT_LE(worst, 1e-9);
}

// ---- (f) determinism, allocation, validation

TEST(PrioritizedSolver, IsBitwiseDeterministic) {
    const StackShape shape = mimic::test::hrp2_shape();
    PrioritizedProblem p(36, 40, 10), other(36, 40, 10);
    PrioritizedSolver first(36, 40, 10), second(36, 40, 10);
    std::mt19937_64 rng(3);
    for (int trial = 0; trial < 200; ++trial) {
        fill_stack(p, shape, rng, 0.05);
        fill_joint_bounds(p, rng, 0.01, 0.05);
        first.solve(p);
        const Eigen::VectorXd once = first.step();
        fill_stack(other, shape, rng, 0.5);  // something else in between
        second.solve(other);
        second.solve(p);
        first.solve(p);
        ASSERT_EQ(0, std::memcmp(once.data(), first.step().data(), sizeof(double) * 36));
        ASSERT_EQ(0, std::memcmp(once.data(), second.step().data(), sizeof(double) * 36));
    }
}

TEST(PrioritizedSolver, AllocatesNothingPerSolve) {
    std::vector<PrioritizedProblem> problems;
    std::mt19937_64 rng(8);
    for (int i = 0; i < 60; ++i) {
        problems.emplace_back(36, 40, 10);
        const StackShape shape = i % 3 == 0 ? dense_shape(36, kHumanoidLevels) : mimic::test::hrp2_shape();
        fill_stack(problems.back(), shape, rng, i % 5 == 0 ? 1e4 : 0.05);
        if (i % 2 == 0) fill_joint_bounds(problems.back(), rng, 0.01, 0.1);
        if (i % 7 == 0) problems.back().jacobian(1).row(1) = problems.back().jacobian(1).row(0);
    }
    PrioritizedSolver solver(36, 40, 10);
    solver.solve(problems[0]);
    int statuses[4] = {0, 0, 0, 0};
    const long new_before = g_new_calls.load();
    const long malloc_before = g_malloc_calls.load();
    int released = 0;  // the release path (basis rebuilt from the level's copy) is covered too
    for (const PrioritizedProblem& p : problems) {
        ++statuses[static_cast<int>(solver.solve(p).status)];
        released += solver.report().released_variables;
    }
    const long new_calls = g_new_calls.load() - new_before;
    const long malloc_calls = g_malloc_calls.load() - malloc_before;
    EXPECT_EQ(new_calls, 0);
    EXPECT_EQ(malloc_calls, 0);
    EXPECT_GT(released, 0);
    EXPECT_GT(statuses[static_cast<int>(SolveStatus::limited)] + statuses[static_cast<int>(SolveStatus::singular)], 10);
    EXPECT_GT(statuses[static_cast<int>(SolveStatus::converged)] + statuses[static_cast<int>(SolveStatus::singular)], 10);
#if !defined(MIMIC_COUNTS_MALLOC)
    std::printf("malloc not counted under ASan (it owns malloc); operator new counted\n");
#endif
    // The counter itself works: a solver construction allocates.
    const long before = g_new_calls.load() + g_malloc_calls.load();
    PrioritizedSolver another(36, 40, 10);
    EXPECT_GT(g_new_calls.load() + g_malloc_calls.load(), before);
}

TEST(PrioritizedSolver, RejectsInvalidProblemsWithoutNaN) {
    PrioritizedProblem p(8, 6, 3);
    PrioritizedSolver solver(8, 6, 3);
    std::mt19937_64 rng(1);
    fill_stack(p, dense_shape(8, {3, 3}), rng, 0.1);
    p.jacobian(1)(2, 4) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(solver.solve(p).status, SolveStatus::invalid_problem);
    EXPECT_TRUE(solver.step().allFinite());
    fill_stack(p, dense_shape(8, {3, 3}), rng, 0.1);
    p.step_min()[3] = 0.2;
    p.step_max()[3] = 0.1;
    EXPECT_EQ(solver.solve(p).status, SolveStatus::invalid_problem);
    p.step_max()[3] = 0.3;
    p.weights(0)[1] = -1.0;
    EXPECT_EQ(solver.solve(p).status, SolveStatus::invalid_problem);
    p.weights(0)[1] = 1.0;
    EXPECT_NE(solver.solve(p).status, SolveStatus::invalid_problem);
    EXPECT_GE(solver.step()[3], 0.2);  // dq = 0 is outside this box: the step starts inside it
    PrioritizedProblem bigger(9, 6, 3);
    EXPECT_EQ(solver.solve(bigger).status, SolveStatus::invalid_problem);
    EXPECT_THROW(p.add_level(1), std::length_error);
    EXPECT_THROW(PrioritizedSolver(4, 4, 4, SolverSettings{0.0, 0.1}), std::invalid_argument);
}

TEST(StepBounds, IntersectsRangeAndSpeedAndHeadsBackFromOutside) {
    PrioritizedProblem p(9, 1, 1);
    Eigen::Vector3d q(0.0, 0.95, 1.5), q_min(-1, -1, -1), q_max(1, 1, 1), v_max(2, 2, 2);
    mimic::ik::set_step_bounds(p, q, q_min, q_max, v_max, 0.1);
    EXPECT_EQ(p.step_min()[0], -std::numeric_limits<double>::infinity());
    EXPECT_EQ(p.step_max()[5], std::numeric_limits<double>::infinity());
    EXPECT_DOUBLE_EQ(p.step_min()[6], -0.2);
    EXPECT_DOUBLE_EQ(p.step_max()[6], 0.2);
    EXPECT_DOUBLE_EQ(p.step_min()[7], -0.2);
    EXPECT_NEAR(p.step_max()[7], 0.05, 1e-15);
    EXPECT_DOUBLE_EQ(p.step_min()[8], -0.2);  // 0.5 rad beyond q_max: back at full speed
    EXPECT_DOUBLE_EQ(p.step_max()[8], -0.2);
}

}  // namespace

// With SolverSettings::reopen_bounds_below, a bound that a level ran into stays an inequality for
// the levels below: they may move the variable back into its range within the level's null space,
// the exact feasible set of the lexicographic optimum. Level 1 wants
// x0 + x1 = 3 (its minimum-norm step 1.5, 1.5 puts x0 past its bound 1, so x0 = 1, x1 = 2);
// level 2 wants x0 = 0, which the null space of level 1 (x0 - x1 direction) allows: (0, 3).
// Clamped for every lower level (the old rule) the answer stayed (1, 2).
TEST(PrioritizedSolver, LowerLevelsMayMoveAVariableBackFromAHigherLevelsBound) {
    for (const bool reopen : {true, false}) {
        PrioritizedProblem p(2, 4, 2);
        p.add_level(1);
        p.add_level(1);
        p.jacobian(0) << 1.0, 1.0;
        p.target(0) << 3.0;
        p.jacobian(1) << 1.0, 0.0;
        p.step_min() << -1.0, -10.0;
        p.step_max() << 1.0, 10.0;
        for (const double wanted : {0.0, -0.5, 5.0}) {
            p.target(1) << wanted;
            SolverSettings settings;
            settings.reopen_bounds_below = reopen;
            PrioritizedSolver solver(2, 4, 2, settings);
            solver.solve(p);
            const Eigen::VectorXd& x = solver.step();
            EXPECT_NEAR(x[0] + x[1], 3.0, 1e-12) << "level 1 keeps its optimum";
            // Pushed outward (5) the variable stays on its bound either way.
            const double expected = reopen ? std::min(wanted, 1.0) : 1.0;
            EXPECT_NEAR(x[0], expected, 1e-12) << "reopen " << reopen << " wanted " << wanted;
        }
    }
}
