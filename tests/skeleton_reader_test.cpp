// Skeleton reader on Debian's assimp-testmodels BVH takes, checked against an independent BVH
// parse written here (tokens -> OFFSET/CHANNELS/MOTION values in double -> forward kinematics),
// and on assimp's FBX test model with a skeleton animation.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iterator>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "formats/format_error.hpp"
#include "formats/skeleton_analysis.hpp"
#include "formats/skeleton_reader.hpp"
#include "formats/skeleton_sampling.hpp"
#include "test_support.hpp"

namespace mimic {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kCmu = (1.0 / 0.45) * 2.54 / 100.0;

// ---- An independent minimal BVH parse (not the reader's scanner, not assimp) -------------------
struct RefJoint {
    std::string name;
    int parent = -1;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    std::vector<std::string> channels;
};
struct RefBvh {
    std::vector<RefJoint> joints;
    std::size_t frames = 0;
    double frame_time = 0;
    std::vector<std::vector<double>> motion;  // one row per frame
};

RefBvh parse_reference(const std::string& path) {
    std::ifstream in(path);
    std::vector<std::string> t((std::istream_iterator<std::string>(in)), std::istream_iterator<std::string>());
    RefBvh bvh;
    std::size_t i = 1;  // past HIERARCHY
    std::function<void(int)> node = [&](int parent) {
        // at the token after ROOT/JOINT, or at "Site"
        RefJoint j;
        j.parent = parent;
        j.name = t[i] == "Site" ? "EndSite_" + bvh.joints[std::size_t(parent)].name : t[i];
        i += 2;  // name, "{"
        const int self = int(bvh.joints.size());
        bvh.joints.push_back(j);
        while (t[i] != "}") {
            if (t[i] == "OFFSET") {
                bvh.joints[std::size_t(self)].offset = {std::stod(t[i + 1]), std::stod(t[i + 2]), std::stod(t[i + 3])};
                i += 4;
            } else if (t[i] == "CHANNELS") {
                const int n = std::stoi(t[i + 1]);
                for (int c = 0; c < n; ++c) bvh.joints[std::size_t(self)].channels.push_back(t[i + 2 + std::size_t(c)]);
                i += 2 + std::size_t(n);
            } else if (t[i] == "JOINT") {
                ++i;
                node(self);
            } else {  // End Site
                ++i;
                node(self);
            }
        }
        ++i;  // "}"
    };
    i = 2;  // past "ROOT"
    node(-1);
    // MOTION Frames: N Frame Time: T values...
    bvh.frames = std::stoul(t[i + 2]);
    bvh.frame_time = std::stod(t[i + 5]);
    i += 6;
    std::size_t per_frame = 0;
    for (const auto& j : bvh.joints) per_frame += j.channels.size();
    for (std::size_t f = 0; f < bvh.frames; ++f) {
        std::vector<double> row;
        for (std::size_t c = 0; c < per_frame; ++c) row.push_back(std::stod(t[i++]));
        bvh.motion.push_back(row);
    }
    return bvh;
}

// BVH forward kinematics: each joint's local transform is Translate(OFFSET, or the position
// channels where present) * R, R the product of the axis rotations in the order the channels are
// written (x_parent = T R x_child).
std::vector<Eigen::Vector3d> reference_world(const RefBvh& bvh, std::size_t frame, double to_metres) {
    std::vector<Eigen::Affine3d> world(bvh.joints.size());
    std::vector<Eigen::Vector3d> out;
    std::size_t v = 0;
    for (std::size_t j = 0; j < bvh.joints.size(); ++j) {
        const RefJoint& joint = bvh.joints[j];
        Eigen::Vector3d t = joint.offset;
        Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
        for (const std::string& c : joint.channels) {
            const double value = bvh.motion[frame][v++];
            const int axis = c[0] - 'X';
            if (c.substr(1) == "position")
                t[axis] = value;
            else
                r = r * Eigen::AngleAxisd(value * kPi / 180.0, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
        }
        Eigen::Affine3d local = Eigen::Translation3d(t * to_metres) * Eigen::Affine3d(r);
        world[j] = joint.parent < 0 ? local : world[std::size_t(joint.parent)] * local;
        out.push_back(world[j].translation());
    }
    return out;
}

// The header lines read independently: "Frames:" and "Frame Time:".
std::pair<std::size_t, double> header_lines(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    std::size_t frames = 0;
    double frame_time = 0;
    while (std::getline(in, line)) {
        if (line.rfind("Frames:", 0) == 0) frames = std::stoul(line.substr(7));
        if (line.rfind("Frame Time:", 0) == 0) frame_time = std::stod(line.substr(11));
    }
    return {frames, frame_time};
}

double max_world_error(const SkeletonTake& take, const RefBvh& ref, std::size_t frame) {
    const auto expected = reference_world(ref, frame, take.provenance.to_metres);
    const SkeletonPose pose = take.world_pose(frame);
    double worst = 0;
    for (std::size_t j = 0; j < expected.size(); ++j) worst = std::max(worst, (pose.positions[j] - expected[j]).norm());
    return worst;
}

std::string write_temp(const std::string& name, const std::string& bytes) {
    const std::string path = test::temp_dir("skeleton_reader") + "/" + name;
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
}

using mimic::test::slurp;

// Expects a one-line FormatError naming `path` whose message contains `fragment`.
void expect_format_error(const std::string& path, const std::string& fragment) {
    try {
        read_skeleton(path);
        ADD_FAILURE() << path << ": no error";
    } catch (const FormatError& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        EXPECT_NE(what.find(fragment), std::string::npos) << what;
    }
}

struct TakeFacts {
    const char* file;
    std::size_t frames;
    double rate_hz;
    std::size_t joints;      // JOINT/ROOT blocks plus End Sites
    std::size_t end_sites;
    const char* units;
    double to_metres;
    bool tpose;
};

const TakeFacts kTakes[] = {
    {"01_01.bvh", 2752, 120.0, 38, 7, "cmu", kCmu, true},
    {"01_03.bvh", 4511, 120.0, 38, 7, "cmu", kCmu, true},
    {"Boxing_Toes.bvh", 3069, 100.0, 26, 5, "cm", 0.01, false},
};

TEST(SkeletonReader, DebianTakesFramesRatesJointsUnitsTpose) {
    for (const TakeFacts& facts : kTakes) {
        MIMIC_REQUIRE_FILE(path, test::debian_bvh(facts.file));
        SCOPED_TRACE(facts.file);
        const auto [header_frames, frame_time] = header_lines(path);
        ASSERT_EQ(header_frames, facts.frames);
        // CMU writes ".0083333": 1 / that is 120.0005 Hz; the reader rounds to 120 Hz because 1/120
        // is within 1e-6 s of the written frame time (see rate_from_frame_time).
        EXPECT_NEAR(1.0 / frame_time, facts.rate_hz, 0.01);

        const SkeletonTake take = read_skeleton(path);
        EXPECT_EQ(take.frame_count(), facts.frames);
        EXPECT_EQ(take.rate_hz(), facts.rate_hz);
        EXPECT_EQ(take.joint_count(), facts.joints);
        std::size_t end_sites = 0;
        for (const auto& j : take.joints()) end_sites += j.end_site;
        EXPECT_EQ(end_sites, facts.end_sites);
        EXPECT_EQ(take.provenance.format, "bvh");
        EXPECT_EQ(take.provenance.source_units, facts.units);
        EXPECT_DOUBLE_EQ(take.provenance.to_metres, facts.to_metres);
        EXPECT_EQ(take.tpose_first_frame, facts.tpose) << take.provenance.metadata.at("tpose_check");

        const RefBvh ref = parse_reference(path);
        ASSERT_EQ(ref.joints.size(), take.joint_count());
        for (std::size_t j = 0; j < ref.joints.size(); ++j) {
            EXPECT_EQ(take.joint(j).name, ref.joints[j].name);
            EXPECT_EQ(take.joint(j).parent, ref.joints[j].parent);
        }
    }
}

TEST(SkeletonReader, BoxingToesNamingAndChannelOrder) {
    MIMIC_REQUIRE_FILE(path, test::debian_bvh("Boxing_Toes.bvh"));
    const SkeletonTake take = read_skeleton(path);
    const char* spine[] = {"Hips", "Ab", "Chest", "Neck", "Head", "EndSite_Head"};
    for (int k = 0; k < 6; ++k) {
        EXPECT_EQ(take.joint(std::size_t(k)).name, spine[k]);
        EXPECT_EQ(take.joint(std::size_t(k)).parent, k - 1);
    }
    EXPECT_EQ(take.joint(0).channels, "Xposition Yposition Zposition Zrotation Xrotation Yrotation");
    EXPECT_EQ(take.joint(1).channels, "Zrotation Xrotation Yrotation");
    // Hand computation, rest pose: EndSite_Head is straight above the hips at the sum of the
    // OFFSET y values 8.268300 + 22.417377 + 22.417377 + 11 + 17 = 81.103054 cm (assimp keeps
    // OFFSETs as float: 3e-8 m).
    const SkeletonPose rest = take.rest_pose();
    EXPECT_NEAR(rest.positions[5].x(), 0.0, 1e-12);
    EXPECT_NEAR(rest.positions[5].y(), 0.81103054, 3e-8);
    EXPECT_NEAR(rest.positions[5].z(), 0.0, 1e-12);
}

TEST(SkeletonReader, RootPositionIsTheMotionLineTimesTheUnit) {
    MIMIC_REQUIRE_FILE(path, test::debian_bvh("01_01.bvh"));
    const SkeletonTake take = read_skeleton(path);
    const RefBvh ref = parse_reference(path);
    for (std::size_t f : {std::size_t(0), std::size_t(1), std::size_t(1000), std::size_t(2751)}) {
        SCOPED_TRACE(f);
        const Eigen::Vector3d root = take.translation(f, 0);
        for (int a = 0; a < 3; ++a) {
            const double v = ref.motion[f][std::size_t(a)];
            // assimp keeps BVH values as float (ai_real): exact equality with the float value.
            EXPECT_EQ(root[a], double(float(v)) * kCmu);
            EXPECT_NEAR(root[a], v * kCmu, 1e-6);
        }
    }
    // 01_01 frame 1 (second MOTION line): 9.3722 17.8693 -17.3198.
    EXPECT_NEAR(take.translation(1, 0).y(), 17.8693 * kCmu, 1e-7);
}

TEST(SkeletonReader, WorldPositionsMatchIndependentParse) {
    // Every joint (End Sites included) at every 25th frame and the last: assimp's float values and
    // float rotation matrices stay within 1e-6 m of the double-precision reference.
    for (const char* file : {"01_01.bvh", "01_03.bvh", "Boxing_Toes.bvh"}) {
        MIMIC_REQUIRE_FILE(path, test::debian_bvh(file));
        SCOPED_TRACE(file);
        const SkeletonTake take = read_skeleton(path);
        const RefBvh ref = parse_reference(path);
        double worst = 0;
        for (std::size_t f = 0; f < take.frame_count(); f += (f + 25 < take.frame_count() ? 25 : 1))
            worst = std::max(worst, max_world_error(take, ref, f));
        EXPECT_LT(worst, 1e-6);
        std::printf("%s: largest world position difference %.3g m\n", file, worst);
    }
}

TEST(SkeletonReader, EndJointHandComputation) {
    // 01_01 frame 0 (the T-pose line) starts "9.3722 17.8693 -17.3198 0 0 0 | 0 0 0 | -17 0 0 | 0 ...":
    // root and LHipJoint unrotated, LeftUpLeg turned -17 deg about z (its first channel), every
    // later joint on the path unrotated. So LeftToeBase's End Site is at
    //   root + LeftUpLeg offset + Rz(-17 deg) (LeftLeg + LeftFoot + LeftToeBase + End Site offsets)
    // with the OFFSETs from the file, all times the CMU unit.
    MIMIC_REQUIRE_FILE(path, test::debian_bvh("01_01.bvh"));
    const SkeletonTake take = read_skeleton(path);
    const int end = take.find("EndSite_LeftToeBase");
    ASSERT_EQ(end, 6);
    const Eigen::Vector3d root(9.3722, 17.8693, -17.3198), up_leg(1.36306, -1.79463, 0.83929);
    const Eigen::Vector3d below = Eigen::Vector3d(2.44811, -6.72613, 0) + Eigen::Vector3d(2.56220, -7.03959, 0) +
                                  Eigen::Vector3d(0.15764, -0.43311, 2.32255) + Eigen::Vector3d(0, 0, 1.18966);
    const Eigen::Vector3d expected =
        (root + up_leg + Eigen::AngleAxisd(-17 * kPi / 180, Eigen::Vector3d::UnitZ()) * below) * kCmu;
    EXPECT_LT((take.world_pose(0).positions[std::size_t(end)] - expected).norm(), 1e-6);
}

TEST(SkeletonReader, TposeIsReportedAndDroppedOnRequest) {
    MIMIC_REQUIRE_FILE(path, test::debian_bvh("01_01.bvh"));
    SkeletonTake take = read_skeleton(path);
    ASSERT_TRUE(take.tpose_first_frame);
    const TposeCheck check = detect_tpose_first_frame(take);
    EXPECT_TRUE(check.arms_horizontal);
    EXPECT_GT(check.jump_deg, 10.0);
    const Eigen::Quaterniond second = take.rotation(1, 9);
    ASSERT_TRUE(drop_tpose_frame(take));
    EXPECT_EQ(take.frame_count(), 2751u);
    EXPECT_FALSE(take.tpose_first_frame);
    EXPECT_TRUE(take.rotation(0, 9).isApprox(second, 0.0));
    EXPECT_FALSE(drop_tpose_frame(take));
    EXPECT_FALSE(detect_tpose_first_frame(take).tpose);
}

TEST(SkeletonReader, ExplicitUnitOverridesTheGuess) {
    MIMIC_REQUIRE_FILE(path, test::debian_bvh("Boxing_Toes.bvh"));
    SkeletonReadOptions options;
    options.to_metres = 0.0254;
    const SkeletonTake take = read_skeleton(path, options);
    EXPECT_EQ(take.provenance.source_units, "explicit");
    EXPECT_NEAR(take.translation(0, 0).y(), 91.753342 * 0.0254, 1e-6);
}

TEST(SkeletonReader, FrameRateRounding) {
    EXPECT_EQ(rate_from_frame_time(0.0083333), 120.0);
    EXPECT_EQ(rate_from_frame_time(0.008333), 120.0);
    EXPECT_EQ(rate_from_frame_time(0.01), 100.0);
    EXPECT_EQ(rate_from_frame_time(0.041666), 24.0);
    EXPECT_EQ(rate_from_frame_time(0.0333333), 30.0);
    EXPECT_NEAR(rate_from_frame_time(0.016683), 59.94, 0.002);  // NTSC stays fractional
    EXPECT_NEAR(rate_from_frame_time(0.0083417), 119.88, 0.002);
}

TEST(SkeletonReader, UnitGuessBoundaries) {
    EXPECT_EQ(guess_units_from_height(1.7).units, "m");
    EXPECT_EQ(guess_units_from_height(30.0).units, "cmu");
    EXPECT_EQ(guess_units_from_height(170.0).units, "cm");
    EXPECT_EQ(guess_units_from_height(1750.0).units, "mm");
    EXPECT_EQ(guess_units_from_height(7.0).units, "m");
    EXPECT_EQ(guess_units_from_height(7.4).units, "cmu");
    EXPECT_EQ(guess_units_from_height(70.0).units, "cmu");
    EXPECT_EQ(guess_units_from_height(73.0).units, "cm");
}

TEST(SkeletonReader, WorldPoseBufferAndConvenienceAgree) {
    MIMIC_REQUIRE_FILE(path, test::debian_bvh("01_03.bvh"));
    const SkeletonTake take = read_skeleton(path);
    std::vector<Eigen::Vector3d> p(take.joint_count());
    std::vector<Eigen::Quaterniond> q(take.joint_count());
    take.world_pose(2000, p, q);
    const SkeletonPose pose = take.world_pose(2000);
    for (std::size_t j = 0; j < take.joint_count(); ++j) {
        EXPECT_EQ(p[j], pose.positions[j]);
        EXPECT_TRUE(q[j].isApprox(pose.orientations[j], 0.0));
    }
    std::vector<Eigen::Vector3d> short_buffer(3);
    EXPECT_THROW(take.world_pose(0, short_buffer, q), std::invalid_argument);
    EXPECT_THROW(take.world_pose(take.frame_count(), p, q), std::invalid_argument);
}

TEST(SkeletonReader, JointTreeLines) {
    MIMIC_REQUIRE_FILE(path, test::debian_bvh("01_01.bvh"));
    const auto lines = joint_tree_lines(read_skeleton(path));
    ASSERT_EQ(lines.size(), 38u);
    EXPECT_EQ(lines[0], "Hips  [Xposition Yposition Zposition Zrotation Yrotation Xrotation]");
    EXPECT_EQ(lines[1], "  LHipJoint  offset 0.0000 0.0000 0.0000 m  [Zrotation Yrotation Xrotation]");
    // 1.18966 units x 0.056444 = 0.0671 m, six levels down.
    EXPECT_EQ(lines[6], "            EndSite_LeftToeBase  offset 0.0000 0.0000 0.0671 m  (end site)");
}

// A 2-joint BVH written here; values by hand: the root turns 90 deg about z, so the child's
// offset (0, 10, 0) points along -x: child at root + (-10, 0, 0).
const char* kTiny =
    "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    " JOINT B\n {\n  OFFSET 0 10 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "  End Site\n  {\n   OFFSET 0 5 0\n  }\n }\n}\n"
    "MOTION\nFrames: 3\nFrame Time: 0.04\n"
    "0 0 0 0 0 0 0 0 0\n1 2 3 90 0 0 0 0 0\n1 2 3 0 0 0 0 90 0\n";

TEST(SkeletonReader, TinyBvhFromMemoryByHand) {
    const std::string text = kTiny;
    SkeletonReadOptions options;
    options.to_metres = 0.01;
    const SkeletonTake take =
        read_skeleton_bytes({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()}, "bvh", "tiny.bvh", options);
    ASSERT_EQ(take.frame_count(), 3u);
    ASSERT_EQ(take.joint_count(), 3u);
    EXPECT_EQ(take.rate_hz(), 25.0);
    const SkeletonPose f1 = take.world_pose(1);
    EXPECT_LT((f1.positions[1] - Eigen::Vector3d(1 - 10, 2, 3) * 0.01).norm(), 1e-7);
    EXPECT_LT((f1.positions[2] - Eigen::Vector3d(1 - 15, 2, 3) * 0.01).norm(), 1e-7);
    // Frame 2: B turns 90 deg about its x axis: the End Site offset (0, 5, 0) becomes (0, 0, 5).
    const SkeletonPose f2 = take.world_pose(2);
    EXPECT_LT((f2.positions[2] - Eigen::Vector3d(1, 2 + 10, 3 + 5) * 0.01).norm(), 1e-7);
}

TEST(SkeletonReader, FbxSkeletonAnimationAndPivotHelpersCollapse) {
    MIMIC_REQUIRE_FILE(path, std::string("/usr/share/assimp/models/FBX/animation_with_skeleton.fbx"));
    const SkeletonTake take = read_skeleton(path);
    EXPECT_EQ(take.provenance.format, "fbx");
    EXPECT_EQ(take.frame_count(), 21u);  // 24 ticks per second, keys at ticks 0..20
    EXPECT_EQ(take.rate_hz(), 24.0);
    EXPECT_EQ(take.joint(0).name, "Armature");
    EXPECT_EQ(take.joint_count(), 17u);  // Armature, Bone..Bone.013, two _end leaves
    for (const auto& j : take.joints()) EXPECT_EQ(j.name.find("$AssimpFbx$"), std::string::npos) << j.name;
    // Units: FBX UnitScaleFactor 1 (cm per unit); the Armature node scales by 100, which is baked
    // into the bone translations: Bone.001 sits 0.0446926 units x 100 x 0.01 m = 4.469 m up Bone.
    EXPECT_EQ(take.provenance.source_units, "cm");
    EXPECT_DOUBLE_EQ(take.provenance.to_metres, 0.01);
    const int bone1 = take.find("Bone.001");
    ASSERT_GT(bone1, 0);
    EXPECT_NEAR(take.joint(std::size_t(bone1)).rest_offset.y(), 4.46926, 1e-4);

    SkeletonReadOptions pivots;
    pivots.fbx_preserve_pivots = true;
    const SkeletonTake with_helpers = read_skeleton(path, pivots);
    ASSERT_EQ(with_helpers.joint_count(), take.joint_count());
    double worst = 0;
    for (std::size_t f = 0; f < take.frame_count(); f += 5) {
        const auto a = take.world_pose(f), b = with_helpers.world_pose(f);
        for (std::size_t j = 0; j < take.joint_count(); ++j) worst = std::max(worst, (a.positions[j] - b.positions[j]).norm());
    }
    EXPECT_LT(worst, 1e-5);
}

TEST(SkeletonReader, BadInputsAreOneLineErrors) {
    expect_format_error("/nonexistent/take.bvh", "no such file");
    expect_format_error(write_temp("empty.bvh", ""), "empty file");
    expect_format_error(write_temp("garbage.bvh", "\x7f" "ELF\x01\x02 this is not motion capture {{{"), "HIERARCHY");
    expect_format_error(write_temp("no_motion.bvh", "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n}\n"), "MOTION");
    std::string zero = kTiny;
    zero.replace(zero.find("Frames: 3"), 9, "Frames: 0");
    expect_format_error(write_temp("zero.bvh", zero), "zero frames");
    std::string unbalanced = kTiny;
    unbalanced.erase(unbalanced.find("  }\n }\n}"), 4);
    expect_format_error(write_temp("unbalanced.bvh", unbalanced), "");
    // Inputs that assimp 5.2 itself mishandles, refused by the reader's pre-scan (bvh_scan.hpp):
    // 200000 nested JOINTs overflow the stack in BVHLoader::ReadNode (SIGSEGV);
    std::string deep = "HIERARCHY\nROOT A\n{\n";
    for (int k = 0; k < 200000; ++k) deep += "JOINT j" + std::to_string(k) + "\n{\n";
    expect_format_error(write_temp("deep.bvh", deep), "nested deeper than 256");
    // "Frames: 4000000000" makes BVHLoader::ReadMotion reserve 96 GB (std::bad_alloc, an abort
    // under ASan) before reading a value;
    std::string huge = kTiny;
    huge.replace(huge.find("Frames: 3"), 9, "Frames: 4000000000");
    expect_format_error(write_temp("huge.bvh", huge), "more than this reader accepts");
    // three position channels only: assimp silently drops them (identity motion);
    std::string positions = kTiny;
    positions.replace(positions.find("CHANNELS 3 Zrotation Xrotation Yrotation"), 40, "CHANNELS 3 Xposition Yposition Zposition");
    expect_format_error(write_temp("positions.bvh", positions), "unsupported channel layout");
    // a 20-digit integer part: assimp's strtoul10_64 overflows, ReadNode throws and leaks its
    // nodes (found by fuzz_bvh; LeakSanitizer);
    std::string long_number = kTiny;
    long_number.replace(long_number.find("OFFSET 0 10 0"), 13, "OFFSET 0 33333333333333333333 0");
    expect_format_error(write_temp("long_number.bvh", long_number), "expected a number for OFFSET");
    // two joints of one name: assimp's channels name nodes, so the second would be ambiguous.
    std::string twice = kTiny;
    twice.replace(twice.find("JOINT B"), 7, "JOINT A");
    expect_format_error(write_temp("twice.bvh", twice), "joint name 'A' used twice");

    MIMIC_REQUIRE_FILE(real, test::debian_bvh("01_01.bvh"));
    const std::string bytes = slurp(real);
    expect_format_error(write_temp("truncated.bvh", bytes.substr(0, bytes.size() / 2)), "truncated");
    expect_format_error(write_temp("header_only.bvh", bytes.substr(0, 3000)), "joint hierarchy");
    MIMIC_REQUIRE_FILE(box, std::string("/usr/share/assimp/models/FBX/box.fbx"));
    expect_format_error(box, "no animation");
}

}  // namespace
}  // namespace mimic
