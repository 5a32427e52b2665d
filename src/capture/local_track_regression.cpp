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

// The span a bridge over [first, end) with edge fits over up to `edge_frames` rows reads.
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

// The slope (per frame, forward in time) of the residual at the edge frame on one side of
// [first, end): a least-squares quadratic through the `count` nearest rows on that side (looked for
// within 3 count frames of the edge), differentiated at the edge frame; a line's slope would be
// the slope half the fit's length away from the edge, biased wherever the residual curves. Zero
// with fewer than four rows (three fit any quadratic: noise, not a slope).
Eigen::Vector3d edge_slope(const LocalTracks& t, const Problem& p, const Prediction& y, std::size_t first,
                           std::size_t end, bool before, std::size_t count) {
    const std::size_t n = p.row.size();
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();  // sum phi phi^T, phi = (1, x, x^2)
    Eigen::Matrix3d moment = Eigen::Matrix3d::Zero();  // sum phi r^T
    std::size_t found = 0;
    for (std::size_t step = 0; step < 3 * count && found < count; ++step) {
        if (before ? step >= first : end + step >= n) break;
        const std::size_t f = before ? first - 1 - step : end + step;
        if (!p.row[f]) continue;
        const double x = before ? -double(step) : double(step);  // frames from the edge frame
        const Eigen::Vector3d phi(1.0, x, x * x);
        normal += phi * phi.transpose();
        moment += phi * (t.target.col(Eigen::Index(f)) - y.at(f)).transpose();
        ++found;
    }
    if (found < 4) return Eigen::Vector3d::Zero();
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(normal);
    if (ldlt.info() != Eigen::Success) return Eigen::Vector3d::Zero();
    const Eigen::Vector3d slope = ldlt.solve(moment).row(1).transpose();
    return slope.allFinite() ? slope : Eigen::Vector3d::Zero();
}

// g(t) = t (exp(-t/tau) - exp(-S/tau)) / (1 - exp(-S/tau)): zero at both edges (t = 0 and S),
// slope one at t = 0, decaying over tau frames, so an edge slope fades out instead of being
// extrapolated across a long gap (a cubic Hermite bridge, tau -> infinity, overshoots there).
double decayed_slope_shape(double t, double span, double tau) {
    const double far = std::exp(-span / tau);
    return t * (std::exp(-t / tau) - far) / (1.0 - far);
}

// Weights of the two edge residuals at t frames from the last frame before the gap (span: to the
// first frame after it). offset_decay 0: the straight blend, (1 - t/S, t/S). offset_decay tau > 0:
// the residual as an Ornstein-Uhlenbeck process of correlation exp(-|dt| / tau), bridged by its
// conditional mean given both edges (the kriging weights; Rasmussen & Williams, Gaussian Processes
// for Machine Learning, 2006, eq. 2.19 with the exponential kernel of section 4.2.1):
// w0 = (a - r b) / (1 - r^2), w1 = (b - r a) / (1 - r^2), a = exp(-t/tau), b = exp(-(S-t)/tau),
// r = exp(-S/tau). Both edges are met exactly; in a gap longer than tau the bridge relaxes towards
// the regression's own prediction instead of carrying an edge's offset across the whole gap. As
// tau grows it tends to the straight blend.
Eigen::Vector2d edge_offset_weights(double t, double span, double offset_decay) {
    if (!(offset_decay > 0.0)) return {1.0 - t / span, t / span};
    const double a = std::exp(-t / offset_decay), b = std::exp(-(span - t) / offset_decay);
    const double r = std::exp(-span / offset_decay);
    return Eigen::Vector2d(a - r * b, b - r * a) / (1.0 - r * r);
}

struct EdgeSetting {
    std::size_t frames = 1;  // edge residual: median over this many rows
    double slope_decay = 0.0;  // frames; 0: no slope term (slopes only with the straight blend)
    double offset_decay = 0.0;  // frames; 0: the edge offsets blended straight (edge_offset_weights)
};

