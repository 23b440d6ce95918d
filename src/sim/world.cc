#include "ecgrasp/sim/world.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include "ecgrasp/core/check.h"
#include "sim/robot_builder.h"

namespace ecgrasp::sim {
namespace {

static_assert(sizeof(btScalar) == sizeof(double),
              "ecgrasp::sim needs Bullet's double-precision build (bullet-float64)");

// Broadphase groups: the robot touches the scene and the object, never itself or its pedestal.
constexpr int kGroupStatic = 1;
constexpr int kGroupObject = 2;
constexpr int kGroupRobot = 4;
constexpr int kGroupPedestal = 8;

constexpr std::array<const char*, World::kNumArmJoints> kArmJointNames = {
    "wam_j1", "wam_j2", "wam_j3", "wam_j4", "wam_j5", "wam_j6", "wam_j7"};
constexpr std::array<const char*, kNumHandJoints> kHandJointNames = {
    "bh_spread_1", "bh_spread_2", "bh_f1_prox", "bh_f2_prox",
    "bh_f3_prox",  "bh_f1_dist",  "bh_f2_dist", "bh_f3_dist"};
constexpr const char* kSensorLink = "ft_sensor";
constexpr const char* kPalmLink = "bh_palm";

btVector3 ToBtVector(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d ToEigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
btMatrix3x3 ToBtMatrix(const Eigen::Matrix3d& R) {
  return btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1),
                     R(2, 2));
}
btTransform ToBtTransform(const Eigen::Isometry3d& X) {
  return btTransform(ToBtMatrix(Eigen::Matrix3d(X.linear())), ToBtVector(X.translation()));
}
Eigen::Isometry3d ToEigen(const btTransform& X) {
  Eigen::Isometry3d result = Eigen::Isometry3d::Identity();
  const btMatrix3x3& R = X.getBasis();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) result.linear()(r, c) = R[r][c];
  }
  result.translation() = ToEigen(X.getOrigin());
  return result;
}

void CheckVector(const Eigen::VectorXd& v, int size, const char* what) {
  ECGRASP_THROW_UNLESS(v.size() == size, "sim::World::" << what << ": expected " << size
                                                        << " values, got " << v.size());
  ECGRASP_THROW_UNLESS(v.allFinite(), "sim::World::" << what << ": values must be finite");
}

// One value per joint, value(body) for each body index in `bodies` (arm_body or hand_body).
template <size_t N, typename Value>
Eigen::VectorXd PerJoint(const std::array<int, N>& bodies, Value value) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(N));
  for (size_t j = 0; j < N; ++j) v[static_cast<Eigen::Index>(j)] = value(bodies[j]);
  return v;
}

}  // namespace

struct World::Impl {
  PhysicsParams params;
  double time_s = 0.0;

  // Bullet objects, destroyed in reverse order of creation (see ~Impl).
  std::unique_ptr<btDefaultCollisionConfiguration> collision_configuration;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> static_objects;
  std::unique_ptr<btRigidBody> object;
  std::unique_ptr<btMultiBody> robot;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;

  std::vector<internal::Body> bodies;  // bodies[k] is multibody link k - 1 (0: the base)
  std::array<int, kNumArmJoints> arm_body{};
  std::array<int, kNumHandJoints> hand_body{};
  std::array<btMultiBodyJointMotor*, kNumHandJoints> hand_motor{};
  // Bodies moved by each arm joint (the joint's body and its descendants).
  std::array<std::vector<int>, kNumArmJoints> arm_subtree;
  // URDF link name -> (body, X_BL).
  std::unordered_map<std::string, std::pair<int, Eigen::Isometry3d>> link_frames;
  // Per collision object of the robot: its body, and per compound child whether it is below
  // the F/T sensor.
  std::unordered_map<const btCollisionObject*, std::vector<bool>> hand_children;
  std::unordered_map<const btCollisionObject*, bool> is_static;
  std::unordered_map<const btCollisionObject*, bool> is_robot;
  // Names for messages: URDF link of each robot compound child, primitive of each static.
  std::unordered_map<const btCollisionObject*, std::vector<std::string>> child_links;
  std::unordered_map<const btCollisionObject*, std::string> static_names;
  std::string robot_environment_pair;
  // Per body, per shape of bodies[k].shapes: below the F/T sensor (the hand).
  std::vector<std::vector<bool>> shape_below_sensor;

  // X_WI of every body, and the unit axis and origin in W of every arm joint, refreshed by
  // UpdateKinematics() (all pose, Jacobian, gravity and mass queries read them).
  std::vector<Eigen::Isometry3d> X_WI;
  std::array<Eigen::Vector3d, kNumArmJoints> arm_axis_W;
  std::array<Eigen::Vector3d, kNumArmJoints> arm_origin_W;
  // in_subtree[j][k]: body k is moved by arm joint j.
  std::array<std::vector<bool>, kNumArmJoints> in_subtree;
  // Joint limits, added to the solver only near a limit (each adds two rows to every solver
  // iteration; 15 idle limits cost ~30 % of a grasping step).
  struct Limit {
    int link = 0;
    double lower = 0.0, upper = 0.0;
    std::unique_ptr<btMultiBodyJointLimitConstraint> constraint;
    bool active = false;
  };
  std::vector<Limit> limits;

