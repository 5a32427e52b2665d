#include "bvh_scan.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>

#include "format_error.hpp"

namespace mimic {
namespace {

// Tokens as assimp's BVH importer sees them: runs of non-space characters, a leading '{' or '}'
// standing alone.
class Tokens {
public:
    explicit Tokens(std::string_view text) : text_(text) {}

    std::string_view next() {
        while (pos_ < text_.size() && is_space(text_[pos_])) {
            if (text_[pos_] == '\n') ++line_;
            ++pos_;
        }
        const std::size_t start = pos_;
        if (pos_ < text_.size() && (text_[pos_] == '{' || text_[pos_] == '}')) return text_.substr(pos_++, 1);
        while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
        return text_.substr(start, pos_ - start);
    }
    std::size_t line() const { return line_; }

private:
    static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }
    std::string_view text_;
    std::size_t pos_ = 0;
    std::size_t line_ = 1;
};

// Longest run of digits before the decimal point and in the exponent.
std::size_t longest_integer_run(std::string_view token) {
    std::size_t longest = 0, run = 0;
    bool fraction = false;
    for (char c : token) {
        if (c >= '0' && c <= '9') {
            if (!fraction) longest = std::max(longest, ++run);
        } else {
            run = 0;
            if (c == '.') fraction = true;
            if (c == 'e' || c == 'E') fraction = false;
        }
    }
    return longest;
}

// A finite number that assimp's fast_atoreal_move<float> reads the same way. Its integer and
// exponent parts go through strtoul10_64, which gives up on more than 19 digits (uint64
// overflow); assimp then throws in the middle of BVHLoader::ReadNode and leaks the nodes read so
// far. Values beyond the float range would become infinite.
bool parse_number(std::string_view token, double& value) {
    if (!token.empty() && token.front() == '+') token.remove_prefix(1);
    if (token.empty() || longest_integer_run(token) > 18) return false;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    return ec == std::errc() && end == token.data() + token.size() && std::isfinite(value) &&
           std::abs(value) < 3.0e38;
}

bool parse_count(std::string_view token, std::size_t& value) {
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    return ec == std::errc() && end == token.data() + token.size() && !token.empty();
}

std::string clip(std::string_view token) {
    std::string s(token.substr(0, 40));
    for (char& c : s)
        if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
    return token.size() > 40 ? s + "..." : s;
}

// Valid layouts: none, the three rotations, or the three positions and the three rotations, each
// axis once and in any order; assimp drops position channels in every other layout.
bool valid_layout(const std::vector<std::string>& channels) {
    std::set<std::string> seen(channels.begin(), channels.end());
    if (seen.size() != channels.size()) return false;
    const bool rotations = seen.count("Xrotation") && seen.count("Yrotation") && seen.count("Zrotation");
    const bool positions = seen.count("Xposition") && seen.count("Yposition") && seen.count("Zposition");
    return channels.empty() || (channels.size() == 3 && rotations) || (channels.size() == 6 && rotations && positions);
}

class Scanner {
public:
    Scanner(std::string_view text, const std::string& name, const BvhScanLimits& limits)
        : tokens_(text), name_(name), limits_(limits) {}

    BvhScan run() {
        expect("HIERARCHY", "does not start with HIERARCHY (not a BVH file)");
        expect("ROOT", "expected ROOT after HIERARCHY");
        hierarchy();
        expect("MOTION", "expected MOTION after the joint hierarchy (only one ROOT is supported)");
        motion();
        return std::move(scan_);
    }

private:
    [[noreturn]] void fail(const std::string& problem) const {
        throw FormatError(name_, "line " + std::to_string(tokens_.line()) + ": " + problem);
    }
    void expect(std::string_view word, const std::string& problem) {
        if (tokens_.next() != word) fail(problem);
    }
    double number(const char* what) {
        const std::string_view t = tokens_.next();
        double v = 0.0;
        if (!parse_number(t, v)) fail(std::string("expected a number for ") + what + ", found '" + clip(t) + "'");
        return v;
    }
    std::size_t count(const char* what) {
        const std::string_view t = tokens_.next();
        std::size_t v = 0;
        if (!parse_count(t, v)) fail(std::string("expected a whole number for ") + what + ", found '" + clip(t) + "'");
        return v;
    }

    void add_joint(std::string name, int parent, bool end_site) {
        if (scan_.joints.size() >= limits_.max_joints)
            fail("more than " + std::to_string(limits_.max_joints) + " joints");
        // aiString holds at most 1023 characters; assimp leaves a longer name empty.
        if (name.size() > 512) fail("joint name '" + clip(name) + "' longer than 512 characters");
        if (!names_.insert(name).second) fail("joint name '" + clip(name) + "' used twice");
        scan_.joints.push_back({std::move(name), parent, end_site, {}});
    }

