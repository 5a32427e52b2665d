#include "src/robot/urdf_joint_order.hpp"

#include <algorithm>
#include <cctype>

namespace mimic::robot {
namespace {

bool is_space(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

// Value of attribute `key` inside the tag text [begin, end) (after the element name), or npos.
bool attribute(std::string_view tag, std::string_view key, std::string_view& value) {
    std::size_t i = 0;
    while (i < tag.size()) {
        while (i < tag.size() && is_space(tag[i])) ++i;
        const std::size_t name_begin = i;
        while (i < tag.size() && !is_space(tag[i]) && tag[i] != '=' && tag[i] != '/' && tag[i] != '>') ++i;
        const std::string_view name = tag.substr(name_begin, i - name_begin);
        while (i < tag.size() && is_space(tag[i])) ++i;
        if (i >= tag.size() || tag[i] != '=') {
            if (name.empty()) ++i;  // '/' or stray character
            continue;
        }
        ++i;
        while (i < tag.size() && is_space(tag[i])) ++i;
        if (i >= tag.size() || (tag[i] != '"' && tag[i] != '\'')) return false;
        const char quote = tag[i++];
        const std::size_t close = tag.find(quote, i);
        if (close == std::string_view::npos) return false;
        if (name == key) {
            value = tag.substr(i, close - i);
            return true;
        }
        i = close + 1;
    }
    return false;
}

}  // namespace

std::vector<std::string> joint_names_in_file_order(std::string_view xml) {
    std::vector<std::string> names;
    std::size_t at = 0;
    while ((at = xml.find('<', at)) != std::string_view::npos) {
        const std::string_view rest = xml.substr(at);
        // Skip the constructs whose text is not markup.
        const std::pair<std::string_view, std::string_view> skipped[] = {
            {"<!--", "-->"}, {"<![CDATA[", "]]>"}, {"<?", "?>"}};
        bool skip = false;
        for (const auto& [open, close] : skipped) {
            if (rest.substr(0, open.size()) == open) {
                const std::size_t end = xml.find(close, at + open.size());
                at = end == std::string_view::npos ? xml.size() : end + close.size();
                skip = true;
                break;
            }
        }
        if (skip) continue;
        const std::size_t tag_end = xml.find('>', at);
        if (tag_end == std::string_view::npos) break;
        const std::string_view tag = xml.substr(at + 1, tag_end - at - 1);
        at = tag_end + 1;
        constexpr std::string_view kJoint = "joint";
        if (tag.substr(0, kJoint.size()) != kJoint || tag.size() == kJoint.size() || !is_space(tag[kJoint.size()]))
            continue;
        const std::string_view attrs = tag.substr(kJoint.size());
        std::string_view name, type;
        if (!attribute(attrs, "name", name) || !attribute(attrs, "type", type)) continue;
        if (std::find(names.begin(), names.end(), name) == names.end()) names.emplace_back(name);
    }
    return names;
}

}  // namespace mimic::robot
