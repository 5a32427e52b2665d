#include "skeleton_map.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "formats/format_error.hpp"
#include "formats/text_file.hpp"
#include "src/core/embedded_samples.hpp"
#include "src/core/json_fields.hpp"

namespace mimic::hn {

namespace {

constexpr std::array<std::string_view, kSkeletonRoleCount> kRoleNames = {
    "pelvis",        "chest",          "neck",        "head",        "left_shoulder", "left_elbow",
    "left_wrist",    "right_shoulder", "right_elbow", "right_wrist", "left_hip",      "left_knee",
    "left_ankle",    "left_toe",       "right_hip",   "right_knee",  "right_ankle",   "right_toe"};

std::string lower(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = char(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

bool contains(const std::string& haystack, std::string_view needle) { return haystack.find(needle) != std::string::npos; }

// 'L' / 'R' side of a joint name: "Left..."/"Right...", a one-letter prefix before a capital or a
// separator ("LHipJoint", "lShldr", "l_elbow"), or a suffix ("elbow_l", "Elbow.L"); 0 for none.
char side_of(const std::string& name) {
    const std::string n = lower(name);
    if (contains(n, "left")) return 'L';
    if (contains(n, "right")) return 'R';
    if (name.size() >= 2) {
        const char c0 = name[0], c1 = name[1];
        const bool boundary = std::isupper(static_cast<unsigned char>(c1)) || c1 == '_' || c1 == '.';
        if (boundary && (c0 == 'l' || c0 == 'L')) return 'L';
        if (boundary && (c0 == 'r' || c0 == 'R')) return 'R';
        const std::string tail = n.substr(n.size() - 2);
        if (tail == "_l" || tail == ".l") return 'L';
        if (tail == "_r" || tail == ".r") return 'R';
    }
    return 0;
}

bool any_of_words(const std::string& n, std::initializer_list<std::string_view> words) {
    return std::any_of(words.begin(), words.end(), [&](std::string_view w) { return contains(n, w); });
}

bool is_elbow_name(const std::string& name) {
    return any_of_words(lower(name), {"forearm", "elbow", "lowerarm", "lowarm", "lwrarm"});
}

bool is_knee_name(const std::string& name) {
    const std::string n = lower(name);
    if (any_of_words(n, {"knee", "shin", "calf", "lowerleg", "lowleg"})) return true;
    return contains(n, "leg") && !any_of_words(n, {"up", "thigh"});
}

int first_child(const SkeletonTake& take, int parent, bool end_site) {
    for (std::size_t j = 0; j < take.joint_count(); ++j)
        if (take.joint(j).parent == parent && take.joint(j).end_site == end_site) return int(j);
    return -1;
}

// Nearest common ancestor (joints are stored parents first).
int common_ancestor(const SkeletonTake& take, int a, int b) {
    while (a >= 0 && b >= 0 && a != b) {
        if (a > b) a = take.joint(std::size_t(a)).parent;
        else b = take.joint(std::size_t(b)).parent;
    }
    return a == b ? a : -1;
}

std::string role_list(const SkeletonMap& m) {
    std::string out;
    for (std::size_t r = 0; r < kSkeletonRoleCount; ++r)
        if (m.joint[r] < 0) out += (out.empty() ? "" : ", ") + std::string(kRoleNames[r]);
    return out;
}

// End sites and rest axes, once the roles are known.
void finish_map(const SkeletonTake& take, SkeletonMap& m) {
    const std::string& file = take.provenance.file;
    if (const std::string missing = role_list(m); !missing.empty())
        throw FormatError(file, "skeleton map " + m.name + ": no joint found for " + missing);
    m.head_top = first_child(take, m[SkeletonRole::head], true);
    m.left_toe_tip = first_child(take, m[SkeletonRole::left_toe], true);
    m.right_toe_tip = first_child(take, m[SkeletonRole::right_toe], true);

    const SkeletonPose rest = take.rest_pose();
    auto at = [&](SkeletonRole r) { return rest.positions[std::size_t(m[r])]; };
    Eigen::Vector3d up = at(SkeletonRole::head) - at(SkeletonRole::pelvis);
    Eigen::Vector3d left = at(SkeletonRole::left_hip) - at(SkeletonRole::right_hip);
    if (!(up.norm() > 1e-6) || !(left.norm() > 1e-6))
        throw FormatError(file, "skeleton map " + m.name + ": the rest pose has the head on the pelvis or the hips together");
    up.normalize();
    left -= left.dot(up) * up;
    if (!(left.norm() > 1e-6)) throw FormatError(file, "skeleton map " + m.name + ": the rest pose's hips lie along its spine");
    left.normalize();
    m.rest_axes.col(0) = left.cross(up);
    m.rest_axes.col(1) = left;
    m.rest_axes.col(2) = up;
}

SkeletonMap from_profile(const SkeletonTake& take, const SkeletonProfile& p, std::string* missing) {
    SkeletonMap m;
    m.name = p.name;
    for (std::size_t r = 0; r < kSkeletonRoleCount; ++r) {
        m.joint[r] = take.find(p.joints[r]);
        if (m.joint[r] < 0 && missing) *missing += (missing->empty() ? "" : " ") + p.joints[r];
    }
    return m;
}

SkeletonProfile load_profile_file(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
        throw FormatError(path, "no such skeleton profile (nor a built-in skeleton map of that name)");
    return parse_skeleton_profile(read_text_file(path, "skeleton profile"), path);
}

}  // namespace

std::string_view skeleton_role_name(SkeletonRole r) {
    return r < SkeletonRole::count ? kRoleNames[std::size_t(r)] : std::string_view("?");
}

SkeletonRole skeleton_role_from_name(std::string_view name) {
    for (std::size_t r = 0; r < kSkeletonRoleCount; ++r)
        if (kRoleNames[r] == name) return SkeletonRole(r);
    return SkeletonRole::count;
}

SkeletonProfile parse_skeleton_profile(std::string_view json_text, const std::string& source) {
    const nlohmann::json j = parse_json_text(std::string(json_text), source);
    const JsonField doc(source, "", j);
    doc.require_object("an object with name and joints");
    doc.allow_only({"name", "title", "joints"});
    SkeletonProfile p;
    p.source = source;
    p.name = doc.at("name", "a string").string("a profile name");
    p.title = p.name;
    if (auto t = doc.find("title")) p.title = t->string("a one-line description");
    const JsonField joints = doc.at("joints", "an object: role -> joint name");
    joints.require_object("an object: role -> joint name");
    for (std::size_t r = 0; r < kSkeletonRoleCount; ++r)
        p.joints[r] = joints.at(kRoleNames[r], "the name of the skeleton's joint").string("a joint name");
    for (const auto& [key, value] : joints.json().items())
        if (skeleton_role_from_name(key) == SkeletonRole::count)
            JsonField(source, "joints." + key, value).fail("a role (pelvis, chest, neck, head, left_shoulder, ...)");
    return p;
}

const std::vector<SkeletonProfile>& builtin_skeleton_profiles() {
    static const std::vector<SkeletonProfile> profiles = [] {
        std::vector<SkeletonProfile> out;
        for (const auto& path : embedded_samples_in("skeletons/")) {
            if (path == "skeletons/joint_points.json") continue;  // the HN points, not a skeleton map
            std::string_view text;
            embedded_sample(path, text);
            out.push_back(parse_skeleton_profile(text, path));
            out.back().source = "built-in " + path;
        }
        return out;
    }();
    return profiles;
}

SkeletonMap guess_skeleton_map(const SkeletonTake& take) {
    SkeletonMap m;
    m.name = "guessed";
    m.joint.fill(-1);
    auto set = [&](SkeletonRole r, int j) { m.joint[std::size_t(r)] = j; };
    for (std::size_t j = 0; j < take.joint_count(); ++j) {
        const SkeletonJoint& joint = take.joint(j);
        if (joint.end_site) continue;
        const char side = side_of(joint.name);
        const bool left = side == 'L';
        if (side && is_elbow_name(joint.name) && m[left ? SkeletonRole::left_elbow : SkeletonRole::right_elbow] < 0) {
            set(left ? SkeletonRole::left_elbow : SkeletonRole::right_elbow, int(j));
            set(left ? SkeletonRole::left_shoulder : SkeletonRole::right_shoulder, joint.parent);
            int wrist = first_child(take, int(j), false);
            set(left ? SkeletonRole::left_wrist : SkeletonRole::right_wrist, wrist >= 0 ? wrist : first_child(take, int(j), true));
        } else if (side && is_knee_name(joint.name) && m[left ? SkeletonRole::left_knee : SkeletonRole::right_knee] < 0) {
            set(left ? SkeletonRole::left_knee : SkeletonRole::right_knee, int(j));
            set(left ? SkeletonRole::left_hip : SkeletonRole::right_hip, joint.parent);
            const int ankle = first_child(take, int(j), false);
            set(left ? SkeletonRole::left_ankle : SkeletonRole::right_ankle, ankle);
            if (ankle >= 0) {
                const int toe = first_child(take, ankle, false);
                set(left ? SkeletonRole::left_toe : SkeletonRole::right_toe, toe >= 0 ? toe : first_child(take, ankle, true));
            }
        } else if (!side && contains(lower(joint.name), "head") && m[SkeletonRole::head] < 0) {
            set(SkeletonRole::head, int(j));
            set(SkeletonRole::neck, joint.parent);
        }
    }
    if (m[SkeletonRole::left_shoulder] >= 0 && m[SkeletonRole::right_shoulder] >= 0)
        set(SkeletonRole::chest, common_ancestor(take, m[SkeletonRole::left_shoulder], m[SkeletonRole::right_shoulder]));
    if (m[SkeletonRole::left_hip] >= 0 && m[SkeletonRole::right_hip] >= 0)
        set(SkeletonRole::pelvis, common_ancestor(take, m[SkeletonRole::left_hip], m[SkeletonRole::right_hip]));
    std::string found;
    for (std::size_t r = 0; r < kSkeletonRoleCount; ++r)
        if (m.joint[r] >= 0)
            found += (found.empty() ? "" : ", ") + std::string(kRoleNames[r]) + "=" + take.joint(std::size_t(m.joint[r])).name;
    m.notes.push_back("skeleton map guessed from the joint names: " + found);
    finish_map(take, m);
    return m;
}

SkeletonMap map_skeleton(const SkeletonTake& take, const std::string& profile) {
    if (!profile.empty()) {
        SkeletonProfile p;
        bool found = false;
        for (const auto& b : builtin_skeleton_profiles())
            if (b.name == profile) p = b, found = true;
        if (!found) p = load_profile_file(profile);
        std::string missing;
        SkeletonMap m = from_profile(take, p, &missing);
        if (!missing.empty())
            throw FormatError(take.provenance.file, "skeleton map " + p.name + ": the take has no joint named " + missing);
        m.notes.push_back("skeleton map " + p.name + " (as asked)");
        finish_map(take, m);
        return m;
    }
    for (const auto& p : builtin_skeleton_profiles()) {
        std::string missing;
        SkeletonMap m = from_profile(take, p, &missing);
        if (!missing.empty()) continue;
        m.notes.push_back("skeleton map " + p.name + " chosen from the joint names");
        finish_map(take, m);
        return m;
    }
    return guess_skeleton_map(take);
}

}  // namespace mimic::hn