  Eigen::VectorXd arm_torques = Eigen::VectorXd::Zero(kNumArmJoints);
  Eigen::Vector3d object_extents = Eigen::Vector3d::Zero();
  Wrench sensor_W;  // about the sensor origin
  int hand_object_contacts = 0;
  int hand_environment_contacts = 0;
  int robot_environment_contacts = 0;
  int arm_environment_contacts = 0;
  std::string arm_environment_pair;
  std::array<int, 3> finger_object_contacts{};

  ~Impl() {
    if (world != nullptr) {
      for (auto& limit : limits) {
        if (limit.active) world->removeMultiBodyConstraint(limit.constraint.get());
      }
      for (auto& constraint : constraints) world->removeMultiBodyConstraint(constraint.get());
      if (robot != nullptr) world->removeMultiBody(robot.get());
      for (auto& collider : colliders) world->removeCollisionObject(collider.get());
      if (object != nullptr) world->removeRigidBody(object.get());
      for (auto& obj : static_objects) world->removeCollisionObject(obj.get());
    }
    constraints.clear();
    limits.clear();
    robot.reset();
    colliders.clear();
    object.reset();
    static_objects.clear();
    world.reset();
    shapes.clear();
  }

  btCollisionShape* AddShape(std::unique_ptr<btCollisionShape> shape) {
    shape->setMargin(params.collision_margin_m);
    shapes.push_back(std::move(shape));
    return shapes.back().get();
  }

  // X_W_I of body k (Bullet's link frame: the principal inertial frame).
  const Eigen::Isometry3d& BodyInertialPose(int k) const { return X_WI[k]; }
  Eigen::Isometry3d BodyPose(int k) const { return BodyInertialPose(k) * bodies[k].X_BI.inverse(); }

  void UpdateKinematics() {
    btAlignedObjectArray<btQuaternion> scratch_q;
    btAlignedObjectArray<btVector3> scratch_m;
    robot->forwardKinematics(scratch_q, scratch_m);
    robot->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
    X_WI.resize(bodies.size());
    X_WI[0] = ToEigen(robot->getBaseWorldTransform());
    for (std::size_t k = 1; k < bodies.size(); ++k) {
      X_WI[k] = ToEigen(robot->getLink(static_cast<int>(k) - 1).m_cachedWorldTransform);
    }
    for (int j = 0; j < kNumArmJoints; ++j) {
      const Eigen::Isometry3d X_WB = BodyPose(arm_body[j]);
      arm_axis_W[j] = X_WB.linear() * bodies[arm_body[j]].axis_B;
      arm_origin_W[j] = X_WB.translation();
    }
  }

  // Adds the limit constraints of joints within a margin of a limit, removes the others.
  void UpdateLimits() {
    for (Limit& limit : limits) {
      const double q = robot->getJointPos(limit.link);
      const double margin =
          0.02 + 4.0 * std::abs(robot->getJointVel(limit.link)) * params.time_step_s;
      const bool near = q < limit.lower + margin || q > limit.upper - margin;
      if (near && !limit.active) {
        world->addMultiBodyConstraint(limit.constraint.get());
      } else if (!near && limit.active) {
        world->removeMultiBodyConstraint(limit.constraint.get());
      }
      limit.active = near;
    }
  }

  // "<URDF link> touches '<primitive>'" for contact point `point` of `manifold` whose robot
  // collider is on `side`.
  std::string ContactPair(const btCollisionObject* robot_object, const btCollisionObject* other,
                          const btManifoldPoint& point, int side) const {
    const std::vector<std::string>& links = child_links.at(robot_object);
    const int child = side == 0 ? point.m_index0 : point.m_index1;
    return (child >= 0 && child < static_cast<int>(links.size()) ? links[child] : links.front()) +
           " touches '" + static_names.at(other) + "'";
  }

