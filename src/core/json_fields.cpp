#include "src/core/json_fields.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "formats/format_error.hpp"
#include "formats/text_file.hpp"

namespace mimic {

namespace {

std::string format_number(double v) {
    std::ostringstream out;
    out << v;
    return out.str();
}

// nlohmann's messages start with "[json.exception.parse_error.101] "; the user needs the rest.
std::string strip_exception_id(const std::string& message) {
    const auto close = message.find("] ");
    std::string text = (message.rfind("[json.exception", 0) == 0 && close != std::string::npos)
                           ? message.substr(close + 2)
                           : message;
    for (char& c : text) {
        if (c == '\n' || c == '\r') c = ' ';
    }
    return text;
}

}  // namespace

nlohmann::json read_json_file(const std::string& path) {
    return parse_json_text(read_text_file(path), path);
}

nlohmann::json parse_json_text(const std::string& text, const std::string& file) {
    // The callback sees every value with its depth; refusing early keeps the document shallow.
    const nlohmann::json::parser_callback_t limit_depth =
        [&file](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
            if (depth > kMaxJsonDepth) {
                throw FormatError(file, "not valid JSON for mimic: nested deeper than " +
                                            std::to_string(kMaxJsonDepth) + " levels");
            }
            return true;
        };
    try {
        return nlohmann::json::parse(text, limit_depth);
    } catch (const nlohmann::json::exception& e) {
        // parse_error for syntax, out_of_range for numbers beyond double (found by fuzzing).
        throw FormatError(file, "not valid JSON: " + strip_exception_id(e.what()));
    }
}

std::string key_problem(std::string_view key, std::string_view expected, std::string_view got) {
    std::string text = "key '";
    text += key;
    text += "': expected ";
    text += expected;
    text += ", ";
    text += got;
    text += " is not one";
    return text;
}

std::string render_json_value(const nlohmann::json& value) {
    std::string text;
    if (value.is_string()) {
        // Appended piecewise: "'" + s + "'" trips a false -Wrestrict in g++ 12.
        text += '\'';
        text += value.get_ref<const std::string&>();
        text += '\'';
    } else {
        text = value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    }
    for (char& c : text) {
        if (c == '\n' || c == '\r') c = ' ';
    }
    if (text.size() > 40) text = text.substr(0, 37) + "...";
    return text;
}

JsonField::JsonField(std::string file, std::string key, const nlohmann::json& value)
    : file_(std::move(file)), key_(std::move(key)), value_(&value) {}

std::string JsonField::child_key(std::string_view name) const {
    return key_.empty() ? std::string(name) : key_ + "." + std::string(name);
}

void JsonField::require_object(std::string_view what) const {
    if (!value_->is_object()) fail(what);
}

JsonField JsonField::at(std::string_view name, std::string_view what) const {
    require_object("an object");
    const auto it = value_->find(name);
    if (it == value_->end()) {
        throw FormatError(file_, "key '" + child_key(name) + "': missing, expected " +
                                     std::string(what));
    }
    return JsonField(file_, child_key(name), *it);
}

std::optional<JsonField> JsonField::find(std::string_view name) const {
    require_object("an object");
    const auto it = value_->find(name);
    if (it == value_->end()) return std::nullopt;
    return JsonField(file_, child_key(name), *it);
}

void JsonField::allow_only(std::initializer_list<std::string_view> allowed) const {
    require_object("an object");
    for (const auto& item : value_->items()) {
        if (item.key() == "notes") continue;
        bool known = false;
        for (const auto a : allowed) known = known || item.key() == a;
        if (known) continue;
        std::string list;
        for (const auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        throw FormatError(file_, "key '" + child_key(item.key()) +
                                     "': unknown key, expected one of: " + list + ", notes");
    }
}

double JsonField::number(double lo, double hi, std::string_view what) const {
    const std::string expected = std::string(what) + " in [" + format_number(lo) + ", " +
                                 format_number(hi) + "]";
    if (!value_->is_number()) fail(expected);
    const double v = value_->get<double>();
    if (!std::isfinite(v) || v < lo || v > hi) fail(expected);
    return v;
}

std::string JsonField::string(std::string_view what) const {
    if (!value_->is_string() || value_->get_ref<const std::string&>().empty()) fail(what);
    return value_->get<std::string>();
}

Eigen::Vector3d JsonField::vector3(double max_abs, std::string_view what) const {
    const std::string expected = std::string(what) + " [x, y, z] with |each| <= " +
                                 format_number(max_abs);
    if (!value_->is_array() || value_->size() != 3) fail(expected);
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
        const auto& e = (*value_)[static_cast<std::size_t>(i)];
        if (!e.is_number()) fail(expected);
        v[i] = e.get<double>();
        if (!std::isfinite(v[i]) || std::abs(v[i]) > max_abs) fail(expected);
    }
    return v;
}

Eigen::Vector2d JsonField::vector2(double max_abs, std::string_view what) const {
    const std::string expected = std::string(what) + " [x, y] with |each| <= " +
                                 format_number(max_abs);
    if (!value_->is_array() || value_->size() != 2) fail(expected);
    Eigen::Vector2d v;
    for (int i = 0; i < 2; ++i) {
        const auto& e = (*value_)[static_cast<std::size_t>(i)];
        if (!e.is_number()) fail(expected);
        v[i] = e.get<double>();
        if (!std::isfinite(v[i]) || std::abs(v[i]) > max_abs) fail(expected);
    }
    return v;
}

Eigen::Vector3d JsonField::direction(std::string_view what) const {
    const std::string expected = std::string(what) + " (a non-zero [x, y, z])";
    const Eigen::Vector3d v = vector3(1e6, expected);
    const double n = v.norm();
    if (!(n > 1e-9)) fail(expected);
    return v / n;
}

void JsonField::fail(std::string_view expected) const {
    throw FormatError(file_, key_problem(key_.empty() ? "(document)" : key_, expected,
                                         render_json_value(*value_)));
}

}  // namespace mimic
