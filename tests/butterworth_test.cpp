// Butterworth low-pass (src/capture/butterworth): coefficients, magnitude response, causal and
// zero-phase runs, edges, missing samples and bad options.
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "capture_synthetic.hpp"
#include "src/capture/butterworth.hpp"

using namespace mimic;
using namespace mimic::capture;

namespace {
constexpr double kPi = std::numbers::pi;

// Amplitude of the response to a sine of frequency f, measured over the middle of a long run so
// start-up transients are gone; `phase` receives the lag in radians.
double sine_gain(double f, double fs, bool zero_phase, int order, double* phase = nullptr,
                 bool corrected = false) {
    const std::size_t n = 4000;
    std::vector<double> x(n), y(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = std::sin(2 * kPi * f * double(i) / fs);
    ButterworthOptions o;
    o.order = order;
    o.cutoff_hz = 6.0;
    o.correct_cutoff_for_two_passes = corrected;
    if (zero_phase) {
        MarkerTake take({"S"}, fs, n);
        for (std::size_t i = 0; i < n; ++i) take.at(i, 0) = Eigen::Vector3d(x[i], 0, 0);
        zero_phase_lowpass(take, o);
        for (std::size_t i = 0; i < n; ++i) y[i] = take.at(i, 0)[0];
    } else {
        CausalButterworth filter(o, fs, 1);
        for (std::size_t i = 0; i < n; ++i) filter.step({&x[i], 1}, {&y[i], 1});
    }
    // Least-squares fit y = c sin + s cos over the middle half.
    double ss = 0, sc = 0, cc = 0, ys = 0, yc = 0;
    for (std::size_t i = n / 4; i < 3 * n / 4; ++i) {
        const double w = 2 * kPi * f * double(i) / fs, s = std::sin(w), c = std::cos(w);
        ss += s * s, sc += s * c, cc += c * c, ys += y[i] * s, yc += y[i] * c;
    }
    const double det = ss * cc - sc * sc;
    const double a = (ys * cc - yc * sc) / det, b = (yc * ss - ys * sc) / det;
    if (phase) *phase = std::atan2(b, a);  // y = A sin(w t + phase)
    return std::hypot(a, b);
}

}  // namespace

TEST(ButterworthDesign, SecondOrder6HzAt120HzMatchesHandComputedCoefficients) {
    // By hand: K = tan(pi 6 / 120) = tan(9 deg) = 0.15838444, K^2 = 0.02508563,
    // D = 1 + sqrt(2) K + K^2 = 1.24907559;
    // b0 = K^2 / D = 0.02008337, b1 = 2 b0 = 0.04016673, b2 = b0;
    // a1 = 2 (K^2 - 1) / D = -1.56101808, a2 = (1 - sqrt(2) K + K^2) / D = 0.64135154
    // (the same as Matlab / SciPy butter(2, 6 / 60)).
    const auto s = design_butterworth_lowpass(2, 6.0, 120.0);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_NEAR(s[0].b0, 0.02008337, 1e-8);
    EXPECT_NEAR(s[0].b1, 0.04016673, 1e-8);
    EXPECT_NEAR(s[0].b2, 0.02008337, 1e-8);
    EXPECT_NEAR(s[0].a1, -1.56101808, 1e-8);
    EXPECT_NEAR(s[0].a2, 0.64135154, 1e-8);
}

TEST(ButterworthDesign, MagnitudeIsTheWarpedButterworthCurve) {
    // The bilinear transform maps analog w to digital f by w = tan(pi f / fs): the digital response
    // is exactly |H|^2 = 1 / (1 + (tan(pi f / fs) / tan(pi fc / fs))^(2N)).
    for (int order : {2, 4, 6, 8}) {
        for (double fc : {3.0, 6.0, 15.0, 40.0}) {
            const auto s = design_butterworth_lowpass(order, fc, 120.0);
            ASSERT_EQ(s.size(), std::size_t(order / 2));
            EXPECT_NEAR(magnitude_response(s, 0.0, 120.0), 1.0, 1e-12);
            EXPECT_NEAR(magnitude_response(s, fc, 120.0), std::sqrt(0.5), 1e-9) << order << " " << fc;
            EXPECT_NEAR(magnitude_response(s, 60.0, 120.0), 0.0, 1e-9);
            for (double f : {1.0, 5.0, 10.0, 25.0, 50.0}) {
                const double ratio = std::tan(kPi * f / 120.0) / std::tan(kPi * fc / 120.0);
                const double expected = 1.0 / std::sqrt(1.0 + std::pow(ratio, 2.0 * order));
                EXPECT_NEAR(magnitude_response(s, f, 120.0), expected, 1e-9) << order << " " << fc << " " << f;
            }
        }
    }
}

TEST(ButterworthDesign, RejectsBadOptionsWithClearMessages) {
    auto message = [](int order, double fc, double fs) {
        try {
            design_butterworth_lowpass(order, fc, fs);
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message(3, 6.0, 120.0), "butterworth: order must be even, 2 to 16, got 3");
    EXPECT_EQ(message(0, 6.0, 120.0), "butterworth: order must be even, 2 to 16, got 0");
    EXPECT_EQ(message(2, 60.0, 120.0), "butterworth: cutoff 60 Hz must be below Nyquist (60 Hz at 120 Hz sampling)");
    EXPECT_EQ(message(2, -1.0, 120.0), "butterworth: cutoff must be > 0 Hz, got -1");
    EXPECT_EQ(message(2, std::numeric_limits<double>::quiet_NaN(), 120.0).substr(0, 31),
              "butterworth: cutoff must be > 0");
    EXPECT_EQ(message(2, 6.0, 0.0), "butterworth: sampling rate must be > 0 Hz, got 0");
    MarkerTake take({"A"}, 10.0, 5);
    EXPECT_THROW(zero_phase_lowpass(take, {}), std::invalid_argument);  // 6 Hz > 5 Hz Nyquist
}

TEST(CausalButterworth, MinusThreeDecibelsAtCutoff) {
    for (int order : {2, 4}) {
        EXPECT_NEAR(sine_gain(6.0, 120.0, false, order), std::sqrt(0.5), 1e-3);
        EXPECT_NEAR(sine_gain(1.0, 120.0, false, order), 1.0, 1e-3);
        EXPECT_LT(sine_gain(20.0, 120.0, false, order), 0.1);
    }
    // A causal filter lags: the phase at cutoff is -N pi / 4 for a Butterworth (-90 deg for N = 2).
    double phase = 0.0;
    sine_gain(6.0, 120.0, false, 2, &phase);
    EXPECT_NEAR(phase, -kPi / 2, 1e-2);
}

TEST(ZeroPhaseButterworth, MinusSixDecibelsAtCutoffAndNoLag) {
    double phase = 1.0;
    EXPECT_NEAR(sine_gain(6.0, 120.0, true, 2, &phase), 0.5, 1e-3);
    EXPECT_NEAR(phase, 0.0, 1e-6);
    EXPECT_NEAR(sine_gain(6.0, 120.0, true, 4, &phase), 0.5, 1e-3);
    EXPECT_NEAR(phase, 0.0, 1e-6);
    // Winter's correction puts the -3 dB point of the double pass back at the cutoff.
    EXPECT_NEAR(sine_gain(6.0, 120.0, true, 2, nullptr, true), std::sqrt(0.5), 1e-3);
    EXPECT_NEAR(sine_gain(6.0, 120.0, true, 4, nullptr, true), std::sqrt(0.5), 1e-3);
}

TEST(ZeroPhaseButterworth, EdgesFollowARampAndALine) {
    // Odd reflection at the ends: a straight line (constant velocity) passes almost unchanged,
    // end samples included; zero-padding or even reflection would pull the ends by centimetres.
    std::vector<double> x(200);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.3 + 1.2 * double(i) / 120.0;  // 1.2 m/s
    MarkerTake take({"R"}, 120.0, x.size());
    for (std::size_t i = 0; i < x.size(); ++i) take.at(i, 0) = Eigen::Vector3d(x[i], 1.0, -x[i]);
    zero_phase_lowpass(take);
    for (std::size_t i = 0; i < x.size(); ++i) {
        EXPECT_NEAR(take.at(i, 0)[0], x[i], 1e-7) << i;
        EXPECT_NEAR(take.at(i, 0)[1], 1.0, 1e-12) << i;
    }
    // With a pad of one cutoff period only, the start-up transient still shows at the ends.
    std::vector<double> y = x;
    zero_phase_filter(y, design_butterworth_lowpass(2, 6.0, 120.0), 20);
    EXPECT_GT(std::abs(y[0] - x[0]), 1e-5);
}

TEST(ZeroPhaseButterworth, RemovesNoiseAndKeepsTheMotion) {
    const MarkerTake truth = mimic::test::smooth_take(3, 120.0, 1200);
    MarkerTake noisy = mimic::test::smooth_take(3, 120.0, 1200, 2e-3);
    auto rms = [&](const MarkerTake& a) {
        double sum = 0.0;
        for (std::size_t i = 0; i < a.positions().size(); ++i)
            sum += std::pow(a.positions()[i] - truth.positions()[i], 2);
        return std::sqrt(sum / double(a.positions().size()));
    };
    const double before = rms(noisy);
    ButterworthOptions o;
    o.cutoff_hz = 8.0;  // above the 3.1 Hz content of the synthetic motion
    zero_phase_lowpass(noisy, o);
    const double after = rms(noisy);
    EXPECT_NEAR(before, 2e-3, 1e-4);
    // White noise keeps about sqrt(2 * 8 * 0.8 / 120) of its power below 8 Hz: ~0.35 of the rms.
    EXPECT_LT(after, 0.45 * before);
}

TEST(ZeroPhaseButterworth, FiltersEachVisibleRunAndNeverSpreadsMissingSamples) {
    MarkerTake take = mimic::test::smooth_take(2, 120.0, 300, 1e-3);
    for (std::size_t f = 100; f < 110; ++f) take.set_missing(f, 0);
    take.set_missing(200, 0);
    take.set_missing(202, 0);  // frame 201 alone: a run too short to filter
    const double lonely = take.at(201, 0)[1];
    // A run filtered alone equals the same run filtered through zero_phase_filter.
    std::vector<double> run;
    for (std::size_t f = 110; f < 200; ++f) run.push_back(take.at(f, 0)[2]);
    ButterworthOptions o;
    zero_phase_filter(run, design_butterworth_lowpass(2, 6.0, 120.0), 60);  // pad = 3 * 120 / 6
    EXPECT_EQ(zero_phase_lowpass(take, o), 3u + 1u);  // marker 0: 0-99, 110-199, 203-299; marker 1
    for (std::size_t f = 0; f < 300; ++f) {
        const bool gap = (f >= 100 && f < 110) || f == 200 || f == 202;
        EXPECT_EQ(take.visible(f, 0), !gap) << f;
        EXPECT_TRUE(take.visible(f, 1)) << f;
    }
    EXPECT_EQ(take.at(201, 0)[1], lonely);
    for (std::size_t f = 110; f < 200; ++f) EXPECT_DOUBLE_EQ(take.at(f, 0)[2], run[f - 110]);
}

TEST(CausalButterworth, RestartsAtRestAfterAMissingSample) {
    CausalButterworth filter(ButterworthOptions{}, 120.0, 2);
    double out[2];
    const double nan = std::numeric_limits<double>::quiet_NaN();
    // A constant signal passes unchanged from the first sample (started at rest at its value).
    for (int i = 0; i < 5; ++i) {
        const double in[2] = {0.8, 0.2};
        filter.step(in, out);
        EXPECT_NEAR(out[0], 0.8, 1e-12);
        EXPECT_NEAR(out[1], 0.2, 1e-12);
    }
    const double lost[2] = {nan, 0.2};
    filter.step(lost, out);
    EXPECT_TRUE(std::isnan(out[0]));
    EXPECT_NEAR(out[1], 0.2, 1e-12);
    const double back[2] = {1.5, 0.2};  // reappears elsewhere: no ramp from the old value
    filter.step(back, out);
    EXPECT_NEAR(out[0], 1.5, 1e-12);
    EXPECT_THROW(filter.step(std::span<const double>(back, 1), out), std::invalid_argument);
}

TEST(CausalButterworth, TakeFilterEqualsStreaming) {
    MarkerTake take = mimic::test::smooth_take(2, 120.0, 100, 1e-3);
    take.set_missing(40, 1);
    MarkerTake streamed = take;
    causal_lowpass(take);
    CausalButterworth filter(ButterworthOptions{}, 120.0, 6);
    for (std::size_t f = 0; f < 100; ++f) {
        std::span<double> frame(&streamed.positions()[f * 6], 6);
        filter.step(frame, frame);
    }
    for (std::size_t i = 0; i < take.positions().size(); ++i) {
        if (std::isnan(take.positions()[i])) {
            EXPECT_TRUE(std::isnan(streamed.positions()[i]));
            continue;
        }
        EXPECT_EQ(take.positions()[i], streamed.positions()[i]);
    }
    EXPECT_FALSE(take.visible(40, 1));
    EXPECT_TRUE(take.visible(41, 1));
}
