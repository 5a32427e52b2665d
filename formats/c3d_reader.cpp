// C3D reader. Layout (C3D User Guide): block 1 = header (byte 1 = first parameter block, byte 2 =
// 0x50), the parameter section (c3d_parameters.hpp), then the data section: per frame, for each
// point X Y Z and a residual word, then the analog samples; int16 when POINT:SCALE > 0 (values x
// scale), 4-byte reals when it is < 0. The byte order comes from the processor byte of the
// parameter section header, so that is read before any multi-byte value.
#include "c3d_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>

#include "c3d_bytes.hpp"
#include "c3d_labels.hpp"
#include "c3d_parameters.hpp"
#include "format_error.hpp"
#include "text_cells.hpp"
#include "trc_header.hpp"

namespace mimic {

using namespace c3d;

namespace {

constexpr std::size_t block_size = 512;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
// Cortex (Motion Analysis) writes this value in the coordinates of an occluded marker.
constexpr double cortex_missing = 9999999.0;

struct Section {
    std::size_t base = 0;          // where the header starts (after leading zero blocks)
    std::size_t parameters = 0;    // byte offset of the parameter section header
    std::size_t parameters_end = 0;
    Processor processor = Processor::intel;
};

std::string hex_byte(unsigned v) {
    const char* digits = "0123456789abcdef";
    return std::string("0x") + digits[(v >> 4) & 15] + digits[v & 15];
}

// An int16 parameter value read back as the uint16 it often means (counts, unsigned offsets);
// reals outside the 16-bit range (possible when a writer stored the field as a real) give 0.
std::uint16_t as_uint16(double v) {
    if (!(v >= -32768.0 && v <= 65535.0)) return 0;
    return std::uint16_t(std::int32_t(v) & 0xffff);
}

bool valid_processor(std::uint8_t b) { return b >= 84 && b <= 86; }

// Finds the header and the parameter section, and the processor type.
Section locate(std::span<const std::uint8_t> bytes, const std::string& name, std::vector<std::string>& warnings) {
    if (bytes.empty()) throw FormatError(name, "empty file (0 bytes)");
    Section s;
    // Some files begin with zero blocks before the header (padded transfers); skip whole blocks
    // of zeros when a header follows them.
    while (s.base + 2 * block_size <= bytes.size() &&
           std::all_of(bytes.begin() + std::ptrdiff_t(s.base), bytes.begin() + std::ptrdiff_t(s.base + block_size),
                       [](std::uint8_t b) { return b == 0; }))
        s.base += block_size;
    if (s.base > 0) {
        if (bytes[s.base + 1] != 0x50) s.base = 0;
        else warnings.push_back("file begins with " + std::to_string(s.base) + " zero bytes; header found after them");
    }
    if (bytes.size() - s.base < block_size)
        throw FormatError(name, "too short for a C3D header (" + std::to_string(bytes.size()) + " bytes, need 512)");
    if (bytes[s.base + 1] != 0x50)
        throw FormatError(name, "not a C3D file: byte 2 is " + hex_byte(bytes[s.base + 1]) + ", expected 0x50");

    const std::size_t blocks = (bytes.size() - s.base) / block_size + ((bytes.size() - s.base) % block_size ? 1 : 0);
    const unsigned pointer = bytes[s.base];
    auto header_at = [&](std::size_t block) -> bool {  // 1-based block holding a parameter header?
        const std::size_t at = s.base + (block - 1) * block_size;
        return block >= 2 && at + 4 <= bytes.size() && valid_processor(bytes[at + 3]);
    };
    std::size_t block = pointer;
    if (!header_at(block)) {
        // The pointer is 0, points into the header or at no parameter header: the guide places
        // the parameters right after the header, so look there.
        if (header_at(2)) {
            warnings.push_back("header points to parameter block " + std::to_string(pointer) + "; parameters found at block 2");
            block = 2;
        } else if (pointer >= 2 && s.base + (pointer - 1) * block_size + 4 > bytes.size()) {
            throw FormatError(name, "parameter section points past the end of the file (block " + std::to_string(pointer) +
                                        " of " + std::to_string(blocks) + ")");
        } else {
            const std::size_t at = s.base + (std::max<std::size_t>(pointer, 2) - 1) * block_size;
            const unsigned type = at + 4 <= bytes.size() ? bytes[at + 3] : 0u;
            throw FormatError(name, "unknown processor type " + std::to_string(type) +
                                        " in the parameter section header (expected 84 Intel, 85 DEC or 86 MIPS)");
        }
    }
    s.parameters = s.base + (block - 1) * block_size;
    s.processor = Processor(bytes[s.parameters + 3]);
    const std::size_t count = bytes[s.parameters + 2];
    s.parameters_end = s.parameters + count * block_size;
    if (count == 0) {
        // No block count: the section runs to the data (header word 9) or to the end of the file.
        const std::size_t data_block = read_u16(&bytes[s.base + 16], s.processor);
        const std::size_t data_at = data_block >= 1 ? s.base + (data_block - 1) * block_size : 0;
        s.parameters_end = data_at > s.parameters ? std::min(data_at, bytes.size()) : bytes.size();
        warnings.push_back("parameter section header gives no block count; read up to byte " + std::to_string(s.parameters_end));
    }
    if (s.parameters_end > bytes.size())
        throw FormatError(name, "parameter section (" + std::to_string(count) + " blocks from block " + std::to_string(block) +
                                    ") runs past the end of the file (" + std::to_string(bytes.size()) + " bytes)");
    return s;
}

struct FrameCount {
    std::uint64_t frames = 0;
    std::uint64_t first_frame = 1;
    std::string source;
};

// POINT:FRAMES (int16, uint16 or real) is the count; 65535 means "too many for 16 bits, see
// TRIAL:ACTUAL_START_FIELD/ACTUAL_END_FIELD", each stored as two uint16 words (low + high x 65536).
FrameCount frame_count(const Parameters& params, std::uint16_t header_first, std::uint16_t header_last) {
    FrameCount fc;
    fc.first_frame = header_first;
    std::optional<std::uint64_t> trial, trial_start;
    const auto start = params.numbers("TRIAL", "ACTUAL_START_FIELD");
    const auto end = params.numbers("TRIAL", "ACTUAL_END_FIELD");
    auto field = [](const std::vector<double>& w) -> std::optional<std::uint64_t> {
        if (w.size() < 2 || !std::isfinite(w[0]) || !std::isfinite(w[1])) return std::nullopt;
        auto word = [](double v) { return std::uint64_t(as_uint16(v)); };
        return word(w[0]) + word(w[1]) * 65536u;
    };
    const auto s = field(start), e = field(end);
    if (s && e && *e >= *s) trial = *e - *s + 1, trial_start = *s;

    const auto declared = params.count("POINT", "FRAMES");
    if (declared && *declared != 65535) {
        fc.frames = *declared;
        fc.source = "POINT:FRAMES";
        // Inconsistent counts: one that wrapped at 16 bits while TRIAL holds the full one, or a 0
        // left by a writer that never filled it in.
        if (trial && *trial > 65535 && *trial % 65536 == *declared) fc.frames = *trial, fc.source = "TRIAL";
        if (*declared == 0 && trial) fc.frames = *trial, fc.source = "TRIAL";
        else if (*declared == 0 && header_last >= header_first && header_first > 0)
            fc.frames = std::uint64_t(header_last) - header_first + 1, fc.source = "header";
    } else if (trial) {
        fc.frames = *trial;
        fc.source = "TRIAL";
    } else if (declared) {
        fc.frames = *declared;
        fc.source = "POINT:FRAMES";
    } else if (header_last >= header_first && header_first > 0) {
        fc.frames = std::uint64_t(header_last) - header_first + 1;
        fc.source = "header";
    } else {
        fc.source = "file size";
        fc.frames = std::numeric_limits<std::uint64_t>::max();
    }
    if (fc.source == "TRIAL") fc.first_frame = *trial_start;
    return fc;
}

// POINT:UNITS as metres per unit. An unknown unit is refused, naming it: read as millimetres, a
// file in another unit would come out scaled by a factor nobody chose (a "km" take 10^6 times too
// small). Empty: the C3D default, millimetres (C3D User Guide, POINT:UNITS).
double units_to_metres(const std::string& units, const std::string& name) {
    if (units.empty()) return 0.001;
    if (const auto factor = trc::metres_per_unit(units)) return *factor;
    for (const char* dm : {"dm", "decimeter", "decimeters", "decimetre", "decimetres"})
        if (text::iequals(units, dm)) return 0.1;
    for (const char* in : {"in", "inch", "inches"})
        if (text::iequals(units, in)) return 0.0254;
    throw FormatError(name, "POINT:UNITS " + text::quoted(units) +
                                " is not a length unit mimic knows (mm, cm, dm, m, in): refused rather than guessed");
}

// Decodes a sample's residual word (C3D User Guide, "3D point data"): negative means the point
// is invalid in that frame. Real-valued files store the int16 word as a real: convert first.
bool residual_valid(double residual) {
    if (!std::isfinite(residual)) return false;
    return std::trunc(residual) >= 0.0;
}

// Splits a valid residual word (C3D User Guide, "3D point residuals": the high byte is the camera
// contribution mask, the low byte the residual in |POINT:SCALE| steps; float files store the same
// 16-bit integer as a float). A word that is 0 (a fill) or not such an integer (a float file
// whose writer stored some other number) gives no residual: residual_m is left NaN.
void residual_parts(double word, double step_m, float& residual_m, std::uint8_t& mask) {
    if (!(word >= 1.0 && word <= 32767.0)) return;
    const auto packed = std::uint16_t(word);
    if (double(packed) != word) return;  // not an integer
    const unsigned low = packed & 0xFFu;  // 0 with camera bits set: seen, with no residual error
    residual_m = float(double(low) * step_m);
    mask = std::uint8_t(packed >> 8);
}

// A residual word of exactly 0 (no residual, no camera bit) says the coordinate "is the result of
// modeling calculations, interpolation, or filtering" and not a measurement (C3D User Guide, "3D
// point residuals"; the camera mask is cleared for the same reason, "Camera contribution mask").
// It tells which samples a lab's software filled only in a track whose other samples carry their
// measured residuals: a file written after filtering (or by a writer that stores 0 everywhere)
// has no residual left to tell measurements from fills, and its samples are kept as measured.
void mark_producer_fills(const std::vector<std::uint8_t>& zero_residual, const std::vector<std::uint8_t>& has_residuals,
                         MarkerTake& take, std::vector<std::string>& warnings) {
    const std::size_t markers = take.marker_count();
    std::size_t samples = 0, tracks = 0;
    for (std::size_t m = 0; m < markers; ++m) {
        if (!has_residuals[m]) continue;
        std::size_t here = 0;
        for (std::size_t f = 0; f < take.frame_count(); ++f)
            if (zero_residual[f * markers + m] && take.visible(f, m)) {
                take.mark_filled(f, m);
                ++here;
            }
        samples += here;
        tracks += here > 0;
    }
    if (samples > 0)
        warnings.push_back(std::to_string(samples) + " samples of " + std::to_string(tracks) +
                           (tracks == 1 ? " marker" : " markers") +
                           " filled by the file's writer (residual 0): kept but not used as measurements");
}

void read_analog(const Parameters& params, std::span<const std::uint8_t> bytes, std::size_t data_at,
                 std::size_t frame_bytes, std::size_t analog_at, std::size_t per_frame, std::size_t frames,
                 bool real_storage, double point_rate, MarkerTake& take) {
    const auto channels = params.count("ANALOG", "USED").value_or(0);
    if (per_frame == 0) return;
    if (channels == 0 || per_frame % channels != 0) {
        take.provenance.warnings.push_back("analog data (" + std::to_string(per_frame) + " values a frame) does not match ANALOG:USED " +
                                           std::to_string(channels) + "; analog channels skipped");
        return;
    }
    const std::size_t samples_per_frame = per_frame / channels;
    AnalogChannels& a = take.analog;
    a.names = params.strings("ANALOG", "LABELS");
    a.names.resize(channels);
    for (std::size_t c = 0; c < channels; ++c)
        if (a.names[c].empty()) a.names[c] = numbered("A", c + 1);
    a.units = params.strings("ANALOG", "UNITS");
    a.units.resize(channels);
    const double rate = params.number("ANALOG", "RATE").value_or(0.0);
    a.rate_hz = std::isfinite(rate) && rate > 0 ? rate : point_rate * double(samples_per_frame);

    // value = (raw - OFFSET[c]) x SCALE[c] x GEN_SCALE (C3D User Guide, ANALOG group).
    double gen_scale = params.number("ANALOG", "GEN_SCALE").value_or(1.0);
    if (!std::isfinite(gen_scale)) gen_scale = 1.0;
    auto scale = params.numbers("ANALOG", "SCALE");
    auto offset = params.numbers("ANALOG", "OFFSET");
    scale.resize(channels, 1.0);
    offset.resize(channels, 0.0);
    for (std::size_t c = 0; c < channels; ++c) {
        if (!std::isfinite(scale[c])) scale[c] = 1.0;
        if (!std::isfinite(offset[c])) offset[c] = 0.0;
        scale[c] *= gen_scale;
    }
    std::string format = params.text("ANALOG", "FORMAT");
    const bool unsigned_samples = format == "UNSIGNED";
    if (unsigned_samples)
        for (auto& o : offset) o = double(as_uint16(o));

    const Processor proc = params.processor();
    a.samples.resize(frames * per_frame);
    double* out = a.samples.data();
    for (std::size_t f = 0; f < frames; ++f) {
        const std::uint8_t* p = bytes.data() + data_at + f * frame_bytes + analog_at;
        for (std::size_t k = 0; k < per_frame; ++k) {
            const std::size_t c = k % channels;
            double raw;
            if (real_storage) raw = read_real(p + 4 * k, proc);
            else raw = unsigned_samples ? double(read_u16(p + 2 * k, proc)) : double(read_i16(p + 2 * k, proc));
            *out++ = std::isfinite(raw) ? (raw - offset[c]) * scale[c] : nan;
        }
    }
}

void read_events(const Parameters& params, MarkerTake& take) {
    const auto used = params.count("EVENT", "USED").value_or(0);
    if (used == 0) return;
    const auto labels = params.strings("EVENT", "LABELS");
    const auto contexts = params.strings("EVENT", "CONTEXTS");
    const auto times = params.numbers("EVENT", "TIMES");  // 2 x n: minutes, seconds
    const std::size_t n = std::min<std::size_t>(used, times.size() / 2);
    for (std::size_t i = 0; i < n; ++i) {
        const double t = times[2 * i] * 60.0 + times[2 * i + 1];
        if (!std::isfinite(t)) continue;
        MarkerEvent e;
        e.label = i < labels.size() ? labels[i] : "";
        e.context = i < contexts.size() ? contexts[i] : "";
        e.time_s = t;
        take.events.push_back(e);
    }
    if (n < used) take.provenance.warnings.push_back("EVENT:USED is " + std::to_string(used) + " but only " + std::to_string(n) + " event times are stored");
}

}  // namespace

MarkerTake read_c3d_bytes(std::span<const std::uint8_t> bytes, const std::string& name) {
    std::vector<std::string> warnings;
    const Section sec = locate(bytes, name, warnings);
    const Processor proc = sec.processor;
    const Parameters params = parse_parameters(bytes, sec.parameters, sec.parameters_end, proc, warnings);
    if (!params.has_group("POINT")) throw FormatError(name, "no POINT group in the parameter section");

    const std::uint8_t* header = bytes.data() + sec.base;
    auto word = [&](int n) { return read_u16(header + 2 * (n - 1), proc); };  // 1-based header words
    const std::uint16_t header_points = word(2), header_analog = word(3), header_first = word(4), header_last = word(5);
    const double header_scale = read_real(header + 12, proc);
    const std::uint16_t header_data_start = word(9);
    const double header_rate = read_real(header + 20, proc);

    const std::uint32_t points = params.count("POINT", "USED").value_or(header_points);
    if (points != header_points)
        warnings.push_back("POINT:USED " + std::to_string(points) + " differs from the header's " + std::to_string(header_points) + " points; POINT:USED used");
    if (points == 0) throw FormatError(name, "no 3D points (POINT:USED is 0)");

    const double scale = params.number("POINT", "SCALE").value_or(header_scale);
    if (!std::isfinite(scale) || scale == 0.0) throw FormatError(name, "POINT:SCALE is " + std::to_string(scale) + " (must be a non-zero number)");
    const bool real_storage = scale < 0.0;

    const double rate = params.number("POINT", "RATE").value_or(header_rate);
    if (!std::isfinite(rate) || rate <= 0.0 || rate > 1e7) throw FormatError(name, "frame rate " + std::to_string(rate) + " Hz is not a positive number");

    const std::uint32_t data_start = params.count("POINT", "DATA_START").value_or(header_data_start);
    const std::size_t data_at = sec.base + (std::size_t(data_start) - 1) * block_size;
    if (data_start == 0 || data_at < sec.parameters_end)
        throw FormatError(name, "data section (block " + std::to_string(data_start) + ") starts inside the header or parameter section");

    const std::size_t word_bytes = real_storage ? 4 : 2;
    const std::size_t analog_per_frame = header_analog;
    const std::size_t frame_bytes = (4 * std::size_t(points) + analog_per_frame) * word_bytes;
    const std::size_t available = data_at >= bytes.size() ? 0 : (bytes.size() - data_at) / frame_bytes;
    const FrameCount declared = frame_count(params, header_first, header_last);
    std::size_t frames = available;
    if (declared.source != "file size") {
        if (declared.frames > available) {
            if (available == 0)
                throw FormatError(name, "no complete frame: the file ends before frame 1 of " + std::to_string(declared.frames) +
                                            " (" + std::to_string(frame_bytes) + " bytes a frame from byte " + std::to_string(data_at) + ")");
            warnings.push_back("file ends after " + std::to_string(available) + " of " + std::to_string(declared.frames) + " frames");
        } else {
            frames = std::size_t(declared.frames);
        }
    }

    std::vector<std::string> label_warnings;
    PointRoles roles = classify_points(params, points, label_warnings);
    if (roles.names.empty()) throw FormatError(name, "no point labels (POINT:LABELS is missing or empty)");
    warnings.insert(warnings.end(), label_warnings.begin(), label_warnings.end());

    std::vector<std::size_t> marker_of(points, SIZE_MAX), computed_of(points, SIZE_MAX);
    std::vector<std::string> marker_names;
    std::vector<std::string> marker_descriptions;
    ComputedPoints computed;
    for (std::size_t i = 0; i < points; ++i) {
        if (roles.kinds[i].empty()) {
            marker_of[i] = marker_names.size();
            marker_names.push_back(roles.names[i]);
            marker_descriptions.push_back(roles.descriptions[i]);
        } else {
            computed_of[i] = computed.names.size();
            computed.names.push_back(roles.names[i]);
            computed.kinds.push_back(roles.kinds[i]);
        }
    }

    if (marker_names.empty()) warnings.push_back("no markers: all " + std::to_string(points) + " points are computed or unlabelled");

    const std::string units = params.text("POINT", "UNITS");
    const double to_metres = units_to_metres(units, name);

    MarkerTake take(marker_names, rate, frames);
    take.descriptions = std::move(marker_descriptions);
    take.subject = roles.subject;
    take.first_frame = std::size_t(declared.first_frame);
    computed.values.assign(frames * computed.names.size() * 3, nan);

    // Per-point factor from stored value to output: int16 values are multiples of POINT:SCALE;
    // positions (markers and position-like computed points) go to metres.
    std::vector<double> factor(points);
    for (std::size_t i = 0; i < points; ++i) {
        const bool position = roles.kinds[i].empty() || is_position_kind(roles.kinds[i]);
        factor[i] = (real_storage ? 1.0 : scale) * (position ? to_metres : 1.0);
    }

    std::size_t non_finite = 0, cortex = 0;
    std::vector<MarkerTake::SampleRef> non_finite_samples;
    double* positions = take.positions().data();
    const std::size_t marker_count = marker_names.size();
    // Per marker sample: residual word 0; per marker: some sample carries a positive residual.
    std::vector<std::uint8_t> zero_residual(frames * marker_count, 0), has_residuals(marker_count, 0);
    // The residuals and camera masks themselves, kept so a cleaned take written back to C3D keeps
    // them (residual_parts); allocated at the first sample that has one.
    std::vector<float> residuals;
    std::vector<std::uint8_t> camera_masks;
    const double residual_step_m = std::fabs(scale) * to_metres;
    const std::size_t computed_count = computed.names.size();
    for (std::size_t f = 0; f < frames; ++f) {
        const std::uint8_t* p = bytes.data() + data_at + f * frame_bytes;
        for (std::size_t i = 0; i < points; ++i, p += 4 * word_bytes) {
            double x, y, z, residual;
            if (real_storage) {
                x = read_real(p, proc), y = read_real(p + 4, proc), z = read_real(p + 8, proc);
                residual = read_real(p + 12, proc);
            } else {
                x = read_i16(p, proc), y = read_i16(p + 2, proc), z = read_i16(p + 4, proc);
                residual = read_i16(p + 6, proc);
            }
            double* out = marker_of[i] != SIZE_MAX ? positions + (f * marker_count + marker_of[i]) * 3
                                                   : computed.values.data() + (f * computed_count + computed_of[i]) * 3;
            if (!residual_valid(residual)) continue;  // stays NaN
            const bool marker = marker_of[i] != SIZE_MAX;
            const std::size_t sample = marker ? f * marker_count + marker_of[i] : 0;
            if (marker) {
                if (residual == 0.0) zero_residual[sample] = 1;
                else has_residuals[marker_of[i]] = 1;
            }
            if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
                ++non_finite;
                if (marker) non_finite_samples.push_back({f, marker_of[i]});
                continue;
            }
            if (x == cortex_missing || y == cortex_missing || z == cortex_missing) { ++cortex; continue; }
            out[0] = x * factor[i], out[1] = y * factor[i], out[2] = z * factor[i];
            if (!std::isfinite(out[0]) || !std::isfinite(out[1]) || !std::isfinite(out[2])) {
                out[0] = out[1] = out[2] = nan;
                ++non_finite;
                if (marker) non_finite_samples.push_back({f, marker_of[i]});
                continue;
            }
            if (marker && residual != 0.0) {
                if (residuals.empty()) {
                    residuals.assign(frames * marker_count, float(nan));
                    camera_masks.assign(frames * marker_count, 0);
                }
                residual_parts(residual, residual_step_m, residuals[sample], camera_masks[sample]);
            }
        }
    }
    if (non_finite > 0) warnings.push_back(std::to_string(non_finite) + " samples with non-finite coordinates marked missing");
    if (cortex > 0) warnings.push_back(std::to_string(cortex) + " samples with Cortex's 9999999 marked missing");
    mark_producer_fills(zero_residual, has_residuals, take, warnings);
    take.residuals = std::move(residuals);
    take.non_finite = std::move(non_finite_samples);
    take.camera_masks = std::move(camera_masks);
    take.computed = std::move(computed);

