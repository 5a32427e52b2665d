// mimic markerset guess (src/hn/markerset_guess.hpp): the shared takes, and relabelled copies of
// them written with the project's writers, guess the landmarks and rules of their built-in
// profiles; a 53-marker set (front/back shoulders, inner/outer elbows and wrists, HEL heels,
// MT1/MT5) made from the CMU take retargets through its guessed profile as the built-in cmu41
// profile does on the original.
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "formats/c3d_writer.hpp"
#include "formats/capture_file.hpp"
#include "formats/format_error.hpp"
#include "formats/marker_writers.hpp"
#include "src/hn/hn_take.hpp"
#include "src/hn/markerset_guess.hpp"
#include "src/hn/take_subjects.hpp"
#include "test_support.hpp"

using namespace mimic;
using mimic::test::quoted;

namespace {

using Rename = std::function<std::string(const std::string&)>;

// A copy of `take` with every label renamed (positions and fill flags kept).
MarkerTake relabelled(const MarkerTake& take, const Rename& rename) {
    std::vector<std::string> names;
    for (const auto& n : take.names()) names.push_back(rename(n));
    MarkerTake out(names, take.rate_hz(), take.frame_count());
    out.provenance = take.provenance;
    out.first_frame = take.first_frame;
    out.positions() = take.positions();
    return out;
}

// Each landmark the profile's rules use -> the labels it resolves to on `labels`.
std::map<std::string, std::set<std::string>> used_landmarks(const hn::MarkerSetProfile& p, const std::vector<std::string>& labels,
                                                            const Rename& rename) {
    const hn::ResolvedMarkerSet r = hn::resolve_marker_set(p, labels, "take");
    std::map<std::string, std::set<std::string>> out;
    for (const auto& rule : p.rules)
        for (const auto& name : rule.landmarks) {
            if (name.empty()) continue;
            std::set<std::string> markers;
            for (int m : r.landmark_markers[std::size_t(r.landmark_index(name))]) markers.insert(rename(labels[std::size_t(m)]));
            out[name] = markers;
        }
    return out;
}

// The guess on `copy` (the take relabelled by `rename`) resolves every landmark of `builtin` to
// the renamed markers of the built-in's, with the same rules.
void expect_same_landmarks(const hn::MarkerSetProfile& builtin, const MarkerTake& original, const MarkerTake& copy,
                           const Rename& rename) {
    const hn::MarkerSetGuess g = hn::guess_marker_set(copy);
    ASSERT_TRUE(g.gaps.empty()) << g.gaps.describe();
    EXPECT_TRUE(g.checks_passed);
    EXPECT_EQ(used_landmarks(g.profile, copy.names(), [](const std::string& s) { return s; }),
              used_landmarks(builtin, original.names(), rename));
    for (std::size_t e = 0; e < hn::kHnElementCount; ++e) {
        EXPECT_EQ(int(g.profile.rules[e].kind), int(builtin.rules[e].kind)) << hn::hn_element_name(hn::HnElement(e));
        EXPECT_EQ(g.profile.rules[e].landmarks, builtin.rules[e].landmarks) << hn::hn_element_name(hn::HnElement(e));
        EXPECT_EQ(g.profile.rules[e].neutral, builtin.rules[e].neutral) << hn::hn_element_name(hn::HnElement(e));
    }
    EXPECT_EQ(g.profile.head_top_offset_m, builtin.head_top_offset_m);
}

using TakeCase = test::SharedTake;
constexpr const auto& kTakes = test::kSharedMarkerTakes;

bool opensim_style(const std::string& label) { return label.find('.') != std::string::npos || label == "Sternum"; }

// The side and the code of a Plug-in Gait / CMU label ("LFHD" -> 'L', "FHD"); side 0 for the
// trunk's C7, T10, CLAV, STRN.
std::pair<char, std::string> split_code(const std::string& label) {
    static const std::set<std::string> unsided{"C7", "T10", "CLAV", "STRN", "SACR"};
    if (unsided.count(label) || label.size() < 3) return {0, label};
    return {label[0], label.substr(1)};
}

// Long names as labs write them with an underscore after the side: L_FrontHead, L_Shoulder,
// L_WristRadial, L_ASIS, L_Heel (Plug-in Gait's places, spelled out).
std::string underscore_long(const std::string& label) {
    static const std::map<std::string, std::string> longs{
        {"FHD", "FrontHead"}, {"BHD", "BackHead"}, {"SHO", "Shoulder"}, {"UPA", "UpperArm"}, {"ELB", "Elbow"},
        {"FRM", "Forearm"}, {"WRA", "WristRadial"}, {"WRB", "WristUlnar"}, {"FIN", "Hand"}, {"ASI", "ASIS"},
        {"PSI", "PSIS"}, {"FWT", "FrontWaist"}, {"BWT", "BackWaist"}, {"THI", "Thigh"}, {"KNE", "Knee"},
        {"TIB", "Shank"}, {"SHN", "Shin"}, {"ANK", "Ankle"}, {"HEE", "Heel"}, {"TOE", "Toe"}, {"MT5", "MT5"},
        {"BAK", "Back"}, {"BAC", "Back"}, {"C7", "C7"}, {"T10", "T10"}, {"CLAV", "Clavicle"}, {"STRN", "Sternum"}};
    const auto [side, code] = split_code(label);
    const std::string name = longs.at(code);
    return side ? std::string(1, side) + "_" + name : name;
}

// Qualisys' and Motive's template style: the side glued in front (LShoulderTop, LElbowOut,
// LWristOut/LWristIn, LHeelBack, LToeTip, LForefootOut) or inside (WaistLFront, HeadFrontL,
// BackR), spine and sternum by their ISB landmarks (SpineTop, IJ, PX).
std::string qualisys_style(const std::string& label) {
    static const std::map<std::string, std::string> glued{
        {"SHO", "ShoulderTop"}, {"UPA", "Arm"}, {"ELB", "ElbowOut"}, {"FRM", "Forearm"}, {"WRA", "WristOut"},
        {"WRB", "WristIn"}, {"FIN", "HandOut"}, {"THI", "Thigh"}, {"KNE", "KneeOut"}, {"TIB", "Shin"},
        {"SHN", "Shin"}, {"ANK", "AnkleOut"}, {"HEE", "HeelBack"}, {"TOE", "ToeTip"}, {"MT5", "ForefootOut"}};
    const auto [side, code] = split_code(label);
    if (!side) {
        static const std::map<std::string, std::string> trunk{{"C7", "SpineTop"}, {"T10", "T10"}, {"CLAV", "IJ"},
                                                              {"STRN", "PX"}};
        return trunk.at(code);
    }
    const std::string s(1, side);
    if (code == "ASI" || code == "FWT") return "Waist" + s + "Front";
    if (code == "PSI" || code == "BWT") return "Waist" + s + "Back";
    if (code == "FHD") return "HeadFront" + s;
    if (code == "BHD") return "HeadBack" + s;
    if (code == "BAK" || code == "BAC") return "Back" + s;
    return s + glued.at(code);
}

std::string lower(std::string s) {
    for (auto& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// OpenCap's style: lower-case side, a separator, the code, "_study" ("r.ASIS_study").
std::string separated(const std::string& label) {
    if (opensim_style(label)) {
        std::string s = label;
        for (auto& c : s)
            if (c == '.') c = '_';
        return s + "_study";
    }
    const auto [side, code] = split_code(label);
    return side ? std::string(1, char(std::tolower(side))) + "." + code + "_study" : code + "_study";
}

// Left and right exchanged on every label (a lab that labels sides from the cameras' view).
std::string mirrored(const std::string& label) {
    auto swap = [](char c) { return c == 'L' ? 'R' : c == 'R' ? 'L' : c; };
    if (opensim_style(label)) {
        if (label.size() > 2 && label[1] == '.') return std::string(1, swap(label[0])) + label.substr(1);
        return label;
    }
    const auto [side, code] = split_code(label);
    return side ? std::string(1, swap(side)) + code : code;
}

}  // namespace

class GuessOnSharedTakes : public ::testing::TestWithParam<TakeCase> {};

TEST_P(GuessOnSharedTakes, GuessesTheBuiltInProfilesLandmarks) {
    MIMIC_REQUIRE_FILE(path, test::data_file(GetParam().file));
    const MarkerTake take = read_marker_file(path);
    const hn::MarkerSetProfile builtin = hn::find_marker_set(GetParam().marker_set);
    expect_same_landmarks(builtin, take, take, [](const std::string& s) { return s; });
    const hn::MarkerSetGuess g = hn::guess_marker_set(take);
    EXPECT_EQ(g.placed.size(), take.marker_count());
    EXPECT_TRUE(g.unplaced.empty());
    EXPECT_TRUE(g.corrections.empty());
    // The same HN model, frame by frame and bit for bit.
    hn::HumanOptions with_guess;
    with_guess.profile = g.profile;
    const hn::HumanTake a = hn::build_human_take(take, with_guess), b = hn::build_human_take(take);
    ASSERT_EQ(a.hn.size(), b.hn.size());
    for (std::size_t f = 0; f < a.hn.size(); ++f) {
        ASSERT_EQ(a.hn[f].valid, b.hn[f].valid) << f;
        for (std::size_t e = 0; e < hn::kHnElementCount; ++e) ASSERT_EQ(a.hn[f].value[e], b.hn[f].value[e]) << f << " " << e;
    }
    // The rigid groups are the built-in's where it has them.
    for (const auto& seg : builtin.segments) {
        bool found = false;
        for (const auto& mine : g.profile.segments)
            if (mine.name == seg.name) {
                found = true;
                std::vector<std::string> theirs;
                for (const auto& m : seg.markers)
                    if (take.find(m) >= 0) theirs.push_back(m);
                EXPECT_EQ(std::set<std::string>(mine.markers.begin(), mine.markers.end()),
                          std::set<std::string>(theirs.begin(), theirs.end()))
                    << seg.name;
            }
        EXPECT_TRUE(found || seg.markers.size() < 2) << seg.name;
    }
}

TEST_P(GuessOnSharedTakes, RelabelledCopiesGuessTheSameLandmarks) {
    MIMIC_REQUIRE_FILE(path, test::data_file(GetParam().file));
    const MarkerTake take = read_marker_file(path);
    const hn::MarkerSetProfile builtin = hn::find_marker_set(GetParam().marker_set);
    const bool opensim = std::string(GetParam().marker_set) == "opensim_tutorial";
    const std::string dir = test::temp_dir("markerset_guess");
    struct Scheme {
        const char* name;
        Rename rename;
        bool c3d;
    };
    std::vector<Scheme> schemes = {
        {"subject_prefix", [](const std::string& s) { return "Lab07_subject:" + s; }, false},
        {"lower_case", lower, true},
        {"separators", separated, false},
        {"mirrored", mirrored, true},
    };
    if (!opensim) {
        schemes.push_back({"underscore_long", underscore_long, true});
        schemes.push_back({"qualisys_style", qualisys_style, false});
    }
    for (const auto& scheme : schemes) {
        SCOPED_TRACE(scheme.name);
        // Through the writers and back, as a lab's file would come.
        const std::string file = dir + "/" + scheme.name + (scheme.c3d ? ".c3d" : ".trc");
        if (scheme.c3d) write_c3d(relabelled(take, scheme.rename), file);
        else write_trc(relabelled(take, scheme.rename), file);
        const MarkerTake copy = read_marker_file(file);
        ASSERT_EQ(copy.marker_count(), take.marker_count());
        EXPECT_EQ(copy.names()[0], scheme.rename(take.names()[0]));
        expect_same_landmarks(builtin, take, copy, scheme.rename);
        const hn::MarkerSetGuess g = hn::guess_marker_set(copy);
        EXPECT_EQ(g.placed.size(), take.marker_count());
        EXPECT_EQ(g.corrections.size(), std::string(scheme.name) == "mirrored" ? 1u : 0u);
    }
}

TEST(GuessChecks, HeadMarkersAtTheFeetFailTheStandingFrameCheck) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/pig_static_trial.c3d"));
    // The labels of the front head markers and the toes exchanged: a head marker sits at the floor.
    const MarkerTake take = relabelled(read_marker_file(path), [](const std::string& s) {
        return s == "LFHD" ? std::string("LTOE") : s == "LTOE" ? std::string("LFHD") : s;
    });
    const hn::MarkerSetGuess g = hn::guess_marker_set(take);
    EXPECT_FALSE(g.checks_passed);
    bool named = false;
    for (const auto& c : g.checks)
        named = named || (c.find("FAILED: head on top: head markers LFHD") == 0 && c.find("are not above LTOE") != std::string::npos);
    EXPECT_TRUE(named) << testing::PrintToString(g.checks);
}

INSTANTIATE_TEST_SUITE_P(Takes, GuessOnSharedTakes, ::testing::ValuesIn(kTakes),
                         [](const ::testing::TestParamInfo<TakeCase>& param) {
                             return test::test_name_of_file(param.param.file);
                         });

TEST(MarkerLabels, ReadSideAndPartWhateverTheSpelling) {
    struct Case {
        const char* label;
        char side;
        hn::MarkerPart part;
    };
    const Case cases[] = {{"Subject:LASI", 'L', hn::MarkerPart::asis},     {"r.ASIS_study", 'R', hn::MarkerPart::asis},
                          {"WaistLFront", 'L', hn::MarkerPart::asis},      {"L.Wrist.Med", 'L', hn::MarkerPart::wrist_ulnar},
                          {"Top.Head", 0, hn::MarkerPart::head_top},       {"LeftShoulder", 'L', hn::MarkerPart::shoulder},
                          {"leftshoulder", 'L', hn::MarkerPart::shoulder}, {"R_Shoulder", 'R', hn::MarkerPart::shoulder},
                          {"LFSH", 'L', hn::MarkerPart::shoulder_front},   {"RBSH", 'R', hn::MarkerPart::shoulder_back},
                          {"LIEL", 'L', hn::MarkerPart::elbow_medial},     {"ROEL", 'R', hn::MarkerPart::elbow_lateral},
                          {"LEPI", 'L', hn::MarkerPart::elbow_lateral},    {"LIWR", 'L', hn::MarkerPart::wrist_ulnar},
                          {"ROWR", 'R', hn::MarkerPart::wrist_radial},     {"LRSTY", 'L', hn::MarkerPart::wrist_radial},
                          {"RUSTY", 'R', hn::MarkerPart::wrist_ulnar},     {"LHEL", 'L', hn::MarkerPart::heel},
                          {"rhee", 'R', hn::MarkerPart::heel},             {"LMT1", 'L', hn::MarkerPart::mt1},
                          {"r_5meta_study", 'R', hn::MarkerPart::mt5},     {"LFWT", 'L', hn::MarkerPart::asis},
                          {"RBWT", 'R', hn::MarkerPart::psis},             {"LFHD", 'L', hn::MarkerPart::head_front},
                          {"RBHD", 'R', hn::MarkerPart::head_back},        {"C7", 0, hn::MarkerPart::c7},
                          {"V.Sacral", 0, hn::MarkerPart::sacrum},         {"LTH3", 'L', hn::MarkerPart::thigh},
                          {"L_ACR", 'L', hn::MarkerPart::shoulder},        {"LAJC", 0, hn::MarkerPart::none},
                          // OpenCap's video markers
                          {"r_calc_study", 'R', hn::MarkerPart::heel},     {"L_lwrist_study", 'L', hn::MarkerPart::wrist_radial},
                          {"r_mwrist_study", 'R', hn::MarkerPart::wrist_ulnar}, {"r_melbow_study", 'R', hn::MarkerPart::elbow_medial},
                          {"L_sh2_study", 'L', hn::MarkerPart::shank},     {"r_thigh1_study", 'R', hn::MarkerPart::thigh},
                          {"C7_study", 0, hn::MarkerPart::c7},             {"L.PSIS_study", 'L', hn::MarkerPart::psis},
                          // Qualisys' sports and animation templates
                          {"HeadL", 'L', hn::MarkerPart::head_side},       {"HeadTop", 0, hn::MarkerPart::head_top},
                          {"HeadFront", 0, hn::MarkerPart::head_front_middle}, {"SpineTop", 0, hn::MarkerPart::c7},
                          {"Chest", 0, hn::MarkerPart::sternum},           {"LShoulderBack", 'L', hn::MarkerPart::shoulder_back},
                          {"RElbowOut", 'R', hn::MarkerPart::elbow_lateral}, {"LWristIn", 'L', hn::MarkerPart::wrist_ulnar},
                          {"WaistRBack", 'R', hn::MarkerPart::psis},       {"LForefootIn", 'L', hn::MarkerPart::mt1},
                          {"RHeelBack", 'R', hn::MarkerPart::heel},        {"LKneeOut", 'L', hn::MarkerPart::knee_lateral}};
    // Labels that are no marker name at all read as nothing, without a fault.
    for (const char* odd : {"", ":", "L", "R_", "Subject:", "____", "L1", "123", "Left", "a:b:c", "LR"})
        EXPECT_EQ(hn::read_marker_label(odd).part, hn::MarkerPart::none) << odd;
    for (const auto& c : cases) {
        const hn::LabelReading r = hn::read_marker_label(c.label);
        EXPECT_EQ(r.side, c.side) << c.label;
        EXPECT_EQ(hn::marker_part_name(r.part), std::string(hn::marker_part_name(c.part))) << c.label;
    }
}

// A 53-marker full-body set as two labs use it, made from the CMU take: front and back shoulder
// markers 4 cm either side of SHO along the thorax's C7 -> CLAV axis (their midpoint is SHO),
// outer/inner elbow markers 3 cm either side of ELB along the wrist bar, wrists OWR/IWR (WRA/WRB
// renamed), ASIS/PSIS for the waist markers, TIB for SHN, HEL heels, MT1 mirrored from MT5 about the toe
// marker, medial knee and ankle markers 9 and 7 cm from the lateral ones across the shank's
// plane, a second thigh marker 5 cm down the thigh. None of its labels is cmu41's for the
// shoulders, elbows, wrists, waist or heels.
MarkerTake fifty_three_markers(const MarkerTake& cmu) {
    const std::size_t frames = cmu.frame_count();
    struct Def {
        std::string name;
        std::function<std::optional<Eigen::Vector3d>(std::size_t)> at;
    };
    auto p = [&](const char* n) {
        const int m = cmu.find(n);
        return [&cmu, m](std::size_t f) -> std::optional<Eigen::Vector3d> {
            if (m < 0 || !cmu.visible(f, std::size_t(m))) return std::nullopt;
            return Eigen::Vector3d(cmu.at(f, std::size_t(m)));
        };
    };
    std::vector<Def> defs;
    auto copy = [&](const std::string& name, const char* from) { defs.push_back({name, p(from)}); };
    for (const char* n : {"LFHD", "RFHD", "LBHD", "RBHD", "C7", "T10", "CLAV", "STRN", "LUPA", "RUPA", "LFRM", "RFRM",
                          "LFIN", "RFIN", "LTHI", "RTHI", "LKNE", "RKNE", "LANK", "RANK", "LTOE", "RTOE", "LMT5", "RMT5"})
        copy(n, n);
    copy("RBAK", "RBAC");
    for (const char* s : {"L", "R"}) {
        const std::string S = s;
        auto sho = p((S + "SHO").c_str()), c7 = p("C7"), clav = p("CLAV");
        for (double sign : {1.0, -1.0})
            defs.push_back({S + (sign > 0 ? "FSH" : "BSH"), [=](std::size_t f) -> std::optional<Eigen::Vector3d> {
                                const auto a = sho(f), b = c7(f), c = clav(f);
                                if (!a || !b || !c) return std::nullopt;
                                return *a + sign * 0.04 * (*c - *b).normalized();
                            }});
        auto elb = p((S + "ELB").c_str()), wra = p((S + "WRA").c_str()), wrb = p((S + "WRB").c_str());
        for (double sign : {1.0, -1.0})
            defs.push_back({S + (sign > 0 ? "OEL" : "IEL"), [=](std::size_t f) -> std::optional<Eigen::Vector3d> {
                                const auto a = elb(f), b = wra(f), c = wrb(f);
                                if (!a || !b || !c) return std::nullopt;
                                return *a + sign * 0.03 * (*b - *c).normalized();
                            }});
        copy(S + "OWR", (S + "WRA").c_str());
        copy(S + "IWR", (S + "WRB").c_str());
        copy(S + "ASI", (S + "FWT").c_str());
        copy(S + "PSI", (S + "BWT").c_str());
        copy(S + "HEL", (S + "HEE").c_str());
        copy(S + "TIB", (S + "SHN").c_str());
        auto toe = p((S + "TOE").c_str()), mt5 = p((S + "MT5").c_str());
        defs.push_back({S + "MT1", [=](std::size_t f) -> std::optional<Eigen::Vector3d> {
                            const auto a = toe(f), b = mt5(f);
                            if (!a || !b) return std::nullopt;
                            return 2.0 * *a - *b;
                        }});
        auto kne = p((S + "KNE").c_str()), shn = p((S + "SHN").c_str()), ank = p((S + "ANK").c_str());
        auto across = [=](std::size_t f, double d, bool at_knee) -> std::optional<Eigen::Vector3d> {
            const auto k = kne(f), s2 = shn(f), a = ank(f);
            if (!k || !s2 || !a) return std::nullopt;
            const Eigen::Vector3d n = (*s2 - *k).cross(*a - *k).normalized();
            return (at_knee ? *k : *a) + d * n;
        };
        defs.push_back({S + "MKNE", [=](std::size_t f) { return across(f, 0.09, true); }});
        defs.push_back({S + "MMAL", [=](std::size_t f) { return across(f, 0.07, false); }});
        auto thi = p((S + "THI").c_str());
        defs.push_back({S + "TH2", [=](std::size_t f) -> std::optional<Eigen::Vector3d> {
                            const auto t = thi(f), k = kne(f);
                            if (!t || !k) return std::nullopt;
                            return *t + 0.05 * (*k - *t).normalized();
                        }});
    }
    std::vector<std::string> names;
    for (const auto& d : defs) names.push_back(d.name);
    MarkerTake out(names, cmu.rate_hz(), frames);
    out.provenance = cmu.provenance;
    for (std::size_t f = 0; f < frames; ++f)
        for (std::size_t m = 0; m < defs.size(); ++m)
            if (const auto v = defs[m].at(f)) out.at(f, m) = *v;
    return out;
}

TEST(FiftyThreeMarkers, TheGuessRetargetsAsTheBuiltInProfileDoes) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/cmu_02_05.c3d"));
    const MarkerTake set53 = fifty_three_markers(read_marker_file(path));
    ASSERT_EQ(set53.marker_count(), 53u);
    const std::string dir = test::temp_dir("markerset_guess_53");
    const std::string take = dir + "/lab53.c3d";
    write_c3d(set53, take);
    const std::string cli = quoted(test::cli_path());

