// The robot's free-space motions against an occupancy octree of the measured points, with FCL
// (the "FCL + OctoMap" check; control::CheckFreeSpaceMotions is its brute-force twin).
#include "ecgrasp/robot/collision_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include <urdf_model/model.h>

#include "core/module_loader.h"
#include "ecgrasp/control/jump_condition.h"
#include "ecgrasp/core/check.h"
#include "robot/occupancy_backend.h"
#include "robot/urdf_parse.h"

namespace ecgrasp::robot {

using Eigen::Isometry3d;
using Eigen::Vector3d;

struct OccupancyMap::Impl {
  double resolution_m = 0.01;
  std::size_t occupied_leaves = 0;
  std::shared_ptr<void> map;  // the backend's octree; null when nothing is occupied

  std::optional<Vector3d> Collide(internal::ShapeKind kind, const Vector3d& params,
                                  const Isometry3d& X_WS) const {
    if (occupied_leaves == 0) return std::nullopt;
    return internal::LoadOccupancyBackend().collide(map.get(), kind, params, X_WS);
  }
};

namespace {

// X_WS of a shape along a → b (its z axis), centred between them.
Isometry3d AlongSegment(const Vector3d& a, const Vector3d& b) {
  Isometry3d X = Isometry3d::Identity();
  X.translation() = 0.5 * (a + b);
  const Vector3d d = b - a;
  if (d.norm() > 1e-12) {
    X.linear() = Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), d).toRotationMatrix();
  }
  return X;
}

}  // namespace

// An empty map needs no octree: FCL and OctoMap are loaded only for a map of points.
OccupancyMap::OccupancyMap() : impl_(std::make_shared<Impl>()) {}

