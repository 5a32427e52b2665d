// Kajita's preview servo (src/balance/preview_control.hpp) and the exact cart-table solution
// (src/balance/cart_table_exact.hpp): Riccati gains against an independent solve, step tracking,
// and the two CoMs on the same reference.
#include <cmath>
#include <cstdio>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "src/balance/cart_table_exact.hpp"
#include "src/balance/preview_control.hpp"
#include "src/balance/swing_foot.hpp"

using namespace mimic::balance;

namespace {

struct Augmented {
    Eigen::Matrix4d A;
    Eigen::Vector4d B;
    Eigen::Matrix4d Q;
};

Augmented augmented(const PreviewGains& g, double q) {
    Augmented a;
    a.A.setZero();
    a.A(0, 0) = 1;
    a.A.block<1, 3>(0, 1) = g.C * g.A;
    a.A.block<3, 3>(1, 1) = g.A;
    a.B(0) = g.C * g.B;
    a.B.tail<3>() = g.B;
    a.Q.setZero();
    a.Q(0, 0) = q;
    return a;
}

Eigen::Matrix4d riccati_step(const Augmented& a, const Eigen::Matrix4d& P, double R) {
    const Eigen::RowVector4d BtPA = a.B.transpose() * P * a.A;
    return a.A.transpose() * P * a.A - BtPA.transpose() * BtPA / (R + a.B.dot(P * a.B)) + a.Q;
}

double rms(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b, std::size_t from,
           std::size_t to, int axis) {
    double s = 0.0;
    for (std::size_t i = from; i < to; ++i) s += std::pow(a[i](axis) - b[i](axis), 2);
    return std::sqrt(s / double(to - from));
}

// A walk-like lateral reference at `rate`: 1 s in the middle, then single supports of 0.4 s at
// y = +-0.095 alternating, joined by 0.15 s minimum-jerk double supports, then 1.5 s in the
// middle; x steps forward by 0.25 m per step the same way.
std::vector<Eigen::Vector2d> walk_reference(double rate, int steps) {
    std::vector<Eigen::Vector2d> out;
    Eigen::Vector2d at(0, 0);
    const auto hold = [&](double s) {
        for (long i = 0; i < std::lround(s * rate); ++i) out.push_back(at);
    };
    const auto move = [&](const Eigen::Vector2d& to, double s) {
        const long m = std::lround(s * rate);
        for (long i = 1; i <= m; ++i) out.push_back(at + (to - at) * minimum_jerk(double(i) / double(m)));
        at = to;
    };
    hold(1.0);
    for (int k = 0; k < steps; ++k) {
        move(Eigen::Vector2d(0.25 * k, k % 2 ? 0.095 : -0.095), 0.15);
        hold(0.4);
    }
    move(Eigen::Vector2d(0.25 * (steps - 1), 0.0), 0.3);
    hold(1.5);
    return out;
}

}  // namespace

TEST(PreviewControl, SubstepsKeepEveryFrameOnTheControlGrid) {
    EXPECT_EQ(preview_substeps(1.0 / 60, 0.005), 4u);
    EXPECT_EQ(preview_substeps(1.0 / 120, 0.005), 2u);
    EXPECT_EQ(preview_substeps(1.0 / 100, 0.005), 2u);
    EXPECT_EQ(preview_substeps(1.0 / 200, 0.005), 1u);
}