  void ReadContacts() {
    const Eigen::Isometry3d X_WS = LinkPoseOf(kSensorLink);
    const Eigen::Vector3d p_WSo = X_WS.translation();
    Wrench wrench;
    int with_object = 0;
    int with_environment = 0;
    int robot_with_environment = 0;
    int arm_with_environment = 0;
    std::array<int, 3> fingers_with_object{};
    const double dt = params.time_step_s;
    const int num_manifolds = dispatcher->getNumManifolds();
    for (int m = 0; m < num_manifolds; ++m) {
      const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
      const btCollisionObject* bodies_ab[2] = {manifold->getBody0(), manifold->getBody1()};
      for (int side = 0; side < 2; ++side) {
        if (is_robot.count(bodies_ab[side]) == 0 || is_static.count(bodies_ab[1 - side]) == 0) {
          continue;
        }
        const auto hand = hand_children.find(bodies_ab[side]);
        for (int c = 0; c < manifold->getNumContacts(); ++c) {
          const btManifoldPoint& point = manifold->getContactPoint(c);
          if (point.getDistance() > 1e-4) continue;
          if (robot_with_environment++ == 0) {
            robot_environment_pair = ContactPair(bodies_ab[side], bodies_ab[1 - side], point, side);
          }
          if (IsBelowSensor(hand, point, side)) continue;
          if (arm_with_environment++ == 0) {
            arm_environment_pair = ContactPair(bodies_ab[side], bodies_ab[1 - side], point, side);
          }
        }
      }
      for (int side = 0; side < 2; ++side) {
        const auto hand = hand_children.find(bodies_ab[side]);
        if (hand == hand_children.end()) continue;
        const btCollisionObject* other = bodies_ab[1 - side];
        if (hand_children.count(other) != 0) continue;
        const bool other_is_object = other == object.get();
        for (int c = 0; c < manifold->getNumContacts(); ++c) {
          const btManifoldPoint& point = manifold->getContactPoint(c);
          if (!IsBelowSensor(hand, point, side)) continue;
          // Bullet's impulses act on body A (+) and B (-); the normal points from B to A.
          Eigen::Vector3d impulse_on_a =
              ToEigen(point.m_normalWorldOnB) * point.m_appliedImpulse +
              ToEigen(point.m_lateralFrictionDir1) * point.m_appliedImpulseLateral1 +
              ToEigen(point.m_lateralFrictionDir2) * point.m_appliedImpulseLateral2;
          const Eigen::Vector3d force = (side == 0 ? 1.0 : -1.0) * impulse_on_a / dt;
          const Eigen::Vector3d p_W =
              ToEigen(side == 0 ? point.getPositionWorldOnA() : point.getPositionWorldOnB());
          wrench.force_N += force;
          wrench.torque_Nm += (p_W - p_WSo).cross(force);
          if (point.getDistance() <= 1e-4) {
            if (other_is_object) {
              ++with_object;
              const int finger = FingerOf(bodies_ab[side], point, side);
              if (finger >= 0) ++fingers_with_object[finger];
            } else if (is_static.count(other) != 0) {
              ++with_environment;
            }
          }
        }
      }
    }
    sensor_W = wrench;
    hand_object_contacts = with_object;
    hand_environment_contacts = with_environment;
    robot_environment_contacts = robot_with_environment;
    arm_environment_contacts = arm_with_environment;
    finger_object_contacts = fingers_with_object;
    if (robot_with_environment == 0) robot_environment_pair.clear();
    if (arm_with_environment == 0) arm_environment_pair.clear();
  }

  // Whether the compound child of contact `point` (robot collider on `side`) is below the F/T
  // sensor; `hand` is the collider's entry in hand_children, or end() for an arm-only collider.
  bool IsBelowSensor(
      std::unordered_map<const btCollisionObject*, std::vector<bool>>::const_iterator hand,
      const btManifoldPoint& point, int side) const {
    if (hand == hand_children.end()) return false;
    const int child = side == 0 ? point.m_index0 : point.m_index1;
    return child >= 0 && child < static_cast<int>(hand->second.size())
               ? hand->second[child]
               : (hand->second.size() == 1 && hand->second[0]);
  }

  // 0, 1, 2 for a compound child on finger F1, F2, F3 (URDF links bh_f<k>_*), else -1.
  int FingerOf(const btCollisionObject* robot_object, const btManifoldPoint& point,
               int side) const {
    const std::vector<std::string>& links = child_links.at(robot_object);
    const int child = side == 0 ? point.m_index0 : point.m_index1;
    const std::string& link =
        child >= 0 && child < static_cast<int>(links.size()) ? links[child] : links.front();
    if (link.size() < 6 || link.compare(0, 4, "bh_f") != 0 || link[5] != '_') return -1;
    const int finger = link[4] - '1';
    return finger >= 0 && finger < 3 ? finger : -1;
  }

  Eigen::Isometry3d LinkPoseOf(const std::string& name) const {
    const auto it = link_frames.find(name);
    ECGRASP_THROW_UNLESS(it != link_frames.end(),
                         "sim::World: no link '" << name << "' in the robot");
    return BodyPose(it->second.first) * it->second.second;
  }
};

