#include "local_track_regression.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace mimic::capture {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The regression problem of one window: per frame the feature column z = [1, standardised
// neighbour coordinates] (NaN where a neighbour is missing) and the normal equations over the
// rows where the target and every feature are measured.
struct Problem {
    Eigen::MatrixXd z;                 // dims x frames
    std::vector<unsigned char> row;    // target and features measured
    std::vector<std::size_t> prefix;   // prefix[f] = rows before frame f
    Eigen::MatrixXd gram;              // sum z z^T over the rows
    Eigen::MatrixXd cross;             // sum z y^T over the rows (dims x 3)
    std::size_t rows = 0;
};

Problem make_problem(const LocalTracks& t, std::size_t neighbours) {
    const auto n = std::size_t(t.target.cols());
    const auto dims = Eigen::Index(1 + 3 * neighbours);
    Problem p;
    p.z.setConstant(dims, Eigen::Index(n), kNaN);
    for (std::size_t f = 0; f < n; ++f) {
        p.z(0, Eigen::Index(f)) = 1.0;
        for (std::size_t k = 0; k < neighbours; ++k)
            p.z.block<3, 1>(Eigen::Index(1 + 3 * k), Eigen::Index(f)) = t.neighbours[k].col(Eigen::Index(f));
    }
    p.row.assign(n, 0);
    p.prefix.assign(n + 1, 0);
    for (std::size_t f = 0; f < n; ++f) {
        p.row[f] = t.target.col(Eigen::Index(f)).allFinite() && p.z.col(Eigen::Index(f)).allFinite();
        p.prefix[f + 1] = p.prefix[f] + p.row[f];
    }
    p.rows = p.prefix[n];
    // Standardise each coordinate over the rows, so one ridge weight suits neighbours that move by
    // millimetres and by decimetres alike.
    for (Eigen::Index d = 1; d < dims; ++d) {
        double mean = 0.0, m2 = 0.0;
        std::size_t count = 0;
        for (std::size_t f = 0; f < n; ++f) {
            if (!p.row[f]) continue;
            const double v = p.z(d, Eigen::Index(f));
            ++count;
            const double delta = v - mean;
            mean += delta / double(count);
            m2 += delta * (v - mean);
        }
        const double sd = count > 1 ? std::sqrt(m2 / double(count - 1)) : 0.0;
        const double scale = std::max(sd, 1e-6);  // a still neighbour: 1 um, not a division by zero
        p.z.row(d) = (p.z.row(d).array() - mean) / scale;
    }
    p.gram.setZero(dims, dims);
    p.cross.setZero(dims, 3);
    for (std::size_t f = 0; f < n; ++f) {
        if (!p.row[f]) continue;
        const auto z = p.z.col(Eigen::Index(f));
        p.gram.selfadjointView<Eigen::Lower>().rankUpdate(z);
        p.cross += z * t.target.col(Eigen::Index(f)).transpose();
    }
    p.gram.triangularView<Eigen::StrictlyUpper>() = p.gram.transpose();
    return p;
}

// Ridge solution with the first `neighbours` features: W (dims x 3), y ~ W^T z.
Eigen::MatrixXd solve(const Eigen::MatrixXd& gram, const Eigen::MatrixXd& cross, std::size_t rows,
                      std::size_t neighbours, double ridge) {
    const auto dims = Eigen::Index(1 + 3 * neighbours);
    Eigen::MatrixXd a = gram.topLeftCorner(dims, dims);
    a.diagonal().tail(dims - 1).array() += ridge * double(rows);
    return a.ldlt().solve(cross.topRows(dims));
}

// Ridge solutions for every leading feature count from one factorisation: the features are nested
// (the first k neighbours), and the Cholesky factor of a leading principal block is the leading
// block of the full factor, so one LLT serves every neighbour count (Golub & Van Loan, Matrix
// Computations, 4th ed., section 4.2). Falls back to a pivoted LDLT per count if the matrix is not
// positive definite (a zero ridge on collinear neighbours).
class NestedRidge {
public:
    NestedRidge(const Eigen::MatrixXd& gram, const Eigen::MatrixXd& cross, std::size_t rows, double ridge)
        : gram_(gram), cross_(cross), rows_(rows), ridge_(ridge) {
        Eigen::MatrixXd a = gram;
        a.diagonal().tail(a.rows() - 1).array() += ridge * double(rows);
        llt_.compute(a);
        ok_ = llt_.info() == Eigen::Success;
    }
    Eigen::MatrixXd solve(std::size_t neighbours) const {
        if (!ok_) return capture::solve(gram_, cross_, rows_, neighbours, ridge_);
        const auto dims = Eigen::Index(1 + 3 * neighbours);
        const auto l = llt_.matrixLLT().topLeftCorner(dims, dims).triangularView<Eigen::Lower>();
        Eigen::MatrixXd w = l.solve(cross_.topRows(dims));
        l.transpose().solveInPlace(w);
        return w;
    }

private:
    const Eigen::MatrixXd& gram_;
    const Eigen::MatrixXd& cross_;
    std::size_t rows_;
    double ridge_;
    Eigen::LLT<Eigen::MatrixXd> llt_;
    bool ok_ = false;
};

