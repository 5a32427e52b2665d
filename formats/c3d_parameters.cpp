#include "c3d_parameters.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

namespace mimic::c3d {

namespace {

std::string upper(std::string s) {
    for (char& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
    return s;
}

struct RawRecord {
    int group_id = 0;
    std::string name;
    int type = 0;
    std::vector<std::size_t> dims;
    std::span<const std::uint8_t> data;
};

}  // namespace

std::string trim(const std::string& s) {
    auto blank = [](char c) { return c == ' ' || c == '\0' || c == '\t' || c == '\r' || c == '\n'; };
    std::size_t b = 0, e = s.size();
    while (b < e && blank(s[b])) ++b;
    while (e > b && blank(s[e - 1])) --e;
    return s.substr(b, e - b);
}

std::string numbered(const std::string& stem, std::uint64_t n) {
    std::string s = stem;
    s.append(std::to_string(n));
    return s;
}

Parameters parse_parameters(std::span<const std::uint8_t> bytes, std::size_t start, std::size_t end,
                            Processor processor, std::vector<std::string>& warnings) {
    std::map<int, std::string> groups;
    std::vector<RawRecord> records;
    end = std::min(end, bytes.size());
    std::size_t pos = start + 4;
    auto stop = [&](const std::string& why) {
        warnings.push_back("parameter section: " + why + " at byte " + std::to_string(pos) +
                           "; later parameters ignored");
    };
    // Each record starts strictly after the previous one, so the walk ends within end - start steps.
    while (pos + 2 <= end) {
        const int name_length = std::abs(int(std::int8_t(bytes[pos])));
        const int group_id = int(std::int8_t(bytes[pos + 1]));
        if (name_length == 0) break;  // the guide's end-of-list marker
        const std::size_t offset_field = pos + 2 + std::size_t(name_length);
        if (offset_field + 2 > end) { stop("record name runs past the section"); break; }
        std::string name(reinterpret_cast<const char*>(&bytes[pos + 2]), std::size_t(name_length));
        // The offset is int16 but a negative one would point backwards, which no writer means:
        // read it as uint16 so that records longer than 32767 bytes still chain.
        const std::size_t next_offset = read_u16(&bytes[offset_field], processor);
        const std::size_t body = offset_field + 2;
        if (group_id < 0) {
            groups.emplace(-group_id, upper(trim(name)));
        } else if (group_id > 0) {
            if (body + 2 > end) { stop("parameter '" + trim(name) + "' is cut short"); break; }
            RawRecord r;
            r.group_id = group_id;
            r.name = upper(trim(name));
            r.type = int(std::int8_t(bytes[body]));
            const std::size_t dim_count = bytes[body + 1];
            if (body + 2 + dim_count > end) { stop("parameter '" + r.name + "' dimensions are cut short"); break; }
            std::size_t elements = 1;
            bool too_big = false;
            for (std::size_t d = 0; d < dim_count; ++d) {
                r.dims.push_back(bytes[body + 2 + d]);
                elements *= r.dims.back();
                if (elements > end) too_big = true, elements = end + 1;  // saturate: cannot fit anyway
            }
            const std::size_t width = std::size_t(std::abs(r.type));
            const std::size_t data_at = body + 2 + dim_count;
            if (r.type != -1 && r.type != 1 && r.type != 2 && r.type != 4) {
                warnings.push_back("parameter '" + r.name + "' has unknown type " + std::to_string(r.type) + "; skipped");
            } else if (too_big || data_at + elements * width > end) {
                stop("parameter '" + r.name + "' data runs past the section");
                break;
            } else {
                r.data = bytes.subspan(data_at, elements * width);
                records.push_back(std::move(r));
            }
        }
        if (next_offset == 0) break;
        pos = offset_field + next_offset;
    }
    std::vector<Parameter> parameters;
    parameters.reserve(records.size());
    for (auto& r : records) {
        auto g = groups.find(r.group_id);
        Parameter p;
        p.group = g != groups.end() ? g->second : numbered("#", std::uint64_t(r.group_id));
        p.name = std::move(r.name);
        p.type = r.type;
        p.dims = std::move(r.dims);
        p.data = r.data;
        parameters.push_back(std::move(p));
    }
    return Parameters(processor, std::move(parameters));
}

const Parameter* Parameters::find(const std::string& group, const std::string& name) const {
    for (const auto& p : parameters_)
        if (p.group == group && p.name == name) return &p;
    return nullptr;
}

bool Parameters::has_group(const std::string& group) const {
    return std::any_of(parameters_.begin(), parameters_.end(), [&](const Parameter& p) { return p.group == group; });
}

double Parameters::element(const Parameter& p, std::size_t i) const {
    const std::uint8_t* at = p.data.data() + i * std::size_t(p.type);
    switch (p.type) {
        case 1: return double(at[0]);
        case 2: return double(read_i16(at, processor_));
        default: return read_real(at, processor_);
    }
}

std::optional<double> Parameters::number(const std::string& group, const std::string& name, std::size_t i) const {
    const Parameter* p = find(group, name);
    if (!p || p->type == -1 || i >= p->count()) return std::nullopt;
    return element(*p, i);
}

std::optional<std::uint32_t> Parameters::count(const std::string& group, const std::string& name) const {
    const Parameter* p = find(group, name);
    if (!p || p->type == -1 || p->count() == 0) return std::nullopt;
    if (p->type == 2) return read_u16(p->data.data(), processor_);
    const double v = element(*p, 0);
    if (!std::isfinite(v) || v < 0 || v > 4294967295.0) return std::nullopt;
    return std::uint32_t(std::lround(v));
}

std::vector<double> Parameters::numbers(const std::string& group, const std::string& name) const {
    std::vector<double> out;
    const Parameter* p = find(group, name);
    if (!p || p->type == -1) return out;
    out.reserve(p->count());
    for (std::size_t i = 0; i < p->count(); ++i) out.push_back(element(*p, i));
    return out;
}

std::vector<std::string> Parameters::strings_of(const Parameter& p) const {
    std::vector<std::string> out;
    if (p.type != -1) return out;
    const char* chars = reinterpret_cast<const char*>(p.data.data());
    if (p.dims.size() <= 1) {
        out.push_back(trim(std::string(chars, p.data.size())));
        return out;
    }
    const std::size_t width = p.dims[0];
    if (width == 0) return out;
    for (std::size_t at = 0; at + width <= p.data.size(); at += width) out.push_back(trim(std::string(chars + at, width)));
    return out;
}

std::vector<std::string> Parameters::strings(const std::string& group, const std::string& name) const {
    std::vector<std::string> out;
    const Parameter* p = find(group, name);
    if (!p) return out;
    out = strings_of(*p);
    for (int k = 2;; ++k) {
        const Parameter* more = find(group, name + std::to_string(k));
        if (!more) break;
        auto extra = strings_of(*more);
        out.insert(out.end(), extra.begin(), extra.end());
    }
    return out;
}

std::string Parameters::text(const std::string& group, const std::string& name) const {
    auto s = strings(group, name);
    return s.empty() ? std::string() : s.front();
}

}  // namespace mimic::c3d