    read_analog(params, bytes, data_at, frame_bytes, 4 * points * word_bytes, analog_per_frame, frames, real_storage, rate, take);
    read_events(params, take);

    Provenance& pv = take.provenance;
    pv.file = name;
    pv.format = "c3d";
    pv.processor = processor_name(proc);
    pv.storage = real_storage ? "float" : "int16";
    pv.source_units = units.empty() ? "mm" : units;
    pv.to_metres = to_metres;
    pv.warnings.insert(pv.warnings.begin(), warnings.begin(), warnings.end());
    pv.metadata["header_first_frame"] = std::to_string(header_first);
    pv.metadata["header_last_frame"] = std::to_string(header_last);
    pv.metadata["frame_count_source"] = declared.source;
    pv.metadata["point_scale"] = std::to_string(scale);
    if (!roles.subject.empty()) {
        pv.metadata["subject"] = roles.subject;
        pv.metadata["subject_prefix"] = roles.subject_prefix;
    }
    if (roles.labels_from_descriptions) pv.metadata["labels_source"] = "POINT:DESCRIPTIONS";
    for (const char* key : {"COMPANY", "SOFTWARE", "VERSION_LABEL"}) {
        const std::string v = params.text("MANUFACTURER", key);
        if (!v.empty()) pv.metadata[std::string("manufacturer_") + key] = v;
    }
    return take;
}

MarkerTake read_c3d(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw FormatError(path, "cannot open for reading");
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    if (size < 0) throw FormatError(path, "cannot read the file size");
    in.seekg(0, std::ios::beg);
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
    if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), size)) throw FormatError(path, "read failed");
    return read_c3d_bytes(bytes, path);
}

}  // namespace mimic
