// The per-frame inverse kinematics of a retargeting: the task stack of a RobotSetup turned into
// task objects once, then for every frame: warm start from the previous solution plus the previous
// frame's motion (targets move smoothly, so this predicts the solution to second order), iterate
// (kinematics, fill the levels, bounds, prioritized solve, integrate) while some level still
// converges, at most `max_iterations` times.
//
// Stopping rule, level by level: a level is done when its error is below `tolerance`, or when the
// last iteration removed less than the fraction `stall_ratio` of it. A gain-1 Gauss-Newton step on
// a reachable level removes nearly all of its error (quadratic convergence); an unreachable level
// converges to its least-squares residual, a fixed point where every further step is tiny, and a
// level that only crawls (its error in directions the damping or a higher level holds back) would
// need hundreds of iterations for what the next frame's warm start carries on anyway. The frame
// stops when every level is done: on a real take most frames take one or two iterations, where
// "error < tolerance for all" never holds (a lower level is nearly always unreachable).
//
// Bounds (thesis 4.5.2: "without joint position or velocity limit violations"): each frame's joint
// motion stays inside the position limits intersected with q_previous +- v_max dt, a budget the
// iterations of the frame share, so the solved motion never exceeds a velocity limit. Within that
// box, the joint acceleration is bounded too: q_prev + (qdot_prev +- a_max dt) dt, where qdot_prev
// is the last frame's joint velocity. Without it, joints that the lower levels push against a
// bound reverse at full speed from frame to frame (hundreds of rad/s^2, which the multi-body ZMP
// sees as a robot about to fall). Position and velocity limits are hard; where the acceleration
// box does not meet them (a joint arriving fast at its limit), the acceleration gives way.
// One FrameSolver per thread; the RobotSetup is shared. No allocation in solve().
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "src/collision/collision_distance.hpp"
#include "src/ik/prioritized_solver.hpp"
#include "src/ik/task_level.hpp"
#include "src/ik/tasks.hpp"
#include "src/retarget/direction_task.hpp"
#include "src/retarget/frame_targets.hpp"
#include "src/retarget/point_tasks.hpp"
#include "src/retarget/reach_limit.hpp"
#include "src/retarget/robot_setup.hpp"
#include "src/robot/robot_data.hpp"

