#include "rigid_fit.hpp"

#include <Eigen/SVD>
#include <cmath>

namespace mimic::capture {

RigidFit fit_rigid(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to) {
    RigidFit fit;
    const Eigen::Index n = from.cols();
    if (n == 0) return fit;
    const Eigen::Vector3d c_from = from.rowwise().mean();
    const Eigen::Vector3d c_to = to.rowwise().mean();
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    if (n >= 3) {
        // H = sum (p - c_p)(q - c_q)^T = U S V^T; R = V diag(1, 1, det(V U^T)) U^T (Arun et al. 1987).
        const Eigen::Matrix3d H = (from.colwise() - c_from) * (to.colwise() - c_to).transpose();
        Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
        const Eigen::Matrix3d& U = svd.matrixU();
        const Eigen::Matrix3d& V = svd.matrixV();
        Eigen::Vector3d d(1.0, 1.0, (V * U.transpose()).determinant() < 0.0 ? -1.0 : 1.0);
        R = V * d.asDiagonal() * U.transpose();
    }
    fit.transform.linear() = R;
    fit.transform.translation() = c_to - R * c_from;
    fit.rms_m = std::sqrt(((fit.transform * from) - to).colwise().squaredNorm().mean());
    return fit;
}

}  // namespace mimic::capture
