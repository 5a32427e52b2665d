#include "src/balance/cart_table_exact.hpp"

#include <stdexcept>

namespace mimic::balance {

std::vector<double> cart_table_exact_axis(const std::vector<double>& p, double T, double zc, double g) {
    if (!(T > 0.0)) throw std::invalid_argument("cart_table_exact: the period must be positive");
    const std::size_t n = p.size();
    std::vector<double> c(p);
    if (n < 3) return c;
    // Thomas algorithm on rows 1 .. n-2: -k c_{i-1} + (1 + 2k) c_i - k c_{i+1} = p_i, the known
    // ends moved to the right-hand side.
    const double k = zc / (g * T * T), diag = 1.0 + 2.0 * k;
    const std::size_t m = n - 2;
    std::vector<double> cp(m), dp(m);
    for (std::size_t r = 0; r < m; ++r) {
        double rhs = p[r + 1];
        if (r == 0) rhs += k * p[0];
        if (r == m - 1) rhs += k * p[n - 1];
        const double denom = r == 0 ? diag : diag + k * cp[r - 1];  // diag - (-k) cp
        cp[r] = -k / denom;
        dp[r] = (r == 0 ? rhs : rhs + k * dp[r - 1]) / denom;
    }
    c[m] = dp[m - 1];
    for (std::size_t r = m - 1; r-- > 0;) c[r + 1] = dp[r] - cp[r] * c[r + 2];
    return c;
}

ComTrajectory cart_table_exact(const std::vector<Eigen::Vector2d>& ref, double rate_hz, double zc, double g) {
    if (!(rate_hz > 0.0)) throw std::invalid_argument("cart_table_exact: rate must be positive");
    const std::size_t n = ref.size();
    ComTrajectory out;
    out.com.resize(n), out.velocity.resize(n), out.acceleration.resize(n), out.zmp.resize(n);
    const double T = 1.0 / rate_hz;
    for (int axis = 0; axis < 2; ++axis) {
        std::vector<double> p(n);
        for (std::size_t i = 0; i < n; ++i) p[i] = ref[i](axis);
        const std::vector<double> c = cart_table_exact_axis(p, T, zc, g);
        for (std::size_t i = 0; i < n; ++i) {
            double v = 0.0, a = 0.0;
            if (n >= 3) {
                const std::size_t j = i == 0 ? 1 : i == n - 1 ? n - 2 : i;  // one-sided at the ends
                a = (c[j + 1] - 2.0 * c[j] + c[j - 1]) / (T * T);
                v = i == 0 ? (c[1] - c[0]) / T : i == n - 1 ? (c[n - 1] - c[n - 2]) / T : (c[i + 1] - c[i - 1]) / (2 * T);
            }
            out.com[i](axis) = c[i], out.velocity[i](axis) = v, out.acceleration[i](axis) = a;
            out.zmp[i](axis) = c[i] - zc / g * a;
        }
    }
    return out;
}

}  // namespace mimic::balance
