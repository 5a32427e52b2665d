// MarkerTake: a motion-capture marker recording in SI units, the common output of every
// marker reader (C3D, TRC) and the input of the capture-cleaning stage.
//
// Conventions (stated once, see docs/ARCHITECTURE.md): positions in metres, in the file's own
// laboratory frame (no axis change here: calibration decides the up axis); a missing sample is
// NaN in all three coordinates; frames are stored frame-major: frame f, marker m, axis a lives at
// positions[(f * marker_count() + m) * 3 + a].
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace mimic {

// Where a take came from and how it was decoded; kept for messages and for `mimic inspect`.
struct Provenance {
    std::string file;              // path as given by the user
    std::string format;            // "c3d", "trc", "bvh", ...
    std::string processor;         // C3D only: "intel", "dec" or "mips"
    std::string storage;           // C3D only: "int16" or "float"
    std::string source_units;      // units named by the file ("mm", "cm", "m", ...)
    double to_metres = 1.0;        // factor applied to the file's values
    std::vector<std::string> warnings;           // recoverable problems met while reading
    std::map<std::string, std::string> metadata; // subject names, software, header fields
};

// Points that a C3D file stores beside the markers but that are not markers: joint angles,
// forces, moments, powers, scalars and modelled (virtual) markers, plus unlabelled trajectories
// ("*115") and Plug-in Gait segment axis points (formats/c3d_labels.hpp says how each is found).
// Values are kept as stored (angles in degrees, forces in the file's units); only the position
// kinds (modeled, unlabelled, segment) are in metres.
struct ComputedPoints {
    std::vector<std::string> names;
    std::vector<std::string> kinds;  // per point: "angle", "force", "moment", "power", "scalar", "modeled",
                                     // "unlabelled", "segment", or a vendor kind from POINT:TYPE_GROUPS
    std::vector<double> values;      // frames x names.size() x 3, NaN where missing
};

// Analog channels (force plates, EMG) of a C3D file, parsed and exposed; not used yet.
struct AnalogChannels {
    std::vector<std::string> names;
    std::vector<std::string> units;
    double rate_hz = 0.0;
    std::vector<double> samples;     // (frames * samples_per_frame) x names.size(), scaled values
};

struct MarkerEvent {
    std::string label;
    std::string context;             // "Left", "Right", "General", ...
    double time_s = 0.0;
};

class MarkerTake {
public:
    MarkerTake() = default;
    MarkerTake(std::vector<std::string> names, double rate_hz, std::size_t frames);

    std::size_t frame_count() const { return frames_; }
    std::size_t marker_count() const { return names_.size(); }
    double rate_hz() const { return rate_hz_; }
    double duration_s() const { return frames_ > 0 && rate_hz_ > 0 ? double(frames_ - 1) / rate_hz_ : 0.0; }
    const std::vector<std::string>& names() const { return names_; }

    // Index of a marker by exact label, or -1.
    int find(const std::string& name) const;

    Eigen::Map<Eigen::Vector3d> at(std::size_t frame, std::size_t marker) {
        return Eigen::Map<Eigen::Vector3d>(&positions_[index(frame, marker) * 3]);
    }
    Eigen::Map<const Eigen::Vector3d> at(std::size_t frame, std::size_t marker) const {
        return Eigen::Map<const Eigen::Vector3d>(&positions_[index(frame, marker) * 3]);
    }
    bool visible(std::size_t frame, std::size_t marker) const;
    void set_missing(std::size_t frame, std::size_t marker);

    // A filled sample was reconstructed by the cleaning stage rather than measured.
    bool filled(std::size_t frame, std::size_t marker) const { return filled_[index(frame, marker)] != 0; }
    void mark_filled(std::size_t frame, std::size_t marker, bool on = true) { filled_[index(frame, marker)] = on ? 1 : 0; }

    // Raw storage, frame-major (see the file comment).
    std::vector<double>& positions() { return positions_; }
    const std::vector<double>& positions() const { return positions_; }

    // Drop frames [count, frame_count()) (used by readers of truncated files).
    void truncate_frames(std::size_t count);

    Provenance provenance;
    std::vector<std::string> descriptions;  // per marker, may be empty
    std::string subject;                     // subject prefix stripped from the labels, if any
    std::size_t first_frame = 1;             // the file's number of the first frame
    ComputedPoints computed;
    AnalogChannels analog;
    std::vector<MarkerEvent> events;

    // Samples the file stored with a non-finite coordinate (NaN, infinity; a C3D real, a TRC cell
    // "NaN" or "inf"): read as missing, listed here so that cleaning and `mimic inspect` can say
    // which samples the file itself got wrong (src/capture/sample_check.hpp). By frame, then marker.
    struct SampleRef {
        std::size_t frame = 0;
        std::size_t marker = 0;
    };
    std::vector<SampleRef> non_finite;

    // C3D point residuals as the file stored them, per sample, frame-major like the fill flags
    // (frame f, marker m at f * marker_count() + m): the residual in metres (the residual word's
    // low byte times |POINT:SCALE|, C3D User Guide "3D point residuals") and the camera
    // contribution mask (its high byte: bit k set when camera k + 1 saw the marker). NaN where
    // the file gives none for a sample (missing, filled, or a residual word that is not a packed
    // integer). Empty when the source carries no residuals (TRC, a skeleton, a synthesized take, a
    // C3D with residual 0 everywhere); the C3D writer then stores its own marks (c3d_writer.hpp).
    std::vector<float> residuals;
    std::vector<std::uint8_t> camera_masks;
    bool has_residuals() const {
        return !residuals.empty() && residuals.size() == frames_ * names_.size() && camera_masks.size() == residuals.size();
    }

private:
    std::size_t index(std::size_t frame, std::size_t marker) const { return frame * names_.size() + marker; }

    std::vector<std::string> names_;
    double rate_hz_ = 0.0;
    std::size_t frames_ = 0;
    std::vector<double> positions_;
    std::vector<std::uint8_t> filled_;
};

// Per-marker visibility statistics for reports and `mimic inspect`.
struct MarkerGapStats {
    std::size_t missing_frames = 0;
    std::size_t longest_gap_frames = 0;
    double missing_fraction = 0.0;
};
MarkerGapStats gap_stats(const MarkerTake& take, std::size_t marker);

}  // namespace mimic
