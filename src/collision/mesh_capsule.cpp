#include "src/collision/mesh_capsule.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <assimp/Importer.hpp>
#include <assimp/scene.h>

#include "formats/format_error.hpp"

namespace mimic::collision {

CapsuleFit fit_capsule(const std::vector<Eigen::Vector3d>& points) {
    if (points.empty()) throw std::invalid_argument("fit_capsule: no points");
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : points) {
        if (!p.allFinite()) throw std::invalid_argument("fit_capsule: non-finite point");
        mean += p;
    }
    mean /= static_cast<double>(points.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const Eigen::Vector3d& p : points) cov += (p - mean) * (p - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    // Eigenvalues ascending: column 2 is the principal axis, 0 and 1 span the cross-section.
    const Eigen::Matrix3d basis = eig.eigenvectors();
    const Eigen::Vector3d axis = basis.col(2).normalized();
    const Eigen::Vector3d u = basis.col(0).normalized(), v = axis.cross(u).normalized();

    // Centre line through the middle of the cross-section extent.
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const Eigen::Vector3d& p : points) {
        const Eigen::Vector2d c((p - mean).dot(u), (p - mean).dot(v));
        lo = lo.cwiseMin(c);
        hi = hi.cwiseMax(c);
    }
    const Eigen::Vector2d mid = 0.5 * (lo + hi);
    const Eigen::Vector3d line_point = mean + mid.x() * u + mid.y() * v;
    double r2 = 0.0;
    for (const Eigen::Vector3d& p : points) {
        const Eigen::Vector3d d = p - line_point;
        const double t = d.dot(axis);
        r2 = std::max(r2, (d - t * axis).squaredNorm());
    }
    // Segment [t0, t1] along the axis: t1 >= t - sqrt(r^2 - rho^2) for every vertex, t0 <= t + sqrt(...).
    double t0 = std::numeric_limits<double>::infinity(), t1 = -t0;
    for (const Eigen::Vector3d& p : points) {
        const Eigen::Vector3d d = p - line_point;
        const double t = d.dot(axis);
        const double cap = std::sqrt(std::max(0.0, r2 - (d - t * axis).squaredNorm()));
        t1 = std::max(t1, t - cap);
        t0 = std::min(t0, t + cap);
    }
    CapsuleFit fit;
    fit.axis = axis;
    fit.radius = std::sqrt(r2);
    if (t0 <= t1) {
        fit.centre = line_point + 0.5 * (t0 + t1) * axis;
        fit.half_length = 0.5 * (t1 - t0);
    } else {
        // A squat cloud: every vertex is covered by the ball at the midpoint of [t1, t0] already.
        fit.centre = line_point + 0.5 * (t0 + t1) * axis;
        fit.half_length = 0.0;
        double rr = 0.0;
        for (const Eigen::Vector3d& p : points) rr = std::max(rr, (p - fit.centre).squaredNorm());
        fit.radius = std::sqrt(rr);
    }
    return fit;
}

BoxFit fit_box(const std::vector<Eigen::Vector3d>& points) {
    if (points.empty()) throw std::invalid_argument("fit_box: no points");
    Eigen::Vector3d lo = points.front(), hi = points.front();
    for (const Eigen::Vector3d& p : points) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    BoxFit fit;
    fit.centre = 0.5 * (lo + hi);
    fit.half_extents = 0.5 * (hi - lo);
    return fit;
}

bool BoxFit::is_plate() const {
    Eigen::Vector3d e = half_extents;
    std::sort(e.data(), e.data() + 3);
    return e[0] < 0.5 * e[1];
}

namespace {

void collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, const Eigen::Vector3d& scale,
             std::vector<Eigen::Vector3d>& out) {
    const aiMatrix4x4 m = parent * node.mTransformation;
    for (unsigned k = 0; k < node.mNumMeshes; ++k) {
        if (node.mMeshes[k] >= scene.mNumMeshes) continue;
        const aiMesh& mesh = *scene.mMeshes[node.mMeshes[k]];
        for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
            const aiVector3D p = m * mesh.mVertices[i];
            out.emplace_back(scale.x() * p.x, scale.y() * p.y, scale.z() * p.z);
        }
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c) collect(scene, *node.mChildren[c], m, scale, out);
}

}  // namespace

std::vector<Eigen::Vector3d> load_mesh_vertices(const std::string& path, const Eigen::Vector3d& scale) {
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(path, 0);
    if (!scene || !scene->mRootNode) {
        const std::string why = importer.GetErrorString();
        throw FormatError(path, "cannot read mesh" + (why.empty() ? std::string() : ": " + why));
    }
    std::vector<Eigen::Vector3d> vertices;
    collect(*scene, *scene->mRootNode, aiMatrix4x4(), scale, vertices);
    if (vertices.empty()) throw FormatError(path, "mesh has no vertex");
    for (const Eigen::Vector3d& p : vertices)
        if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 1e4) throw FormatError(path, "mesh has a non-finite or huge vertex");
    return vertices;
}

}  // namespace mimic::collision