// The bridge over [first, end): prediction plus the edge residuals blended in time between the
// last frame before and the first after (straight, or relaxing over offset_decay frames:
// edge_offset_weights), plus (slope_decay > 0, straight blend, both edges measured)
// the difference between each edge's residual slope and the blend's, decaying into the gap
// (decayed_slope_shape): the residual's value and slope are continuous at both edges. Frames
// whose features are missing stay NaN.
Eigen::Matrix3Xd bridge(const LocalTracks& t, const Problem& p, const Prediction& prediction, std::size_t first,
                        std::size_t end, const EdgeSetting& edge, std::size_t slope_frames) {
    Eigen::Matrix3Xd out;
    out.setConstant(3, Eigen::Index(end - first), kNaN);
    const auto r0 = edge_residual(t, p, prediction, first, end, true, edge.frames);
    const auto r1 = edge_residual(t, p, prediction, first, end, false, edge.frames);
    if (!r0 && !r1) return out;
    const double span = double(end - first + 1);  // frames from the last before to the first after
    Eigen::Vector3d a0 = Eigen::Vector3d::Zero(), a1 = Eigen::Vector3d::Zero();
    const bool slopes = edge.slope_decay > 0.0 && edge.offset_decay == 0.0 && r0 && r1;
    if (slopes) {
        const Eigen::Vector3d blend = (*r1 - *r0) / span;
        a0 = edge_slope(t, p, prediction, first, end, true, slope_frames) - blend;
        a1 = edge_slope(t, p, prediction, first, end, false, slope_frames) - blend;
    }
    for (std::size_t f = first; f < end; ++f) {
        const Eigen::Vector3d y = prediction.at(f);
        if (!y.allFinite()) continue;
        Eigen::Vector2d w(r0 ? 1.0 : 0.0, r0 ? 0.0 : 1.0);  // one side only: hold that side's offset
        if (r0 && r1) w = edge_offset_weights(double(f + 1 - first), span, edge.offset_decay);
        Eigen::Vector3d r = w[0] * r0.value_or(Eigen::Vector3d::Zero()) + w[1] * r1.value_or(Eigen::Vector3d::Zero());
        if (slopes) {
            const double t0 = double(f + 1 - first);
            r += decayed_slope_shape(t0, span, edge.slope_decay) * a0 -
                 decayed_slope_shape(span - t0, span, edge.slope_decay) * a1;
        }
        out.col(Eigen::Index(f - first)) = y + r;
    }
    return out;
}

// The squared error of bridge() on one pseudo-gap for every edge setting at once. The bridge's
// residual is a sum of fixed shapes over the gap frames (the two edge weights, and per slope decay
// the two slope shapes) times edge vectors, so with e = y - truth the error sum_f |e_f + sum_j B_j(f) c_j|^2
// expands into |e|^2 + 2 sum_j c_j . (sum_f B_j e_f) + sum_jl G_jl c_j . c_l: the shapes' sums
// and Gram matrix G depend on the gap length only (computed once), the rest is O(length) per
// pseudo-gap and neighbour count instead of per setting.
class EdgeSettingScorer {
public:
    EdgeSettingScorer(std::size_t length, const std::vector<EdgeSetting>& settings, std::size_t slope_frames)
        : length_(length), settings_(settings), slope_frames_(slope_frames), span_(double(length + 1)) {
        for (const EdgeSetting& e : settings) {
            if (std::find(frames_.begin(), frames_.end(), e.frames) == frames_.end()) frames_.push_back(e.frames);
            const Shape key{e.slope_decay, e.offset_decay};
            if (std::find(shapes_of_.begin(), shapes_of_.end(), key) == shapes_of_.end()) shapes_of_.push_back(key);
        }
        for (const auto& [tau, offset_decay] : shapes_of_) {
            Eigen::Matrix<double, 4, Eigen::Dynamic> b(4, Eigen::Index(length));
            for (std::size_t i = 0; i < length; ++i) {
                const double t0 = double(i + 1);
                const auto c = Eigen::Index(i);
                b.block<2, 1>(0, c) = edge_offset_weights(t0, span_, offset_decay);
                const bool slope = tau > 0.0 && offset_decay == 0.0;
                b(2, c) = slope ? decayed_slope_shape(t0, span_, tau) : 0.0;
                b(3, c) = slope ? -decayed_slope_shape(span_ - t0, span_, tau) : 0.0;
            }
            gram_.push_back(b * b.transpose());
            shapes_.push_back(std::move(b));
        }
    }

