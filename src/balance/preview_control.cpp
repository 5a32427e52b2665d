#include "src/balance/preview_control.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/LU>

namespace mimic::balance {

Eigen::Matrix4d solve_dare_doubling(const Eigen::Matrix4d& A, const Eigen::Vector4d& B, const Eigen::Matrix4d& Q,
                                    double R, int* iterations) {
    // SDA (Chu, Fan, Lin 2005): A_0 = A, G_0 = B R⁻¹ Bᵀ, H_0 = Q;
    //   W = I + G_k H_k, A_{k+1} = A_k W⁻¹ A_k, G_{k+1} = G_k + A_k W⁻¹ G_k A_kᵀ,
    //   H_{k+1} = H_k + A_kᵀ H_k W⁻¹ A_k;  H_k -> P.
    Eigen::Matrix4d Ak = A, G = B * B.transpose() / R, H = Q;
    const Eigen::Matrix4d I = Eigen::Matrix4d::Identity();
    int k = 0;
    for (; k < 200; ++k) {
        const Eigen::Matrix4d Winv = (I + G * H).inverse();
        const Eigen::Matrix4d An = Ak * Winv * Ak;
        const Eigen::Matrix4d Gn = G + Ak * Winv * G * Ak.transpose();
        const Eigen::Matrix4d Hn = H + Ak.transpose() * H * Winv * Ak;
        const double change = (Hn - H).norm() / std::max(1e-300, Hn.norm());
        Ak = An, G = 0.5 * (Gn + Gn.transpose()), H = 0.5 * (Hn + Hn.transpose());
        if (change < 1e-13) { ++k; break; }
    }
    // Polish by Newton's method on the DARE (Hewer 1971): with K from P, solve the Stein equation
    // P = A_cᵀ P A_c + Q + Kᵀ R K, A_c = A − B K, exactly (16 unknowns). At R = 1e-6 the doubling's
    // I + G H has a condition number near 1e7 and leaves P about 6e-6 off; two Newton steps bring
    // the residual to rounding (balance_preview_control_test).
    Eigen::Matrix4d P = 0.5 * (H + H.transpose());
    for (int newton = 0; newton < 6; ++newton) {
        const Eigen::RowVector4d K = (B.transpose() * P * A) / (R + B.dot(P * B));
        const Eigen::Matrix4d Ac = A - B * K;
        Eigen::Matrix<double, 16, 16> L = Eigen::Matrix<double, 16, 16>::Identity();
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j)
                for (int r = 0; r < 4; ++r)
                    for (int c = 0; c < 4; ++c) L(i * 4 + j, r * 4 + c) -= Ac(r, i) * Ac(c, j);
        const Eigen::Matrix4d rhs = Q + K.transpose() * R * K;
        Eigen::Matrix<double, 16, 1> v;
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) v(i * 4 + j) = rhs(i, j);
        const Eigen::Matrix<double, 16, 1> x = L.fullPivLu().solve(v);
        Eigen::Matrix4d Pn;
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) Pn(i, j) = x(i * 4 + j);
        Pn = 0.5 * (Pn + Pn.transpose());
        const double change = (Pn - P).norm() / std::max(1e-300, Pn.norm());
        P = Pn;
        ++k;
        if (change < 1e-14) break;
    }
    if (iterations) *iterations = k;
    return P;
}

PreviewGains preview_gains(double T, const PreviewOptions& o) {
    if (!(T > 0.0)) throw std::invalid_argument("preview_gains: the period must be positive");
    PreviewGains g;
    g.period_s = T;
    g.A << 1, T, T * T / 2, 0, 1, T, 0, 0, 1;
    g.B << T * T * T / 6, T * T / 2, T;
    g.C << 1, 0, -o.com_height_m / o.gravity;
    Eigen::Matrix4d At = Eigen::Matrix4d::Zero();
    At(0, 0) = 1.0;
    At.block<1, 3>(0, 1) = g.C * g.A;
    At.block<3, 3>(1, 1) = g.A;
    Eigen::Vector4d Bt;
    Bt(0) = g.C * g.B;
    Bt.tail<3>() = g.B;
    Eigen::Matrix4d Qt = Eigen::Matrix4d::Zero();
    Qt(0, 0) = o.q;
    g.P = solve_dare_doubling(At, Bt, Qt, o.r, &g.iterations);
    const double s = 1.0 / (o.r + Bt.dot(g.P * Bt));
    const Eigen::RowVector4d K = s * Bt.transpose() * g.P * At;
    g.gi = K(0);
    g.gx = K.tail<3>();
    const Eigen::Matrix4d Ac = At - Bt * K;
    const std::size_t N = std::max<std::size_t>(1, std::size_t(std::lround(o.preview_s / T)));
    g.gp.resize(N);
    g.gp[0] = -g.gi;
    Eigen::Vector4d X = -Ac.transpose() * g.P * Eigen::Vector4d::UnitX();
    for (std::size_t j = 1; j < N; ++j) {
        g.gp[j] = s * Bt.dot(X);
        X = Ac.transpose() * X;
    }
    return g;
}