// The map's prediction over frames [lo, lo + y.cols()): one product for the whole span, which
// every edge setting then reuses.
struct Prediction {
    Eigen::Matrix3Xd y;
    std::size_t lo = 0;
    Eigen::Vector3d at(std::size_t f) const { return y.col(Eigen::Index(f - lo)); }
};

// The span a bridge over [first, end) with edge medians over up to `edge_frames` reads.
Prediction predict_span(const Problem& p, const Eigen::MatrixXd& w, std::size_t first, std::size_t end,
                        std::size_t edge_frames) {
    Prediction out;
    out.lo = first > 3 * edge_frames ? first - 3 * edge_frames : 0;
    const std::size_t hi = std::min(p.row.size(), end + 3 * edge_frames);
    out.y = w.transpose() * p.z.block(0, Eigen::Index(out.lo), w.rows(), Eigen::Index(hi - out.lo));
    return out;
}

// The edge residual (target - prediction) on one side of [first, end): the median, per coordinate,
// over the `count` nearest rows on that side, looked for within 3 count frames of the edge.
std::optional<Eigen::Vector3d> edge_residual(const LocalTracks& t, const Problem& p, const Prediction& y,
                                             std::size_t first, std::size_t end, bool before, std::size_t count) {
    const std::size_t n = p.row.size();
    Eigen::Matrix3Xd r(3, Eigen::Index(count));
    Eigen::Index found = 0;
    for (std::size_t step = 0; step < 3 * count && std::size_t(found) < count; ++step) {
        if (before ? step >= first : end + step >= n) break;
        const std::size_t f = before ? first - 1 - step : end + step;
        if (!p.row[f]) continue;
        r.col(found++) = t.target.col(Eigen::Index(f)) - y.at(f);
    }
    if (found == 0) return std::nullopt;
    Eigen::Vector3d median;
    for (int a = 0; a < 3; ++a) {
        Eigen::RowVectorXd v = r.row(a).head(found);
        std::nth_element(v.begin(), v.begin() + found / 2, v.end());
        median[a] = v[found / 2];
    }
    return median;
}

// The bridge over [first, end): prediction plus the edge residuals blended linearly in time
// between the last frame before and the first after. Frames whose features are missing stay NaN.
Eigen::Matrix3Xd bridge(const LocalTracks& t, const Problem& p, const Prediction& prediction, std::size_t first,
                        std::size_t end, std::size_t edge_frames) {
    Eigen::Matrix3Xd out;
    out.setConstant(3, Eigen::Index(end - first), kNaN);
    const auto r0 = edge_residual(t, p, prediction, first, end, true, edge_frames);
    const auto r1 = edge_residual(t, p, prediction, first, end, false, edge_frames);
    if (!r0 && !r1) return out;
    for (std::size_t f = first; f < end; ++f) {
        const Eigen::Vector3d y = prediction.at(f);
        if (!y.allFinite()) continue;
        double s = r0 ? 0.0 : 1.0;  // weight of the far edge
        if (r0 && r1) s = double(f + 1 - first) / double(end - first + 1);
        out.col(Eigen::Index(f - first)) = y + (1.0 - s) * r0.value_or(Eigen::Vector3d::Zero()) +
                                           s * r1.value_or(Eigen::Vector3d::Zero());
    }
    return out;
}

// Starts s of pseudo-gaps [s, s + length) whose frames and both edges are rows, spread evenly.
std::vector<std::size_t> validation_starts(const Problem& p, std::size_t length, std::size_t wanted) {
    const std::size_t n = p.row.size();
    std::vector<std::size_t> candidates;
    for (std::size_t s = 1; s + length < n; ++s)
        if (p.prefix[s + length + 1] - p.prefix[s - 1] == length + 2) candidates.push_back(s);
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < wanted && !candidates.empty(); ++i) {
        const std::size_t s = candidates[(2 * i + 1) * candidates.size() / (2 * wanted)];
        if (out.empty() || out.back() != s) out.push_back(s);
    }
    return out;
}

}  // namespace

