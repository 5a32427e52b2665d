// Virtual points (profile key "virtual", src/hn/virtual_points.hpp): the frame and offset math on
// hand-built markers, the strict keys, and an OpenCap-like take (the CMU take relabelled with
// OpenCap's "_study" names, its head markers and the markers OpenCap has no counterpart for
// dropped) whose guessed profile builds a head from C7 and the shoulders, checked against the head
// markers that were dropped.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <filesystem>
#include <map>
#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "formats/c3d_writer.hpp"
#include "formats/capture_file.hpp"
#include "formats/format_error.hpp"
#include "src/hn/hn_take.hpp"
#include "src/hn/markerset_guess.hpp"
#include "src/hn/virtual_points.hpp"
#include "test_support.hpp"

using namespace mimic;
using mimic::test::quoted;

namespace {

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const FormatError& e) {
        return e.what();
    }
    return "(no error)";
}

// A minimal profile whose landmarks all name one marker, with `virtual_json` as its "virtual" key.
std::string profile_with(const std::string& virtual_json, const std::string& head = "HEAD") {
    nlohmann::json j;
    j["name"] = "lab";
    j["landmarks"] = nlohmann::json::object();
    for (const char* l : {"head_centre", "head_front", "head_back", "head_left", "head_right", "chest_front", "chest_back",
                          "shoulder_left", "shoulder_right", "pelvis_front", "pelvis_back", "pelvis_left",
                          "pelvis_right", "pelvis_centre", "left_elbow", "left_wrist", "right_elbow", "right_wrist",
                          "left_foot", "left_heel", "left_toe", "right_foot", "right_heel", "right_toe"})
        j["landmarks"][l] = nlohmann::json::array({nlohmann::json::array({std::string(l).find("head") == 0 ? head : "M"})});
    // Spliced as text: nlohmann would refuse "1e999" before the profile reader sees it.
    std::string text = j.dump();
    text.pop_back();
    return text + ", \"virtual\": " + virtual_json + "}";
}

}  // namespace

// The frame of (p0, p1, p2): origin p0, x = unit(p1 - p0), z = unit((p1 - p0) x (p2 - p0)),
// y = z x x. With p1 - p0 = (0, 2, 0) and p2 - p0 = (-3, 1, 0): x = (0, 1, 0), z = (0, 0, 1),
// y = (-1, 0, 0), so the offset (0.1, 0.2, 0.3) lands at p0 + (-0.2, 0.1, 0.3).
TEST(VirtualFrame, HandBuiltMarkersGiveTheKnownPoint) {
    const Eigen::Vector3d p0(1, 2, 3), p1 = p0 + Eigen::Vector3d(0, 2, 0), p2 = p0 + Eigen::Vector3d(-3, 1, 0);
    Eigen::Matrix3d axes;
    ASSERT_TRUE(hn::virtual_frame(p0, p1, p2, axes));
    EXPECT_LT((axes.col(0) - Eigen::Vector3d(0, 1, 0)).norm(), 1e-12);
    EXPECT_LT((axes.col(1) - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-12);
    EXPECT_LT((axes.col(2) - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
    Eigen::Vector3d v;
    ASSERT_TRUE(hn::virtual_point(p0, p1, p2, Eigen::Vector3d(0.1, 0.2, 0.3), v));
    EXPECT_LT((v - Eigen::Vector3d(0.8, 2.1, 3.3)).norm(), 1e-12) << v.transpose();

    // Moved rigidly, the three markers carry the point with them; virtual_offset inverts it.
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized())).toRotationMatrix();
    const Eigen::Vector3d t(-4, 0.25, 9);
    Eigen::Vector3d w, back;
    ASSERT_TRUE(hn::virtual_point(R * p0 + t, R * p1 + t, R * p2 + t, Eigen::Vector3d(0.1, 0.2, 0.3), w));
    EXPECT_LT((w - (R * v + t)).norm(), 1e-12);
    ASSERT_TRUE(hn::virtual_offset(R * p0 + t, R * p1 + t, R * p2 + t, w, back));
    EXPECT_LT((back - Eigen::Vector3d(0.1, 0.2, 0.3)).norm(), 1e-12);

    // Degenerate: the three on a line, or two together.
    EXPECT_FALSE(hn::virtual_point(p0, p1, p0 + Eigen::Vector3d(0, -5, 0), Eigen::Vector3d(0.1, 0, 0), v));
    EXPECT_FALSE(hn::virtual_point(p0, p0 + Eigen::Vector3d(1e-4, 0, 0), p2, Eigen::Vector3d(0.1, 0, 0), v));
}

// As trajectories: missing where a source is missing, filled where a source is filled, and a
// point built from an earlier virtual point.
TEST(VirtualFrame, TrajectoriesFollowTheirSources) {
    MarkerTake take({"A", "B", "C"}, 100.0, 3);
    for (std::size_t f = 0; f < 3; ++f) {
        take.at(f, 0) = Eigen::Vector3d(double(f), 0, 0);
        take.at(f, 1) = Eigen::Vector3d(double(f), 1, 0);
        take.at(f, 2) = Eigen::Vector3d(double(f) + 1, 0, 0);
    }
    take.set_missing(1, 2);
    take.mark_filled(2, 1);
    const hn::MarkerSetProfile p = hn::parse_marker_set(
        profile_with(R"([{"name": "V", "from": ["A", "B", "C"], "offset": [0, 0, 0.5]},
                         {"name": "W", "from": ["V", "A", "B"], "offset": [1, 0, 0]}])",
                     "V"),
        "lab.json");
    const MarkerTake out = hn::with_virtual_points(take, p);
    ASSERT_EQ(out.marker_count(), 5u);
    EXPECT_EQ(out.names()[3], "V");
    EXPECT_EQ(out.names()[4], "W");
    // x = +y (A to B), z = (0,1,0) x (1,0,0) = (0,0,-1): V is 0.5 m below A; W is 1 m from V toward A.
    EXPECT_LT((out.at(0, 3) - Eigen::Vector3d(0, 0, -0.5)).norm(), 1e-12);
    EXPECT_LT((out.at(0, 4) - Eigen::Vector3d(0, 0, 0.5)).norm(), 1e-12);
    EXPECT_FALSE(out.visible(1, 3));
    EXPECT_FALSE(out.visible(1, 4));
    EXPECT_TRUE(out.visible(2, 3));
    EXPECT_TRUE(out.filled(2, 3));
    EXPECT_FALSE(out.filled(0, 3));
    for (std::size_t f = 0; f < 3; ++f)
        for (std::size_t m = 0; m < 3; ++m)
            if (take.visible(f, m)) {
                EXPECT_EQ(out.at(f, m), take.at(f, m));
            }
}