    // Adds each setting's squared error on the pseudo-gap [first, first + length) to sums[i].
    void add(const LocalTracks& t, const Problem& p, const Prediction& y, std::size_t first, double* sums) const {
        const std::size_t end = first + length_;
        Eigen::Matrix3Xd e(3, Eigen::Index(length_));
        for (std::size_t f = first; f < end; ++f) e.col(Eigen::Index(f - first)) = y.at(f) - t.target.col(Eigen::Index(f));
        const double e2 = e.squaredNorm();
        std::vector<std::optional<Eigen::Vector3d>> r0, r1;
        for (std::size_t k : frames_) {
            r0.push_back(edge_residual(t, p, y, first, end, true, k));
            r1.push_back(edge_residual(t, p, y, first, end, false, k));
        }
        const Eigen::Vector3d v0 = edge_slope(t, p, y, first, end, true, slope_frames_);
        const Eigen::Vector3d v1 = edge_slope(t, p, y, first, end, false, slope_frames_);
        std::vector<Eigen::Matrix<double, 3, 4>> moments;
        for (const auto& b : shapes_) moments.push_back(e * b.transpose());
        for (std::size_t i = 0; i < settings_.size(); ++i) {
            const EdgeSetting& setting = settings_[i];
            const auto fi = std::size_t(std::find(frames_.begin(), frames_.end(), setting.frames) - frames_.begin());
            const auto di = std::size_t(std::find(shapes_of_.begin(), shapes_of_.end(),
                                                  Shape{setting.slope_decay, setting.offset_decay}) -
                                        shapes_of_.begin());
            if (!r0[fi] || !r1[fi]) {  // a one-sided pseudo-gap cannot happen (both edges are rows)
                sums[i] = std::numeric_limits<double>::quiet_NaN();
                continue;
            }
            Eigen::Matrix<double, 3, 4> c;
            c.col(0) = *r0[fi];
            c.col(1) = *r1[fi];
            const Eigen::Vector3d blend = (*r1[fi] - *r0[fi]) / span_;
            const bool slope = setting.slope_decay > 0.0 && setting.offset_decay == 0.0;
            c.col(2) = slope ? Eigen::Vector3d(v0 - blend) : Eigen::Vector3d::Zero();
            c.col(3) = slope ? Eigen::Vector3d(v1 - blend) : Eigen::Vector3d::Zero();
            sums[i] += e2 + 2.0 * (c.array() * moments[di].array()).sum() +
                       (gram_[di].array() * (c.transpose() * c).array()).sum();
        }
    }

private:
    std::size_t length_;
    const std::vector<EdgeSetting>& settings_;
    std::size_t slope_frames_;
    double span_;
    std::vector<std::size_t> frames_;
    using Shape = std::pair<double, double>;  // (slope decay, offset decay)
    std::vector<Shape> shapes_of_;
    std::vector<Eigen::Matrix<double, 4, Eigen::Dynamic>> shapes_;
    std::vector<Eigen::Matrix4d> gram_;
};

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
    std::vector<double> decays;
    for (double tau : options.edge_slope_decay_frames)
        if (tau >= 0.0 && std::isfinite(tau)) decays.push_back(tau);
    if (decays.empty()) decays.push_back(0.0);
    std::vector<std::size_t> edge_counts;
    for (std::size_t e : options.edge_frames) edge_counts.push_back(std::max<std::size_t>(e, 1));
    if (edge_counts.empty()) edge_counts.push_back(1);
    std::vector<EdgeSetting> edges;
    for (std::size_t e : edge_counts) {
        for (double tau : decays) edges.push_back({e, tau, 0.0});
        for (double tau : options.edge_offset_decay_frames)
            if (tau > 0.0 && std::isfinite(tau)) edges.push_back({e, 0.0, tau});
    }
    const std::size_t slope_frames = options.edge_slope_frames;
    std::size_t max_edge = slope_frames;
    for (const EdgeSetting& e : edges) max_edge = std::max(max_edge, e.frames);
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

    // Squared error per (neighbour count, ridge, edge setting) over the folds; one factorisation
    // per fold and ridge serves every count (NestedRidge), one pass over each pseudo-gap every
    // edge setting (EdgeSettingScorer).
    const std::size_t nk = counts.size(), nr = ridges.size(), ne = edges.size();
    std::vector<double> sums(nk * nr * ne, 0.0);
    const EdgeSettingScorer scorer(length, edges, slope_frames);
    for (std::size_t r = 0; r < nr; ++r) {
        for (const Fold& fold : folds) {
            const NestedRidge fit(fold.gram, fold.cross, p.rows - length, ridges[r]);
            for (std::size_t ki = 0; ki < nk; ++ki) {
                if (counts[ki] == 0 && r > 0) continue;  // the mean alone: the ridge does not act
                const Prediction y = predict_span(p, fit.solve(counts[ki]), fold.start, fold.start + length, max_edge);
                scorer.add(tracks, p, y, fold.start, &sums[(ki * nr + r) * ne]);
            }
        }
    }
    double best = std::numeric_limits<double>::infinity();
    const std::size_t samples = folds.size() * length;
    std::size_t scored = 0;
    if (folds.empty()) {  // nothing to choose by: the first setting (the straight bridge by default)
        result.neighbours = counts.front();
        result.ridge = ridges.front();
        result.edge_frames = edges.front().frames;
        result.edge_slope_decay_frames = edges.front().slope_decay;
        result.edge_offset_decay_frames = edges.front().offset_decay;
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
                    result.edge_frames = edges[e].frames;
                    result.edge_slope_decay_frames = edges[e].slope_decay;
                    result.edge_offset_decay_frames = edges[e].offset_decay;
                    scored = samples;
                }
            }
        }
    }
    result.validation_rms_m = scored > 0 ? std::sqrt(best) : 0.0;
    result.validation_gaps = folds.size();
    const Eigen::MatrixXd w = solve(p.gram, p.cross, p.rows, result.neighbours, result.ridge);
    const EdgeSetting chosen{result.edge_frames, result.edge_slope_decay_frames, result.edge_offset_decay_frames};
    result.fill = bridge(tracks, p, predict_span(p, w, first, end, max_edge), first, end, chosen, slope_frames);
    return result;
}

}  // namespace mimic::capture
