// HnFrame: the Humanoid Normalized model of one instant (thesis eq. 5.7; REFERENCE section 2):
// positions and unit vectors describing the performer without a skeleton, each with a validity
// flag so that a lost marker or a straight arm is visible downstream instead of becoming a NaN.
//
// All values are in the floor frame (x forward, z up, origin midway between the feet at the
// standing posture), already scaled to the robot's height.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mimic::hn {

// The 13 elements of the complete HN model plus the two forearm directions that the wrist target
// rotation needs (thesis eq. 4.14: R = [N_arm x V, N_arm, V], V the unit vector elbow -> wrist).
enum class HnElement : std::uint8_t {
    head_position,       // P_h
    head_forward,        // V_h (unit)
    chest_normal,        // N_c (unit, forward)
    waist_forward,       // V_w (unit, horizontal)
    left_hand,           // P_lh
    left_arm_normal,     // N_la (unit)
    left_forearm,        // V, elbow -> wrist (unit)
    right_hand,          // P_rh
    right_arm_normal,    // N_ra (unit)
    right_forearm,       // V, elbow -> wrist (unit)
    left_foot,           // P_lf
    left_foot_forward,   // V_lf (unit, horizontal)
    right_foot,          // P_rf
    right_foot_forward,  // V_rf (unit, horizontal)
    com,                 // CoM ground projection (z = 0)
    count
};

inline constexpr std::size_t kHnElementCount = static_cast<std::size_t>(HnElement::count);

// Stable names used in profiles, CSV/JSON columns and messages.
std::string_view hn_element_name(HnElement e);
// The element of a name, or HnElement::count when unknown.
HnElement hn_element_from_name(std::string_view name);
// True for unit-vector elements, false for positions.
bool hn_element_is_direction(HnElement e);

struct HnFrame {
    std::array<Eigen::Vector3d, kHnElementCount> value{};
    std::uint32_t valid = 0;  // bit e: element e was computed (its markers were seen)
    std::uint32_t held = 0;   // bit e: value held or reconstructed (e.g. arm normal of a straight arm)

    const Eigen::Vector3d& operator[](HnElement e) const { return value[std::size_t(e)]; }
    Eigen::Vector3d& operator[](HnElement e) { return value[std::size_t(e)]; }
    bool is_valid(HnElement e) const { return (valid >> unsigned(e)) & 1u; }
    bool is_held(HnElement e) const { return (held >> unsigned(e)) & 1u; }
    void set_valid(HnElement e, bool on) {
        valid = on ? (valid | (1u << unsigned(e))) : (valid & ~(1u << unsigned(e)));
    }
    void set_held(HnElement e, bool on) {
        held = on ? (held | (1u << unsigned(e))) : (held & ~(1u << unsigned(e)));
    }
};

}  // namespace mimic::hn
