#include "hn_io.hpp"

#include <cstdio>
#include <ostream>

#include <nlohmann/json.hpp>

#include "formats/atomic_file.hpp"

namespace mimic::hn {

namespace {

void put(std::ostream& out, double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    out << buf;
}

}  // namespace

void write_hn_csv(const std::vector<HnFrame>& frames, double rate_hz, const std::string& path) {
    write_file_atomically(path, [&](std::ostream& out) {
        out << "time";
        for (std::size_t e = 0; e < kHnElementCount; ++e) {
            const std::string n(hn_element_name(HnElement(e)));
            out << "," << n << "_x," << n << "_y," << n << "_z," << n << "_valid";
        }
        out << "\n";
        for (std::size_t f = 0; f < frames.size(); ++f) {
            put(out, double(f) / rate_hz);
            for (std::size_t e = 0; e < kHnElementCount; ++e) {
                const HnElement el = HnElement(e);
                const bool ok = frames[f].is_valid(el);
                for (int a = 0; a < 3; ++a) {
                    out << ",";
                    if (ok) put(out, frames[f][el][a]);
                }
                out << "," << (ok ? (frames[f].is_held(el) ? "held" : "1") : "0");
            }
            out << "\n";
        }
    });
}

void write_hn_json(const std::vector<HnFrame>& frames, double rate_hz, const std::string& path,
                   const std::vector<std::string>& notes) {
    nlohmann::json j;
    j["rate_hz"] = rate_hz;
    j["frames"] = frames.size();
    j["notes"] = notes;
    j["frame_convention"] = "floor frame: x forward, z up, origin midway between the feet; metres, scaled";
    nlohmann::json elements = nlohmann::json::object();
    for (std::size_t e = 0; e < kHnElementCount; ++e) {
        const HnElement el = HnElement(e);
        nlohmann::json values = nlohmann::json::array(), valid = nlohmann::json::array();
        for (const auto& fr : frames) {
            if (fr.is_valid(el)) values.push_back({fr[el].x(), fr[el].y(), fr[el].z()});
            else values.push_back(nullptr);
            valid.push_back(fr.is_valid(el) ? (fr.is_held(el) ? "held" : "measured") : "missing");
        }
        elements[std::string(hn_element_name(el))] = {
            {"kind", hn_element_is_direction(el) ? "unit_vector" : "position"}, {"values", values}, {"status", valid}};
    }
    j["elements"] = elements;
    write_file_atomically(path, [&](std::ostream& out) { out << j.dump(1) << "\n"; });
}

}  // namespace mimic::hn
