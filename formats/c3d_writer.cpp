#include "c3d_writer.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <map>

#include "atomic_file.hpp"
#include "c3d_labels.hpp"
#include "format_error.hpp"

namespace mimic {

using c3d::Processor;

namespace {

constexpr std::size_t block_size = 512;

// Builds the chain of parameter records (c3d_parameters.hpp describes the record layout).
class ParameterWriter {
public:
    ParameterWriter(Processor proc, std::string name) : proc_(proc), name_(std::move(name)) {}

    void group(int id, const std::string& group_name) {
        begin(group_name, -id);
        out_.push_back(0);  // description length
    }
    void int16s(int id, const std::string& n, std::vector<std::size_t> dims, const std::vector<std::int64_t>& values) {
        begin_parameter(id, n, 2, dims);
        for (auto v : values) {
            std::uint8_t b[2];
            c3d::write_u16(b, std::uint16_t(v & 0xffff), proc_);
            out_.insert(out_.end(), b, b + 2);
        }
        out_.push_back(0);
    }
    void int16(int id, const std::string& n, std::int64_t v) { int16s(id, n, {}, {v}); }
    void reals(int id, const std::string& n, std::vector<std::size_t> dims, const std::vector<double>& values) {
        begin_parameter(id, n, 4, dims);
        for (double v : values) {
            std::uint8_t b[4];
            if (!std::isfinite(v) || !c3d::write_real(b, float(v), proc_))
                throw FormatError(name_, "parameter " + n + " value " + std::to_string(v) + " cannot be stored");
            out_.insert(out_.end(), b, b + 4);
        }
        out_.push_back(0);
    }
    void real(int id, const std::string& n, double v) { reals(id, n, {}, {v}); }
    void text(int id, const std::string& n, const std::string& s) {
        if (s.size() > 255) throw FormatError(name_, "parameter " + n + " text longer than 255 characters");
        begin_parameter(id, n, -1, {s.size()});
        out_.insert(out_.end(), s.begin(), s.end());
        out_.push_back(0);
    }
    // A string list in NAME, NAME2, NAME3... of at most 255 entries each.
    void strings(int id, const std::string& n, const std::vector<std::string>& list) {
        std::size_t width = 1;
        for (const auto& s : list) width = std::max(width, s.size());
        if (width > 255) throw FormatError(name_, "a " + n + " entry is longer than 255 characters");
        std::size_t part = 0;
        do {
            const std::size_t from = part * 255, count = std::min<std::size_t>(255, list.size() - from);
            begin_parameter(id, part == 0 ? n : n + std::to_string(part + 1), -1, {width, count});
            for (std::size_t i = from; i < from + count; ++i) {
                std::string s = list[i];
                s.resize(width, ' ');
                out_.insert(out_.end(), s.begin(), s.end());
            }
            out_.push_back(0);
            ++part;
        } while (part * 255 < list.size());
    }

    // The section: 4-byte header then the records, the last one's offset set to 0, padded to blocks.
    std::vector<std::uint8_t> finish() {
        patch_offset();
        if (last_offset_ != SIZE_MAX) c3d::write_u16(&out_[last_offset_], 0, proc_);
        const std::size_t blocks = (4 + out_.size() + block_size - 1) / block_size;
        if (blocks > 255) throw FormatError(name_, "parameters need more than 255 blocks");
        std::vector<std::uint8_t> section;
        section.reserve(blocks * block_size);
        for (std::uint8_t b : {std::uint8_t(1), std::uint8_t(0x50), std::uint8_t(blocks), std::uint8_t(proc_)}) section.push_back(b);
        section.insert(section.end(), out_.begin(), out_.end());
        section.resize(blocks * block_size, 0);
        return section;
    }

private:
    void begin(const std::string& n, int id) {
        patch_offset();
        out_.push_back(std::uint8_t(std::int8_t(n.size())));
        out_.push_back(std::uint8_t(std::int8_t(id)));
        out_.insert(out_.end(), n.begin(), n.end());
        last_offset_ = out_.size();
        out_.push_back(0), out_.push_back(0);
    }
    void begin_parameter(int id, const std::string& n, int type, const std::vector<std::size_t>& dims) {
        begin(n, id);
        out_.push_back(std::uint8_t(std::int8_t(type)));
        out_.push_back(std::uint8_t(dims.size()));
        for (auto d : dims) {
            if (d > 255) throw FormatError(name_, "parameter " + n + " dimension " + std::to_string(d) + " exceeds 255");
            out_.push_back(std::uint8_t(d));
        }
    }
    // The previous record's offset: from its offset field to here.
    void patch_offset() {
        if (last_offset_ == SIZE_MAX) return;
        const std::size_t distance = out_.size() - last_offset_;
        if (distance > 65535) throw FormatError(name_, "a parameter record is longer than 65535 bytes");
        c3d::write_u16(&out_[last_offset_], std::uint16_t(distance), proc_);
    }

