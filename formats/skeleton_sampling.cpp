#include "skeleton_sampling.hpp"

#include <algorithm>
#include <cmath>

namespace mimic {
namespace {

// Index of the last key at or before t (0 when t precedes every key).
template <class Key>
unsigned key_before(const Key* keys, unsigned n, double t) {
    const Key* it = std::upper_bound(keys, keys + n, t, [](double x, const Key& k) { return x < k.mTime; });
    return it == keys ? 0u : unsigned(it - keys - 1);
}

Eigen::Vector3d vec(const aiVector3D& v) { return {double(v.x), double(v.y), double(v.z)}; }
Eigen::Quaterniond quat(const aiQuaternion& q) { return Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized(); }

Eigen::Vector3d sample(const aiVectorKey* keys, unsigned n, double t) {
    const unsigned i = key_before(keys, n, t);
    if (i + 1 >= n || keys[i].mTime >= t) return vec(keys[i].mValue);
    const double span = keys[i + 1].mTime - keys[i].mTime;
    const double a = span > 0 ? (t - keys[i].mTime) / span : 0.0;
    return (1 - a) * vec(keys[i].mValue) + a * vec(keys[i + 1].mValue);
}

Eigen::Quaterniond sample(const aiQuatKey* keys, unsigned n, double t) {
    const unsigned i = key_before(keys, n, t);
    if (i + 1 >= n || keys[i].mTime >= t) return quat(keys[i].mValue);
    const double span = keys[i + 1].mTime - keys[i].mTime;
    const double a = span > 0 ? (t - keys[i].mTime) / span : 0.0;
    return quat(keys[i].mValue).slerp(a, quat(keys[i + 1].mValue));
}

}  // namespace

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
    Eigen::Matrix4d e;
    e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
    return e;
}

RigidScale decompose(const Eigen::Matrix4d& m) {
    RigidScale r;
    r.translation = m.block<3, 1>(0, 3);
    Eigen::Matrix3d l = m.block<3, 3>(0, 0);
    const Eigen::Vector3d s = l.colwise().norm();
    r.scale = s.mean();
    r.non_uniform = (s.maxCoeff() - s.minCoeff()) > 1e-6 * s.maxCoeff();
    if (s.minCoeff() > 0 && std::isfinite(s.sum())) {
        l = l * s.cwiseInverse().asDiagonal();
        r.rotation = Eigen::Quaterniond(l).normalized();
    } else {
        r.scale = 1.0;
    }
    if (!std::isfinite(r.scale)) r.scale = 1.0;
    return r;
}

RigidScale sample_chain(const std::vector<ChainNode>& chain, double t) {
    RigidScale out;
    for (const ChainNode& c : chain) {
        const RigidScale& fixed = c.fixed;
        const aiNodeAnim* ch = std::isnan(t) ? nullptr : c.channel;
        const Eigen::Vector3d translation =
            ch && ch->mNumPositionKeys ? sample(ch->mPositionKeys, ch->mNumPositionKeys, t) : fixed.translation;
        const Eigen::Quaterniond rotation =
            ch && ch->mNumRotationKeys ? sample(ch->mRotationKeys, ch->mNumRotationKeys, t) : fixed.rotation;
        double scale = fixed.scale;
        bool non_uniform = fixed.non_uniform;
        if (ch && ch->mNumScalingKeys) {
            const Eigen::Vector3d s = sample(ch->mScalingKeys, ch->mNumScalingKeys, t);
            scale = s.mean();
            non_uniform = (s.maxCoeff() - s.minCoeff()) > 1e-6 * s.cwiseAbs().maxCoeff();
        }
        out.translation += out.scale * (out.rotation * translation);
        out.rotation = out.rotation * rotation;
        out.scale *= scale;
        out.non_uniform = out.non_uniform || non_uniform;
    }
    return out;
}

double rate_from_frame_time(double frame_time_s) {
    const double rate = 1.0 / frame_time_s;
    const double whole = std::round(rate);
    if (whole >= 1.0 && std::abs(1.0 / whole - frame_time_s) <= 5e-7) return whole;
    return rate;
}

}  // namespace mimic
