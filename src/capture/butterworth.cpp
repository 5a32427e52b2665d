#include "butterworth.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace mimic::capture {

namespace {

std::string num(double v) {
    std::string s = std::to_string(v);
    s.erase(s.find_last_not_of('0') + 1);
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
}

void validate(int order, double cutoff_hz, double rate_hz) {
    if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
        throw std::invalid_argument("butterworth: sampling rate must be > 0 Hz, got " + num(rate_hz));
    if (order < 2 || order > 16 || order % 2 != 0)
        throw std::invalid_argument("butterworth: order must be even, 2 to 16, got " + std::to_string(order));
    if (!(cutoff_hz > 0.0) || !std::isfinite(cutoff_hz))
        throw std::invalid_argument("butterworth: cutoff must be > 0 Hz, got " + num(cutoff_hz));
    if (cutoff_hz >= rate_hz / 2.0)
        throw std::invalid_argument("butterworth: cutoff " + num(cutoff_hz) + " Hz must be below Nyquist (" +
                                    num(rate_hz / 2.0) + " Hz at " + num(rate_hz) + " Hz sampling)");
}

// Sections for a prewarped analog cutoff K = tan(pi fc / fs) (bilinear transform s = (1 - z^-1) /
// (K (1 + z^-1)) with the analog cutoff normalised to 1). Pole pair k of the analog prototype sits
// at angle phi_k = pi (2k + 1) / (2N) from the negative real axis, giving the section
// 1 / (s^2 + 2 cos(phi_k) s + 1). Substituting and multiplying through by K^2 (1 + z^-1)^2:
//   b = K^2 [1, 2, 1] / D,  a = [1, 2 (K^2 - 1) / D, (1 - d K + K^2) / D],  D = 1 + d K + K^2,
// with d = 2 cos(phi_k).
std::vector<Biquad> sections_for(int order, double K) {
    std::vector<Biquad> sections;
    for (int k = 0; k < order / 2; ++k) {
        const double phi = std::numbers::pi * double(2 * k + 1) / double(2 * order);
        const double d = 2.0 * std::cos(phi);
        const double K2 = K * K;
        const double D = 1.0 + d * K + K2;
        Biquad s;
        s.b0 = K2 / D;
        s.b1 = 2.0 * K2 / D;
        s.b2 = K2 / D;
        s.a1 = 2.0 * (K2 - 1.0) / D;
        s.a2 = (1.0 - d * K + K2) / D;
        sections.push_back(s);
    }
    return sections;
}

std::vector<Biquad> design(const ButterworthOptions& o, double rate_hz, bool two_passes) {
    validate(o.order, o.cutoff_hz, rate_hz);
    double K = std::tan(std::numbers::pi * o.cutoff_hz / rate_hz);
    if (two_passes && o.correct_cutoff_for_two_passes) {
        // |H|^2 of the double pass is 1 / (1 + (w/wc)^2N) squared: it equals 1/2 at
        // (w/wc)^2N = sqrt(2) - 1, so the single-pass cutoff moves up by 1 / C.
        const double C = std::pow(std::sqrt(2.0) - 1.0, 1.0 / (2.0 * o.order));
        K /= C;
    }
    return sections_for(o.order, K);
}

// Transposed direct form II: fewer state variables and good round-off behaviour.
inline double biquad_step(const Biquad& s, double x, double& z1, double& z2) {
    const double y = s.b0 * x + z1;
    z1 = s.b1 * x - s.a1 * y + z2;
    z2 = s.b2 * x - s.a2 * y;
    return y;
}

// State of a section at rest with constant input and output v (the DC gain is 1):
// z1 = (1 - b0) v, z2 = (b2 - a2) v.
inline void biquad_rest(const Biquad& s, double v, double& z1, double& z2) {
    z1 = (1.0 - s.b0) * v;
    z2 = (s.b2 - s.a2) * v;
}

void filter_pass(std::vector<double>& x, std::span<const Biquad> sections, bool backward) {
    const std::size_t n = x.size();
    for (const Biquad& s : sections) {
        double z1, z2;
        biquad_rest(s, backward ? x[n - 1] : x[0], z1, z2);
        if (backward)
            for (std::size_t i = n; i-- > 0;) x[i] = biquad_step(s, x[i], z1, z2);
        else
            for (std::size_t i = 0; i < n; ++i) x[i] = biquad_step(s, x[i], z1, z2);
    }
}

}  // namespace

std::vector<Biquad> design_butterworth_lowpass(int order, double cutoff_hz, double rate_hz) {
    ButterworthOptions o;
    o.order = order;
    o.cutoff_hz = cutoff_hz;
    return design(o, rate_hz, false);
}

