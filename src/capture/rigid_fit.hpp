// Least-squares rigid transform between two sets of corresponding points (Kabsch, Acta Cryst. A32,
// 1976; Arun, Huang & Blostein, IEEE PAMI 9(5), 1987: SVD of the cross-covariance with the
// reflection fix).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mimic::capture {

struct RigidFit {
    Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();  // maps `from` onto `to`
    double rms_m = 0.0;                                            // residual of the points (unweighted)
};

// from, to: 3 x n with n >= 3 non-collinear points (n < 3 gives the identity rotation and the
// centroid shift).
RigidFit fit_rigid(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to);
// Weighted: minimises sum w_i |R p_i + t - q_i|^2 (weights > 0): the weighted centroids and the
// weighted cross-covariance in the same SVD (Arun et al. 1987, section III with weights).
RigidFit fit_rigid(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to, const Eigen::VectorXd& weights);

}  // namespace mimic::capture