World::World(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
World::~World() = default;

std::unique_ptr<World> World::Create(const scene::Scene& scene, const std::string& urdf_path,
                                     const PhysicsParams& params) {
  std::string error;
  ECGRASP_THROW_UNLESS(params.IsValid(&error), "sim::World: PhysicsParams." << error);
  auto impl = std::make_unique<Impl>();
  Impl& s = *impl;
  s.params = params;
  s.bodies = internal::BuildBodies(urdf_path, "wam_base");

  auto find_body = [&s, &urdf_path](const char* joint) {
    for (std::size_t k = 1; k < s.bodies.size(); ++k) {
      if (s.bodies[k].joint_name == joint) return static_cast<int>(k);
    }
    throw std::invalid_argument(std::string("sim::World: no joint '") + joint + "' in '" +
                                urdf_path + "'");
  };
  for (int j = 0; j < kNumArmJoints; ++j) s.arm_body[j] = find_body(kArmJointNames[j]);
  for (int j = 0; j < kNumHandJoints; ++j) s.hand_body[j] = find_body(kHandJointNames[j]);
  for (std::size_t k = 0; k < s.bodies.size(); ++k) {
    for (std::size_t l = 0; l < s.bodies[k].merged_links.size(); ++l) {
      s.link_frames[s.bodies[k].merged_links[l]] = {static_cast<int>(k), s.bodies[k].X_BL[l]};
    }
  }
  for (const char* link : {kSensorLink, kPalmLink}) {
    ECGRASP_THROW_UNLESS(s.link_frames.count(link) != 0,
                         "sim::World: no link '" << link << "' in '" << urdf_path << "'");
  }
  for (int j = 0; j < kNumArmJoints; ++j) {
    for (std::size_t k = 0; k < s.bodies.size(); ++k) {
      for (int a = static_cast<int>(k); a >= 0; a = s.bodies[a].parent) {
        if (a == s.arm_body[j]) {
          s.arm_subtree[j].push_back(static_cast<int>(k));
          break;
        }
      }
    }
  }

  s.collision_configuration = std::make_unique<btDefaultCollisionConfiguration>();
  s.dispatcher = std::make_unique<btCollisionDispatcher>(s.collision_configuration.get());
  s.broadphase = std::make_unique<btDbvtBroadphase>();
  s.solver = std::make_unique<btMultiBodyConstraintSolver>();
  s.world = std::make_unique<btMultiBodyDynamicsWorld>(
      s.dispatcher.get(), s.broadphase.get(), s.solver.get(), s.collision_configuration.get());
  s.world->setGravity(ToBtVector(params.gravity_W));
  btContactSolverInfo& solver_info = s.world->getSolverInfo();
  solver_info.m_timeStep = params.time_step_s;
  solver_info.m_numIterations = params.solver_iterations;
  solver_info.m_erp = params.contact_erp;
  solver_info.m_erp2 = params.contact_erp;
  solver_info.m_restitution = 0.0;
  solver_info.m_splitImpulse = params.split_impulse ? 1 : 0;
  solver_info.m_leastSquaresResidualThreshold = params.solver_residual_threshold;
  if (params.articulated_warm_starting) {
    solver_info.m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
  }
  if (params.two_friction_directions) {
    solver_info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  } else {
    solver_info.m_solverMode &= ~SOLVER_USE_2_FRICTION_DIRECTIONS;
  }

  // Scene primitives: static collision objects.
  for (const scene::Primitive& primitive : scene.primitives) {
    btCollisionShape* shape = nullptr;
    Eigen::Isometry3d X_WShape = primitive.X_WP;
    switch (primitive.type) {
      case scene::PrimitiveType::kBox:
        shape = s.AddShape(
            std::make_unique<btBoxShape>(ToBtVector(Eigen::Vector3d(0.5 * primitive.extents_m))));
        break;
      case scene::PrimitiveType::kCylinder:
        shape = s.AddShape(std::make_unique<btCylinderShapeZ>(
            btVector3(primitive.radius_m, primitive.radius_m, 0.5 * primitive.length_m)));
        break;
      case scene::PrimitiveType::kPlane:
        if (primitive.extents_m.x() <= 0.0 && primitive.extents_m.y() <= 0.0) {
          shape = s.AddShape(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0.0));
        } else {
          // A bounded plane is a 1 cm slab under its rectangle (an unbounded side: 100 m).
          constexpr double kThickness = 0.01;
          const double hx = primitive.extents_m.x() > 0.0 ? 0.5 * primitive.extents_m.x() : 50.0;
          const double hy = primitive.extents_m.y() > 0.0 ? 0.5 * primitive.extents_m.y() : 50.0;
          shape = s.AddShape(std::make_unique<btBoxShape>(btVector3(hx, hy, 0.5 * kThickness)));
          X_WShape = primitive.X_WP * Eigen::Translation3d(0.0, 0.0, -0.5 * kThickness);
        }
        break;
    }
    auto object = std::make_unique<btCollisionObject>();
    object->setCollisionShape(shape);
    object->setWorldTransform(ToBtTransform(X_WShape));
    object->setFriction(primitive.friction);
    object->setRestitution(0.0);
    object->setContactProcessingThreshold(params.contact_processing_threshold_m);
    const bool pedestal = primitive.label == "robot_base";
    s.world->addCollisionObject(object.get(), pedestal ? kGroupPedestal : kGroupStatic,
                                pedestal ? kGroupObject : (kGroupObject | kGroupRobot));
    s.is_static[object.get()] = true;
    s.static_names[object.get()] = primitive.name;
    s.static_objects.push_back(std::move(object));
  }

  // The target box.
  s.object_extents = scene.object.extents_m;
  {
    btCollisionShape* shape = s.AddShape(
        std::make_unique<btBoxShape>(ToBtVector(Eigen::Vector3d(0.5 * scene.object.extents_m))));
    btVector3 inertia(0, 0, 0);
    shape->calculateLocalInertia(scene.object.mass_kg, inertia);
    btRigidBody::btRigidBodyConstructionInfo info(scene.object.mass_kg, nullptr, shape, inertia);
    info.m_friction = scene.object.friction;
    info.m_rollingFriction = params.object_rolling_friction_m;
    info.m_spinningFriction = params.object_spinning_friction_m;
    info.m_restitution = 0.0;
    info.m_startWorldTransform = ToBtTransform(scene.object.X_WO);
    s.object = std::make_unique<btRigidBody>(info);
    s.object->setActivationState(DISABLE_DEACTIVATION);  // no sleeping: tests see real drift
    s.object->setContactProcessingThreshold(params.contact_processing_threshold_m);
    s.world->addRigidBody(s.object.get(), kGroupObject,
                          kGroupStatic | kGroupRobot | kGroupPedestal | kGroupObject);
  }

  // The robot: a fixed-base btMultiBody whose link frames are the principal inertial frames.
  const int num_links = static_cast<int>(s.bodies.size()) - 1;
  const internal::Body& base = s.bodies[0];
  s.robot =
      std::make_unique<btMultiBody>(num_links, base.mass_kg, ToBtVector(base.principal_inertia),
                                    /*fixedBase=*/true, /*canSleep=*/false);
  s.robot->setBaseWorldTransform(ToBtTransform(scene.X_WRobotBase * base.X_BI));
  for (int link = 0; link < num_links; ++link) {
    const internal::Body& body = s.bodies[link + 1];
    const internal::Body& parent = s.bodies[body.parent];
    // Joint frame J in the parent's inertial frame, and this body's frame B in its own
    // inertial frame I; at q = 0, J = B.
    const Eigen::Isometry3d X_IpJ = parent.X_BI.inverse() * body.X_PJ;
    const Eigen::Isometry3d X_IB = body.X_BI.inverse();
    const Eigen::Matrix3d R_IIp = X_IB.linear() * X_IpJ.linear().transpose();
    const Eigen::Quaterniond q_IIp(R_IIp);
    const btQuaternion rot_parent_to_this(q_IIp.x(), q_IIp.y(), q_IIp.z(), q_IIp.w());
    const btVector3 axis_I = ToBtVector(Eigen::Vector3d(X_IB.linear() * body.axis_B));
    const btVector3 parent_com_to_pivot = ToBtVector(Eigen::Vector3d(X_IpJ.translation()));
    const btVector3 pivot_to_com = ToBtVector(Eigen::Vector3d(-X_IB.translation()));
    if (body.prismatic) {
      s.robot->setupPrismatic(link, body.mass_kg, ToBtVector(body.principal_inertia),
                              body.parent - 1, rot_parent_to_this, axis_I, parent_com_to_pivot,
                              pivot_to_com, true);
    } else {
      s.robot->setupRevolute(link, body.mass_kg, ToBtVector(body.principal_inertia),
                             body.parent - 1, rot_parent_to_this, axis_I, parent_com_to_pivot,
                             pivot_to_com, true);
    }
  }
  s.robot->finalizeMultiDof();
  s.robot->setLinearDamping(0.0);
  s.robot->setAngularDamping(0.0);
  s.robot->setHasSelfCollision(false);
  s.robot->setUseGyroTerm(true);
  s.world->addMultiBody(s.robot.get(), kGroupRobot, kGroupStatic | kGroupObject);

  // Which URDF links are below the F/T sensor: the sensor link, links merged under it, and
  // every body descending from the sensor's body.
  const int sensor_body = s.link_frames.at(kSensorLink).first;
  auto is_below_sensor = [&s, sensor_body](int k, const std::string& link) {
    for (int a = s.bodies[k].parent; a >= 0; a = s.bodies[a].parent) {
      if (a == sensor_body) return true;
    }
    if (k != sensor_body) return false;
    const internal::Body& body = s.bodies[k];
    int m = static_cast<int>(std::find(body.merged_links.begin(), body.merged_links.end(), link) -
                             body.merged_links.begin());
    for (; m >= 0; m = body.merged_parent[m]) {
      if (body.merged_links[m] == kSensorLink) return true;
    }
    return false;
  };

  for (int k = 0; k < static_cast<int>(s.bodies.size()); ++k) {
    const internal::Body& body = s.bodies[k];
    if (body.shapes.empty()) continue;
    auto compound = std::make_unique<btCompoundShape>();
    std::vector<bool> below;
    const Eigen::Isometry3d X_IB = body.X_BI.inverse();
    for (const internal::BodyShape& shape : body.shapes) {
      btCollisionShape* child = nullptr;
      switch (shape.type) {
        case internal::BodyShape::Type::kBox:
          child = s.AddShape(std::make_unique<btBoxShape>(ToBtVector(shape.half_extents_m)));
          break;
        case internal::BodyShape::Type::kCylinder:
          child = s.AddShape(std::make_unique<btCylinderShapeZ>(
              btVector3(shape.radius_m, shape.radius_m, 0.5 * shape.length_m)));
          break;
        case internal::BodyShape::Type::kSphere:
          child = s.AddShape(std::make_unique<btSphereShape>(shape.radius_m));
          break;
      }
      compound->addChildShape(ToBtTransform(X_IB * shape.X_BS), child);
      below.push_back(is_below_sensor(k, shape.urdf_link));
    }
    btCollisionShape* compound_shape = s.AddShape(std::move(compound));
    auto collider = std::make_unique<btMultiBodyLinkCollider>(s.robot.get(), k - 1);
    collider->setCollisionShape(compound_shape);
    const bool hand = std::any_of(below.begin(), below.end(), [](bool b) { return b; });
    collider->setFriction(hand ? params.hand_friction : params.arm_friction);
    collider->setRestitution(0.0);
    collider->setActivationState(DISABLE_DEACTIVATION);
    collider->setContactProcessingThreshold(params.contact_processing_threshold_m);
    s.hand_children[collider.get()] = below;
    s.shape_below_sensor.resize(s.bodies.size());
    s.shape_below_sensor[k] = below;
    s.is_robot[collider.get()] = true;
    for (const internal::BodyShape& shape : body.shapes) {
      s.child_links[collider.get()].push_back(shape.urdf_link);
    }
    if (k == 0) {
      collider->setCollisionFlags(collider->getCollisionFlags() |
                                  btCollisionObject::CF_STATIC_OBJECT);
      s.world->addCollisionObject(collider.get(), kGroupRobot, kGroupObject);
      s.robot->setBaseCollider(collider.get());
    } else {
      s.world->addCollisionObject(collider.get(), kGroupRobot, kGroupStatic | kGroupObject);
      s.robot->getLink(k - 1).m_collider = collider.get();
    }
    s.colliders.push_back(std::move(collider));
  }
  // Only hand colliders (some child below the sensor) are read by the sensor.
  for (auto it = s.hand_children.begin(); it != s.hand_children.end();) {
    const bool any = std::any_of(it->second.begin(), it->second.end(), [](bool b) { return b; });
    it = any ? std::next(it) : s.hand_children.erase(it);
  }

  // Joint limits on every limited joint; a motor on each hand joint (off until commanded).
  for (int link = 0; link < num_links; ++link) {
    const internal::Body& body = s.bodies[link + 1];
    if (!body.has_limits) continue;
    auto limit = std::make_unique<btMultiBodyJointLimitConstraint>(s.robot.get(), link, body.lower,
                                                                   body.upper);
    s.world->addMultiBodyConstraint(limit.get());
    s.constraints.push_back(std::move(limit));
  }
  for (int j = 0; j < kNumHandJoints; ++j) {
    auto motor =
        std::make_unique<btMultiBodyJointMotor>(s.robot.get(), s.hand_body[j] - 1, 0, 0.0, 0.0);
    s.hand_motor[j] = motor.get();
    s.world->addMultiBodyConstraint(motor.get());
    s.constraints.push_back(std::move(motor));
  }
  for (int j = 0; j < kNumArmJoints; ++j) {
    s.in_subtree[j].assign(s.bodies.size(), false);
    for (const int k : s.arm_subtree[j]) s.in_subtree[j][k] = true;
  }
  s.UpdateKinematics();
  return std::unique_ptr<World>(new World(std::move(impl)));
}