// The doubling solution against the plain Riccati iteration from P = Q (an independent, slowly
// converging computation), its residual, a stabilising closed loop, and preview gains that decay
// to ~0 within the 1.6 s preview (Kajita 2003, fig. 5: the gain is negligible after about 1 s).
TEST(PreviewControl, RiccatiGainsAgreeWithAnIndependentSolveAndThePreviewGainsDecay) {
    const PreviewOptions o;  // z_c 0.814, Q 1, R 1e-6, 1.6 s
    const PreviewGains g = preview_gains(0.005, o);
    const Augmented a = augmented(g, o.q);
    std::printf("doubling + Newton: %d steps, |P| %.6g; Gi %.8g Gx [%.8g %.8g %.8g]\n", g.iterations, g.P.norm(),
                g.gi, g.gx(0), g.gx(1), g.gx(2));
    EXPECT_LT(g.iterations, 40);
    // The plain Riccati iteration from P = Q converges linearly (rate |λ_max(A_c)|² = 0.966):
    // about 1,200 steps to a change below 1e-12.
    Eigen::Matrix4d P = a.Q;
    int it = 0;
    for (; it < 100000; ++it) {
        const Eigen::Matrix4d next = riccati_step(a, P, o.r);
        const double change = (next - P).norm();
        P = next;
        if (change < 1e-12 * P.norm()) break;
    }
    std::printf("plain iteration: %d steps, relative difference to ours %.3g\n", it, (P - g.P).norm() / g.P.norm());
    EXPECT_LT((P - g.P).norm(), 1e-8 * g.P.norm());
    // The residual in long double (the DARE is ill-conditioned: a P 6e-6 off, the doubling's
    // alone, leaves a residual of 2e-7 |P|, so the residual must be small indeed).
    {
        using M4 = Eigen::Matrix<long double, 4, 4>;
        using V4 = Eigen::Matrix<long double, 4, 1>;
        const M4 A = a.A.cast<long double>(), X = g.P.cast<long double>();
        const V4 B = a.B.cast<long double>();
        const Eigen::Matrix<long double, 1, 4> BtPA = B.transpose() * X * A;
        const M4 r = A.transpose() * X * A - BtPA.transpose() * BtPA / (static_cast<long double>(o.r) + B.dot(X * B)) +
                     a.Q.cast<long double>() - X;
        std::printf("long double residual %.3g (relative %.3g)\n", double(r.norm()), double(r.norm()) / g.P.norm());
        EXPECT_LT(double(r.norm()), 1e-12 * g.P.norm());
    }
    // The closed loop Ã - B̃K is stable.
    const double s = 1.0 / (o.r + a.B.dot(g.P * a.B));
    const Eigen::RowVector4d K = s * a.B.transpose() * g.P * a.A;
    EXPECT_NEAR(K(0), g.gi, 1e-9 * std::abs(g.gi));
    const Eigen::Matrix4d Ac = a.A - a.B * K;
    const Eigen::Vector4cd ev = Ac.eigenvalues();
    double rho = 0.0;
    for (int i = 0; i < 4; ++i) rho = std::max(rho, std::abs(ev(i)));
    EXPECT_NEAR(rho, 0.9828, 1e-4);  // measured 0.98279 (the slow pair), the other pair 0.6295
    // Preview gains: G_p(1) = -G_i, then a decay to ~0 by 1.6 s.
    ASSERT_EQ(g.gp.size(), 320u);
    EXPECT_EQ(g.gp[0], -g.gi);
    double peak = 0.0;
    for (double v : g.gp) peak = std::max(peak, std::abs(v));
    std::printf("G_p: peak %.6g, at 0.5 s %.3g, 1.0 s %.3g, 1.6 s %.3g (relative to the peak)\n", peak,
                std::abs(g.gp[99]) / peak, std::abs(g.gp[199]) / peak, std::abs(g.gp[319]) / peak);
    EXPECT_LT(std::abs(g.gp[199]) / peak, 0.05);   // measured 0.034
    EXPECT_LT(std::abs(g.gp[319]) / peak, 0.006);  // measured 0.0043: ~0 at 1.6 s
}