// Every key error names the file and the key.
TEST(VirtualStrict, ErrorsNameTheFileAndTheKey) {
    const std::vector<std::string> labels{"A", "B", "C", "M"};
    auto parse = [](const std::string& v) { return hn::parse_marker_set(profile_with(v, "V"), "lab.json"); };
    struct Case {
        const char* virtual_json;
        const char* expect;
    };
    for (const Case& c : std::initializer_list<Case>{
             {R"([{"name": "V", "from": ["A", "B", "C"], "ofset": [0, 0, 1]}])", "lab.json: key 'virtual[0].ofset': unknown key"},
             {R"([{"name": "V", "from": ["A", "B", "C"], "offset": [0, "1", 1]}])", "lab.json: key 'virtual[0].offset': expected [x, y, z], three finite numbers"},
             // Beyond a double: refused by the JSON reader, naming the file and the number.
             {R"([{"name": "V", "from": ["A", "B", "C"], "offset": [0, 1e999, 1]}])", "lab.json: not valid JSON: [json.exception.out_of_range.406] number overflow parsing '1e999'"},
             {R"([{"name": "V", "from": ["A", "B", "C"], "offset": [0, 1]}])", "lab.json: key 'virtual[0].offset'"},
             {R"([{"name": "V", "from": ["A", "B"], "offset": [0, 0, 1]}])", "lab.json: key 'virtual[0].from': expected three"},
             {R"([{"name": "V", "from": ["A", "B", "A"], "offset": [0, 0, 1]}])", "key 'virtual[0].from': expected three different"},
             {R"([{"name": "V", "from": ["A", "B", "C"], "offset": [0, 0, 1]}, {"name": "V", "from": ["A", "B", "C"], "offset": [0, 0, 1]}])",
              "lab.json: key 'virtual[1].name'"},
             {R"({"V": {"from": ["A", "B", "C"]}})", "lab.json: key 'virtual': expected a list"}}) {
        SCOPED_TRACE(c.virtual_json);
        const std::string e = error_of([&] { parse(c.virtual_json); });
        EXPECT_NE(e.find(c.expect), std::string::npos) << e;
    }
    // Checked against the take's labels when the profile is bound.
    for (const Case& c : std::initializer_list<Case>{
             {R"([{"name": "A", "from": ["M", "B", "C"], "offset": [0, 0, 1]}])",
              "lab.json: key 'virtual[0].name': 'A' is a label of the take"},
             {R"([{"name": "V", "from": ["A", "B", "X"], "offset": [0, 0, 1]}])",
              "lab.json: key 'virtual[0].from': 'X' is neither a label of the take nor an earlier virtual point"},
             {R"([{"name": "V", "from": ["A", "B", "W"], "offset": [0, 0, 1]}, {"name": "W", "from": ["A", "B", "C"], "offset": [0, 0, 1]}])",
              "lab.json: key 'virtual[0].from': 'W' is neither a label of the take nor an earlier virtual point"}}) {
        SCOPED_TRACE(c.virtual_json);
        const hn::MarkerSetProfile p = parse(c.virtual_json);
        const std::string e = error_of([&] { hn::resolve_marker_set(p, labels, "take.c3d"); });
        EXPECT_NE(e.find(c.expect), std::string::npos) << e;
    }
    // A frame degenerate on every frame where its sources are measured: A, B, C on a line.
    MarkerTake take(labels, 100.0, 2);
    for (std::size_t f = 0; f < 2; ++f)
        for (std::size_t m = 0; m < 4; ++m) take.at(f, m) = Eigen::Vector3d(double(m), 0, 0);
    const hn::MarkerSetProfile p = parse(R"([{"name": "V", "from": ["A", "B", "C"], "offset": [0, 0, 1]}])");
    const std::string e = error_of([&] { hn::with_virtual_points(take, p); });
    EXPECT_NE(e.find("lab.json: key 'virtual[0].from': the frame of A, B, C is degenerate"), std::string::npos) << e;
    EXPECT_NE(e.find("on all 2 frames"), std::string::npos) << e;
    // A landmark may use a virtual point; the notes say which landmarks are virtual.
    const hn::ResolvedMarkerSet r = hn::resolve_marker_set(p, labels, "take.c3d");
    ASSERT_FALSE(r.notes.empty());
    EXPECT_NE(r.notes.back().find("virtual point V (assumed, not measured): offset (0.000, 0.000, 1.000) m from A in the "
                                  "frame of A, B, C; landmarks head_back, head_centre, head_front, head_left, head_right "
                                  "are virtual"),
              std::string::npos)
        << r.notes.back();
}