const PhysicsParams& World::params() const { return impl_->params; }
double World::time_s() const { return impl_->time_s; }

void World::Step() {
  Impl& s = *impl_;
  s.robot->clearForcesAndTorques();
  for (int j = 0; j < kNumArmJoints; ++j) {
    s.robot->addJointTorque(s.arm_body[j] - 1, s.arm_torques[j]);
  }
  s.UpdateLimits();
  // maxSubSteps = 0: exactly one step of time_step_s, no interpolation.
  s.world->stepSimulation(s.params.time_step_s, 0, s.params.time_step_s);
  s.time_s += s.params.time_step_s;
  s.UpdateKinematics();
  s.ReadContacts();
}

Eigen::VectorXd World::ArmPositions() const {
  return PerJoint(impl_->arm_body, [this](int b) { return impl_->robot->getJointPos(b - 1); });
}
Eigen::VectorXd World::ArmVelocities() const {
  return PerJoint(impl_->arm_body, [this](int b) { return impl_->robot->getJointVel(b - 1); });
}
Eigen::VectorXd World::ArmLowerLimits() const {
  return PerJoint(impl_->arm_body, [this](int b) { return impl_->bodies[b].lower; });
}
Eigen::VectorXd World::ArmUpperLimits() const {
  return PerJoint(impl_->arm_body, [this](int b) { return impl_->bodies[b].upper; });
}
Eigen::VectorXd World::ArmEffortLimits() const {
  return PerJoint(impl_->arm_body, [this](int b) { return impl_->bodies[b].effort; });
}

