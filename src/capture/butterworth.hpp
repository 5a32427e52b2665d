// Low-pass Butterworth filters for marker trajectories (REFERENCE.md section 5; Winter,
// "Biomechanics and Motor Control of Human Movement", 4th ed., 2009, section 3.4.4).
//
// Design: the analog Butterworth prototype of even order N has its poles in conjugate pairs, so the
// filter is a cascade of N/2 second-order sections; each is mapped to z by the bilinear transform
// with the cutoff prewarped, K = tan(pi fc / fs), so the digital -3 dB point is exactly fc.
//
// Two ways to run it:
//   - causal (CausalButterworth): single pass, sample by sample, for a live stream; like any causal
//     filter it delays the signal (near DC, sqrt(2) / (2 pi fc) = 37 ms for N = 2 at 6 Hz).
//   - zero-phase (zero_phase_lowpass): forward then backward over a recorded take, no delay, the
//     magnitude squared: -6 dB at fc (Winter's "4th-order zero-lag" filter is N = 2 run twice).
//     Set correct_cutoff_for_two_passes to move the -3 dB point of the double pass back to fc
//     (Winter 2009, ch. 3: for n passes of a 2nd-order filter C = (2^(1/n) - 1)^(1/4), 0.802 for
//     n = 2; for order N the exponent is 1/(2N); the prewarped K is divided by C).
// Missing samples are never filtered across: each contiguous visible run is filtered on its own,
// so a NaN never spreads (fill gaps first to filter through them).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "formats/marker_take.hpp"

namespace mimic::capture {

// One second-order section: y = b0 x + b1 x[-1] + b2 x[-2] - a1 y[-1] - a2 y[-2] (a0 = 1).
struct Biquad {
    double b0 = 1.0, b1 = 0.0, b2 = 0.0, a1 = 0.0, a2 = 0.0;
};

struct ButterworthOptions {
    // Winter 2009 (ch. 3, residual analysis of gait marker data) settles on about 6 Hz for
    // walking; fast upper-body motion (throws, strikes) needs 10-15 Hz.
    double cutoff_hz = 6.0;
    int order = 2;  // per pass; even (a cascade of order/2 biquads)
    bool correct_cutoff_for_two_passes = false;  // zero-phase only, see the file comment
};

// The sections of an order-N low-pass with cutoff fc at sampling rate fs. Throws
// std::invalid_argument for an odd or non-positive order (or above 16), a cutoff <= 0, or a
// cutoff at or above Nyquist (fs / 2), naming the values.
std::vector<Biquad> design_butterworth_lowpass(int order, double cutoff_hz, double rate_hz);

// |H(e^{j 2 pi f / fs})| of the cascade.
double magnitude_response(std::span<const Biquad> sections, double frequency_hz, double rate_hz);

// Causal filter over `channels` independent signals (3 per marker for one frame of MarkerTake).
// A NaN input gives a NaN output and restarts that channel: the next sample starts it at rest at
// its own value (no ramp from zero). No allocation in step().
class CausalButterworth {
public:
    CausalButterworth(std::vector<Biquad> sections, std::size_t channels);
    CausalButterworth(const ButterworthOptions& options, double rate_hz, std::size_t channels);

    void step(std::span<const double> in, std::span<double> out);
    void reset();
    const std::vector<Biquad>& sections() const { return sections_; }

private:
    std::vector<Biquad> sections_;
    std::size_t channels_ = 0;
    std::vector<double> state_;       // channels x sections x 2 (transposed direct form II)
    std::vector<std::uint8_t> started_;
};

// Zero-phase filtering of one finite signal in place (forward, then backward). The ends are
// extended by odd reflection about the end samples (as Matlab / SciPy filtfilt) and each pass
// starts at rest at the extended signal's first value, so a straight line passes unchanged and
// the ends do not ring. Signals of fewer than 2 samples are left as they are.
// pad_frames: length of each reflected extension, clipped to signal.size() - 1.
void zero_phase_filter(std::span<double> signal, std::span<const Biquad> sections, std::size_t pad_frames);

// Whole-take filters: every marker axis, each visible run on its own (zero-phase runs are padded
// by three cutoff periods, so a marker moving at the start of a run shows no start-up transient:
// a 1.2 m/s ramp comes out within 0.1 um). A run shorter than
// `min_run_frames` is left as measured (too short to filter meaningfully). Returns the number of
// runs filtered.
std::size_t zero_phase_lowpass(MarkerTake& take, const ButterworthOptions& options = {},
                               std::size_t min_run_frames = 4);
void causal_lowpass(MarkerTake& take, const ButterworthOptions& options = {});

}  // namespace mimic::capture