    // The guess places every label and builds every element.
    std::string out;
    ASSERT_EQ(test::run_command(cli + " markerset guess " + quoted(take) + " -o " + quoted(dir + "/lab53.json"), &out), 0)
        << out;
    EXPECT_NE(out.find("placed     53 of 53 labels"), std::string::npos) << out;
    EXPECT_NE(out.find("left_elbow      LOEL LIEL  |  LOEL  |  LIEL"), std::string::npos) << out;
    EXPECT_NE(out.find("shoulder_left   LFSH LBSH"), std::string::npos) << out;
    EXPECT_NE(out.find("left_toe        LTOE  |  LMT1 LMT5"), std::string::npos) << out;
    EXPECT_NE(out.find("result     the profile builds all 15 HN elements"), std::string::npos) << out;

    ASSERT_EQ(test::run_command(cli + " hn " + quoted(take) + " --markerset " + quoted(dir + "/lab53.json") + " -o " +
                                    quoted(dir + "/hn.csv"),
                                &out),
              0)
        << out;
    ASSERT_EQ(test::run_command(cli + " retarget " + quoted(take) + " --robot hrp2 --markerset " +
                                    quoted(dir + "/lab53.json") + " -o " + quoted(dir + "/guessed"),
                                &out),
              0)
        << out;
    ASSERT_EQ(test::run_command(cli + " retarget " + quoted(path) + " --robot hrp2 -o " + quoted(dir + "/builtin"), &out), 0)
        << out;
    const auto guessed = nlohmann::json::parse(test::slurp(dir + "/guessed/metrics.json"))["rms"];
    const auto builtin = nlohmann::json::parse(test::slurp(dir + "/builtin/metrics.json"))["rms"];
    auto total = [](const nlohmann::json& rms, const char* key) { return rms[key]["total"].get<double>(); };
    auto reachable = [](const nlohmann::json& rms, const char* key) { return rms[key]["reachable"]["total"].get<double>(); };
    // Measured, guessed / built-in (RMS): CoM 0.34 / 0.32 mm, head 2.6 / 1.9 mm, wrists where the
    // arm reaches 11.0 / 16.0 and 23.5 / 22.6 mm (right wrist overall 58.0 / 50.2 mm: its 328
    // frames beyond the arm), head 52.8 / 52.6 deg, chest 11.8 / 12.7 deg, waist 18.8 / 19.8 deg.
    // They differ through the feet: MT1 joins the foot point and the toe is TOE alone (MT5 and MT1
    // cancel), so the floor frame moves by a few millimetres.
    EXPECT_NEAR(total(guessed, "com_xy_m"), total(builtin, "com_xy_m"), 0.5e-3);
    EXPECT_NEAR(total(guessed, "head_position_m"), total(builtin, "head_position_m"), 2e-3);
    for (const char* key : {"left_wrist_position_m", "right_wrist_position_m"}) {
        SCOPED_TRACE(key);
        EXPECT_NEAR(reachable(guessed, key), reachable(builtin, key), 6e-3);
        EXPECT_NEAR(total(guessed, key), total(builtin, key), 10e-3);
    }
    for (const char* key : {"head_orientation_deg", "chest_orientation_deg", "waist_orientation_deg"}) {
        SCOPED_TRACE(key);
        EXPECT_NEAR(total(guessed, key), total(builtin, key), 1.5);
    }