void World::ResetArm(const Eigen::VectorXd& q) {
  CheckVector(q, kNumArmJoints, "ResetArm");
  for (int j = 0; j < kNumArmJoints; ++j) {
    impl_->robot->setJointPos(impl_->arm_body[j] - 1, q[j]);
    impl_->robot->setJointVel(impl_->arm_body[j] - 1, 0.0);
  }
  impl_->UpdateKinematics();
}

void World::SetArmTorques(const Eigen::VectorXd& tau) {
  CheckVector(tau, kNumArmJoints, "SetArmTorques");
  const Eigen::VectorXd limit = ArmEffortLimits();
  impl_->arm_torques = tau.cwiseMax(-limit).cwiseMin(limit);
}

Eigen::VectorXd World::ArmGravityTorques() const {
  const Impl& s = *impl_;
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(kNumArmJoints);
  for (int j = 0; j < kNumArmJoints; ++j) {
    for (const int k : s.arm_subtree[j]) {
      const Eigen::Vector3d force = s.bodies[k].mass_kg * s.params.gravity_W;
      tau[j] -= s.arm_axis_W[j].dot(
          (s.BodyInertialPose(k).translation() - s.arm_origin_W[j]).cross(force));
    }
  }
  return tau;
}

Eigen::Matrix<double, 7, 7> World::ArmMassMatrix() const {
  const Impl& s = *impl_;
  const auto& axis_W = s.arm_axis_W;
  const auto& o_W = s.arm_origin_W;
  Eigen::Matrix<double, 7, 7> M = Eigen::Matrix<double, 7, 7>::Zero();
  // Every body moved by wam_j1 (the whole arm below the base).
  for (const int k : s.arm_subtree[0]) {
    const Eigen::Isometry3d X_WI = s.BodyInertialPose(k);
    const Eigen::Matrix3d I_W =
        X_WI.linear() * s.bodies[k].principal_inertia.asDiagonal() * X_WI.linear().transpose();
    Eigen::Matrix<double, 3, 7> J_v = Eigen::Matrix<double, 3, 7>::Zero();
    Eigen::Matrix<double, 3, 7> J_w = Eigen::Matrix<double, 3, 7>::Zero();
    for (int j = 0; j < kNumArmJoints; ++j) {
      if (!s.in_subtree[j][k]) continue;
      J_w.col(j) = axis_W[j];
      J_v.col(j) = axis_W[j].cross(X_WI.translation() - o_W[j]);
    }
    M += s.bodies[k].mass_kg * J_v.transpose() * J_v + J_w.transpose() * I_W * J_w;
  }
  return M;
}

