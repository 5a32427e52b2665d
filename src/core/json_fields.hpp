// JsonField: a value found at a dotted key ("head.link") of a JSON configuration file, with typed
// accessors that refuse a wrong value with a FormatError naming the file, the key and the
// expected form, e.g.
//   "g1.map.json: key 'height': expected a number of metres in [0.3, 4], '\"tall\"' is not one".
// Configuration is validated data (DESIGN.md): robot maps, task stacks and marker-set profiles
// all read through this, so every message has the same shape.
#pragma once

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace mimic {

// Parses a whole JSON file; FormatError "FILE: cannot read the file" or "FILE: not valid JSON: ...".
// Documents nested deeper than kMaxJsonDepth are refused (configuration is shallow, and deep
// nesting would exhaust the stack of recursive consumers such as dump()).
nlohmann::json read_json_file(const std::string& path);
// The same for text already in memory; `file` names it in messages.
nlohmann::json parse_json_text(const std::string& text, const std::string& file);
inline constexpr int kMaxJsonDepth = 32;

// The one-line problem text used by every configuration message:
//   key 'KEY': expected EXPECTED, GOT is not one
std::string key_problem(std::string_view key, std::string_view expected, std::string_view got);

// A short rendering of a JSON value for messages: strings in single quotes, the rest dumped,
// cut at 40 characters.
std::string render_json_value(const nlohmann::json& value);

class JsonField {
public:
    // `key` is the dotted path of `value` inside `file`; empty for the document itself.
    JsonField(std::string file, std::string key, const nlohmann::json& value);

    // `value` must outlive the field (it is not copied).
    const std::string& file() const { return file_; }
    const std::string& key() const { return key_; }
    const nlohmann::json& json() const { return *value_; }

    // Member `name` of this object; missing -> "key 'K.name': missing, expected WHAT".
    JsonField at(std::string_view name, std::string_view what) const;
    // Member `name` when present.
    std::optional<JsonField> find(std::string_view name) const;
    // Refuses members not in `allowed` ("notes" is always allowed, for comments).
    void allow_only(std::initializer_list<std::string_view> allowed) const;

    void require_object(std::string_view what) const;
    // A finite number in [lo, hi]; `what` names it, e.g. "a number of metres".
    double number(double lo, double hi, std::string_view what) const;
    std::string string(std::string_view what) const;  // non-empty string
    Eigen::Vector3d vector3(double max_abs, std::string_view what) const;
    Eigen::Vector2d vector2(double max_abs, std::string_view what) const;
    // A non-zero 3-vector, returned normalized.
    Eigen::Vector3d direction(std::string_view what) const;

    // Throws FormatError(file, key_problem(key, expected, render(value))).
    [[noreturn]] void fail(std::string_view expected) const;

private:
    std::string child_key(std::string_view name) const;

    std::string file_;
    std::string key_;
    const nlohmann::json* value_;
};

}  // namespace mimic
