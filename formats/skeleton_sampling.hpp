// Sampling assimp animation channels at a tick: the pieces of the skeleton reader that know
// assimp's key layout (aiVectorKey / aiQuatKey arrays sorted by time). Internal to formats/.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <assimp/anim.h>
#include <assimp/matrix4x4.h>
#include <assimp/scene.h>

namespace mimic {

// A similarity transform x' = t + s R x (FBX armatures often carry a uniform scale, e.g. 100).
struct RigidScale {
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
    double scale = 1.0;         // mean of the three axis scales
    bool non_uniform = false;   // axis scales differ by more than 1e-6 relative
};

// One assimp node of a joint's chain, its static transform decomposed once, and its animation
// channel (null when not animated).
struct ChainNode {
    const aiNode* node = nullptr;
    const aiNodeAnim* channel = nullptr;
    RigidScale fixed;
};

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m);

// Splits an affine transform into translation, rotation and scale (columns of the 3x3 part).
RigidScale decompose(const Eigen::Matrix4d& m);

// The product, top-down, of the chain's local transforms at tick t: each node's channel where it
// has keys (linear interpolation of positions and scales, slerp of rotations, exact keys returned
// as stored), else its static transform. With t = NaN only the static transforms (rest pose).
// Scales are kept uniform (the mean); non_uniform is set when one was not.
RigidScale sample_chain(const std::vector<ChainNode>& chain, double t);

// Frame rate from a frame time, rounded to a whole number of Hz when 1/n lies within 5e-7 s of the
// frame time: CMU's ".0083333" (7 decimals) and "0.008333" (6 decimals) both give 120 Hz, while
// 59.94 Hz (0.016683 s) stays 59.94.
double rate_from_frame_time(double frame_time_s);

}  // namespace mimic