Eigen::Isometry3d World::LinkPose(const std::string& urdf_link) const {
  return impl_->LinkPoseOf(urdf_link);
}
Eigen::Isometry3d World::PalmPose() const { return impl_->LinkPoseOf(kPalmLink); }

Eigen::Matrix<double, 6, 7> World::PalmJacobian() const {
  const Impl& s = *impl_;
  const Eigen::Vector3d p_WPalm = PalmPose().translation();
  Eigen::Matrix<double, 6, 7> J;
  for (int j = 0; j < kNumArmJoints; ++j) {
    J.block<3, 1>(0, j) = s.arm_axis_W[j];
    J.block<3, 1>(3, j) = s.arm_axis_W[j].cross(p_WPalm - s.arm_origin_W[j]);
  }
  return J;
}

Eigen::Matrix<double, 6, 1> World::PalmVelocity() const { return PalmJacobian() * ArmVelocities(); }

Eigen::VectorXd World::HandPositions() const {
  return PerJoint(impl_->hand_body, [this](int b) { return impl_->robot->getJointPos(b - 1); });
}
Eigen::VectorXd World::HandVelocities() const {
  return PerJoint(impl_->hand_body, [this](int b) { return impl_->robot->getJointVel(b - 1); });
}
Eigen::VectorXd World::HandLowerLimits() const {
  return PerJoint(impl_->hand_body, [this](int b) { return impl_->bodies[b].lower; });
}
Eigen::VectorXd World::HandUpperLimits() const {
  return PerJoint(impl_->hand_body, [this](int b) { return impl_->bodies[b].upper; });
}

void World::SetHandMotor(HandJoint joint, double target_velocity, double max_torque) {
  const int j = static_cast<int>(joint);
  ECGRASP_THROW_UNLESS(j >= 0 && j < kNumHandJoints, "sim::World::SetHandMotor: bad joint " << j);
  ECGRASP_THROW_UNLESS(
      std::isfinite(target_velocity) && std::isfinite(max_torque) && max_torque >= 0.0,
      "sim::World::SetHandMotor: target velocity must be finite and the "
      "torque limit finite and >= 0");
  btMultiBodyJointMotor* motor = impl_->hand_motor[j];
  motor->setVelocityTarget(target_velocity, 1.0);
  motor->setMaxAppliedImpulse(max_torque * impl_->params.time_step_s);
}

void World::ResetHand(const Eigen::VectorXd& q) {
  CheckVector(q, kNumHandJoints, "ResetHand");
  for (int j = 0; j < kNumHandJoints; ++j) {
    impl_->robot->setJointPos(impl_->hand_body[j] - 1, q[j]);
    impl_->robot->setJointVel(impl_->hand_body[j] - 1, 0.0);
  }
  impl_->UpdateKinematics();
}

double World::HandMotorTorque(HandJoint joint) const {
  const int j = static_cast<int>(joint);
  ECGRASP_THROW_UNLESS(j >= 0 && j < kNumHandJoints,
                       "sim::World::HandMotorTorque: bad joint " << j);
  return impl_->hand_motor[j]->getAppliedImpulse(0) / impl_->params.time_step_s;
}

Wrench World::SensorWrenchInWorld() const { return impl_->sensor_W; }

Wrench World::SensorWrench() const {
  const Eigen::Matrix3d R_SW = impl_->LinkPoseOf(kSensorLink).linear().transpose();
  Wrench wrench;
  wrench.force_N = R_SW * impl_->sensor_W.force_N;
  wrench.torque_Nm = R_SW * impl_->sensor_W.torque_Nm;
  return wrench;
}