// A 0.1 m step of the reference at 200 Hz: the cart-table ZMP follows it within a few mm around
// the step (the CoM starts moving ahead of it, the ZMP swings back first: the non-minimum phase
// of the cart-table) and within 0.1 mm once settled.
TEST(PreviewControl, TheCartTableZmpTracksAStepReference) {
    const double rate = 200.0;
    std::vector<Eigen::Vector2d> ref(1200, Eigen::Vector2d::Zero());
    for (std::size_t i = 400; i < ref.size(); ++i) ref[i] = Eigen::Vector2d(0.1, -0.05);
    const ComTrajectory c = preview_com(ref, rate);
    const double whole = rms(c.zmp, ref, 0, ref.size(), 0);
    const double settled = rms(c.zmp, ref, 500, ref.size(), 0);
    double peak = 0.0;
    for (std::size_t i = 0; i < ref.size(); ++i) peak = std::max(peak, std::abs(c.zmp[i].x() - ref[i].x()));
    std::printf("step 0.1 m: ZMP error RMS %.3f mm over 6 s, %.4f mm from 0.5 s after the step, peak %.2f mm;"
                " CoM at the step %.4f m\n",
                whole * 1e3, settled * 1e3, peak * 1e3, c.com[400].x());
    EXPECT_LT(whole, 0.003);
    EXPECT_LT(settled, 1e-4);
    EXPECT_NEAR(c.com.back().x(), 0.1, 1e-4);
    EXPECT_NEAR(c.com.back().y(), -0.05, 1e-4);
    EXPECT_LT(std::abs(c.velocity.back().x()), 1e-3);
    EXPECT_GT(c.com[400].x(), 0.02);  // it anticipates
    EXPECT_LT(c.com[400].x(), 0.08);
    // The exact solution: ZMP = reference at every interior frame.
    const ComTrajectory e = cart_table_exact(ref, rate, 0.814);
    double worst = 0.0;
    for (std::size_t i = 1; i + 1 < ref.size(); ++i) worst = std::max(worst, (e.zmp[i] - ref[i]).norm());
    EXPECT_LT(worst, 1e-9);
    std::printf("exact: ZMP error max %.3g m; CoM at the step %.4f m (by symmetry half the step)\n", worst, e.com[400].x());
}

// The two CoMs on a walk-like reference at 60 Hz (the shared walk's rate; the preview runs 4
// substeps of 4.17 ms): the preview's ZMP error and the difference between the two CoMs, the
// figures docs/stepping.md quotes.
TEST(PreviewControl, PreviewAndExactAgreeOnAWalkReference) {
    for (const double rate : {60.0, 120.0}) {
        const std::vector<Eigen::Vector2d> ref = walk_reference(rate, 8);
        const ComTrajectory p = preview_com(ref, rate);
        const ComTrajectory e = cart_table_exact(ref, rate, 0.814);
        double com_max = 0.0, com_sq = 0.0, exact_err = 0.0;
        for (std::size_t i = 0; i < ref.size(); ++i) {
            com_max = std::max(com_max, (p.com[i] - e.com[i]).norm());
            com_sq += (p.com[i] - e.com[i]).squaredNorm();
            if (i > 0 && i + 1 < ref.size()) exact_err = std::max(exact_err, (e.zmp[i] - ref[i]).norm());
        }
        const double px = rms(p.zmp, ref, 0, ref.size(), 0), py = rms(p.zmp, ref, 0, ref.size(), 1);
        std::printf("%.0f Hz: preview ZMP error RMS x %.3f mm y %.3f mm; exact ZMP error max %.2g m; CoM difference "
                    "RMS %.3f mm, max %.3f mm\n",
                    rate, px * 1e3, py * 1e3, exact_err, std::sqrt(com_sq / double(ref.size())) * 1e3, com_max * 1e3);
        EXPECT_LT(std::hypot(px, py), 0.005);  // issue 17: within 5 mm RMS
        EXPECT_LT(exact_err, 1e-9);
        EXPECT_LT(com_max, 0.005);
    }
}

// Started 2 cm off its reference (the robot's CoM where it stands), the preview pulls the CoM
// onto the reference: the ZMP error is below 0.5 mm after 1.5 s (measured 0.24 mm).
TEST(PreviewControl, AnOffsetStartConverges) {
    const std::vector<Eigen::Vector2d> ref(600, Eigen::Vector2d(0.01, 0.0));
    const Eigen::Vector2d start(0.03, 0.0);
    const ComTrajectory c = preview_com(ref, 120.0, PreviewOptions{}, &start);
    EXPECT_EQ(c.com[0], start);
    EXPECT_LT(std::abs(c.zmp[180].x() - 0.01), 5e-4);
    EXPECT_NEAR(c.com.back().x(), 0.01, 1e-5);
}