std::size_t preview_substeps(double frame_period_s, double max_period_s) {
    if (!(max_period_s > 0.0) || !(frame_period_s > 0.0)) return 1;
    return std::max<std::size_t>(1, std::size_t(std::ceil(frame_period_s / max_period_s - 1e-9)));
}

ComTrajectory preview_com(const std::vector<Eigen::Vector2d>& ref, double rate_hz, const PreviewOptions& o,
                          const Eigen::Vector2d* initial_com, const PreviewGains* given) {
    if (!(rate_hz > 0.0)) throw std::invalid_argument("preview_com: rate must be positive");
    const std::size_t n = ref.size();
    ComTrajectory out;
    out.com.resize(n), out.velocity.resize(n), out.acceleration.resize(n), out.zmp.resize(n);
    if (n == 0) return out;
    const std::size_t sub = preview_substeps(1.0 / rate_hz, o.max_period_s);
    const double T = 1.0 / (rate_hz * double(sub));
    PreviewGains local;
    if (!given || std::abs(given->period_s - T) > 1e-12 * T) local = preview_gains(T, o);
    const PreviewGains& g = (given && std::abs(given->period_s - T) <= 1e-12 * T) ? *given : local;
    const std::size_t N = g.gp.size();
    // The reference on the control grid (linear between frames), padded with its last value so
    // the preview sees past the end of the take.
    const std::size_t M = (n - 1) * sub + 1;
    std::vector<double> rx(M + N), ry(M + N);
    for (std::size_t m = 0; m < M + N; ++m) {
        const std::size_t f = std::min(m / sub, n - 1);
        const double w = f + 1 < n ? double(m - f * sub) / double(sub) : 0.0;
        const Eigen::Vector2d p = f + 1 < n ? Eigen::Vector2d((1 - w) * ref[f] + w * ref[f + 1]) : ref[n - 1];
        rx[m] = p.x(), ry[m] = p.y();
    }
    // Relative to the first reference: the servo with its integral is not translation invariant
    // (G_x(0) + Σ G_p ≠ 0 for a finite preview), so a CoM at rest on a constant reference far from
    // the origin would otherwise start with a jerk.
    const Eigen::Vector2d origin = ref[0];
    for (std::size_t m = 0; m < M + N; ++m) rx[m] -= origin.x(), ry[m] -= origin.y();
    const Eigen::Vector2d c0 = (initial_com ? *initial_com : ref[0]) - origin;
    Eigen::Vector3d x(c0.x(), 0, 0), y(c0.y(), 0, 0);
    double sx = 0.0, sy = 0.0;  // Σ e
    for (std::size_t m = 0; m < M; ++m) {
        if (m % sub == 0) {
            const std::size_t f = m / sub;
            out.com[f] = Eigen::Vector2d(x(0), y(0)) + origin;
            out.velocity[f] = {x(1), y(1)}, out.acceleration[f] = {x(2), y(2)};
            out.zmp[f] = Eigen::Vector2d(g.C * x, g.C * y) + origin;
        }
        sx += g.C * x - rx[m], sy += g.C * y - ry[m];
        double px = 0.0, py = 0.0;
        const double* fx = &rx[m + 1];
        const double* fy = &ry[m + 1];
        for (std::size_t j = 0; j < N; ++j) px += g.gp[j] * fx[j], py += g.gp[j] * fy[j];
        const double ux = -g.gi * sx - g.gx * x - px, uy = -g.gi * sy - g.gx * y - py;
        x = g.A * x + g.B * ux, y = g.A * y + g.B * uy;
    }
    return out;
}

}  // namespace mimic::balance