namespace {

// CMU's 41 labels -> OpenCap's video markers (LaiUhlrich2022 "_study" set). The head markers and
// the markers OpenCap has no counterpart for (CLAV, STRN, T10, RBAC, upper arm, forearm, finger)
// are dropped.
const std::map<std::string, std::string> kOpenCapNames{
    {"C7", "C7_study"},          {"RSHO", "r_shoulder_study"}, {"LSHO", "L_shoulder_study"},
    {"RFWT", "r.ASIS_study"},    {"LFWT", "L.ASIS_study"},     {"RBWT", "r.PSIS_study"},
    {"LBWT", "L.PSIS_study"},    {"RKNE", "r_knee_study"},     {"LKNE", "L_knee_study"},
    {"RANK", "r_ankle_study"},   {"LANK", "L_ankle_study"},    {"RHEE", "r_calc_study"},
    {"LHEE", "L_calc_study"},    {"RTOE", "r_toe_study"},      {"LTOE", "L_toe_study"},
    {"RMT5", "r_5meta_study"},   {"LMT5", "L_5meta_study"},    {"RELB", "r_lelbow_study"},
    {"LELB", "L_lelbow_study"},  {"RWRA", "r_lwrist_study"},   {"RWRB", "r_mwrist_study"},
    {"LWRA", "L_lwrist_study"},  {"LWRB", "L_mwrist_study"},   {"RTHI", "r_thigh1_study"},
    {"LTHI", "L_thigh1_study"},  {"RSHN", "r_sh1_study"},      {"LSHN", "L_sh1_study"}};

MarkerTake opencap_like(const MarkerTake& take) {
    std::vector<std::string> names;
    std::vector<std::size_t> from;
    for (std::size_t m = 0; m < take.marker_count(); ++m)
        if (const auto it = kOpenCapNames.find(take.names()[m]); it != kOpenCapNames.end())
            names.push_back(it->second), from.push_back(m);
    MarkerTake out(names, take.rate_hz(), take.frame_count());
    out.provenance = take.provenance;
    out.first_frame = take.first_frame;
    for (std::size_t f = 0; f < take.frame_count(); ++f)
        for (std::size_t k = 0; k < from.size(); ++k) {
            if (take.visible(f, from[k])) out.at(f, k) = take.at(f, from[k]);
            out.mark_filled(f, k, take.filled(f, from[k]));
        }
    return out;
}

}  // namespace