    Processor proc_;
    std::string name_;
    std::vector<std::uint8_t> out_;
    std::size_t last_offset_ = SIZE_MAX;
};

double metres_per_unit(const std::string& units, const std::string& name) {
    if (units == "mm") return 0.001;
    if (units == "cm") return 0.01;
    if (units == "m") return 1.0;
    throw FormatError(name, "unsupported C3D units '" + units + "' (mm, cm or m)");
}

std::string group_parameter_of(const std::string& kind) {
    if (kind == "modeled") return "MODELED_MARKERS";
    std::string g;
    for (char c : kind) g += char(std::toupper(static_cast<unsigned char>(c)));
    return g + "S";
}

struct PointOut {
    std::string label;
    const double* first = nullptr;  // frame 0 sample
    std::size_t stride = 0;         // doubles between frames
    double to_file = 1.0;           // factor from take value to file value
    std::size_t marker = SIZE_MAX;  // the take's marker (its filled flags), SIZE_MAX for a computed point
};

// The residual word (C3D User Guide, "3D point residuals"): -1 for a missing sample; 0, "the
// result of modeling calculations, interpolation, or filtering", for a sample the cleaning stage
// filled (MarkerTake::filled); for a measured marker sample, the residual and camera mask the
// source file gave it (MarkerTake::residuals, in this file's |POINT:SCALE| steps, at least one step
// when no camera bit is set, so it never reads as a fill), or else 1 (one step, no camera bits),
// which only says "measured": our reader, and any reader that treats residual 0 as computed,
// tells the fills from the measurements again. Computed points (angles, forces) are model
// outputs: 0.
std::int16_t residual_word(const MarkerTake& take, const PointOut& p, std::size_t f, bool valid, double step_m) {
    if (!valid) return -1;
    if (p.marker == SIZE_MAX || take.filled(f, p.marker)) return 0;
    if (!take.has_residuals()) return 1;
    const std::size_t sample = f * take.marker_count() + p.marker;
    const double residual = take.residuals[sample];
    if (!std::isfinite(residual) || residual < 0.0) return 1;
    const unsigned mask = take.camera_masks[sample] & 0x7Fu;  // bit 15 would make the word negative: missing
    const double steps = std::clamp(std::round(residual / step_m), mask ? 0.0 : 1.0, 255.0);
    return std::int16_t((mask << 8) | unsigned(steps));
}

}  // namespace

std::vector<std::uint8_t> encode_c3d(const MarkerTake& take, const C3dWriteOptions& opt, const std::string& name) {
    const double unit = metres_per_unit(opt.units, name);
    if (!std::isfinite(opt.scale) || opt.scale <= 0) throw FormatError(name, "C3D scale must be a positive number");
    const bool real = opt.storage == C3dStorage::float32;
    const std::size_t frames = take.frame_count();
    const std::size_t markers = take.marker_count();
    const ComputedPoints& cp = take.computed;
    if (cp.values.size() != frames * cp.names.size() * 3 || cp.kinds.size() != cp.names.size())
        throw FormatError(name, "computed points do not match the frame count");
    const std::string prefix = take.subject.empty() ? "" : take.subject + ":";

    std::vector<PointOut> points;
    for (std::size_t m = 0; m < markers; ++m)
        points.push_back({prefix + take.names()[m], take.positions().data() + m * 3, markers * 3, 1.0 / unit, m});
    std::map<std::string, std::vector<std::string>> lists;  // group parameter -> labels
    std::vector<std::string> list_order;
    for (std::size_t c = 0; c < cp.names.size(); ++c) {
        const std::string& kind = cp.kinds[c];
        std::string label = cp.names[c];
        if (kind == "unlabelled") {
            if (label.empty() || label[0] != '*') label = "*" + label;
        } else {
            label = prefix + label;
            const std::string g = group_parameter_of(kind);
            if (!lists.count(g)) list_order.push_back(g);
            lists[g].push_back(label);
        }
        const double f = c3d::is_position_kind(kind) ? 1.0 / unit : 1.0;
        points.push_back({label, cp.values.data() + c * 3, cp.names.size() * 3, f});
    }
    if (points.empty()) throw FormatError(name, "nothing to write: no markers");
    if (points.size() > 65535) throw FormatError(name, "more than 65535 points");

    // Analog: samples are (frames x per_frame_samples) x channels, row-major.
    const AnalogChannels& an = take.analog;
    const std::size_t channels = an.names.size();
    std::size_t per_sample_frame = 0;
    if (channels > 0 && frames > 0) {
        if (an.samples.size() % (frames * channels) != 0) throw FormatError(name, "analog samples do not fill whole frames");
        per_sample_frame = an.samples.size() / (frames * channels);
    }
    const std::size_t analog_per_frame = channels * per_sample_frame;
    if (analog_per_frame > 65535) throw FormatError(name, "more than 65535 analog values per frame");
    std::vector<double> analog_scale(channels, 1.0);
    if (!real)
        for (std::size_t c = 0; c < channels; ++c) {
            double peak = 0;
            for (std::size_t k = c; k < an.samples.size(); k += channels)
                if (std::isfinite(an.samples[k])) peak = std::max(peak, std::fabs(an.samples[k]));
            analog_scale[c] = peak > 0 ? peak / 32000.0 : 1.0;
        }

    // Frame numbers of the first and last frame; an empty take ends before it starts.
    const std::uint64_t last_frame = frames > 0 ? take.first_frame + frames - 1 : (take.first_frame > 0 ? take.first_frame - 1 : 0);

    // Parameters.
    const std::size_t point_count = points.size();
    std::vector<std::uint8_t> section;
    // The data start block depends on the section size: build once with a guess, rebuild if needed.
    auto build = [&](std::size_t data_start) {
        ParameterWriter w(opt.processor, name);
        w.group(1, "POINT");
        w.int16(1, "USED", std::int64_t(point_count));
        w.int16(1, "FRAMES", std::int64_t(std::min<std::size_t>(frames, 65535)));
        w.int16(1, "DATA_START", std::int64_t(data_start));
        w.real(1, "SCALE", real ? -opt.scale : opt.scale);
        w.real(1, "RATE", take.rate_hz());
        w.text(1, "UNITS", opt.units);
        std::vector<std::string> labels, descriptions;
        for (const auto& p : points) labels.push_back(p.label);
        w.strings(1, "LABELS", labels);
        bool any_description = false;
        descriptions.resize(point_count);
        for (std::size_t m = 0; m < markers && m < take.descriptions.size(); ++m)
            descriptions[m] = take.descriptions[m], any_description |= !descriptions[m].empty();
        if (any_description) w.strings(1, "DESCRIPTIONS", descriptions);
        std::vector<std::string> type_groups;
        for (const auto& g : list_order) {
            w.strings(1, g, lists[g]);
            type_groups.push_back(g);
            type_groups.push_back(g == "MODELED_MARKERS" ? "MODELED_MARKER" : g.substr(0, g.size() - 1));
        }
        if (!type_groups.empty()) w.strings(1, "TYPE_GROUPS", type_groups);

        w.group(2, "ANALOG");
        w.int16(2, "USED", std::int64_t(channels));
        w.real(2, "RATE", channels > 0 ? (an.rate_hz > 0 ? an.rate_hz : take.rate_hz() * double(per_sample_frame)) : take.rate_hz());
        w.real(2, "GEN_SCALE", 1.0);
        if (channels > 0) {
            w.strings(2, "LABELS", an.names);
            std::vector<std::string> units = an.units;
            units.resize(channels);
            w.strings(2, "UNITS", units);
            if (channels > 255) throw FormatError(name, "more than 255 analog channels");
            w.reals(2, "SCALE", {channels}, analog_scale);
            w.int16s(2, "OFFSET", {channels}, std::vector<std::int64_t>(channels, 0));
        }

        // Frame numbers past 16 bits: POINT:FRAMES says 65535, TRIAL holds low + high x 65536.
        const std::uint64_t first = take.first_frame, last = last_frame;
        w.group(3, "TRIAL");
        w.int16s(3, "ACTUAL_START_FIELD", {2}, {std::int64_t(first & 0xffff), std::int64_t(first >> 16)});
        w.int16s(3, "ACTUAL_END_FIELD", {2}, {std::int64_t(last & 0xffff), std::int64_t(last >> 16)});

        if (!take.subject.empty()) {
            w.group(4, "SUBJECTS");
            w.int16(4, "USED", 1);
            w.int16(4, "USES_PREFIXES", 1);
            w.strings(4, "NAMES", {take.subject});
            w.strings(4, "LABEL_PREFIXES", {prefix});
        }
        if (!take.events.empty()) {
            const std::size_t n = take.events.size();
            if (n > 255) throw FormatError(name, "more than 255 events");
            std::vector<std::string> elabels, contexts;
            std::vector<double> times;
            for (const auto& e : take.events) {
                elabels.push_back(e.label), contexts.push_back(e.context);
                const double minutes = std::floor(e.time_s / 60.0);
                times.push_back(minutes), times.push_back(e.time_s - minutes * 60.0);
            }
            w.group(5, "EVENT");
            w.int16(5, "USED", std::int64_t(n));
            w.strings(5, "LABELS", elabels);
            w.strings(5, "CONTEXTS", contexts);
            w.reals(5, "TIMES", {2, n}, times);
        }
        w.group(6, "MANUFACTURER");
        w.text(6, "SOFTWARE", "mimic");
        return w.finish();
    };
    std::size_t data_start = 3;
    for (;;) {
        section = build(data_start);
        const std::size_t needed = 2 + section.size() / block_size;
        if (needed == data_start) break;
        data_start = needed;
    }

    const std::size_t word = real ? 4 : 2;
    const std::size_t frame_words = 4 * point_count + analog_per_frame;
    // Header (block 1).
    std::array<std::uint8_t, block_size> h{};
    h[0] = 2, h[1] = 0x50;
    auto hword = [&](int n, std::uint16_t v) { c3d::write_u16(&h[std::size_t(2 * (n - 1))], v, opt.processor); };
    hword(2, std::uint16_t(point_count));
    hword(3, std::uint16_t(analog_per_frame));
    hword(4, std::uint16_t(std::min<std::uint64_t>(take.first_frame, 65535)));
    hword(5, std::uint16_t(std::min<std::uint64_t>(last_frame, 65535)));
    hword(6, 0);
    c3d::write_real(&h[12], float(real ? -opt.scale : opt.scale), opt.processor);
    hword(9, std::uint16_t(data_start));
    hword(10, std::uint16_t(per_sample_frame));
    if (!c3d::write_real(&h[20], float(take.rate_hz()), opt.processor)) throw FormatError(name, "frame rate cannot be stored");
    std::vector<std::uint8_t> out;
    out.reserve(block_size + section.size() + frames * frame_words * word);
    out.insert(out.end(), h.begin(), h.end());
    out.insert(out.end(), section.begin(), section.end());
    out.resize(block_size + section.size() + frames * frame_words * word, 0);

    // Data.
    std::uint8_t* d = out.data() + (data_start - 1) * block_size;
    auto put = [&](double v, std::uint8_t*& at, const char* what) {
        if (real) {
            if (!c3d::write_real(at, float(v), opt.processor) || !std::isfinite(float(v)))
                throw FormatError(name, std::string(what) + " value " + std::to_string(v) + " cannot be stored as a C3D real");
            at += 4;
        } else {
            const double q = std::round(v / opt.scale);
            if (!(q >= -32768 && q <= 32767))
                throw FormatError(name, std::string(what) + " value " + std::to_string(v) + " does not fit int16 at scale " + std::to_string(opt.scale));
            c3d::write_i16(at, std::int16_t(q), opt.processor);
            at += 2;
        }
    };
    for (std::size_t f = 0; f < frames; ++f) {
        for (const auto& p : points) {
            const double* s = p.first + f * p.stride;
            const bool valid = std::isfinite(s[0]) && std::isfinite(s[1]) && std::isfinite(s[2]);
            for (int a = 0; a < 3; ++a) put(valid ? s[a] * p.to_file : 0.0, d, "point");
            const std::int16_t residual = residual_word(take, p, f, valid, opt.scale * unit);
            if (real) c3d::write_real(d, float(residual), opt.processor), d += 4;
            else c3d::write_i16(d, residual, opt.processor), d += 2;
        }
        for (std::size_t k = 0; k < analog_per_frame; ++k) {
            const double v = an.samples[f * analog_per_frame + k];
            const double value = std::isfinite(v) ? v : 0.0;
            if (real) put(value, d, "analog");
            else {
                const double q = std::round(value / analog_scale[k % channels]);
                c3d::write_i16(d, std::int16_t(std::clamp(q, -32768.0, 32767.0)), opt.processor);
                d += 2;
            }
        }
    }
    return out;
}

void write_c3d(const MarkerTake& take, const std::string& path, const C3dWriteOptions& options) {
    const auto bytes = encode_c3d(take, options, path);
    write_file_atomically(path, [&](std::ostream& out) {
        out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    });
}

}  // namespace mimic