    // Without --markerset the built-in sets do not build it and the guess is used, said so.
    ASSERT_EQ(test::run_command(cli + " hn " + quoted(take) + " -o " + quoted(dir + "/hn_auto.csv"), &out), 0) << out;
    EXPECT_NE(out.find("marker set guessed from the labels"), std::string::npos) << out;
    EXPECT_EQ(test::slurp(dir + "/hn_auto.csv"), test::slurp(dir + "/hn.csv"));
}

// mimic inspect named the rigidity groups by their position among the groups the take has two
// markers of, not among the profile's: with cmu41 on the 53-marker set (no SHO, ELB, WRA/WRB,
// FWT/BWT, HEE, SHN) the groups were printed under the names of others (the issue's case:
// "left_forearm LKNE LSHN LANK").
TEST(FiftyThreeMarkers, InspectNamesEachSegmentAfterItsOwnMarkers) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/cmu_02_05.c3d"));
    const std::string dir = test::temp_dir("markerset_inspect");
    const std::string take = dir + "/lab53.c3d";
    MarkerTake set53 = fifty_three_markers(read_marker_file(path));
    write_c3d(set53, take);
    std::string out;
    ASSERT_EQ(test::run_command(quoted(test::cli_path()) + " inspect --json --markerset cmu41 " + quoted(take) +
                                    " 2>/dev/null",
                                &out),
              0)
        << out;
    const hn::MarkerSetProfile cmu41 = hn::find_marker_set("cmu41");
    const auto groups = nlohmann::json::parse(out)["segments"]["groups"];
    ASSERT_FALSE(groups.empty());
    std::set<std::string> seen;
    for (const auto& g : groups) {
        const std::string name = g["name"];
        seen.insert(name);
        const hn::SegmentDef* def = nullptr;
        for (const auto& s : cmu41.segments)
            if (s.name == name) def = &s;
        ASSERT_NE(def, nullptr) << name;
        for (const auto& m : g["markers"])
            EXPECT_TRUE(std::find(def->markers.begin(), def->markers.end(), m["name"].get<std::string>()) != def->markers.end())
                << name << " printed with " << m["name"];
    }
    EXPECT_TRUE(seen.count("left_foot")) << out;  // LANK LTOE LMT5 (its LHEE is LHEL here)
    ASSERT_EQ(test::run_command(quoted(test::cli_path()) + " inspect --markerset cmu41 " + quoted(take), &out), 0) << out;
    EXPECT_EQ(out.find("left_forearm"), std::string::npos) << out;  // the take has one of its markers only (LFRM)
    EXPECT_NE(out.find("  left_foot "), std::string::npos) << out;
    // Without --markerset, the set hn would use: the guess, and its segments.
    ASSERT_EQ(test::run_command(quoted(test::cli_path()) + " inspect " + quoted(take), &out), 0) << out;
    EXPECT_NE(out.find("segments   marker set guessed (guessed from the labels, as mimic markerset guess does)"),
              std::string::npos)
        << out;
    EXPECT_NE(out.find("  left_forearm "), std::string::npos) << out;  // LOEL LIEL LFRM LOWR LIWR
}

