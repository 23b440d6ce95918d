#include "sim/robot_builder.h"

#include <stdexcept>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include <urdf_model/model.h>

#include "ecgrasp/core/check.h"
#include "robot/urdf_parse.h"

namespace ecgrasp::sim::internal {
namespace {

using robot::internal::ToIsometry;

// Mass, first moment and inertia (about the body origin, in B) accumulated over merged links.
struct MassAccumulator {
  double mass = 0.0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_about_origin = Eigen::Matrix3d::Zero();

  void Add(double m, const Eigen::Isometry3d& X_BC, const Eigen::Matrix3d& I_C) {
    const Eigen::Vector3d& p = X_BC.translation();
    mass += m;
    first_moment += m * p;
    inertia_about_origin += X_BC.linear() * I_C * X_BC.linear().transpose() +
                            m * (p.squaredNorm() * Eigen::Matrix3d::Identity() - p * p.transpose());
  }
};

void AddShapes(const urdf::Link& link, const Eigen::Isometry3d& X_BL, const std::string& source,
               Body* body) {
  for (const urdf::CollisionSharedPtr& collision : link.collision_array) {
    if (collision == nullptr || collision->geometry == nullptr) continue;
    BodyShape shape;
    static_cast<robot::CollisionPrimitive&>(shape) =
        robot::internal::ToCollisionPrimitive(*collision->geometry, link.name, source, "sim",
                                              "box, cylinder and sphere collisions are simulated");
    shape.urdf_link = link.name;
    shape.X_BS = X_BL * ToIsometry(collision->origin);
    body->shapes.push_back(shape);
  }
}

// Merges `link` (at X_BL in body B) and, recursively, every child behind a fixed joint into
// `body`; children behind movable joints are queued as new bodies.
void MergeLink(const urdf::Link& link, const Eigen::Isometry3d& X_BL, int parent_index,
               const std::string& source, Body* body, MassAccumulator* mass,
               std::vector<std::pair<const urdf::Link*, Eigen::Isometry3d>>* movable_children) {
  const int index = static_cast<int>(body->merged_links.size());
  body->merged_links.push_back(link.name);
  body->X_BL.push_back(X_BL);
  body->merged_parent.push_back(parent_index);
  if (link.inertial != nullptr && link.inertial->mass > 0.0) {
    const urdf::Inertial& in = *link.inertial;
    Eigen::Matrix3d I_C;
    I_C << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    mass->Add(in.mass, X_BL * ToIsometry(in.origin), I_C);
  }
  AddShapes(link, X_BL, source, body);
  for (const urdf::LinkSharedPtr& child : link.child_links) {
    const urdf::Joint& joint = *child->parent_joint;
    const Eigen::Isometry3d X_LJ = ToIsometry(joint.parent_to_joint_origin_transform);
    if (joint.type == urdf::Joint::FIXED) {
      MergeLink(*child, X_BL * X_LJ, index, source, body, mass, movable_children);
    } else {
      movable_children->emplace_back(child.get(), X_BL * X_LJ);
    }
  }
}

}  // namespace

std::vector<Body> BuildBodies(const std::string& urdf_path, const std::string& root_link) {
  const urdf::ModelInterfaceSharedPtr model = robot::internal::ParseUrdf(
      robot::internal::ReadUrdfText(urdf_path, "sim::World"), urdf_path, "sim::World");
  const urdf::LinkConstSharedPtr root = model->getLink(root_link);
  ECGRASP_THROW_UNLESS(root != nullptr,
                       "sim::World: no link '" << root_link << "' in '" << urdf_path << "'");

  std::vector<Body> bodies;
  // Breadth-first over bodies: (first link, parent body, X_PJ of its joint).
  struct Pending {
    const urdf::Link* link;
    int parent;
    Eigen::Isometry3d X_PJ;
  };
  std::vector<Pending> queue{{root.get(), -1, Eigen::Isometry3d::Identity()}};
  for (std::size_t next = 0; next < queue.size(); ++next) {
    const Pending pending = queue[next];
    Body body;
    body.name = pending.link->name;
    body.parent = pending.parent;
    body.X_PJ = pending.X_PJ;
    if (pending.parent >= 0) {
      const urdf::Joint& joint = *pending.link->parent_joint;
      body.joint_name = joint.name;
      switch (joint.type) {
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
          break;
        case urdf::Joint::PRISMATIC:
          body.prismatic = true;
          break;
        default:
          throw std::invalid_argument("sim::World: joint '" + joint.name + "' in '" + urdf_path +
                                      "' is floating or planar; only revolute, continuous, "
                                      "prismatic and fixed joints are simulated");
      }
      const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
      ECGRASP_THROW_UNLESS(axis.norm() > 1e-9, "sim::World: joint '" << joint.name << "' in '"
                                                                     << urdf_path
                                                                     << "' has a zero axis");
      body.axis_B = axis.normalized();
      if (joint.limits != nullptr) {
        body.lower = joint.limits->lower;
        body.upper = joint.limits->upper;
        body.velocity = joint.limits->velocity;
        body.effort = joint.limits->effort;
        body.has_limits = joint.type != urdf::Joint::CONTINUOUS && body.lower < body.upper;
      }
    }
    MassAccumulator mass;
    std::vector<std::pair<const urdf::Link*, Eigen::Isometry3d>> movable_children;
    MergeLink(*pending.link, Eigen::Isometry3d::Identity(), -1, urdf_path, &body, &mass,
              &movable_children);
    body.mass_kg = mass.mass;
    if (mass.mass > 0.0) {
      const Eigen::Vector3d c = mass.first_moment / mass.mass;
      const Eigen::Matrix3d I_c =
          mass.inertia_about_origin -
          mass.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(0.5 * (I_c + I_c.transpose()));
      Eigen::Matrix3d R_BI = eigen.eigenvectors();
      if (R_BI.determinant() < 0.0) R_BI.col(2) = -R_BI.col(2);
      body.X_BI.linear() = R_BI;
      body.X_BI.translation() = c;
      // A point mass or a slender rod has (near) zero principal moments, which Bullet cannot
      // invert; 1e-8 kg m^2 is far below any link's (the smallest here is ~1e-6).
      body.principal_inertia = eigen.eigenvalues().cwiseMax(1e-8);
    } else if (pending.parent >= 0) {
      throw std::invalid_argument("sim::World: link '" + body.name + "' in '" + urdf_path +
                                  "' moves but has no mass (give it an <inertial>)");
    }
    const int index = static_cast<int>(bodies.size());
    bodies.push_back(std::move(body));
    for (const auto& [child, X_BJ] : movable_children) {
      queue.push_back({child, index, X_BJ});
    }
  }
  return bodies;
}

}  // namespace ecgrasp::sim::internal
