// Physically impossible marker samples: what no body can produce, found before anything is filled
// or retargeted (issue 16 item 2; docs/capture-cleaning.md, "Impossible samples"). Three kinds:
//   - non-finite: the file stored NaN or infinity in a coordinate (MarkerTake::non_finite; the
//     readers already read such a sample as missing, this names it);
//   - outside the capture volume: farther from where the take's samples lie than any lab's volume
//     or a body's reach allows; the volume is measured on the take itself (robust quantiles);
//   - too fast: a short run of samples that jumped off the marker's own track and back, farther
//     than a body point can travel in the time between them.
// The cleaning stage (take_cleaning.hpp) treats them as missing, counts them per marker and fills
// them like any other gap; `mimic inspect` lists them without changing the take.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "formats/marker_take.hpp"

namespace mimic::capture {

struct SampleCheckOptions {
    bool enabled = true;
    // Fastest a marker on a body moves. The fastest body points measured in sport stay below it: a
    // pitcher's fingers release the ball at its speed, 40-47 m/s for the fastest pitches on record;
    // a kick's foot reaches 15-25 m/s, a punch's fist 10-15 m/s. Equipment (a club head, a racket)
    // is faster: raise it (`--max-speed`) for markers on equipment.
    double max_speed_m_s = 50.0;
    // Longest glitch: a run of samples off the track and back, at most this long, is impossible
    // when the track before and after it join up. Longer runs are left alone (the capture volume
    // still applies): a capture glitch (a ghost marker, a swap) lasts a few frames.
    double max_spike_s = 0.1;
    // Added to the distance a body could travel between two samples: marker jitter and a
    // reconstruction that jumps between camera pairs, a few millimetres in practice.
    double speed_tolerance_m = 0.02;
    // The capture volume: per axis, the band between these quantiles of every visible sample of
    // the take (98 % of them), widened on each side by the band's own width plus the margin. The
    // 1 % left out on either side is a small share of the take's time, in which no body leaves the
    // band by more than its width; the margin covers a body's own reach (2.5 m with the arms up),
    // a second subject and the largest optical volumes (tens of metres).
    double volume_quantile = 0.01;
    double volume_margin_m = 10.0;
};

enum class ImpossibleKind { non_finite, outside_volume, too_fast };
const char* impossible_kind_name(ImpossibleKind kind);  // "non-finite", "outside the volume", "too fast"

struct ImpossibleSample {
    std::size_t frame = 0;   // index in the take (0-based); the file's frame number is first_frame + frame
    std::size_t marker = 0;
    ImpossibleKind kind = ImpossibleKind::non_finite;
    double excess_m = 0.0;   // outside: distance beyond the volume; too fast: the jump (largest
                             // axis) onto the glitch beyond what max_speed_m_s allows; non-finite: 0
    double allowed_m = 0.0;  // too fast: the distance a body could have travelled in that time
    double window_s = 0.0;   // too fast: the time of the jump
};

struct CaptureVolume {
    bool valid = false;                  // false: no visible sample
    Eigen::Vector3d low = Eigen::Vector3d::Zero(), high = Eigen::Vector3d::Zero();  // widened box
};

struct SampleCheck {
    CaptureVolume volume;
    std::vector<ImpossibleSample> samples;   // by frame, then marker
    std::vector<std::size_t> per_marker;     // count per marker of the take
    std::array<std::size_t, 3> per_kind{};   // by ImpossibleKind
};

// Finds the impossible samples of `take`; changes nothing. Empty when options.enabled is false.
SampleCheck check_samples(const MarkerTake& take, const SampleCheckOptions& options = {});

// Marks every sample of `check` missing in `take` (and not filled). Returns how many were visible.
std::size_t reject_samples(MarkerTake& take, const SampleCheck& check);

// "LFHD, frame 251 (2.083 s): 9.99 km outside the take's capture volume": the marker, the file's
// frame number, the time from the take's start, and why.
std::string describe_impossible(const MarkerTake& take, const ImpossibleSample& sample);

// One note line for a report: "3 impossible samples treated as missing (2 outside the capture
// volume, 1 too fast): LFHD, frame 251 (...); ..." listing at most `listed` of them. Empty when none.
std::string impossible_summary(const MarkerTake& take, const SampleCheck& check, std::size_t listed = 3);

// A one-line description of the thresholds, for describe_cleaning.
std::string describe_sample_check(const SampleCheckOptions& options);

}  // namespace mimic::capture
