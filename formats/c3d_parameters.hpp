// The C3D parameter section (C3D User Guide, chapter "The parameter section"): a 4-byte header
// (byte 3 = processor type) then a chain of group and parameter records. Each record: int8 name
// length (negative = locked), int8 group id (negative for a group, the group's id for its
// parameters), the name, an int16 offset to the next record counted from the offset field itself
// (0 = last record); a parameter then has an int8 type (-1 char, 1 byte, 2 int16, 4 real), a dim
// count, the dims and the data in column-major (first index fastest) order.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "c3d_bytes.hpp"

namespace mimic::c3d {

struct Parameter {
    std::string group;               // upper case
    std::string name;                // upper case
    int type = 0;                    // -1, 1, 2 or 4
    std::vector<std::size_t> dims;
    std::span<const std::uint8_t> data;  // view into the file bytes, dims product x |type| bytes
    std::size_t count() const { return data.size() / std::size_t(type < 0 ? -type : type); }
};

class Parameters {
public:
    Parameters(Processor processor, std::vector<Parameter> parameters)
        : processor_(processor), parameters_(std::move(parameters)) {}

    const Parameter* find(const std::string& group, const std::string& name) const;
    bool has_group(const std::string& group) const;

    // Element i as a number (int16 as signed, byte as unsigned), nullopt when absent or too short.
    std::optional<double> number(const std::string& group, const std::string& name, std::size_t i = 0) const;
    // A count: int16 read as uint16 (counts above 32767 are common), reals rounded; nullopt when
    // absent or not a finite non-negative value.
    std::optional<std::uint32_t> count(const std::string& group, const std::string& name) const;
    // All elements as numbers.
    std::vector<double> numbers(const std::string& group, const std::string& name) const;
    // A character parameter as a list of strings, each trimmed of spaces and NULs: dims [w, n, ...]
    // give n x ... strings of w characters, dims [w] or [] a single one. The list continues in
    // NAME2, NAME3, ... (C3D's answer to the 255-entry limit of one dimension).
    std::vector<std::string> strings(const std::string& group, const std::string& name) const;
    // The first string, or "".
    std::string text(const std::string& group, const std::string& name) const;

    Processor processor() const { return processor_; }
    const std::vector<Parameter>& all() const { return parameters_; }

private:
    double element(const Parameter& p, std::size_t i) const;
    std::vector<std::string> strings_of(const Parameter& p) const;

    Processor processor_;
    std::vector<Parameter> parameters_;
};

// Parses the records of the section whose 4-byte header starts at bytes[start]; records must lie
// within bytes[start, end). Malformed records end the chain (the parameters before them are kept)
// and add a line to `warnings`.
Parameters parse_parameters(std::span<const std::uint8_t> bytes, std::size_t start, std::size_t end,
                            Processor processor, std::vector<std::string>& warnings);

std::string trim(const std::string& s);

// stem + decimal n ("*12", "LABELS2"), built without operator+ (g++ 12 -Wrestrict false positive).
std::string numbered(const std::string& stem, std::uint64_t n);

}  // namespace mimic::c3d