int World::HandObjectContacts() const { return impl_->hand_object_contacts; }
int World::HandEnvironmentContacts() const { return impl_->hand_environment_contacts; }
int World::RobotEnvironmentContacts() const { return impl_->robot_environment_contacts; }
const std::string& World::RobotEnvironmentContactPair() const {
  return impl_->robot_environment_pair;
}
int World::ArmEnvironmentContacts() const { return impl_->arm_environment_contacts; }
const std::string& World::ArmEnvironmentContactPair() const { return impl_->arm_environment_pair; }
std::array<int, 3> World::FingerObjectContacts() const { return impl_->finger_object_contacts; }

Eigen::Isometry3d World::ObjectPose() const { return ToEigen(impl_->object->getWorldTransform()); }
Eigen::Vector3d World::ObjectVelocity() const {
  return ToEigen(impl_->object->getLinearVelocity());
}
void World::ResetObject(const Eigen::Isometry3d& X_WO) {
  ECGRASP_THROW_UNLESS(X_WO.matrix().allFinite(), "sim::World::ResetObject: pose must be finite");
  impl_->object->setWorldTransform(ToBtTransform(X_WO));
  impl_->object->setLinearVelocity(btVector3(0, 0, 0));
  impl_->object->setAngularVelocity(btVector3(0, 0, 0));
  impl_->object->clearForces();
}
Eigen::Vector3d World::object_extents_m() const { return impl_->object_extents; }
double World::object_mass_kg() const { return 1.0 / impl_->object->getInvMass(); }
int World::num_contact_points() const {
  int count = 0;
  for (int m = 0; m < impl_->dispatcher->getNumManifolds(); ++m) {
    count += impl_->dispatcher->getManifoldByIndexInternal(m)->getNumContacts();
  }
  return count;
}

int World::num_solved_contact_points() const {
  int count = 0;
  for (int m = 0; m < impl_->dispatcher->getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = impl_->dispatcher->getManifoldByIndexInternal(m);
    for (int c = 0; c < manifold->getNumContacts(); ++c) {
      if (manifold->getContactPoint(c).getDistance() <= manifold->getContactProcessingThreshold()) {
        ++count;
      }
    }
  }
  return count;
}

int World::num_static_objects() const { return static_cast<int>(impl_->static_objects.size()); }

std::vector<ContactPoint> World::ContactPoints() const {
  const Impl& s = *impl_;
  std::vector<ContactPoint> points;
  for (int m = 0; m < s.dispatcher->getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = s.dispatcher->getManifoldByIndexInternal(m);
    const btCollisionObject* ab[2] = {manifold->getBody0(), manifold->getBody1()};
    const bool robot[2] = {s.is_robot.count(ab[0]) != 0, s.is_robot.count(ab[1]) != 0};
    const bool object[2] = {ab[0] == s.object.get(), ab[1] == s.object.get()};
    const bool fixed[2] = {s.is_static.count(ab[0]) != 0, s.is_static.count(ab[1]) != 0};
    for (int c = 0; c < manifold->getNumContacts(); ++c) {
      const btManifoldPoint& point = manifold->getContactPoint(c);
      if (point.getDistance() > 1e-4) continue;
      ContactPoint p;
      p.p_W = 0.5 * (ToEigen(point.getPositionWorldOnA()) + ToEigen(point.getPositionWorldOnB()));
      const int r = robot[0] ? 0 : robot[1] ? 1 : -1;
      if (r >= 0 && (object[1 - r] || fixed[1 - r])) {
        const bool hand = s.IsBelowSensor(s.hand_children.find(ab[r]), point, r);
        p.pair = object[1 - r] ? ContactPoint::Pair::kHandObject
                 : hand        ? ContactPoint::Pair::kHandEnvironment
                               : ContactPoint::Pair::kArmEnvironment;
      } else if ((object[0] && fixed[1]) || (object[1] && fixed[0])) {
        p.pair = ContactPoint::Pair::kObjectEnvironment;
      } else {
        continue;
      }
      points.push_back(p);
    }
  }
  return points;
}

std::vector<RobotShape> World::RobotShapes() const {
  const Impl& s = *impl_;
  std::vector<RobotShape> shapes;
  for (std::size_t k = 0; k < s.bodies.size(); ++k) {
    const internal::Body& body = s.bodies[k];
    const Eigen::Isometry3d X_WB = s.BodyPose(static_cast<int>(k));
    for (std::size_t i = 0; i < body.shapes.size(); ++i) {
      const internal::BodyShape& b = body.shapes[i];
      RobotShape shape;
      static_cast<robot::CollisionPrimitive&>(shape) = b;
      shape.link = b.urdf_link;
      shape.hand = k < s.shape_below_sensor.size() && i < s.shape_below_sensor[k].size() &&
                   s.shape_below_sensor[k][i];
      shape.X_WS = X_WB * b.X_BS;
      shapes.push_back(shape);
    }
  }
  return shapes;
}

}  // namespace ecgrasp::sim