TEST(OpenCapHead, TheGuessBuildsAVirtualHeadNearTheDroppedHeadMarkers) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/cmu_02_05.c3d"));
    const MarkerTake cmu = read_marker_file(path);
    MarkerTake take = opencap_like(cmu);
    ASSERT_EQ(take.marker_count(), kOpenCapNames.size());
    take.provenance.file = "opencap_like.c3d";

    const hn::MarkerSetGuess g = hn::guess_marker_set(take);
    ASSERT_TRUE(g.gaps.empty()) << g.gaps.describe();
    EXPECT_TRUE(g.checks_passed);
    ASSERT_EQ(g.profile.virtual_points.size(), 5u);
    EXPECT_EQ(g.profile.virtual_points[0].name, "vHEAD");
    const std::array<std::string, 3> from{"C7_study", "r_shoulder_study", "L_shoulder_study"};
    EXPECT_EQ(g.profile.virtual_points[0].from, from);
    ASSERT_FALSE(g.assumptions.empty());
    EXPECT_NE(g.assumptions.front().find("no head markers: the head is assumed"), std::string::npos);
    EXPECT_NE(g.assumptions.front().find("follow the chest"), std::string::npos);

    // (a) Without its virtual points (what the guess wrote before them: placeholders) the profile
    // refuses the take, naming the head.
    {
        auto j = nlohmann::json::parse(g.profile_json);
        j.erase("virtual");
        for (const char* l : {"head_centre", "head_front", "head_back", "head_left", "head_right"})
            j["landmarks"][l] = nlohmann::json::array({nlohmann::json::array({"?LFHD"})});
        const hn::MarkerSetProfile before = hn::parse_marker_set(j.dump(), "before.json");
        const std::string e = error_of([&] { hn::resolve_marker_set(before, take.names(), take.provenance.file); });
        EXPECT_NE(e.find("cannot build the HN model"), std::string::npos) << e;
        EXPECT_NE(e.find("head_position"), std::string::npos) << e;
        EXPECT_NE(e.find("head_centre (no marker like LFHD)"), std::string::npos) << e;
    }

    // (b) The virtual head against the centroid of the four head markers that were dropped, in the
    // lab frame, over the whole take.
    const MarkerTake with = hn::with_virtual_points(take, g.profile);
    const int v = with.find("vHEAD");
    ASSERT_GE(v, 0);
    const std::array<int, 4> heads{cmu.find("LFHD"), cmu.find("RFHD"), cmu.find("LBHD"), cmu.find("RBHD")};
    double sum2 = 0.0, worst = 0.0, sum_up = 0.0;
    std::size_t n = 0;
    for (std::size_t f = 0; f < cmu.frame_count(); ++f) {
        if (!with.visible(f, std::size_t(v))) continue;
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        bool all = true;
        for (int h : heads) {
            if (!cmu.visible(f, std::size_t(h))) all = false;
            else c += cmu.at(f, std::size_t(h));
        }
        if (!all) continue;
        c /= 4.0;
        const Eigen::Vector3d d = with.at(f, std::size_t(v)) - c;
        sum2 += d.squaredNorm();
        sum_up += d.z();  // CMU is z-up
        worst = std::max(worst, d.norm());
        ++n;
    }
    ASSERT_GT(n, cmu.frame_count() * 9 / 10);
    const double rms = std::sqrt(sum2 / double(n));
    // Measured: RMS 43.4 mm, worst 100.3 mm, mean vertical error +3.2 mm over 1854 frames: an adult
    // estimate, a few centimetres off on this performer, more where the head turns or bends away
    // from the chest (the virtual head cannot).
    std::printf("virtual head vs dropped head markers: %zu frames, RMS %.1f mm, worst %.1f mm, mean vertical %.1f mm\n", n,
                1e3 * rms, 1e3 * worst, 1e3 * sum_up / double(n));
    EXPECT_LT(rms, 0.08);
    EXPECT_LT(worst, 0.16);

    // The HN model builds, with its head from the virtual points, and the notes say it is assumed.
    const hn::HumanTake human = hn::build_human_take(take);
    ASSERT_EQ(human.hn.size(), take.frame_count());
    std::size_t valid = 0, forward = 0;
    for (const auto& fr : human.hn) valid += fr.is_valid(hn::HnElement::head_position), forward += fr.is_valid(hn::HnElement::head_forward);
    EXPECT_GT(valid, take.frame_count() * 9 / 10);
    EXPECT_GT(forward, take.frame_count() * 9 / 10);
    // Against the HN model of the original take with its head markers (cmu41), frame by frame in
    // their floor frames: the position is close, the forward direction is the chest's, not the
    // head's. Measured: head position RMS 43.4 mm (worst 97 mm); head forward RMS 36.5 deg, median
    // 21.9 deg, worst 71.5 deg (the performer's head turns that a head rigid with the trunk cannot
    // follow); chest normal (from C7 to the shoulders' midpoint instead of C7/T10 to CLAV/STRN) RMS
    // 21.0 deg.
    const hn::HumanTake marked = hn::build_human_take(cmu);
    ASSERT_EQ(marked.hn.size(), human.hn.size());
    double pos2 = 0.0, fwd2 = 0.0;
    std::size_t both = 0;
    for (std::size_t f = 0; f < human.hn.size(); ++f) {
        const hn::HnFrame &a = human.hn[f], &b = marked.hn[f];
        if (!a.is_valid(hn::HnElement::head_position) || !b.is_valid(hn::HnElement::head_position) ||
            !a.is_valid(hn::HnElement::head_forward) || !b.is_valid(hn::HnElement::head_forward))
            continue;
        pos2 += (a[hn::HnElement::head_position] - b[hn::HnElement::head_position]).squaredNorm();
        const double c = std::clamp(a[hn::HnElement::head_forward].dot(b[hn::HnElement::head_forward]), -1.0, 1.0);
        fwd2 += std::pow(std::acos(c) * 180.0 / std::numbers::pi, 2);
        ++both;
    }
    ASSERT_GT(both, human.hn.size() * 9 / 10);
    const double pos_rms = std::sqrt(pos2 / double(both)), fwd_rms = std::sqrt(fwd2 / double(both));
    std::printf("HN vs cmu41 on the original: %zu frames, head position RMS %.1f mm, head forward RMS %.1f deg\n", both,
                1e3 * pos_rms, fwd_rms);
    EXPECT_LT(pos_rms, 0.06);
    EXPECT_LT(fwd_rms, 45.0);

    std::string notes;
    for (const auto& s : human.notes) notes += s + "\n";
    EXPECT_NE(notes.find("marker set guess: no head markers: the head is assumed, built from C7_study and the shoulders"),
              std::string::npos)
        << notes;
    EXPECT_NE(notes.find("virtual point vHEAD (assumed, not measured)"), std::string::npos) << notes;
    EXPECT_NE(notes.find("landmark head_centre is virtual"), std::string::npos) << notes;
}

