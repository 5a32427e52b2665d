#include "synthetic_markers.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "formats/format_error.hpp"

namespace mimic::hn {

namespace {

// Standard normal deviates from the Box-Muller transform over std::mt19937_64, whose output the
// C++ standard fixes: the same seed gives the same noise with any standard library (unlike
// std::normal_distribution).
class Gaussian {
public:
    explicit Gaussian(std::uint64_t seed) : rng_(seed) {}
    double uniform() { return (double(rng_() >> 11) + 0.5) * 0x1.0p-53; }  // (0, 1)
    double next() {
        if (has_spare_) {
            has_spare_ = false;
            return spare_;
        }
        const double r = std::sqrt(-2.0 * std::log(uniform())), a = 2.0 * std::numbers::pi * uniform();
        spare_ = r * std::sin(a);
        has_spare_ = true;
        return r * std::cos(a);
    }

private:
    std::mt19937_64 rng_;
    double spare_ = 0.0;
    bool has_spare_ = false;
};

double seconds(const std::string& text, const std::string& item, double lo, double hi) {
    std::size_t used = 0;
    double v = 0.0;
    try {
        v = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != text.size() || !std::isfinite(v) || v < lo || v > hi) {
        std::ostringstream s;
        s << "'" << item << "': '" << text << "' is not a number in [" << lo << ", " << hi << "]";
        throw FormatError("--gaps", s.str());
    }
    return v;
}

}  // namespace

std::vector<SyntheticGap> parse_gap_spec(const std::string& spec) {
    std::vector<SyntheticGap> out;
    std::stringstream items(spec);
    std::string item;
    while (std::getline(items, item, ',')) {
        if (item.empty()) continue;
        std::vector<std::string> parts;
        std::stringstream fields(item);
        std::string f;
        while (std::getline(fields, f, ':')) parts.push_back(f);
        if (parts.size() != 3 || parts[0].empty())
            throw FormatError("--gaps", "'" + item + "': expected MARKER:START:DURATION or random:COUNT:DURATION (seconds)");
        const double duration = seconds(parts[2], item, 0.0, 3600.0);
        if (parts[0] == "random") {
            const double count = seconds(parts[1], item, 1.0, 10000.0);
            if (count != std::floor(count)) throw FormatError("--gaps", "'" + item + "': COUNT must be a whole number");
            for (int i = 0; i < int(count); ++i) out.push_back({"", -1.0, duration});
        } else {
            out.push_back({parts[0], seconds(parts[1], item, 0.0, 1e6), duration});
        }
    }
    if (out.empty()) throw FormatError("--gaps", "'" + spec + "': no gap given");
    return out;
}

MarkerTake synthesize_markers(const SkeletonTake& take, const SkeletonMap& map, const MarkerPlacement& placement,
                              const SynthOptions& options) {
    const std::vector<BoundMarker> bound = bind_placement(placement, take, map);
    std::vector<std::string> names;
    for (const auto& m : placement.markers) names.push_back(m.name);
    MarkerTake out(names, take.rate_hz(), take.frame_count());
    out.provenance.file = take.provenance.file;
    out.provenance.format = "synthetic";
    out.provenance.source_units = "m";
    out.provenance.metadata["marker_set"] = placement.marker_set;
    out.provenance.metadata["skeleton_map"] = map.name;

    std::vector<Eigen::Vector3d> positions(take.joint_count());
    std::vector<Eigen::Quaterniond> orientations(take.joint_count());
    Gaussian noise(options.seed);
    const double sigma = options.noise_mm * 1e-3;
    for (std::size_t f = 0; f < take.frame_count(); ++f) {
        take.world_pose(f, positions, orientations);
        for (std::size_t m = 0; m < bound.size(); ++m) {
            const std::size_t c = std::size_t(bound[m].carrier);
            Eigen::Vector3d p = positions[c] + orientations[c] * bound[m].local;
            if (sigma > 0) p += sigma * Eigen::Vector3d(noise.next(), noise.next(), noise.next());
            out.at(f, m) = p;
        }
    }

    // Gaps after the noise, from their own stream, so that adding a gap leaves the noise alone.
    Gaussian pick(options.seed ^ 0x9e3779b97f4a7c15ULL);
    const double last_s = take.duration_s();
    for (const SyntheticGap& g : options.gaps) {
        int marker = g.marker.empty() ? int(pick.uniform() * double(names.size())) : out.find(g.marker);
        if (marker < 0) throw FormatError("--gaps", "no marker '" + g.marker + "' in marker set " + placement.marker_set);
        marker = std::min(marker, int(names.size()) - 1);
        const double start = g.start_s >= 0 ? g.start_s : pick.uniform() * std::max(0.0, last_s - g.duration_s);
        const auto first = std::size_t(std::llround(start * take.rate_hz()));
        const auto count = std::size_t(std::llround(g.duration_s * take.rate_hz()));
        for (std::size_t f = first; f < std::min(first + count, take.frame_count()); ++f)
            out.set_missing(f, std::size_t(marker));
    }
    return out;
}

}  // namespace mimic::hn