OccupancyMap::OccupancyMap(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

OccupancyMap OccupancyMap::FromPoints(const std::vector<Vector3d>& points_W, double resolution_m,
                                      const std::optional<core::Obb>& free_box, double margin_m) {
  ECGRASP_THROW_UNLESS(
      std::isfinite(resolution_m) && resolution_m >= 1e-3 && resolution_m <= 1.0,
      "robot::OccupancyMap: resolution_m must be in [0.001, 1] m, got " << resolution_m);
  ECGRASP_THROW_UNLESS(std::isfinite(margin_m) && margin_m >= 0.0,
                       "robot::OccupancyMap: margin_m must be >= 0, got " << margin_m);
  std::vector<Vector3d> kept;
  kept.reserve(points_W.size());
  for (const Vector3d& p : points_W) {
    if (!p.allFinite()) continue;
    if (free_box && free_box->Contains(p, margin_m)) continue;
    kept.push_back(p);
  }
  auto impl = std::make_shared<Impl>();
  impl->resolution_m = resolution_m;
  const internal::OccupancyBackend& backend = internal::LoadOccupancyBackend();
  impl->map = std::shared_ptr<void>(backend.create(kept, resolution_m, &impl->occupied_leaves),
                                    backend.destroy);
  return OccupancyMap(std::move(impl));
}

double OccupancyMap::resolution_m() const { return impl_->resolution_m; }

std::size_t OccupancyMap::num_occupied_leaves() const { return impl_->occupied_leaves; }

std::optional<Vector3d> OccupancyMap::CollideBox(const Isometry3d& X_WS,
                                                 const Vector3d& half_extents_m) const {
  return impl_->Collide(internal::ShapeKind::kBox, half_extents_m, X_WS);
}

std::optional<Vector3d> OccupancyMap::CollideCapsule(const Vector3d& a_W, const Vector3d& b_W,
                                                     double radius_m) const {
  const double length = (b_W - a_W).norm();
  if (length < 1e-9) return CollideSphere(a_W, radius_m);
  return impl_->Collide(internal::ShapeKind::kCapsule, Vector3d(radius_m, length, 0.0),
                        AlongSegment(a_W, b_W));
}

std::optional<Vector3d> OccupancyMap::CollideCylinder(const Isometry3d& X_WS, double radius_m,
                                                      double length_m) const {
  return impl_->Collide(internal::ShapeKind::kCylinder, Vector3d(radius_m, length_m, 0.0), X_WS);
}

std::optional<Vector3d> OccupancyMap::CollideSphere(const Vector3d& p_W, double radius_m) const {
  Isometry3d X = Isometry3d::Identity();
  X.translation() = p_W;
  return impl_->Collide(internal::ShapeKind::kSphere, Vector3d(radius_m, 0.0, 0.0), X);
}

namespace internal {

const OccupancyBackend& LoadOccupancyBackend() {
  return core::internal::LoadBackendModule<OccupancyBackend>(
      "libecgrasp_fcl.so", "ecgrasp_fcl_backend", "ECGRASP_FCL_MODULE",
      "collision checks need ecgrasp's FCL module (libecgrasp_fcl.so, built with FCL and "
      "OctoMap)");
}

}  // namespace internal

std::vector<LinkShape> ArmLinkShapes(const RobotModel& model, const std::string& urdf_path) {
  const char* who = "robot::ArmLinkShapes";
  const urdf::ModelInterfaceSharedPtr urdf =
      internal::ParseUrdf(internal::ReadUrdfText(urdf_path, who), urdf_path, who);
  std::vector<LinkShape> shapes;
  const std::vector<std::string>& links = model.link_names();
  for (int k = 1; k + 1 < static_cast<int>(links.size()); ++k) {
    const urdf::LinkConstSharedPtr link = urdf->getLink(links[static_cast<std::size_t>(k)]);
    ECGRASP_THROW_UNLESS(link != nullptr, who << ": no link '" << links[static_cast<std::size_t>(k)]
                                              << "' in '" << urdf_path << "'");
    for (const urdf::CollisionSharedPtr& collision : link->collision_array) {
      if (collision == nullptr || collision->geometry == nullptr) continue;
      LinkShape shape;
      static_cast<CollisionPrimitive&>(shape) =
          internal::ToCollisionPrimitive(*collision->geometry, link->name, urdf_path, who,
                                         "boxes, cylinders and spheres are checked");
      shape.link_index = k;
      shape.link = link->name;
      shape.X_LS = internal::ToIsometry(collision->origin);
      shapes.push_back(shape);
    }
  }
  return shapes;
}

std::vector<Eigen::VectorXd> ArmIkSeeds() {
  std::vector<Eigen::VectorXd> seeds;
  // The upper arm untwisted first, then twisted both ways (the elbow swung out to either side:
  // more room from the wrist's limits, or around an obstacle).
  for (const double q3 : {0.0, 1.0, -1.0}) {
    for (const double q7 : {1.57, -1.57, 0.0}) {
      for (const double q1 : {0.0, 0.6, -0.6}) {
        seeds.push_back((Eigen::VectorXd(7) << q1, 0.7, q3, 1.9, 0.0, 0.5, q7).finished());
      }
    }
  }
  return seeds;
}

namespace {

// How far q is from the nearest joint limit [rad].
double JointLimitMargin(const RobotModel& model, const Eigen::VectorXd& q) {
  return std::min((q - model.lower_limits()).minCoeff(), (model.upper_limits() - q).minCoeff());
}

// ... and from the q6 = 0 wrist singularity (J5 and J7 aligned) less 0.1 rad, if nearer.
double LimitMargin(const RobotModel& model, const Eigen::VectorXd& q) {
  return std::min(JointLimitMargin(model, q), std::abs(q[5]) - 0.1);
}

}  // namespace

std::vector<ArmBranch> SolveArmBranches(const RobotModel& model, const Isometry3d& X_BE_start,
                                        const std::vector<Isometry3d>& X_BE_targets,
                                        const IkOptions& ik) {
  ECGRASP_THROW_UNLESS(model.num_joints() == 7, "robot::SolveArmBranches: the model has "
                                                    << model.num_joints()
                                                    << " joints, the WAM's seeds 7");
  struct Ranked {
    ArmBranch branch;
    double margin;        // LimitMargin, the least along the branch
    double joint_margin;  // JointLimitMargin, the least along the branch
    bool twisted;         // from a seed with the upper arm twisted
  };
  std::vector<Ranked> ranked;
  IkOptions chained = ik;
  chained.num_restarts = 0;
  for (const Eigen::VectorXd& seed : ArmIkSeeds()) {
    IkResult start = model.SolveIk(X_BE_start, seed, chained);
    if (!start.success) start = model.SolveIk(X_BE_start, seed, ik);
    if (!start.success) continue;
    // A seed that converged to a start already found gives the same branch.
    const bool known = std::any_of(ranked.begin(), ranked.end(), [&](const Ranked& r) {
      return (r.branch.q_start - start.q).cwiseAbs().maxCoeff() < 1e-3;
    });
    if (known) continue;
    ArmBranch branch;
    branch.q_start = start.q;
    double margin = LimitMargin(model, start.q);
    double joint_margin = JointLimitMargin(model, start.q);
    Eigen::VectorXd q = start.q;
    for (std::size_t m = 0; m < X_BE_targets.size(); ++m) {
      IkResult r = model.SolveIk(X_BE_targets[m], q, chained);
      if (!r.success) r = model.SolveIk(X_BE_targets[m], q, ik);
      if (!r.success) {
        branch.first_unreached = static_cast<int>(m);
        break;
      }
      q = r.q;
      branch.q_targets.push_back(q);
      margin = std::min(margin, LimitMargin(model, q));
      joint_margin = std::min(joint_margin, JointLimitMargin(model, q));
    }
    ranked.push_back({std::move(branch), margin, joint_margin, seed[2] != 0.0});
  }
  // Most targets first; then those kept kClear_rad off every joint limit; then the untwisted
  // upper arm (its branches ran every plan before the twisted seeds came: a twisted branch's
  // larger margin does not make it hold the palm better, and a run's outcome may hang on it);
  // then the larger margin.
  constexpr double kClear_rad = 0.1;
  std::stable_sort(ranked.begin(), ranked.end(), [](const Ranked& a, const Ranked& b) {
    if (a.branch.q_targets.size() != b.branch.q_targets.size()) {
      return a.branch.q_targets.size() > b.branch.q_targets.size();
    }
    const bool a_clear = a.joint_margin >= kClear_rad, b_clear = b.joint_margin >= kClear_rad;
    if (a_clear != b_clear) return a_clear;
    if (a_clear && a.twisted != b.twisted) return !a.twisted;
    return a.margin > b.margin;
  });
  std::vector<ArmBranch> branches;
  for (Ranked& r : ranked) branches.push_back(std::move(r.branch));
  return branches;
}

std::vector<ArmBranch> ArmBranchesOf(const RobotModel& model, const Isometry3d& X_WBase,
                                     const control::HybridAutomaton& automaton,
                                     const IkOptions& ik) {
  const Isometry3d X_HPalm(Eigen::Translation3d(0.0, 0.0, -automaton.palm_face_offset_m));
  const Isometry3d X_BW = X_WBase.inverse();
  std::vector<Isometry3d> targets_B;
  for (const Isometry3d& X_WH : control::NominalEnds(automaton)) {
    targets_B.push_back(X_BW * (X_WH * X_HPalm));
  }
  return SolveArmBranches(model, X_BW * automaton.X_WH_start * X_HPalm, targets_B, ik);
}

ArmBranch SolveArmBranch(const RobotModel& model, const Isometry3d& X_BE_start,
                         const std::vector<Isometry3d>& X_BE_targets, const IkOptions& ik) {
  std::vector<ArmBranch> branches = SolveArmBranches(model, X_BE_start, X_BE_targets, ik);
  return branches.empty() ? ArmBranch() : std::move(branches.front());
}

MotionCollisionChecker::MotionCollisionChecker(OccupancyMap map, control::HandGeometry hand,
                                               CollisionCheckOptions options)
    : map_(std::move(map)), hand_(hand), options_(std::move(options)) {
  ECGRASP_THROW_UNLESS(
      std::isfinite(options_.step_m) && options_.step_m >= 1e-4,
      "robot::MotionCollisionChecker: step_m must be >= 1e-4, got " << options_.step_m);
}

MotionCollisionChecker::MotionCollisionChecker(OccupancyMap map, control::HandGeometry hand,
                                               const RobotModel& model,
                                               const std::string& urdf_path,
                                               const Isometry3d& X_WBase,
                                               CollisionCheckOptions options)
    : MotionCollisionChecker(std::move(map), hand, std::move(options)) {
  model_ = std::make_shared<const RobotModel>(model);
  arm_shapes_ = ArmLinkShapes(model, urdf_path);
  X_WBase_ = X_WBase;
}

namespace {

// The hand at X_WH and pre-shape `shape` against the map: the part and the place, or nothing.
std::optional<std::pair<const char*, Vector3d>> HandCollision(const OccupancyMap& map,
                                                              const control::HandShape& shape,
                                                              const Isometry3d& X_WH) {
  Isometry3d X_WPalm = X_WH;
  X_WPalm.translation() = X_WH * shape.palm_center_H;
  if (auto p = map.CollideBox(X_WPalm, shape.palm_half_extents_m)) return {{"palm", *p}};
  static constexpr std::array<const char*, 3> kNames = {"F1", "F2", "F3"};
  for (int f = 0; f < 3; ++f) {
    const auto& s = shape.fingers[f];
    for (int k = 0; k < 2; ++k) {
      if (auto p = map.CollideCapsule(X_WH * s[k], X_WH * s[k + 1], shape.finger_radius_m)) {
        return {{kNames[f], *p}};
      }
    }
  }
  return std::nullopt;
}

std::optional<Vector3d> LinkCollision(const OccupancyMap& map, const LinkShape& shape,
                                      const Isometry3d& X_WL) {
  const Isometry3d X_WS = X_WL * shape.X_LS;
  switch (shape.type) {
    case LinkShape::Type::kBox:
      return map.CollideBox(X_WS, shape.half_extents_m);
    case LinkShape::Type::kCylinder:
      return map.CollideCylinder(X_WS, shape.radius_m, shape.length_m);
    case LinkShape::Type::kSphere:
      return map.CollideSphere(X_WS.translation(), shape.radius_m);
  }
  return std::nullopt;
}

}  // namespace

control::MotionHit MotionCollisionChecker::Check(const control::HybridAutomaton& a) const {
  const std::vector<control::FreeSpaceMotion> motions =
      control::FreeSpaceMotions(a, options_.step_m);
  if (map_.num_occupied_leaves() == 0) return {};
  if (model_ == nullptr) return CheckBranch(a, motions, ArmBranch());
  // The branches ExecutePlan can run: the arm at the start and at every mode's nominal end.
  const std::vector<ArmBranch> branches = ArmBranchesOf(*model_, X_WBase_, a, options_.ik);
  if (branches.empty()) return CheckBranch(a, motions, ArmBranch());
  control::MotionHit best;
  for (std::size_t k = 0; k < branches.size(); ++k) {
    control::MotionHit hit = CheckBranch(a, motions, branches[k]);
    hit.arm_branch = static_cast<int>(k);
    if (!hit.hit) return hit;
    if (k == 0) best = hit;
    // The hand moves the same on every branch: a hand that hits here hits on all the rest.
    if (hit.part == "palm" || hit.part.front() == 'F') break;
  }
  return best;
}

control::MotionHit MotionCollisionChecker::CheckBranch(
    const control::HybridAutomaton& a, const std::vector<control::FreeSpaceMotion>& motions,
    const ArmBranch& branch) const {
  control::MotionHit hit;
  const Isometry3d X_HPalm(Eigen::Translation3d(0.0, 0.0, -a.palm_face_offset_m));
  const Isometry3d X_BaseW = X_WBase_.inverse();
  IkOptions chained = options_.ik;
  chained.num_restarts = 0;
  Eigen::VectorXd q;  // the arm at the last checked step (empty: not known)
  auto record = [&](const control::FreeSpaceMotion& motion, const std::string& part,
                    const Vector3d& p_W, const Isometry3d& X_WH) {
    hit.hit = true;
    hit.mode = a.modes[static_cast<std::size_t>(motion.mode)].name;
    hit.part = part;
    hit.p_W = p_W;
    hit.p_WH = X_WH.translation();
  };
  for (const control::FreeSpaceMotion& motion : motions) {
    // Where ExecutePlan's arm is when the motion starts (empty: that mode is not reached); a
    // mode's later segments go on from where its previous one ended.
    const std::size_t before_mode = static_cast<std::size_t>(motion.mode);
    if (motion.segment == 0) {
      q = motion.mode == 0                            ? branch.q_start
          : before_mode - 1 < branch.q_targets.size() ? branch.q_targets[before_mode - 1]
                                                      : Eigen::VectorXd();
    }
    const control::HandShape before(hand_, motion.proximal_before_rad);
    const control::HandShape during(hand_, motion.proximal_rad);
    for (int s = 0; s <= motion.steps; ++s) {
      const Isometry3d X_WH = motion.At(s);
      for (const control::HandShape* shape : {&before, &during}) {
        if (const auto c = HandCollision(map_, *shape, X_WH)) {
          record(motion, c->first, c->second, X_WH);
          return hit;
        }
      }
      if (model_ == nullptr) continue;
      const Isometry3d X_BasePalm = X_BaseW * X_WH * X_HPalm;
      if (q.size() == 0) continue;  // ExecutePlan reports the mode unreachable
      const IkResult ik = model_->SolveIk(X_BasePalm, q, chained);
      if (!ik.success) continue;
      q = ik.q;
      if (const auto c = ArmCollision(q)) {
        record(motion, c->first, c->second, X_WH);
        return hit;
      }
    }
  }
  return hit;
}

control::MotionHit MotionCollisionChecker::CheckStart(const control::HybridAutomaton& a) const {
  std::vector<control::FreeSpaceMotion> motions = control::FreeSpaceMotions(a, options_.step_m);
  motions.erase(std::remove_if(motions.begin(), motions.end(),
                               [](const control::FreeSpaceMotion& m) { return m.mode != 0; }),
                motions.end());
  if (map_.num_occupied_leaves() == 0 || a.modes.empty()) return {};
  control::MotionHit hit = CheckBranch(a, motions, ArmBranch());  // the hand
  if (hit.hit || model_ == nullptr) return hit;
  const Isometry3d X_HPalm(Eigen::Translation3d(0.0, 0.0, -a.palm_face_offset_m));
  const Isometry3d X_BW = X_WBase_.inverse();
  const Isometry3d X_WH_end = control::NominalEnds(a).front();
  const std::vector<ArmBranch> branches = SolveArmBranches(
      *model_, X_BW * a.X_WH_start * X_HPalm, {X_BW * (X_WH_end * X_HPalm)}, options_.ik);
  control::MotionHit first;
  first.hit = true;
  first.mode = a.modes.front().name;
  first.part = "arm";
  first.p_W = a.X_WH_start.translation();
  first.p_WH = a.X_WH_start.translation();
  for (std::size_t k = 0; k < branches.size(); ++k) {
    const ArmBranch& branch = branches[k];
    if (!branch.reached_all()) continue;
    auto c = ArmCollision(branch.q_start);
    const Isometry3d& X_WH = c ? a.X_WH_start : X_WH_end;
    if (!c) c = ArmCollision(branch.q_targets.front());
    if (!c) {
      control::MotionHit free;
      free.arm_branch = static_cast<int>(k);
      return free;
    }
    if (first.part == "arm") {  // the best solution's hit is the one reported
      first.part = c->first;
      first.p_W = c->second;
      first.p_WH = X_WH.translation();
    }
  }
  return first;
}

std::optional<std::pair<std::string, Vector3d>> MotionCollisionChecker::ArmCollision(
    const Eigen::VectorXd& q) const {
  const std::vector<Isometry3d> X_BaseL = model_->ForwardKinematics(q);
  for (const LinkShape& shape : arm_shapes_) {
    const Isometry3d X_WL = X_WBase_ * X_BaseL[static_cast<std::size_t>(shape.link_index)];
    if (const auto p = LinkCollision(map_, shape, X_WL)) return {{shape.link, *p}};
  }
  return std::nullopt;
}

control::MotionCheck MotionCollisionChecker::AsCheck() const {
  return [this](const control::HybridAutomaton& a) { return Check(a); };
}

}  // namespace ecgrasp::robot