// The same through the command line: `markerset guess` prints the assumption and `hn` builds the
// take it refused before.
TEST(OpenCapHead, TheCommandLineSaysTheHeadIsAssumed) {
    MIMIC_REQUIRE_FILE(path, test::data_file("mocap/cmu_02_05.c3d"));
    const std::string dir = test::temp_dir("virtual_opencap");
    const std::string file = dir + "/opencap_like.c3d";
    write_c3d(opencap_like(read_marker_file(path)), file);
    const std::string cli = quoted(test::cli_path());
    std::string out;
    ASSERT_EQ(test::run_command(cli + " markerset guess " + quoted(file) + " -o " + quoted(dir + "/lab.json"), &out), 0) << out;
    EXPECT_NE(out.find("assumed    no head markers: the head is assumed"), std::string::npos) << out;
    EXPECT_NE(out.find("head_centre     vHEAD"), std::string::npos) << out;
    ASSERT_EQ(test::run_command(cli + " hn " + quoted(file) + " -o " + quoted(dir + "/hn.csv"), &out), 0) << out;
    EXPECT_NE(out.find("virtual point vHEAD (assumed, not measured)"), std::string::npos) << out;
    // The profile it wrote reads back, and gives the same model.
    ASSERT_EQ(test::run_command(cli + " hn " + quoted(file) + " --markerset " + quoted(dir + "/lab.json") + " -o " +
                                    quoted(dir + "/hn2.csv"),
                                &out),
              0)
        << out;
    EXPECT_EQ(test::slurp(dir + "/hn.csv"), test::slurp(dir + "/hn2.csv"));
    // inspect lists the virtual points of the marker set it checks, as assumed.
    ASSERT_EQ(test::run_command(cli + " inspect " + quoted(file), &out), 0) << out;
    EXPECT_NE(out.find("virtual    vHEAD (assumed, not measured): "), std::string::npos) << out;
    EXPECT_NE(out.find(" from C7_study in the frame of C7_study"), std::string::npos) << out;
}