    // ROOT/JOINT blocks with an explicit stack (no recursion on crafted nesting).
    void hierarchy() {
        const std::string_view root = tokens_.next();
        if (root.empty() || root == "{" || root == "}") fail("expected the root joint's name");
        add_joint(std::string(root), -1, false);
        expect("{", "expected '{' after ROOT " + clip(root));
        std::vector<int> open{0};
        std::vector<int> offsets{0}, channel_lists{0};
        while (!open.empty()) {
            const int joint = open.back();
            const std::string_view t = tokens_.next();
            if (t == "OFFSET") {
                if (offsets.back()++) fail("second OFFSET in joint " + clip(scan_.joints[std::size_t(joint)].name));
                for (int k = 0; k < 3; ++k) number("OFFSET");
            } else if (t == "CHANNELS") {
                if (channel_lists.back()++) fail("second CHANNELS in joint " + clip(scan_.joints[std::size_t(joint)].name));
                read_channels(std::size_t(joint));
            } else if (t == "JOINT") {
                if (open.size() >= limits_.max_depth) fail("joints nested deeper than " + std::to_string(limits_.max_depth));
                const std::string_view name = tokens_.next();
                if (name.empty() || name == "{" || name == "}") fail("expected a joint name after JOINT");
                add_joint(std::string(name), joint, false);
                expect("{", "expected '{' after JOINT " + clip(name));
                open.push_back(int(scan_.joints.size()) - 1);
                offsets.push_back(0);
                channel_lists.push_back(0);
            } else if (t == "End") {
                expect("Site", "expected 'End Site'");
                expect("{", "expected '{' after End Site");
                add_joint("EndSite_" + scan_.joints[std::size_t(joint)].name, joint, true);
                expect("OFFSET", "expected OFFSET in End Site");
                for (int k = 0; k < 3; ++k) number("OFFSET");
                expect("}", "expected '}' closing End Site");
            } else if (t == "}") {
                open.pop_back();
                offsets.pop_back();
                channel_lists.pop_back();
            } else if (t.empty()) {
                fail("file ends inside the joint hierarchy (unbalanced braces)");
            } else {
                fail("unexpected '" + clip(t) + "' in the joint hierarchy");
            }
        }
    }

    void read_channels(std::size_t joint) {
        const std::size_t n = count("the CHANNELS count");
        if (n > 6) fail("CHANNELS " + std::to_string(n) + " in joint " + clip(scan_.joints[joint].name) + " (at most 6)");
        auto& channels = scan_.joints[joint].channels;
        for (std::size_t c = 0; c < n; ++c) channels.emplace_back(tokens_.next());
        if (!valid_layout(channels))
            fail("joint " + clip(scan_.joints[joint].name) +
                 ": unsupported channel layout (need 3 rotations, or 3 positions and 3 rotations)");
        scan_.channel_count += n;
    }

    void motion() {
        expect("Frames:", "expected 'Frames:' after MOTION");
        scan_.frames = count("Frames:");
        if (scan_.frames == 0) fail("zero frames");
        expect("Frame", "expected 'Frame Time:'");
        expect("Time:", "expected 'Frame Time:'");
        scan_.frame_time_s = number("Frame Time:");
        if (!(scan_.frame_time_s > 0.0)) fail("Frame Time must be positive");
        if (scan_.frames > limits_.max_samples / scan_.joints.size())
            fail(std::to_string(scan_.frames) + " frames x " + std::to_string(scan_.joints.size()) +
                 " joints is more than this reader accepts");
        const std::size_t expected = scan_.frames * scan_.channel_count;
        std::size_t values = 0;
        for (std::string_view t = tokens_.next(); !t.empty(); t = tokens_.next(), ++values) {
            double v = 0.0;
            if (!parse_number(t, v))
                fail("value " + std::to_string(values + 1) + " of the motion data is not a finite number: '" +
                     clip(t) + "'");
        }
        if (values < expected)
            fail("truncated: Frames: " + std::to_string(scan_.frames) + " needs " + std::to_string(expected) +
                 " values but only " + std::to_string(values) + " follow (" +
                 std::to_string(scan_.channel_count ? values / scan_.channel_count : 0) + " whole frames)");
        scan_.values_after_frames = values - expected;
        if (scan_.values_after_frames)
            scan_.warnings.push_back(std::to_string(scan_.values_after_frames) +
                                     " values after the last frame ignored");
    }

    Tokens tokens_;
    const std::string& name_;
    BvhScanLimits limits_;
    BvhScan scan_;
    std::set<std::string> names_;
};

}  // namespace

BvhScan scan_bvh(std::string_view text, const std::string& name, const BvhScanLimits& limits) {
    return Scanner(text, name, limits).run();
}

}  // namespace mimic