namespace mimic::retarget {

struct FrameSolverOptions {
    int max_iterations = 20;
    double tolerance = 1e-5;       // m or rad, largest task error (max norm) that counts as solved
    // Joint acceleration bound: > 0 the same for every joint (rad/s^2, m/s^2); with
    // robot_acceleration_bound each joint's own, what its motor can give what it swings
    // (RobotSetup::a_max); neither (the default): none. Measured in docs/retarget.md ("Joint
    // accelerations"): on the slow boxing take it halves the 95th percentile of the joints'
    // accelerations and moves the ZMP inside on 88% of the frames instead of 80%, but a greedy
    // per-frame solver that may not speed up lags the fast take (head 26 mm): not the default yet.
    double max_acceleration = 0.0;
    bool robot_acceleration_bound = false;
    double min_step = 1e-4;        // rad: stop when the step's largest entry is below this (0.05 mm at 0.5 m)
    // A level is done when an iteration leaves more than this fraction of its error (stalled).
    double stall_ratio = 0.5;
    bool predict = true;           // warm start with the previous frame's motion
    double max_step = 0.05;        // rad per iteration and joint (trust region); <= 0: none
    // Damping only below sigma = 0.005 (bench_thesis_stack's): with the solver's default 0.05 /
    // 0.02 the lower levels crawl and stop at a different place every frame.
    ik::SolverSettings solver{0.005, 0.002};
    // Chest, waist and head with the thesis's error V_target x V (REFERENCE section 3,
    // ik::OrientationVectorTask, whose error past 90 degrees is 2 - sin(theta) so that it no
    // longer turns a trunk pulled past 90 degrees half a turn round) instead of the angle
    // (src/retarget/direction_task.hpp). Both are path dependent on fast takes; on cmu_02_05 the
    // angle gave G1 head 0.31 mm and wrists 14 / 20 mm, the cross product 1.03 mm and 29 / 29 mm.
    // The character validation uses the cross product (src/character/character_validation.cpp).
    bool cross_product_directions = false;
    // The CoM level leaves the arm joints that sit on a bound of this iteration's box to the
    // levels below (their CoM columns are zeroed; the CoM they move is corrected at the next
    // iteration). Why: the solver fixes a variable that a level's step pushes onto a bound for that
    // level and all lower ones (src/ik/prioritized_solver.hpp), and the CoM's minimum-norm step
    // moves every arm joint a little, so an arm joint at the edge of its velocity box (a fast
    // take) was frozen for the wrists by a CoM correction of micrometres: the wrists lagged
    // 6 cm on targets the arm alone reaches (hrp2 cmu_02_05; docs/retarget.md).
    bool com_yields_arm_bounds = true;
    // Reach-limited wrist targets (src/retarget/reach_limit.hpp, docs/retarget.md): at every
    // iteration a wrist position target further from the shoulder than the limb's reach
    // (RobotSetup::left_arm / right_arm: reach_m about reach_body's joint, where that
    // iteration's posture has it) is aimed at the reach sphere instead, the rotation target kept,
    // with a smooth blend `reach_blend_m` wide inside the reach (ReachLimitedPoseTask). The FrameTargets given to solve()
    // (what the metrics score) are not changed. Off by default for robots (measured in
    // docs/retarget.md); the character validation turns it on.
    bool limit_wrist_reach = false;
    // Self-collision avoidance (issue 15 item 3; off by default, measured in docs/retarget.md): a
    // level right below the first two (the feet and the CoM) keeps every tested link pair of the
    // robot's collision proxies (RobotSetup::self_collision, src/collision/collision_distance.hpp)
    // apart, as an inequality with a velocity damper (Kanoun, Lamiraux & Wieber 2011; Faverjon &
    // Tournassoud 1987): a pair d apart, closer than `collision_influence_m`, may close at most the
    // fraction `collision_damper` of its gap to `collision_margin_m` per iteration,
    //   n^T (J_b - J_a) dq >= -damper (d - margin),
    // which also pushes a pair already inside the margin back out. The solver has box bounds only,
    // so the rows are an active set: each iteration solves without them, and a pair whose
    // predicted step breaks its bound gets its row as an equality on that bound (the step stops
    // on it) and the stack is solved again, at most `collision_passes` times. A pair that the
    // motion takes apart anyway costs nothing. At most `collision_rows` pairs, the closest first.
    bool avoid_self_collision = false;
    double collision_margin_m = 0.02;
    double collision_influence_m = 0.05;
    double collision_damper = 0.5;
    int collision_rows = 12;
    int collision_passes = 3;

