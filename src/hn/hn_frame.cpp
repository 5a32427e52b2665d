#include "hn_frame.hpp"

namespace mimic::hn {

namespace {
constexpr std::array<std::string_view, kHnElementCount> kNames = {
    "head_position", "head_forward",     "chest_normal",     "waist_forward",
    "left_hand",     "left_arm_normal",  "left_forearm",     "right_hand",
    "right_arm_normal", "right_forearm", "left_foot",        "left_foot_forward",
    "right_foot",    "right_foot_forward", "com"};
}  // namespace

std::string_view hn_element_name(HnElement e) {
    return e < HnElement::count ? kNames[std::size_t(e)] : std::string_view("?");
}

HnElement hn_element_from_name(std::string_view name) {
    for (std::size_t i = 0; i < kHnElementCount; ++i)
        if (kNames[i] == name) return HnElement(i);
    return HnElement::count;
}

bool hn_element_is_direction(HnElement e) {
    switch (e) {
        case HnElement::head_forward:
        case HnElement::chest_normal:
        case HnElement::waist_forward:
        case HnElement::left_arm_normal:
        case HnElement::left_forearm:
        case HnElement::right_arm_normal:
        case HnElement::right_forearm:
        case HnElement::left_foot_forward:
        case HnElement::right_foot_forward: return true;
        default: return false;
    }
}

}  // namespace mimic::hn
