// CollisionModel: the convex proxies of every link of a RobotModel, built once from the URDF
// <collision> elements kept in RobotModel::collisions.
//
// box, sphere: as they are; cylinder: an exact flat-ended cylinder (tested by GJK/EPA);
// mesh: a capsule covering every vertex (mesh_capsule.hpp). A mesh that is missing or unreadable is
// a warning naming the link, and that geometry gets no proxy; the rest of the robot is still checked.
#pragma once

#include <string>
#include <vector>

#include "src/collision/convex_shape.hpp"
#include "src/robot/robot_model.hpp"

namespace mimic::collision {

struct LinkShape {
    int link = 0;            // index in CollisionModel::links
    int frame = 0;           // the link's frame in the RobotModel
    robot::SE3 frame_M_shape;  // link frame -> shape frame (shape centre, z along capsule/cylinder axis)
    ConvexShape shape;       // dimensions; R and p are filled per frame
};

struct CollisionLink {
    std::string name;
    int frame = 0;
    int body = 0;
};

struct CollisionModel {
    std::vector<CollisionLink> links;  // links with at least one proxy, in RobotModel frame order
    std::vector<LinkShape> shapes;
    std::vector<std::string> warnings;
    // Links with a <collision> element that got no proxy (mesh missing or unreadable), once each in
    // URDF order: self-collision does not check them, or checks them only in part.
    std::vector<std::string> links_not_checked;
};

CollisionModel build_collision_model(const robot::RobotModel& model);

// The shape placed in the world for the link frame placement oMf.
void place(const LinkShape& s, const robot::SE3& oMf, ConvexShape& out);

}  // namespace mimic::collision
