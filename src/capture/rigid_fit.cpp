#include "rigid_fit.hpp"

#include <Eigen/SVD>
#include <cmath>

namespace mimic::capture {

namespace {

// R minimising sum w |R (p - c_p) - (q - c_q)|^2, from H = sum w (p - c_p)(q - c_q)^T = U S V^T:
// R = V diag(1, 1, det(V U^T)) U^T (Arun et al. 1987).
Eigen::Matrix3d rotation_of(const Eigen::Matrix3d& H) {
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Matrix3d& U = svd.matrixU();
    const Eigen::Matrix3d& V = svd.matrixV();
    const Eigen::Vector3d d(1.0, 1.0, (V * U.transpose()).determinant() < 0.0 ? -1.0 : 1.0);
    return V * d.asDiagonal() * U.transpose();
}

RigidFit finish(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to, const Eigen::Matrix3d& R,
                const Eigen::Vector3d& c_from, const Eigen::Vector3d& c_to) {
    RigidFit fit;
    fit.transform.linear() = R;
    fit.transform.translation() = c_to - R * c_from;
    fit.rms_m = std::sqrt(((fit.transform * from) - to).colwise().squaredNorm().mean());
    return fit;
}

}  // namespace

RigidFit fit_rigid(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to) {
    if (from.cols() == 0) return {};
    const Eigen::Vector3d c_from = from.rowwise().mean();
    const Eigen::Vector3d c_to = to.rowwise().mean();
    const Eigen::Matrix3d R = from.cols() >= 3 ? rotation_of((from.colwise() - c_from) * (to.colwise() - c_to).transpose())
                                               : Eigen::Matrix3d::Identity();
    return finish(from, to, R, c_from, c_to);
}

RigidFit fit_rigid(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to, const Eigen::VectorXd& weights) {
    if (from.cols() == 0) return {};
    const double total = weights.sum();
    const Eigen::Vector3d c_from = from * weights / total;
    const Eigen::Vector3d c_to = to * weights / total;
    const Eigen::Matrix3d R =
        from.cols() >= 3 ? rotation_of((from.colwise() - c_from) * weights.asDiagonal() * (to.colwise() - c_to).transpose())
                         : Eigen::Matrix3d::Identity();
    return finish(from, to, R, c_from, c_to);
}

}  // namespace mimic::capture