LocalTrackBridge bridge_local_track_by_regression(const LocalTracks& tracks, std::size_t first, std::size_t end,
                                                  const LocalTrackRegressionOptions& options) {
    LocalTrackBridge result;
    const auto n = std::size_t(tracks.target.cols());
    end = std::min(end, n);
    first = std::min(first, end);
    std::vector<std::size_t> counts;
    for (std::size_t k : options.neighbour_counts)
        if (k <= tracks.neighbours.size()) counts.push_back(k);
    if (counts.empty()) counts.push_back(0);
    std::sort(counts.begin(), counts.end());
    counts.erase(std::unique(counts.begin(), counts.end()), counts.end());
    std::vector<std::size_t> edges;
    for (std::size_t e : options.edge_frames) edges.push_back(std::max<std::size_t>(e, 1));
    if (edges.empty()) edges.push_back(1);
    const std::size_t max_edge = *std::max_element(edges.begin(), edges.end());
    std::vector<double> ridges = options.ridge;
    if (ridges.empty()) ridges.push_back(0.0);

    const Problem p = make_problem(tracks, counts.back());
    // Pseudo-gaps as long as the gap, shorter where the training frames leave no room.
    std::size_t length = end - first;
    std::vector<std::size_t> starts = validation_starts(p, length, options.validation_gaps);
    while (starts.empty() && length > 2) {
        length = length * 3 / 4;
        starts = validation_starts(p, length, options.validation_gaps);
    }
    struct Fold {
        std::size_t start;
        Eigen::MatrixXd gram, cross;
    };
    std::vector<Fold> folds;
    for (std::size_t s : starts) {
        // The block's contribution in one product each (not a rank-1 update per frame).
        Fold fold{s, p.gram, p.cross};
        const auto z = p.z.middleCols(Eigen::Index(s), Eigen::Index(length));
        fold.gram.noalias() -= z * z.transpose();
        fold.cross.noalias() -= z * tracks.target.middleCols(Eigen::Index(s), Eigen::Index(length)).transpose();
        folds.push_back(std::move(fold));
    }

    // Squared error per (neighbour count, ridge, edge count) over the folds; one factorisation
    // per fold and ridge serves every count (NestedRidge).
    const std::size_t nk = counts.size(), nr = ridges.size(), ne = edges.size();
    std::vector<double> sums(nk * nr * ne, 0.0);
    for (std::size_t r = 0; r < nr; ++r) {
        for (const Fold& fold : folds) {
            const NestedRidge fit(fold.gram, fold.cross, p.rows - length, ridges[r]);
            const auto truth = tracks.target.middleCols(Eigen::Index(fold.start), Eigen::Index(length));
            for (std::size_t ki = 0; ki < nk; ++ki) {
                if (counts[ki] == 0 && r > 0) continue;  // the mean alone: the ridge does not act
                const Prediction y = predict_span(p, fit.solve(counts[ki]), fold.start, fold.start + length, max_edge);
                for (std::size_t e = 0; e < ne; ++e)
                    sums[(ki * nr + r) * ne + e] +=
                        (bridge(tracks, p, y, fold.start, fold.start + length, edges[e]) - truth)
                            .colwise()
                            .squaredNorm()
                            .sum();
            }
        }
    }
    double best = std::numeric_limits<double>::infinity();
    const std::size_t samples = folds.size() * length;
    std::size_t scored = 0;
    if (folds.empty()) {  // nothing to choose by: the first setting (the straight bridge by default)
        result.neighbours = counts.front();
        result.ridge = ridges.front();
        result.edge_frames = edges.front();
    }
    for (std::size_t ki = 0; ki < nk && !folds.empty(); ++ki) {
        for (std::size_t r = 0; r < nr; ++r) {
            if (counts[ki] == 0 && r > 0) break;
            for (std::size_t e = 0; e < ne; ++e) {
                const double score = sums[(ki * nr + r) * ne + e] / double(samples);
                if (std::isfinite(score) && score < best) {
                    best = score;
                    result.neighbours = counts[ki];
                    result.ridge = ridges[r];
                    result.edge_frames = edges[e];
                    scored = samples;
                }
            }
        }
    }
    result.validation_rms_m = scored > 0 ? std::sqrt(best) : 0.0;
    result.validation_gaps = folds.size();
    const Eigen::MatrixXd w = solve(p.gram, p.cross, p.rows, result.neighbours, result.ridge);
    result.fill = bridge(tracks, p, predict_span(p, w, first, end, result.edge_frames), first, end, result.edge_frames);
    return result;
}

}  // namespace mimic::capture
