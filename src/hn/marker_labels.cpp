#include "marker_labels.hpp"

#include <cctype>
#include <optional>
#include <utility>
#include <vector>

namespace mimic::hn {

namespace {

using P = MarkerPart;

struct PartName {
    const char* part_name;
    P part;
};
constexpr PartName kPartNames[] = {
    {"head_front", P::head_front}, {"head_back", P::head_back}, {"head_side", P::head_side},
    {"head_top", P::head_top}, {"head_front_middle", P::head_front_middle}, {"head_back_middle", P::head_back_middle},
    {"c7", P::c7}, {"t10", P::t10}, {"clavicle", P::clavicle}, {"sternum", P::sternum}, {"back", P::back},
    {"sacrum", P::sacrum}, {"shoulder", P::shoulder}, {"shoulder_front", P::shoulder_front},
    {"shoulder_back", P::shoulder_back}, {"upper_arm", P::upper_arm}, {"elbow_lateral", P::elbow_lateral},
    {"elbow_medial", P::elbow_medial}, {"forearm", P::forearm}, {"wrist_radial", P::wrist_radial},
    {"wrist_ulnar", P::wrist_ulnar}, {"wrist", P::wrist}, {"hand", P::hand}, {"asis", P::asis}, {"psis", P::psis},
    {"thigh", P::thigh}, {"knee_lateral", P::knee_lateral}, {"knee_medial", P::knee_medial}, {"shank", P::shank},
    {"ankle_lateral", P::ankle_lateral}, {"ankle_medial", P::ankle_medial}, {"heel", P::heel}, {"toe", P::toe},
    {"mt1", P::mt1}, {"mt5", P::mt5}, {"midfoot", P::midfoot}, {"none", P::none}};

// The naming patterns: a label's words (side removed, lower case, joined) -> the part, for a label
// with a side and for one without (P::none: that reading needs, or must not have, a side).
// Sources: Plug-in Gait and CMU codes (REFERENCE.md section 8), OpenSim's tutorial and OpenCap's
// "_study" sets, the ISB / CAST anatomical names (ASIS, PSIS, epicondyles, styloids, malleoli,
// metatarsal heads), the long names of Qualisys' and Motive's templates (LShoulderTop, WaistLFront,
// LElbowOut, LWristIn, LHeelBack, LForefootOut), and the 53-marker sets' FSH/BSH, IEL/OEL,
// IWR/OWR, HEL.
struct Pattern {
    const char* key;
    P sided;
    P unsided;
};
constexpr Pattern kPatterns[] = {
    // head
    {"fhd", P::head_front, P::head_front_middle}, {"fronthead", P::head_front, P::head_front_middle},
    {"headfront", P::head_front, P::head_front_middle}, {"forehead", P::head_front, P::head_front_middle},
    {"bhd", P::head_back, P::head_back_middle}, {"backhead", P::head_back, P::head_back_middle},
    {"headback", P::head_back, P::head_back_middle}, {"rearhead", P::head_back, P::head_back_middle},
    {"occiput", P::none, P::head_back_middle},
    {"temple", P::head_side, P::none}, {"tmp", P::head_side, P::none}, {"head", P::head_side, P::none},
    {"headside", P::head_side, P::none}, {"ear", P::head_side, P::none},
    {"tophead", P::none, P::head_top}, {"headtop", P::none, P::head_top}, {"vertex", P::none, P::head_top},
    {"top", P::none, P::head_top},
    // trunk
    {"c7", P::none, P::c7}, {"cv7", P::none, P::c7}, {"spinetop", P::none, P::c7}, {"t10", P::none, P::t10},
    {"t8", P::none, P::t10}, {"midback", P::none, P::t10}, {"clav", P::none, P::clavicle},
    {"clavicle", P::none, P::clavicle}, {"ij", P::none, P::clavicle}, {"jugular", P::none, P::clavicle},
    {"jugularnotch", P::none, P::clavicle}, {"manubrium", P::none, P::clavicle}, {"strn", P::none, P::sternum},
    {"sternum", P::none, P::sternum}, {"xiphoid", P::none, P::sternum}, {"px", P::none, P::sternum},
    {"chest", P::none, P::sternum}, {"bak", P::back, P::back}, {"bac", P::back, P::back}, {"back", P::back, P::back},
    {"scapula", P::back, P::back}, {"sacr", P::none, P::sacrum}, {"sacrum", P::none, P::sacrum},
    {"sacral", P::none, P::sacrum}, {"vsacral", P::none, P::sacrum}, {"sac", P::none, P::sacrum},
    // shoulders and arms
    {"sho", P::shoulder, P::none}, {"shoulder", P::shoulder, P::none}, {"acr", P::shoulder, P::none},
    {"acromion", P::shoulder, P::none}, {"acromium", P::shoulder, P::none}, {"acromial", P::shoulder, P::none},
    {"shouldertop", P::shoulder, P::none}, {"sae", P::shoulder, P::none}, {"fsh", P::shoulder_front, P::none},
    {"frontshoulder", P::shoulder_front, P::none}, {"shoulderfront", P::shoulder_front, P::none},
    {"ash", P::shoulder_front, P::none}, {"bsh", P::shoulder_back, P::none},
    {"backshoulder", P::shoulder_back, P::none}, {"shoulderback", P::shoulder_back, P::none},
    {"psh", P::shoulder_back, P::none}, {"upa", P::upper_arm, P::none}, {"upperarm", P::upper_arm, P::none},
    {"arm", P::upper_arm, P::none}, {"bicep", P::upper_arm, P::none}, {"biceps", P::upper_arm, P::none},
    {"elb", P::elbow_lateral, P::none}, {"elbow", P::elbow_lateral, P::none}, {"epi", P::elbow_lateral, P::none},
    {"lel", P::elbow_lateral, P::none}, {"oel", P::elbow_lateral, P::none}, {"lelbow", P::elbow_lateral, P::none},
    {"elbowlat", P::elbow_lateral, P::none}, {"elbowout", P::elbow_lateral, P::none},
    {"lateralelbow", P::elbow_lateral, P::none}, {"lhe", P::elbow_lateral, P::none},
    {"iel", P::elbow_medial, P::none}, {"mel", P::elbow_medial, P::none}, {"melbow", P::elbow_medial, P::none},
    {"elbowmed", P::elbow_medial, P::none}, {"elbowin", P::elbow_medial, P::none},
    {"medialelbow", P::elbow_medial, P::none}, {"mhe", P::elbow_medial, P::none},
    {"frm", P::forearm, P::none}, {"forearm", P::forearm, P::none},
    {"wra", P::wrist_radial, P::none}, {"rsty", P::wrist_radial, P::none}, {"owr", P::wrist_radial, P::none},
    {"wristlat", P::wrist_radial, P::none}, {"wristout", P::wrist_radial, P::none},
    {"wristradial", P::wrist_radial, P::none}, {"lwrist", P::wrist_radial, P::none},
    {"radialstyloid", P::wrist_radial, P::none}, {"wrb", P::wrist_ulnar, P::none},
    {"usty", P::wrist_ulnar, P::none}, {"iwr", P::wrist_ulnar, P::none}, {"wristmed", P::wrist_ulnar, P::none},
    {"wristin", P::wrist_ulnar, P::none}, {"wristulnar", P::wrist_ulnar, P::none},
    {"mwrist", P::wrist_ulnar, P::none}, {"ulnarstyloid", P::wrist_ulnar, P::none},
    {"wrist", P::wrist, P::none}, {"wri", P::wrist, P::none}, {"wrs", P::wrist, P::none},
    {"fin", P::hand, P::none}, {"hand", P::hand, P::none}, {"handout", P::hand, P::none},
    {"handin", P::hand, P::none}, {"mcp", P::hand, P::none},
    // pelvis and legs
    {"asi", P::asis, P::none}, {"asis", P::asis, P::none}, {"fwt", P::asis, P::none},
    {"frontwaist", P::asis, P::none}, {"waistfront", P::asis, P::none}, {"psi", P::psis, P::none},
    {"psis", P::psis, P::none}, {"bwt", P::psis, P::none}, {"backwaist", P::psis, P::none},
    {"waistback", P::psis, P::none}, {"thi", P::thigh, P::none}, {"thigh", P::thigh, P::none},
    {"thighupper", P::thigh, P::none}, {"thighfront", P::thigh, P::none}, {"thighrear", P::thigh, P::none},
    {"th", P::thigh, P::none}, {"kne", P::knee_lateral, P::none}, {"knee", P::knee_lateral, P::none},
    {"kneeout", P::knee_lateral, P::none}, {"kneelat", P::knee_lateral, P::none},
    {"lfc", P::knee_lateral, P::none}, {"lknee", P::knee_lateral, P::none}, {"mfc", P::knee_medial, P::none},
    {"kneein", P::knee_medial, P::none}, {"kneemed", P::knee_medial, P::none}, {"mknee", P::knee_medial, P::none},
    {"mkne", P::knee_medial, P::none}, {"kne2", P::knee_medial, P::none},
    {"tib", P::shank, P::none}, {"shn", P::shank, P::none}, {"sh", P::shank, P::none}, {"shank", P::shank, P::none},
    {"shin", P::shank, P::none}, {"shankupper", P::shank, P::none}, {"shankfront", P::shank, P::none},
    {"shankrear", P::shank, P::none}, {"tb", P::shank, P::none}, {"ank", P::ankle_lateral, P::none},
    {"ankle", P::ankle_lateral, P::none}, {"ankleout", P::ankle_lateral, P::none},
    {"anklelat", P::ankle_lateral, P::none}, {"lmal", P::ankle_lateral, P::none},
    {"lankle", P::ankle_lateral, P::none}, {"mmal", P::ankle_medial, P::none},
    {"ankein", P::ankle_medial, P::none}, {"anklein", P::ankle_medial, P::none},
    {"anklemed", P::ankle_medial, P::none}, {"mankle", P::ankle_medial, P::none},
    // feet
    {"hee", P::heel, P::none}, {"hel", P::heel, P::none}, {"heel", P::heel, P::none}, {"heelback", P::heel, P::none},
    {"cal", P::heel, P::none}, {"calc", P::heel, P::none}, {"calcaneus", P::heel, P::none},
    {"toe", P::toe, P::none}, {"toetip", P::toe, P::none}, {"tt", P::toe, P::none}, {"mt2", P::toe, P::none},
    {"toe2", P::toe, P::none}, {"mt1", P::mt1, P::none}, {"mth1", P::mt1, P::none}, {"meta1", P::mt1, P::none},
    {"1meta", P::mt1, P::none}, {"toemed", P::mt1, P::none}, {"forefootin", P::mt1, P::none},
    {"mt5", P::mt5, P::none}, {"mth5", P::mt5, P::none}, {"meta5", P::mt5, P::none}, {"5meta", P::mt5, P::none},
    {"toelat", P::mt5, P::none}, {"forefootout", P::mt5, P::none}, {"vmh", P::mt5, P::none},
    {"midfoot", P::midfoot, P::none}, {"midfootsup", P::midfoot, P::none}, {"midfootlat", P::midfoot, P::none},
    {"navicular", P::midfoot, P::none},
};

// Words that say nothing about the place: OpenCap's "_study", a lab's "marker".
bool ignorable(const std::string& w) { return w == "study" || w == "marker" || w == "mkr"; }

// Words of a label: split at separators, at lower-to-upper case changes ("LeftShoulder") and
// before the last capital of a capital run that starts a word ("LShoulderTop" -> L Shoulder Top);
// "LFHD" and "MT5" stay whole.
std::vector<std::string> label_words(std::string_view label) {
    const auto colon = label.rfind(':');
    if (colon != std::string_view::npos) label = label.substr(colon + 1);
    std::vector<std::string> words;
    std::string cur;
    auto flush = [&] {
        if (!cur.empty()) words.push_back(cur);
        cur.clear();
    };
    for (std::size_t i = 0; i < label.size(); ++i) {
        const unsigned char c = static_cast<unsigned char>(label[i]);
        if (!std::isalnum(c)) {
            flush();
            continue;
        }
        if (std::isupper(c) && i > 0) {
            const unsigned char prev = static_cast<unsigned char>(label[i - 1]);
            const bool next_lower = i + 1 < label.size() && std::islower(static_cast<unsigned char>(label[i + 1]));
            if (std::islower(prev) || (std::isupper(prev) && next_lower)) flush();
        }
        cur.push_back(char(std::tolower(c)));
    }
    flush();
    return words;
}

std::optional<P> lookup(const std::string& key, char side) {
    for (const auto& p : kPatterns)
        if (key == p.key) {
            const P part = side ? p.sided : p.unsided;
            if (part != P::none) return part;
        }
    return std::nullopt;
}

std::optional<P> lookup_allowing_digits(std::string key, char side) {
    if (auto p = lookup(key, side)) return p;
    // Cluster markers numbered by the lab (LTH1, LTB3): the part without its number.
    while (!key.empty() && std::isdigit(static_cast<unsigned char>(key.back()))) key.pop_back();
    return key.empty() ? std::nullopt : lookup(key, side);
}

bool sided(P p) {
    switch (p) {
        case P::head_top: case P::head_front_middle: case P::head_back_middle: case P::c7: case P::t10:
        case P::clavicle: case P::sternum: case P::sacrum: case P::back: return false;
        default: return true;
    }
}

}  // namespace

const char* marker_part_name(MarkerPart part) {
    for (const auto& p : kPartNames)
        if (p.part == part) return p.part_name;
    return "none";
}

LabelReading read_marker_label(std::string_view label) {
    LabelReading r;
    std::vector<std::string> words;
    char side = 0;
    bool conflicting = false;
    for (auto& w : label_words(label)) {
        char s = 0;
        if (w == "l" || w == "left" || w == "lt") s = 'L';
        else if (w == "r" || w == "right" || w == "rt") s = 'R';
        if (s) {
            conflicting = conflicting || (side && side != s);
            side = s;
        } else if (!ignorable(w)) {
            words.push_back(w);
        }
    }
    std::string key;
    for (const auto& w : words) key += w;
    r.key = key;
    if (conflicting || key.empty()) return r;
    // The label's own words first, then a side glued to them: "LASI", "leftshoulder",
    // "shoulderright" (a lower-case copy has no case change to split at).
    std::vector<std::pair<char, std::string>> readings{{side, key}};
    if (!side) {
        for (const auto& [prefix, s] : {std::pair{"left", 'L'}, {"right", 'R'}, {"l", 'L'}, {"r", 'R'}}) {
            const std::string p = prefix;
            if (key.size() > p.size() && key.compare(0, p.size(), p) == 0) readings.push_back({s, key.substr(p.size())});
            if (p.size() > 1 && key.size() > p.size() && key.compare(key.size() - p.size(), p.size(), p) == 0)
                readings.push_back({s, key.substr(0, key.size() - p.size())});
        }
    }
    for (const auto& [s, k] : readings)
        if (auto part = lookup_allowing_digits(k, s)) {
            r.side = sided(*part) || *part == P::back ? s : 0;
            r.part = *part;
            r.key = k;
            return r;
        }
    return r;
}

}  // namespace mimic::hn
