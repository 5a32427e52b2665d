#include "src/collision/collision_model.hpp"

#include <algorithm>
#include <exception>
#include <numbers>

#include <Eigen/Geometry>

#include "src/collision/mesh_capsule.hpp"

namespace mimic::collision {
namespace {

using Geometry = robot::CollisionGeometry;

// A rotation whose z column is `axis`.
Eigen::Matrix3d frame_with_z(const Eigen::Vector3d& axis) {
    return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
}

// The proxy of one <collision>; false (and a warning) when it has none.
bool make_shape(const robot::RobotModel& model, const Geometry& g, LinkShape& out, std::vector<std::string>& warnings) {
    out.frame_M_shape = g.origin;
    switch (g.kind) {
        case Geometry::Kind::Box:
            out.shape.kind = ShapeKind::Box;
            out.shape.half_extents = 0.5 * g.size;
            return true;
        case Geometry::Kind::Sphere:
            out.shape.kind = ShapeKind::Sphere;
            out.shape.radius = g.size.x();
            return true;
        case Geometry::Kind::Cylinder:
            out.shape.kind = ShapeKind::Cylinder;
            out.shape.radius = g.size.x();
            out.shape.half_length = 0.5 * g.size.y();
            return true;
        case Geometry::Kind::Mesh:
            break;
    }
    if (g.path.empty()) {
        warnings.push_back(model.source + ": link '" + g.link + "': collision mesh '" + g.uri +
                           "' not found: the link has no collision proxy for it");
        return false;
    }
    try {
        const std::vector<Eigen::Vector3d> vertices = load_mesh_vertices(g.path, g.scale);
        const CapsuleFit fit = fit_capsule(vertices);
        const BoxFit plate = fit_box(vertices);
        constexpr double kPi = std::numbers::pi;
        const double capsule_volume = kPi * fit.radius * fit.radius * (2.0 * fit.half_length + 4.0 / 3.0 * fit.radius);
        if (plate.is_plate() && 8.0 * plate.half_extents.prod() < capsule_volume) {
            // A capsule around a plate stands out of it by nearly the plate's half width: the G1's
            // logo capsule (radius 0.079 m around a 3 cm plate) stood 6 cm proud of the chest and
            // took every arm passing in front of it. The plate's box covers the same vertices in
            // a seventh of the volume (the G1's ankle pitch links are the other two plates).
            robot::SE3 mesh_M_box;
            mesh_M_box.p = plate.centre;
            out.frame_M_shape = g.origin * mesh_M_box;
            out.shape.kind = ShapeKind::Box;
            out.shape.half_extents = plate.half_extents;
            return true;
        }
        robot::SE3 mesh_M_capsule;
        mesh_M_capsule.R = frame_with_z(fit.axis);
        mesh_M_capsule.p = fit.centre;
        out.frame_M_shape = g.origin * mesh_M_capsule;
        out.shape.kind = ShapeKind::Capsule;
        out.shape.radius = fit.radius;
        out.shape.half_length = fit.half_length;
        return true;
    } catch (const std::exception& e) {
        warnings.push_back(model.source + ": link '" + g.link + "': collision mesh unusable (" + e.what() +
                           "): the link has no collision proxy for it");
        return false;
    }
}

}  // namespace

CollisionModel build_collision_model(const robot::RobotModel& model) {
    CollisionModel out;
    std::vector<int> link_of_frame(model.frames.size(), -1);
    for (const Geometry& g : model.collisions) {
        LinkShape s;
        if (!make_shape(model, g, s, out.warnings)) {
            auto& skipped = out.links_not_checked;
            if (std::find(skipped.begin(), skipped.end(), g.link) == skipped.end()) skipped.push_back(g.link);
            continue;
        }
        const auto f = static_cast<std::size_t>(g.frame);
        if (link_of_frame[f] < 0) {
            link_of_frame[f] = static_cast<int>(out.links.size());
            out.links.push_back(CollisionLink{g.link, g.frame, model.frames[f].body});
        }
        s.link = link_of_frame[f];
        s.frame = g.frame;
        out.shapes.push_back(s);
    }
    return out;
}

void place(const LinkShape& s, const robot::SE3& oMf, ConvexShape& out) {
    out.kind = s.shape.kind;
    out.half_extents = s.shape.half_extents;
    out.radius = s.shape.radius;
    out.half_length = s.shape.half_length;
    out.R.noalias() = oMf.R * s.frame_M_shape.R;
    out.p.noalias() = oMf.R * s.frame_M_shape.p;
    out.p += oMf.p;
}

}  // namespace mimic::collision