double magnitude_response(std::span<const Biquad> sections, double frequency_hz, double rate_hz) {
    const std::complex<double> z1 = std::polar(1.0, -2.0 * std::numbers::pi * frequency_hz / rate_hz);  // z^-1
    std::complex<double> h = 1.0;
    for (const Biquad& s : sections)
        h *= (s.b0 + s.b1 * z1 + s.b2 * z1 * z1) / (1.0 + s.a1 * z1 + s.a2 * z1 * z1);
    return std::abs(h);
}

CausalButterworth::CausalButterworth(std::vector<Biquad> sections, std::size_t channels)
    : sections_(std::move(sections)),
      channels_(channels),
      state_(channels * sections_.size() * 2, 0.0),
      started_(channels, 0) {}

CausalButterworth::CausalButterworth(const ButterworthOptions& options, double rate_hz, std::size_t channels)
    : CausalButterworth(design(options, rate_hz, false), channels) {}

void CausalButterworth::step(std::span<const double> in, std::span<double> out) {
    if (in.size() != channels_ || out.size() != channels_)
        throw std::invalid_argument("CausalButterworth::step: " + std::to_string(in.size()) + " inputs, " +
                                    std::to_string(out.size()) + " outputs for " + std::to_string(channels_) +
                                    " channels");
    const std::size_t ns = sections_.size();
    for (std::size_t c = 0; c < channels_; ++c) {
        double* z = &state_[c * ns * 2];
        double x = in[c];
        if (!std::isfinite(x)) {
            started_[c] = 0;
            out[c] = std::numeric_limits<double>::quiet_NaN();
            continue;
        }
        if (!started_[c]) {
            for (std::size_t k = 0; k < ns; ++k) biquad_rest(sections_[k], x, z[2 * k], z[2 * k + 1]);
            started_[c] = 1;
        }
        for (std::size_t k = 0; k < ns; ++k) x = biquad_step(sections_[k], x, z[2 * k], z[2 * k + 1]);
        out[c] = x;
    }
}

void CausalButterworth::reset() {
    std::fill(started_.begin(), started_.end(), std::uint8_t{0});
}

void zero_phase_filter(std::span<double> signal, std::span<const Biquad> sections, std::size_t pad_frames) {
    const std::size_t n = signal.size();
    if (n < 2) return;
    const std::size_t pad = std::min(pad_frames, n - 1);
    // Odd reflection: x[-k] = 2 x[0] - x[k], x[n-1+k] = 2 x[n-1] - x[n-1-k] keeps value and slope
    // continuous at the ends, so the filter sees no step there.
    std::vector<double> x(n + 2 * pad);
    for (std::size_t k = 1; k <= pad; ++k) {
        x[pad - k] = 2.0 * signal[0] - signal[k];
        x[pad + n - 1 + k] = 2.0 * signal[n - 1] - signal[n - 1 - k];
    }
    std::copy(signal.begin(), signal.end(), x.begin() + long(pad));
    filter_pass(x, sections, false);
    filter_pass(x, sections, true);
    std::copy(x.begin() + long(pad), x.begin() + long(pad + n), signal.begin());
}

std::size_t zero_phase_lowpass(MarkerTake& take, const ButterworthOptions& options, std::size_t min_run_frames) {
    const auto sections = design(options, take.rate_hz(), true);
    // Extend each end by three periods of the cutoff: the filter starts at rest while the signal
    // may be moving, and that start-up transient decays by the pole radius per sample (0.80 for
    // N = 2 at 6 / 120 Hz: 1e-6 after 60 samples, but only 1e-2 after SciPy's 3 (N + 1) = 9).
    const std::size_t pad = std::max<std::size_t>(std::size_t(3 * (options.order + 1)),
                                                  std::size_t(std::ceil(3.0 * take.rate_hz() / options.cutoff_hz)));
    std::size_t runs = 0;
    std::vector<double> signal;
    for (std::size_t m = 0; m < take.marker_count(); ++m) {
        std::size_t f = 0;
        while (f < take.frame_count()) {
            if (!take.visible(f, m)) {
                ++f;
                continue;
            }
            const std::size_t first = f;
            while (f < take.frame_count() && take.visible(f, m)) ++f;
            if (f - first < std::max<std::size_t>(min_run_frames, 2)) continue;
            for (int axis = 0; axis < 3; ++axis) {
                signal.resize(f - first);
                for (std::size_t k = first; k < f; ++k) signal[k - first] = take.at(k, m)[axis];
                zero_phase_filter(signal, sections, pad);
                for (std::size_t k = first; k < f; ++k) take.at(k, m)[axis] = signal[k - first];
            }
            ++runs;
        }
    }
    return runs;
}

void causal_lowpass(MarkerTake& take, const ButterworthOptions& options) {
    const std::size_t channels = take.marker_count() * 3;
    CausalButterworth filter(options, take.rate_hz(), channels);
    for (std::size_t f = 0; f < take.frame_count(); ++f) {
        std::span<double> frame(take.positions().data() + f * channels, channels);
        filter.step(frame, frame);
    }
}

}  // namespace mimic::capture