TEST(StrictProfiles, AnUnknownKeyIsAnErrorNamingIt) {
    auto message = [](const std::string& text) {
        try {
            hn::parse_marker_set(text, "lab.json");
        } catch (const FormatError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const std::string landmarks = R"("landmarks": {"a": [["A"]]})";
    EXPECT_NE(message(R"({"name": "x", "segmnets": {}, )" + landmarks + "}").find("lab.json: key 'segmnets': unknown key"),
              std::string::npos);
    EXPECT_NE(message(R"({"name": "x", )" + landmarks + R"(, "elements": {"com": {"position": "a", "orthogonal": true}}})")
                  .find("key 'elements.com.orthogonal': unknown key"),
              std::string::npos);
    EXPECT_NE(message(R"({"name": "x", )" + landmarks + R"(, "elements": {"com": {"position": "a", "ground_position": "a"}}})")
                  .find("key 'elements.com': expected one rule kind"),
              std::string::npos);
    EXPECT_NE(message(R"({"name": "x", )" + landmarks + R"(, "elements": {"com": {"position": "a", "ground": true}}})")
                  .find("orthogonal_to and ground only with a direction"),
              std::string::npos);
    // Comments pass: "notes" and any "*_notes" (the built-in sets use segments_notes, placement_notes).
    const hn::MarkerSetGuess g = [] {
        MarkerTake t({"LFHD"}, 100.0, 1);
        return hn::guess_marker_set(t);
    }();
    auto j = nlohmann::json::parse(g.profile_json);
    j["notes"] = "ours";
    j["segments_notes"] = "why";
    EXPECT_NO_THROW(hn::parse_marker_set(j.dump(), "lab.json"));
    EXPECT_EQ(hn::builtin_marker_sets().size(), 3u);  // and the built-in sets are strict-clean
}

TEST(MarkerSetRefusal, NamesEachMissingLandmarkOnceAndPointsToTheGuess) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/opensim_subject01_walk1.trc"));
    const std::string cli = quoted(test::cli_path());
    const std::string dir = test::temp_dir("markerset_refusal");
    std::string out;
    // A profile that fits nothing of the take: 2047 characters before, every landmark once now.
    ASSERT_EQ(test::run_command(cli + " hn " + quoted(path) + " --markerset cmu41 -o " + quoted(dir + "/hn.csv"), &out), 2);
    EXPECT_LT(out.size(), 1200u) << out;
    for (const char* l : {"head_centre (", "left_wrist (", "left_heel ("}) {
        const auto first = out.find(l);
        EXPECT_NE(first, std::string::npos) << l;
        EXPECT_EQ(out.find(l, first + 1), std::string::npos) << l << " named twice: " << out;
    }
    EXPECT_NE(out.find("none of the 15 HN elements can be built"), std::string::npos) << out;
    EXPECT_NE(out.find("mimic markerset guess"), std::string::npos) << out;
    EXPECT_NE(out.find("docs/hn-model.md"), std::string::npos) << out;

    // No built-in set and no guess builds the model: what the guess lacks, in a few lines.
    MIMIC_REQUIRE_FILE(legs, test::data_file("mocap/opensim_blanks_for_missing.trc"));
    ASSERT_EQ(test::run_command(cli + " hn " + quoted(legs) + " -o " + quoted(dir + "/hn.csv"), &out), 2);
    EXPECT_LT(out.size(), 1000u) << out;
    EXPECT_NE(out.find("guessed from the labels, 9 of 15 HN elements cannot be built"), std::string::npos) << out;
    EXPECT_NE(out.find("shoulder_left (no marker like LSHO)"), std::string::npos) << out;
    EXPECT_FALSE(std::filesystem::exists(dir + "/hn.csv"));
}

namespace {

// Two performers in one C3D, as Vicon writes them: every label prefixed by its subject.
MarkerTake two_subjects(const MarkerTake& take, const Eigen::Vector3d& anna_offset) {
    std::vector<std::string> names;
    for (const char* s : {"Anna:", "Ben:"})
        for (const auto& n : take.names()) names.push_back(s + n);
    MarkerTake out(names, take.rate_hz(), take.frame_count());
    out.provenance = take.provenance;
    const std::size_t n = take.marker_count();
    for (std::size_t f = 0; f < take.frame_count(); ++f)
        for (std::size_t m = 0; m < n; ++m)
            if (take.visible(f, m)) {
                out.at(f, m) = take.at(f, m) + anna_offset;
                out.at(f, n + m) = take.at(f, m);
            }
    return out;
}

}  // namespace

TEST(TwoSubjects, InspectListsThemAndSubjectPicksOne) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/pig_static_trial.c3d"));
    const MarkerTake take = read_marker_file(path);
    const std::string dir = test::temp_dir("markerset_subjects");
    write_c3d(two_subjects(take, Eigen::Vector3d(2.0, 0.5, 0.0)), dir + "/pair.c3d");
    MarkerTake ben = relabelled(take, [](const std::string& s) { return s; });
    write_c3d(ben, dir + "/ben.c3d");
    const std::string cli = quoted(test::cli_path());
    std::string out;

    ASSERT_EQ(test::run_command(cli + " inspect --json " + quoted(dir + "/pair.c3d") + " 2>/dev/null", &out), 0) << out;
    EXPECT_EQ(nlohmann::json::parse(out)["subjects"], nlohmann::json::array({"Anna", "Ben"}));
    ASSERT_EQ(test::run_command(cli + " inspect " + quoted(dir + "/pair.c3d"), &out), 0) << out;
    EXPECT_NE(out.find("subjects   2: Anna Ben (labels prefixed NAME:; pick one with --subject NAME)"), std::string::npos) << out;
    EXPECT_NE(out.find("segments   the labels are of several subjects"), std::string::npos) << out;
    ASSERT_EQ(test::run_command(cli + " inspect --subject Ben " + quoted(dir + "/pair.c3d"), &out), 0) << out;
    EXPECT_NE(out.find("segments   marker set plug_in_gait (chosen from the labels)"), std::string::npos) << out;

    ASSERT_EQ(test::run_command(cli + " hn " + quoted(dir + "/pair.c3d") + " -o " + quoted(dir + "/x.csv"), &out), 2) << out;
    EXPECT_NE(out.find("the labels are of 2 subjects (Anna, Ben): choose one with --subject NAME"), std::string::npos) << out;
    ASSERT_EQ(test::run_command(cli + " hn " + quoted(dir + "/pair.c3d") + " --subject Carl -o " + quoted(dir + "/x.csv"), &out), 2);
    EXPECT_NE(out.find("--subject Carl: no such subject in the labels (subjects: Anna, Ben)"), std::string::npos) << out;

    // Ben's model from the pair is the model of Ben alone; Anna's is the same performer 2 m away,
    // and the floor frame puts both at the origin.
    for (const char* s : {"Ben", "Anna"})
        ASSERT_EQ(test::run_command(cli + " hn " + quoted(dir + "/pair.c3d") + " --subject " + s + " -o " +
                                        quoted(dir + "/" + s + ".csv"),
                                    &out),
                  0)
            << out;
    ASSERT_EQ(test::run_command(cli + " hn " + quoted(dir + "/ben.c3d") + " -o " + quoted(dir + "/alone.csv"), &out), 0) << out;
    EXPECT_EQ(test::slurp(dir + "/Ben.csv"), test::slurp(dir + "/alone.csv"));
    EXPECT_FALSE(test::slurp(dir + "/Anna.csv").empty());
    ASSERT_EQ(test::run_command(cli + " markerset guess " + quoted(dir + "/pair.c3d") + " --subject Anna", &out), 0) << out;
    EXPECT_NE(out.find("placed     39 of 39 labels"), std::string::npos) << out;
}

