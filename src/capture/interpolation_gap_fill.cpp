#include "interpolation_gap_fill.hpp"

#include <vector>

#include "gap_runs.hpp"

namespace mimic::capture {

std::size_t linear_fill_marker(MarkerTake& take, std::size_t marker, const InterpolationGapFillOptions& options) {
    const std::size_t max_gap = frames_for(options.max_gap_s, take.rate_hz());
    std::size_t filled = 0;
    for (const auto& g : find_gaps(take, marker)) {
        if (!g.interior() || g.count > max_gap) continue;
        const Eigen::Vector3d p0 = take.at(g.first - 1, marker);
        const Eigen::Vector3d p1 = take.at(g.end(), marker);
        for (std::size_t k = 1; k <= g.count; ++k) {
            const double w = double(k) / double(g.count + 1);
            take.at(g.first + k - 1, marker) = (1.0 - w) * p0 + w * p1;
            take.mark_filled(g.first + k - 1, marker);
            ++filled;
        }
    }
    return filled;
}

namespace {

// Natural cubic spline through knots (t[i], y.row(i)), evaluated at the missing frames between
// them. y has one column per axis: the tridiagonal matrix depends on the knots only, so the
// three axes share one elimination.
std::size_t fill_segment_with_spline(MarkerTake& take, std::size_t marker, const std::vector<double>& t,
                                     const Eigen::MatrixX3d& y) {
    const std::size_t n = t.size();
    if (n < 2) return 0;
    // M: curvature (second derivative) at each knot, M[0] = M[n-1] = 0 (natural end conditions).
    Eigen::MatrixX3d M = Eigen::MatrixX3d::Zero(Eigen::Index(n), 3);
    if (n > 2) {
        // Row i (1..n-2): h[i-1] M[i-1] + 2 (h[i-1] + h[i]) M[i] + h[i] M[i+1] = 6 (slope[i] - slope[i-1]).
        const std::size_t m = n - 2;
        std::vector<double> diag(m), upper(m);
        Eigen::MatrixX3d rhs(Eigen::Index(m), 3);
        for (std::size_t i = 1; i + 1 < n; ++i) {
            const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
            diag[i - 1] = 2.0 * (h0 + h1);
            upper[i - 1] = h1;
            rhs.row(Eigen::Index(i - 1)) =
                6.0 * ((y.row(Eigen::Index(i + 1)) - y.row(Eigen::Index(i))) / h1 -
                       (y.row(Eigen::Index(i)) - y.row(Eigen::Index(i - 1))) / h0);
        }
        // Thomas algorithm; the sub-diagonal of row i is h[i-1] = upper[i-1] (symmetric matrix).
        for (std::size_t i = 1; i < m; ++i) {
            const double w = upper[i - 1] / diag[i - 1];
            diag[i] -= w * upper[i - 1];
            rhs.row(Eigen::Index(i)) -= w * rhs.row(Eigen::Index(i - 1));
        }
        M.row(Eigen::Index(m)) = rhs.row(Eigen::Index(m - 1)) / diag[m - 1];
        for (std::size_t i = m - 1; i-- > 0;)
            M.row(Eigen::Index(i + 1)) = (rhs.row(Eigen::Index(i)) - upper[i] * M.row(Eigen::Index(i + 2))) / diag[i];
    }
    std::size_t filled = 0;
    for (std::size_t i = 0; i + 1 < n; ++i) {
        const double h = t[i + 1] - t[i];
        const auto I = Eigen::Index(i), J = Eigen::Index(i + 1);
        for (std::size_t f = std::size_t(t[i]) + 1; f < std::size_t(t[i + 1]); ++f) {
            const double a = t[i + 1] - double(f), b = double(f) - t[i];
            const Eigen::RowVector3d s = M.row(I) * (a * a * a / (6.0 * h)) + M.row(J) * (b * b * b / (6.0 * h)) +
                                         (y.row(I) / h - M.row(I) * h / 6.0) * a +
                                         (y.row(J) / h - M.row(J) * h / 6.0) * b;
            take.at(f, marker) = s.transpose();
            take.mark_filled(f, marker);
            ++filled;
        }
    }
    return filled;
}

}  // namespace

std::size_t cubic_spline_fill_marker(MarkerTake& take, std::size_t marker, const InterpolationGapFillOptions& options) {
    const auto gaps = find_gaps(take, marker);
    if (gaps.empty()) return 0;
    const std::size_t max_gap = frames_for(options.max_gap_s, take.rate_hz());
    std::vector<double> t;
    std::vector<Eigen::RowVector3d> ys;
    std::size_t filled = 0;
    auto flush = [&] {
        Eigen::MatrixX3d y(Eigen::Index(ys.size()), 3);
        for (std::size_t i = 0; i < ys.size(); ++i) y.row(Eigen::Index(i)) = ys[i];
        filled += fill_segment_with_spline(take, marker, t, y);
        t.clear();
        ys.clear();
    };
    // Knots: the visible frames, in segments split at gaps longer than max_gap. The fill is
    // written after each segment is solved, and only between its knots, so later reads of
    // visibility are unaffected.
    std::size_t next_gap = 0;
    for (std::size_t f = 0; f < take.frame_count(); ++f) {
        if (next_gap < gaps.size() && f == gaps[next_gap].first) {
            const GapRun& g = gaps[next_gap++];
            if (g.interior() && g.count > max_gap) flush();
            f = g.end() - 1;
            continue;
        }
        t.push_back(double(f));
        ys.push_back(take.at(f, marker).transpose());
    }
    flush();
    return filled;
}

std::size_t linear_fill(MarkerTake& take, const InterpolationGapFillOptions& options) {
    std::size_t filled = 0;
    for (std::size_t m = 0; m < take.marker_count(); ++m) filled += linear_fill_marker(take, m, options);
    return filled;
}

std::size_t cubic_spline_fill(MarkerTake& take, const InterpolationGapFillOptions& options) {
    std::size_t filled = 0;
    for (std::size_t m = 0; m < take.marker_count(); ++m) filled += cubic_spline_fill_marker(take, m, options);
    return filled;
}

}  // namespace mimic::capture