    double reach_blend_m = 0.02;
    // The row weight of a foot the plan has in the air, against 1 for a foot in contact, when both
    // feet share a level (the stacks' first): a swing the legs cannot follow at their speed
    // limits (a jump bridged into a 5 m/s step, CMU 01_01) then lags alone instead of dragging the
    // stance foot with it (docs/stepping.md). Feet fixed: both always in contact, no effect.
    double swing_foot_weight = 0.01;
};

struct FrameSolveStats {
    int iterations = 0;
    bool converged = false;  // stopped by the rule (every level below the tolerance or stalled), not by the cap
    double max_error = 0.0;  // largest task error after the last iteration's kinematics
    // limit_wrist_reach: the wrist's target was moved at the last iteration (beyond reach - blend).
    bool left_reach_limited = false, right_reach_limited = false;
    // avoid_self_collision: the most distance rows any iteration of the frame had to activate.
    int collision_rows = 0;
};

class FrameSolver {
public:
    FrameSolver(const RobotSetup& setup, const FrameSolverOptions& options = {});
    // With another stack than the setup's (the stepping stack); it must outlive the solver.
    FrameSolver(const RobotSetup& setup, const FrameSolverOptions& options, const TaskStack& stack);
    // q: the previous frame's solution in, this frame's out. dt: the frame period (s).
    // max_iterations > 0 overrides the options' cap. settle: iterate while any level's error still
    // decreases at all (stall ratio 1), for the approach to the first frame, where a level that
    // crawls must still end at its fixed point.
    FrameSolveStats solve(const FrameTargets& targets, double dt, Eigen::VectorXd& q, int max_iterations = 0,
                          bool settle = false);
    // Placements, Jacobians and CoM of the last kinematics update (the final q after solve()).
    const robot::RobotData& data() const { return data_; }
    // Kinematics (placements, Jacobians, CoM) at q into data().
    void update(const Eigen::VectorXd& q);
    // The robot is at rest: the next frame's acceleration bound and warm start see zero velocity.
    void reset_velocity() {
        joint_velocity_.setZero();
        frame_motion_.setZero();
    }
    // While set, the CoM and head position tasks weigh nothing (the approach to the first pose,
    // take_solver.cpp): they follow the robot instead of holding it.
    void free_com_and_head(bool free) { free_com_and_head_ = free; }
    // Per level, the largest task error (max norm, before gains) at the last kinematics update.
    const Eigen::VectorXd& level_errors() const { return level_error_; }

private:
    std::unique_ptr<ik::Task> direction_task(const robot::RobotModel& m, int frame, const Eigen::Vector3d& axis,
                                             bool heading, Eigen::Vector3d*& target) const;
    std::unique_ptr<ik::Task> wrist_task(const robot::RobotModel& m, int frame, const Eigen::Vector3d& offset,
                                         const ArmReach& arm, ReachLimitedPoseTask*& limited) const;
    void set_targets(const FrameTargets& targets);
    double fill(const Eigen::VectorXd& q);

    const RobotSetup* setup_;
    FrameSolverOptions options_;
    robot::RobotData data_;
    struct Slot {
        ik::Task* task;
        int level;
        int first_row;
        double weight;
        Eigen::VectorXd weights;  // per row; empty: `weight`
    };
    std::vector<std::unique_ptr<ik::Task>> owned_;
    std::vector<Slot> slots_;
    std::vector<int> level_rows_;
    ik::PoseTask* left_foot_ = nullptr;
    ik::PoseTask* right_foot_ = nullptr;
    ik::ComGroundTask* com_ = nullptr;
    PointPositionTask* head_position_ = nullptr;
    PointPoseTask* left_wrist_ = nullptr;
    PointPoseTask* right_wrist_ = nullptr;
    ReachLimitedPoseTask* left_reach_ = nullptr;   // limit_wrist_reach: the wrist tasks, as these
    ReachLimitedPoseTask* right_reach_ = nullptr;
    Eigen::Vector3d* chest_target_ = nullptr;
    Eigen::Vector3d* waist_target_ = nullptr;
    Eigen::Vector3d* head_target_ = nullptr;
    bool free_com_and_head_ = false;
    bool left_contact_ = true, right_contact_ = true;  // of the last targets set
    ik::PrioritizedProblem problem_;
    ik::PrioritizedSolver solver_;
    Eigen::VectorXd lo_, hi_, no_speed_limit_, step_limit_;
    Eigen::VectorXd joint_velocity_;  // last frame's joint velocity (for the acceleration bound)
    Eigen::VectorXd q_before_;
    Eigen::VectorXd frame_motion_;    // nv: the last frame's motion (prediction + steps), the next warm start
    Eigen::VectorXd level_error_, previous_level_error_;
    std::vector<int> arm_columns_;  // velocity indices of the arm joints (shoulder to wrist, both arms)
    int com_level_ = -1;
    // Self-collision avoidance: the distances (empty when off or the robot has no proxies), its
    // level, and the pairs of the last fill sorted by distance.
    std::unique_ptr<collision::CollisionDistance> distance_;
    int collision_level_ = -1;
    std::vector<const collision::PairDistance*> closest_;
    Eigen::VectorXd collision_bound_;  // per row: the smallest allowed change of its pair's distance
    std::vector<double> pair_margin_;  // per tested pair: the margin, or less where the start is closer
    int collision_pairs_ = 0;          // rows in use
    void fill_collision_rows();
    // Activates the rows whose pair the last solve's step takes closer than its bound; returns how
    // many it activated.
    int activate_collision_rows(const Eigen::VectorXd& step);
};

}  // namespace mimic::retarget