// batch: a markerset.json beside the takes of a folder is their profile.
TEST(BatchFolderProfile, TakesUseTheProfileBesideThem) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/cmu_02_05.c3d"));
    const std::string dir = test::temp_dir("markerset_batch");
    std::filesystem::create_directories(dir + "/lab");
    write_c3d(fifty_three_markers(read_marker_file(path)), dir + "/lab/lab53.c3d");
    auto profile = nlohmann::json::parse(hn::guess_marker_set(read_marker_file(dir + "/lab/lab53.c3d")).profile_json);
    profile["name"] = "lab53_profile";
    {
        std::ofstream f(dir + "/lab/markerset.json");
        f << profile.dump(2);
    }
    std::string out;
    ASSERT_EQ(test::run_command(quoted(test::cli_path()) + " batch --do hn " + quoted(dir + "/lab") + " -o " +
                                    quoted(dir + "/out") + " --quiet",
                                &out),
              0)
        << out;
    const std::string summary = test::slurp(dir + "/out/summary.csv");
    EXPECT_NE(summary.find(",lab53_profile,1.0000,"), std::string::npos) << summary;
}

// Qualisys' animation head: HeadFront, HeadL, HeadR and HeadTop instead of a four-marker band
// (made from Plug-in Gait's: the front pair's midpoint, each side pair's midpoint, the band's
// centre 10 cm up), the other labels in Qualisys' style. No built-in set fits; the guess builds the
// head's forward from the side markers' midpoint to HeadFront, across HeadR -> HeadL. Made this way
// the side markers' midpoint is the band's centre, on the back-to-front line, so the direction is
// the built-in profile's exactly: what is tested is that the guess finds this rule.
TEST(QualisysHead, TheGuessBuildsTheHeadFromFrontSideAndTopMarkers) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/pig_static_trial.c3d"));
    const MarkerTake pig = read_marker_file(path);
    std::vector<std::string> names;
    for (const auto& n : pig.names())
        if (n.find("HD") == std::string::npos) names.push_back(qualisys_style(n));
    for (const char* n : {"HeadFront", "HeadL", "HeadR", "HeadTop"}) names.push_back(n);
    MarkerTake q(names, pig.rate_hz(), pig.frame_count());
    q.provenance = pig.provenance;
    const int lf = pig.find("LFHD"), rf = pig.find("RFHD"), lb = pig.find("LBHD"), rb = pig.find("RBHD");
    for (std::size_t f = 0; f < pig.frame_count(); ++f) {
        std::size_t k = 0;
        for (std::size_t m = 0; m < pig.marker_count(); ++m)
            if (pig.names()[m].find("HD") == std::string::npos) {
                if (pig.visible(f, m)) q.at(f, k) = pig.at(f, m);
                ++k;
            }
        const auto at = [&](int m) { return Eigen::Vector3d(pig.at(f, std::size_t(m))); };
        if (!(pig.visible(f, std::size_t(lf)) && pig.visible(f, std::size_t(rf)) && pig.visible(f, std::size_t(lb)) &&
              pig.visible(f, std::size_t(rb))))
            continue;
        q.at(f, k) = 0.5 * (at(lf) + at(rf));
        q.at(f, k + 1) = 0.5 * (at(lf) + at(lb));
        q.at(f, k + 2) = 0.5 * (at(rf) + at(rb));
        q.at(f, k + 3) = 0.25 * (at(lf) + at(rf) + at(lb) + at(rb)) + Eigen::Vector3d(0, 0, 0.10);
    }
    const hn::MarkerSetGuess g = hn::guess_marker_set(q);
    ASSERT_TRUE(g.gaps.empty()) << g.gaps.describe();
    EXPECT_TRUE(g.checks_passed) << testing::PrintToString(g.checks);
    EXPECT_EQ(g.profile.head_top_offset_m, 0.0);  // a top-of-head marker: the height is its own
    const hn::HumanTake guessed = hn::build_human_take(q), builtin = hn::build_human_take(pig);
    EXPECT_NE(guessed.notes[0].find("marker set guessed from the labels"), std::string::npos) << guessed.notes[0];
    ASSERT_EQ(guessed.hn.size(), builtin.hn.size());
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t f = 0; f < guessed.hn.size(); ++f) {
        if (!guessed.hn[f].is_valid(hn::HnElement::head_forward) || !builtin.hn[f].is_valid(hn::HnElement::head_forward)) continue;
        const Eigen::Vector3d a = guessed.hn[f][hn::HnElement::head_forward], b = builtin.hn[f][hn::HnElement::head_forward];
        const double deg = std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
        sum += deg * deg, ++n;
    }
    ASSERT_GT(n, guessed.hn.size() / 2);
    EXPECT_LT(std::sqrt(sum / double(n)), 1e-3);  // measured: below 1e-4 deg on all 498 frames
}
