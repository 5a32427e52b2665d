// What a marker label names on the body: a side (L/R, Left/Right, anywhere in the label) and a
// part, read by the naming patterns labs use (Plug-in Gait and CMU codes LFHD, LASI, LWRA, LFWT;
// the 53-marker sets' FSH/BSH, IEL/OEL, IWR/OWR, HEL, MT1/MT5; long names L_Shoulder, LeftElbow,
// WaistLFront; OpenSim's R.Wrist.Med, OpenCap's r.ASIS_study). A subject prefix "Name:" and the
// case are ignored. The guess of a marker-set profile (markerset_guess.hpp) starts from this.
#pragma once

#include <string>
#include <string_view>

namespace mimic::hn {

// What a label names on the body.
enum class MarkerPart {
    head_front, head_back, head_side, head_top, head_front_middle, head_back_middle,
    c7, t10, clavicle, sternum, back, sacrum,
    shoulder, shoulder_front, shoulder_back, upper_arm,
    elbow_lateral, elbow_medial, forearm, wrist_radial, wrist_ulnar, wrist, hand,
    asis, psis, thigh, knee_lateral, knee_medial, shank, ankle_lateral, ankle_medial,
    heel, toe, mt1, mt5, midfoot,
    none
};
const char* marker_part_name(MarkerPart part);

struct LabelReading {
    char side = 0;                  // 'L', 'R' or 0
    MarkerPart part = MarkerPart::none;
    std::string key;                // the body part's words, lower case, joined ("wristmed", "fhd")
};
// Reads one label: "Subject:LASI" -> L asis; "r.ASIS_study" -> R asis; "WaistLFront" -> L asis;
// "L.Wrist.Med" -> L wrist_ulnar; "Top.Head" -> head_top. Part none when no pattern fits.
LabelReading read_marker_label(std::string_view label);

}  // namespace mimic::hn
