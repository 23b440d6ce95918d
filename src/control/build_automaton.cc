// The plan → hybrid automaton conversion of the paper's Sec. III: one hybrid position/force
// controller per ECE, switched when the hand senses what the next ECE's region and wrench
// predict. The per-kind behaviour follows Sec. IV and the BarrettHand strategies of Eppner &
// Brock, IROS 2013 (guarded moves onto the support, compliant closing).
#include "ecgrasp/control/build_automaton.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "ecgrasp/control/jump_condition.h"
#include "ecgrasp/core/check.h"
#include "ecgrasp/core/so3_grid.h"

namespace ecgrasp::control {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

// Two wrenches differ in a component when it changes by more than this (the ECE model's
// tolerance, core::Differ).
constexpr double kWrenchEpsilon = 1e-6;
// A guarded descent onto the object's support expects at least this much of the contact force.
constexpr double kContactShare = 0.5;
// A side grasp's hand pitched down about its closing axis [rad] (GraspOrientations).
constexpr double kSidePitch_rad = 0.2;

std::string Format(double value) {
  std::ostringstream out;
  out << std::setprecision(3) << value;
  return out.str();
}

Isometry3d Pose(const Matrix3d& R, const Vector3d& p) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

Vector3d ClampInto(const core::Obb& box, const Vector3d& p_W) {
  const Vector3d local = box.rotation().transpose() * (p_W - box.center());
  const Vector3d clamped = local.cwiseMax(-box.half_extents()).cwiseMin(box.half_extents());
  return box.center() + box.rotation() * clamped;
}

// The point of a ∩ b nearest to p (Dykstra's alternating projections, which converge to the
// projection onto an intersection of convex sets); nullopt when the boxes do not overlap.
std::optional<Vector3d> NearestInBoth(const core::Obb& a, const core::Obb& b, const Vector3d& p) {
  if (!a.Overlaps(b)) return std::nullopt;
  Vector3d x = p;
  Vector3d correction_a = Vector3d::Zero();
  Vector3d correction_b = Vector3d::Zero();
  for (int iteration = 0; iteration < 500; ++iteration) {
    const Vector3d y = ClampInto(a, x + correction_a);
    correction_a = x + correction_a - y;
    const Vector3d next = ClampInto(b, y + correction_b);
    correction_b = y + correction_b - next;
    const bool converged = (next - x).norm() < 1e-10;
    x = next;
    if (converged) break;
  }
  return x;
}

bool InBoth(const core::Obb& a, const core::Obb& b, const Vector3d& p) {
  constexpr double kTolerance_m = 1e-3;
  return a.Contains(p, kTolerance_m) && b.Contains(p, kTolerance_m);
}

Vector3d Tangent(const Vector3d& v, const Vector3d& n) {
  const Vector3d t = v - v.dot(n) * n;
  return t.norm() > 1e-12 ? t.normalized() : Vector3d::Zero();
}

// A rotation whose z axis is `z` (for task frames: force along z).
Matrix3d FrameWithZ(const Vector3d& z_W) {
  const Vector3d z = z_W.normalized();
  const Vector3d helper = std::abs(z.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  const Vector3d x = (helper - helper.dot(z) * z).normalized();
  Matrix3d R;
  R << x, z.cross(x), z;
  return R;
}

double RotationAngle(const Matrix3d& a, const Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

const ece::Ece& EceById(const std::vector<ece::Ece>& eces, int id) {
  for (const ece::Ece& e : eces) {
    if (e.id == id) return e;
  }
  throw std::invalid_argument("control::BuildAutomaton: the plan's ECE " + std::to_string(id) +
                              " is not in the ECE set");
}

bool HasForce(const core::Wrench& w) { return w.force_N.norm() > kWrenchEpsilon; }
bool HasTorque(const core::Wrench& w) { return w.torque_Nm.norm() > kWrenchEpsilon; }

core::Wrench Minus(const core::Wrench& a, const core::Wrench& b) {
  return {a.force_N - b.force_N, a.torque_Nm - b.torque_Nm};
}

// Entering `to` from `from` makes a contact the hand can feel: the wrench gains a force (or a
// torque) in the direction `to` predicts, rather than losing one.
bool IsContactGain(const ece::Ece& from, const ece::Ece& to) {
  const core::Wrench change = Minus(to.wrench, from.wrench);
  const bool force_gain =
      HasForce(to.wrench) &&
      change.force_N.dot(to.wrench.force_N.normalized()) > 0.5 * to.wrench.force_N.norm();
  const bool torque_gain =
      HasTorque(to.wrench) &&
      change.torque_Nm.dot(to.wrench.torque_Nm.normalized()) > 0.5 * to.wrench.torque_Nm.norm();
  return force_gain || torque_gain;
}

bool IsCaged(const ece::Ece& e) { return e.modes.Contains(core::ContactMode::kCaged); }

// The plan's direction of pushing the caged object: toward the wall of its wall grasp, or over
// the edge of its edge grasp (zero when the plan pushes nothing).
Vector3d PushDirection(const std::vector<const ece::Ece*>& plan, const Vector3d& up) {
  const ece::Ece& goal = *plan.back();
  if (goal.kind == ece::EceKind::kWallGrasp && HasForce(goal.wrench)) {
    return Tangent(-goal.wrench.force_N, up);
  }
  if (goal.kind == ece::EceKind::kEdgeGrasp && HasTorque(goal.wrench) && HasForce(goal.wrench)) {
    const Vector3d n = goal.wrench.force_N.normalized();
    return Tangent(goal.wrench.torque_Nm.normalized().cross(n), up);
  }
  return Vector3d::Zero();
}

class Builder {
 public:
  Builder(const std::vector<const ece::Ece*>& plan, const core::Obb& object,
          const Vector3d& gravity_W, const Isometry3d& X_WH_start, const Matrix3d& R_grasp,
          const AutomatonOptions& options)
      : plan_(plan), o_(options), object_(object), up_(-gravity_W.normalized()), R_grasp_(R_grasp) {
    const double half_height = object.HalfExtentAlong(up_);
    support_point_ = object.center() - half_height * up_;
    height_ = 2.0 * half_height;
    half_pass_ = object.HalfExtentAlong(R_grasp.col(0));
    half_close_ = object.HalfExtentAlong(R_grasp.col(1));
    cage_preshape_ = CagingPreshape(o_.hand, half_close_, o_.finger_gap_m);
    const double slide =
        SlidingPreshape(o_.hand, half_close_, o_.finger_gap_m, height_ + o_.finger_gap_m);
    slide_preshape_ = slide >= 0.0 ? slide : 0.0;
    // From the side (the approach about horizontal): the hand comes down on its side at the
    // pre-grasp, the fingers already open around the object.
    side_ = std::abs(R_grasp.col(2).dot(up_)) < 0.5;
    if (side_) {
      face_normal_ = Tangent(-R_grasp.col(2), up_);
      slide_preshape_ = cage_preshape_;
    }
    X_hand_ = X_WH_start;
    object_center_ = object.center();
    a_.X_WH_start = X_WH_start;
    a_.palm_face_offset_m = o_.hand.palm_face_offset_m;
  }

  HybridAutomaton Build() {
    if (!plan_.back()->is_goal()) {
      throw std::invalid_argument("control::BuildAutomaton: the plan's last ECE " +
                                  std::to_string(plan_.back()->id) + " is not a grasp");
    }
    AddApproach();
    for (std::size_t i = 0; i < plan_.size(); ++i) {
      const ece::Ece& e = *plan_[i];
      const ece::Ece* prev = i > 0 ? plan_[i - 1] : nullptr;
      const ece::Ece* next = i + 1 < plan_.size() ? plan_[i + 1] : nullptr;
      // A contact reached from free space (positioning, caging) needs a guarded move of its
      // own; a slide or push already drove into it.
      const bool guarded = prev != nullptr && e.kind != ece::EceKind::kPositioning &&
                           prev->kind != ece::EceKind::kSliding && IsContactGain(*prev, e);
      if (guarded) AddGuardedContact(e, *prev);
      switch (e.kind) {
        case ece::EceKind::kPositioning:
          AddPositioning(e, next);
          break;
        case ece::EceKind::kSliding:
          if (IsCaged(e)) {
            AddPush(e, next);
          } else {
            AddSlide(e, next);
          }
          break;
        case ece::EceKind::kCaging:
          AddCaging(e, next);
          break;
        case ece::EceKind::kSurfaceGrasp:
          AddClose(e, ModeKind::kSurfaceGrasp, side_ ? face_normal_ : up_, PressForce(e));
          break;
        case ece::EceKind::kWallGrasp:
          AddWallGrasp(e, prev, guarded);
          break;
        case ece::EceKind::kEdgeGrasp:
          AddEdgeGrasp(e, prev, guarded);
          break;
      }
    }
    AddLiftAndHold();
    return std::move(a_);
  }

 private:
  // --- Quantities of the ECEs ---

  double ContactForce(const ece::Ece& e) const {
    if (o_.contact_force_N > 0.0) return o_.contact_force_N;
    return HasForce(e.wrench) ? e.wrench.force_N.norm() : 5.0;
  }
  double PressForce(const ece::Ece& e) const {
    return o_.grasp_press_force_N > 0.0 ? o_.grasp_press_force_N : ContactForce(e);
  }
  // The normal of the surface a sliding ECE's wrench pushes the hand from.
  Vector3d SurfaceNormal(const ece::Ece& e) const {
    return HasForce(e.wrench) ? Vector3d(e.wrench.force_N.normalized()) : up_;
  }
  // A point of the plane the hand touches in a sliding ECE: its box's face opposite the
  // surface normal (the slab lies on the surface, or on the object for {caged}).
  Vector3d ContactPlanePoint(const ece::Ece& e) const {
    const Vector3d n = SurfaceNormal(e);
    return e.obb.center() - e.obb.HalfExtentAlong(n) * n;
  }
  double SupportHeight(const Vector3d& p) const { return (p - support_point_).dot(up_); }

  // The orientation of a mode exploiting `a` on the way to `b`: the pre-grasp orientation if
  // both hold it, else the cell of R_a ∩ R_b nearest to it.
  Matrix3d Orientation(const ece::Ece& a, const ece::Ece* b, bool* in_both) const {
    if (side_) {
      // A side grasp's ECEs hold the face's two rotations' cells; the hand keeps the pre-grasp
      // orientation, pitched from them (GraspOrientations), in every mode.
      const Eigen::Quaterniond pitched(R_grasp_);
      *in_both = a.orientations.ContainsRotation(pitched) &&
                 (b == nullptr || b->orientations.ContainsRotation(pitched));
      return R_grasp_;
    }
    const Eigen::Quaterniond preferred(R_grasp_);
    const bool a_has = a.orientations.ContainsRotation(preferred);
    const bool b_has = b == nullptr || b->orientations.ContainsRotation(preferred);
    if (a_has && b_has) {
      *in_both = true;
      return R_grasp_;
    }
    const core::OrientationSet both =
        b == nullptr ? a.orientations : a.orientations.And(b->orientations);
    const std::vector<int> cells = both.Cells();
    *in_both = !cells.empty();
    if (cells.empty()) return R_grasp_;
    const core::So3Grid& grid = both.grid();
    int best = cells.front();
    double best_distance = std::numeric_limits<double>::infinity();
    for (const int cell : cells) {
      const double d = core::So3Grid::Distance(grid.CellQuaternion(cell), preferred);
      if (d < best_distance) {
        best_distance = d;
        best = cell;
      }
    }
    return grid.CellRotation(best);
  }

  // The caging fingers reach at least 1 cm past the object's height: in the pre-grasp and while
  // sliding their tips rest on the support (they drag on it and feel its edge); otherwise the
  // palm rests on the object's top and the fingers hang above the support (found on generated
  // scenes: a 10.7 cm box, fingers reaching 10.6 cm, every push timed out waiting for the edge).
  bool FingersTouchTheSupport() const {
    return o_.hand.ReachBeyondPalm(cage_preshape_) >= height_ + 0.01;
  }

  // The pre-grasp pose over the object: palm over its centre, fingertips `clearance_m` above
  // the support (the palm face at least that far above the object's top).
  Isometry3d PreGrasp() const {
    if (side_) return SidePreGrasp(o_.clearance_m);
    const double reach = o_.hand.ReachBeyondPalm(cage_preshape_);
    const double height = std::max(reach, height_) + o_.clearance_m;
    const Vector3d p = object_center_ + (height - SupportHeight(object_center_)) * up_;
    return Pose(R_grasp_, p);
  }

  // How far the side hand reaches below H toward the support: the palm plate's front edge or
  // the tip of the lower of F1, F2 (its x is about vertical), pitched down by kSidePitch_rad.
  double SideLowerExtent() const {
    const double sin_pitch = std::max(0.0, -R_grasp_.col(2).dot(up_));
    const double cos_pitch = std::sqrt(1.0 - sin_pitch * sin_pitch);
    return std::max(o_.hand.palm_half_x_m * cos_pitch,
                    (o_.hand.finger_offset_x_m + o_.hand.finger_half_width_m) * cos_pitch +
                        o_.hand.ReachBeyondPalm(cage_preshape_) * sin_pitch);
  }
  // The side pre-grasp: the palm face `gap` in front of the object's face, the palm at the
  // object's mid-height, at most a finger's half width under its top (F3 stays on it) and at
  // least high enough for the lower fingertip to clear the support by a finger gap; where the
  // two bounds conflict (a low object), the lower one wins.
  Isometry3d SidePreGrasp(double gap) const {
    const double low = SideLowerExtent() + o_.finger_gap_m;
    const double high = height_ - o_.hand.finger_half_width_m;
    const double h = std::max(low, std::min(0.5 * height_, high));
    const Vector3d on_support = object_center_ - SupportHeight(object_center_) * up_;
    const Vector3d p =
        on_support + h * up_ + (object_.HalfExtentAlong(face_normal_) + gap) * face_normal_;
    return Pose(R_grasp_, p);
  }

  // --- Building blocks ---

  std::string ModeName(ModeKind kind, const ece::Ece* e, const std::string& phase) const {
    std::ostringstream name;
    name << a_.modes.size() << ' ' << ToString(kind);
    if (e != nullptr) name << " (ECE " << e->id << ')';
    if (!phase.empty()) name << ": " << phase;
    return name.str();
  }

  // A mode named by its index, kind, ECE and phase, with its ECE id and hand command.
  ControlMode NewMode(ModeKind kind, const ece::Ece* e, const std::string& phase,
                      const HandCommand& hand = HandCommand{}) const {
    ControlMode mode;
    mode.kind = kind;
    if (e != nullptr) mode.ece_id = e->id;
    mode.name = ModeName(kind, e, phase);
    mode.hand = hand;
    return mode;
  }

  PalmControl Motion(const std::vector<Waypoint>& waypoints, double speed) const {
    PalmControl palm;
    palm.waypoints = waypoints;
    palm.speed_m_per_s = speed;
    palm.angular_speed_rad_per_s = o_.angular_speed_rad_per_s;
    return palm;
  }

  // Force control along the surface normal n (the hand pushes with `force_N` into it), the
  // trajectory in the other directions.
  PalmControl ForceMotion(const std::vector<Waypoint>& waypoints, double speed, const Vector3d& n,
                          double force_N) const {
    PalmControl palm = Motion(waypoints, speed);
    palm.R_WT = FrameWithZ(n);
    palm.force_axes = {false, false, true};
    palm.wrench_T.force_N = Vector3d(0.0, 0.0, -force_N);
    return palm;
  }

  // Expected duration of a trajectory from the nominal hand pose through the waypoints.
  double Duration(const PalmControl& palm) const {
    Isometry3d X = X_hand_;
    double seconds = palm.start_delay_s;
    for (const Waypoint& w : palm.waypoints) {
      const Isometry3d Y = ResolveWaypoint(w, X);
      seconds += (Y.translation() - X.translation()).norm() / palm.speed_m_per_s +
                 RotationAngle(X.linear(), Y.linear()) / palm.angular_speed_rad_per_s;
      X = Y;
    }
    return seconds;
  }

  // Appends a mode, its switch to the next mode (conditions held for hold_s) and its timeout
  // switch to failure; the nominal hand pose moves to the trajectory's end. A mode in free
  // space (positioning, caging) also fails on an unexpected contact.
  void AddMode(ControlMode mode, std::vector<JumpCondition> conditions, double hold_s,
               double extra_expected_s, const std::string& timeout_what) {
    const int index = static_cast<int>(a_.modes.size());
    // In free space, guarded against unexpected contact: positioning and caging, unless the
    // mode starts in contact (a lift off the surface the hand slid on, pressing with the
    // contact force, would read leaving it as a collision).
    const bool starts_in_contact =
        !a_.modes.empty() &&
        std::any_of(a_.modes.back().palm.force_axes.begin(), a_.modes.back().palm.force_axes.end(),
                    [](bool b) { return b; });
    const bool free_space = (mode.kind == ModeKind::kPositioning ||
                             (mode.kind == ModeKind::kCaging && !mode.palm.force_axes[2])) &&
                            !starts_in_contact;
    const double expected = Duration(mode.palm) + extra_expected_s;
    const Isometry3d entry = X_hand_;  // relative waypoints are relative to it
    for (const Waypoint& w : mode.palm.waypoints) X_hand_ = ResolveWaypoint(w, entry);
    a_.modes.push_back(std::move(mode));
    ControlSwitch next;
    next.name = a_.modes.back().name + " done";
    next.source = index;
    next.target = index + 1;
    next.conditions = std::move(conditions);
    next.hold_s = hold_s;
    a_.switches.push_back(std::move(next));
    ControlSwitch timeout;
    const double limit = o_.timeout_factor * expected + o_.timeout_margin_s;
    timeout.name = a_.modes.back().name + " timeout";
    timeout.source = index;
    timeout.target = kFailed;
    timeout.conditions = {Clock{limit}};
    std::ostringstream reason;
    reason << timeout_what << " within " << Format(limit) << " s";
    timeout.failure_reason = reason.str();
    a_.switches.push_back(std::move(timeout));
    if (free_space) {
      ControlSwitch bump;
      bump.name = a_.modes.back().name + " collision";
      bump.source = index;
      bump.target = kFailed;
      bump.conditions = {WrenchMagnitude{o_.collision_force_N}};
      bump.hold_s = o_.wrench_hold_s;
      bump.failure_reason =
          "unexpected contact in free space (the F/T force changed by more than " +
          Format(o_.collision_force_N) + " N)";
      a_.switches.push_back(std::move(bump));
    }
  }

  // A second way on from the push toward an edge that AddMode added last, to the same next
  // mode: the palm at X_at_edge, where the fingers pass the edge as perceived (and where the
  // hand is modelled to be next, as after the wrench switch), `normal` force-controlled and not
  // measured. Fingers that pass the edge unloaded (the trailing ones carried the normal force
  // all along) tilt no wrench.
  void AddPastTheEdgeSwitch(const Isometry3d& X_at_edge, const Vector3d& normal) {
    ControlSwitch past;
    past.source = static_cast<int>(a_.modes.size()) - 1;
    past.name = a_.modes.back().name + " past the edge";
    past.target = past.source + 1;
    past.conditions = {PoseSwitch(Waypoint{X_at_edge, false}, normal)};
    a_.switches.push_back(std::move(past));
  }

  PoseReached PoseSwitch(const Waypoint& goal, const Vector3d& unmeasured = Vector3d::Zero(),
                         double tolerance_m = 0.0) const {
    PoseReached c;
    c.goal = goal;
    c.position_tolerance_m = tolerance_m > 0.0 ? tolerance_m : o_.position_tolerance_m;
    c.angle_tolerance_rad = o_.angle_tolerance_rad;
    c.unmeasured_axis_W = unmeasured;
    return c;
  }

  // A switch on the predicted change; components of it smaller than their threshold are noise
  // of perception (two estimates of one table's normal), not a prediction.
  WrenchChange WrenchSwitch(const core::Wrench& predicted) const {
    WrenchChange c;
    c.predicted_change_W = predicted;
    if (predicted.force_N.norm() < o_.contact_force_threshold_N &&
        predicted.torque_Nm.norm() >= o_.contact_torque_threshold_Nm) {
      c.predicted_change_W.force_N.setZero();
    }
    if (predicted.torque_Nm.norm() < o_.contact_torque_threshold_Nm &&
        predicted.force_N.norm() >= o_.contact_force_threshold_N) {
      c.predicted_change_W.torque_Nm.setZero();
    }
    c.force_threshold_N = o_.contact_force_threshold_N;
    c.torque_threshold_Nm = o_.contact_torque_threshold_Nm;
    return c;
  }

  // The switch of a push that waits for the fingers to pass an edge: the torque about the
  // fingertips' contact plane (under H, as deep as the caging pre-shape reaches), where their
  // friction on the support has no moment.
  WrenchChange EdgeSwitch(const core::Wrench& predicted) const {
    WrenchChange c = WrenchSwitch(predicted);
    c.torque_point_H = Vector3d(0.0, 0.0, o_.hand.ReachBeyondPalm(cage_preshape_));
    return c;
  }

  HandCommand Open(double proximal_rad) const {
    HandCommand hand;
    hand.action = HandCommand::Action::kOpen;
    hand.proximal_rad = proximal_rad;
    return hand;
  }
  HandCommand Close() const {
    HandCommand hand;
    hand.action = HandCommand::Action::kClose;
    hand.torque_limit_Nm = o_.grasp_torque_limit_Nm;
    return hand;
  }

  // The pre-shape the hand holds while exploiting `e`: the open sliding pre-shape before the
  // object is caged, the caging pre-shape from the caging ECE on.
  double PreshapeFor(const ece::Ece& e) const {
    return IsCaged(e) ? cage_preshape_ : slide_preshape_;
  }

  // --- The modes of each kind ---

  void AddApproach() {
    double first = slide_preshape_;
    for (const ece::Ece* e : plan_) {
      if (e->kind == ece::EceKind::kPositioning) continue;
      first = PreshapeFor(*e);
      break;
    }
    ControlMode mode = NewMode(ModeKind::kApproach, nullptr, "");
    mode.palm = Motion({Waypoint{X_hand_, false}}, o_.free_speed_m_per_s);
    mode.hand = Open(first);
    FingersAt fingers;
    fingers.proximal_rad = first;
    AddMode(std::move(mode), {fingers, PoseSwitch(Waypoint{X_hand_, false})}, 0.0, 1.0,
            "the fingers did not reach their pre-shape");
  }

  // Where the hand touches a sliding ECE's surface coming from `from`: beside the object on the
  // side the hand comes from, `run_up_m` before it, so that the slide carries the open fingers
  // past it (or on the object's top when the ECE is the object's own top face).
  Isometry3d TouchDown(const ece::Ece& slide, const ece::Ece& from, bool* in_both) const {
    if (side_) {
      // At the pre-grasp, the open fingers beside the object, the lower edge on the support.
      Isometry3d X = SidePreGrasp(o_.clearance_m);
      X.translation() -= (SupportHeight(X.translation()) - SideLowerExtent()) * up_;
      bool orientation_ok = false;
      X.linear() = Orientation(from, &slide, &orientation_ok);
      *in_both = orientation_ok && InBoth(from.obb, slide.obb, X.translation());
      return X;
    }
    const Vector3d n = SurfaceNormal(slide);
    const Vector3d plane = ContactPlanePoint(slide);
    const bool on_object_top = std::abs(SupportHeight(plane) - height_) < 0.01;
    const Vector3d center = object_center_ - (object_center_ - plane).dot(n) * n;
    Vector3d anchor = center;
    double reach = 0.0;
    if (!on_object_top) {
      const Vector3d x = Tangent(R_grasp_.col(0), n);
      const double side = (X_hand_.translation() - object_center_).dot(x) >= 0.0 ? 1.0 : -1.0;
      anchor = center + side * (half_pass_ + o_.hand.palm_half_x_m + o_.run_up_m) * x;
      reach = o_.hand.ReachBeyondPalm(slide_preshape_);
    }
    // Keep the touch-down inside both regions in the surface's plane.
    const std::optional<Vector3d> nearest =
        NearestInBoth(from.obb, slide.obb, anchor + (reach + o_.clearance_m) * n);
    Vector3d p = anchor;
    if (nearest) p = *nearest - (*nearest - plane).dot(n) * n;
    p += reach * n;
    bool orientation_ok = false;
    const Matrix3d R = Orientation(from, &slide, &orientation_ok);
    *in_both = orientation_ok && nearest && InBoth(from.obb, slide.obb, p);
    return Pose(R, p);
  }

  void AddPositioning(const ece::Ece& e, const ece::Ece* next) {
    ControlMode mode = NewMode(ModeKind::kPositioning, &e, "", Open(slide_preshape_));
    bool in_both = false;
    Isometry3d target = X_hand_;
    if (next != nullptr && next->kind == ece::EceKind::kSliding && IsContactGain(e, *next)) {
      bool touch_down_in_both = false;
      target = TouchDown(*next, e, &touch_down_in_both);
      target.translation() += o_.clearance_m * SurfaceNormal(*next);
      // The guarded move that follows ends in both; this target is clearance_m short of it.
      in_both = touch_down_in_both && InBoth(e.obb, next->obb, target.translation());
    } else if (next != nullptr) {
      const std::optional<Vector3d> p = NearestInBoth(e.obb, next->obb, object_center_);
      bool orientation_ok = false;
      target = Pose(Orientation(e, next, &orientation_ok), p ? *p : object_center_);
      in_both = p.has_value() && orientation_ok;
    }
    mode.target_in_intersection = in_both;
    mode.palm = Motion({Waypoint{target, false}}, o_.free_speed_m_per_s);
    AddMode(std::move(mode), {PoseSwitch(Waypoint{target, false})}, 0.0, 0.0,
            "the hand did not reach the next ECE's region");
  }

  // A guarded move from free space onto the surface of `e` (a slide's surface, or the
  // object's support for what follows caging) until the wrench changes as predicted.
  void AddGuardedContact(const ece::Ece& e, const ece::Ece& prev) {
    ControlMode mode = NewMode(ModeKindOf(e.kind), &e, "contact", Open(PreshapeFor(e)));
    const bool slide = e.kind == ece::EceKind::kSliding;
    // From the side the palm meets the object's face.
    const Vector3d n = slide ? SurfaceNormal(e) : side_ ? face_normal_ : up_;
    // The descent can only make the normal force; what else the change predicts (an edge's
    // torque, a wall's push) comes from the moves after it.
    const core::Wrench change = Minus(e.wrench, prev.wrench);
    core::Wrench predicted;
    const double along = change.force_N.dot(n);
    predicted.force_N = (along > kContactShare * ContactForce(e) ? along : ContactForce(e)) * n;
    const Vector3d depth = -(o_.clearance_m + o_.guarded_overshoot_m) * n;
    mode.palm = Motion({Waypoint{Pose(X_hand_.linear(), X_hand_.translation() + depth), false}},
                       o_.contact_speed_m_per_s);
    AddMode(std::move(mode), {WrenchSwitch(predicted)}, o_.wrench_hold_s, 0.0,
            "no contact with the surface");
    // The hand stops at the contact, not at the end of its guarded trajectory.
    X_hand_.translation() -= depth;
    X_hand_.translation() -= o_.clearance_m * n;
    if (side_ && !slide) {
      // A light object slides on its support before it pushes back: the palm a finger gap
      // past the face (the object pushed on by that much, so on the palm) is the contact too.
      ControlSwitch pushed;
      pushed.source = static_cast<int>(a_.modes.size()) - 1;
      pushed.name = a_.modes.back().name + " pushing";
      pushed.target = pushed.source + 1;
      // The pose switch fires within position_tolerance_m of its goal: the goal that far on.
      pushed.conditions = {PoseSwitch(
          Waypoint{Pose(X_hand_.linear(),
                        X_hand_.translation() - (o_.finger_gap_m + o_.position_tolerance_m) * n),
                   false})};
      a_.switches.push_back(std::move(pushed));
    }
  }

  // Sliding {away}: the open hand slides on the surface until it is over the object.
  void AddSlide(const ece::Ece& e, const ece::Ece* next) {
    ControlMode mode = NewMode(ModeKind::kSliding, &e, "", Open(slide_preshape_));
    const Vector3d n = SurfaceNormal(e);
    // Over the object; from the side, to the pre-grasp in front of its face.
    const Vector3d over = side_ ? SidePreGrasp(o_.clearance_m).translation() : object_center_;
    Vector3d p = over + (X_hand_.translation() - over).dot(n) * n;
    bool orientation_ok = false;
    const Matrix3d R = Orientation(e, next, &orientation_ok);
    if (next != nullptr) {
      mode.target_in_intersection = orientation_ok && InBoth(e.obb, next->obb, p);
    }
    const Waypoint target{Pose(R, p), false};
    mode.palm = ForceMotion({target}, o_.contact_speed_m_per_s, n, ContactForce(e));
    AddMode(std::move(mode), {PoseSwitch(target, n)}, 0.0, 0.0,
            "the hand did not slide over the object");
  }

  // Caging: lift off the surface, pre-shape the fingers around the object, palm over it.
  void AddCaging(const ece::Ece& e, const ece::Ece* next) {
    const Isometry3d pre = PreGrasp();
    const double rise =
        std::max(0.0, SupportHeight(pre.translation()) - SupportHeight(X_hand_.translation()));
    {
      ControlMode lift_off = NewMode(ModeKind::kCaging, &e, "lift off", Open(slide_preshape_));
      Isometry3d offset = Pose(X_hand_.linear(), rise * up_);
      const Waypoint up_by{offset, true};
      lift_off.palm = Motion({up_by}, o_.contact_speed_m_per_s);
      AddMode(std::move(lift_off), {PoseSwitch(up_by)}, 0.0, 0.0,
              "the hand did not lift off the surface");
    }
    ControlMode mode = NewMode(ModeKind::kCaging, &e, "", Open(cage_preshape_));
    bool orientation_ok = false;
    const Isometry3d target = Pose(Orientation(e, next, &orientation_ok), pre.translation());
    if (next != nullptr) {
      // The pre-grasp height comes from the fingers' reach; it may lie above the next slab.
      mode.target_in_intersection =
          orientation_ok && InBoth(e.obb, next->obb, target.translation());
    }
    mode.palm = Motion({Waypoint{target, false}}, o_.contact_speed_m_per_s);
    FingersAt fingers;
    fingers.proximal_rad = cage_preshape_;
    AddMode(std::move(mode), {PoseSwitch(Waypoint{target, false}), fingers}, 0.0, 1.0,
            "the hand did not reach the pre-grasp");
  }

  // Sliding {caged}: push the caged object along the support toward the next ECE.
  void AddPush(const ece::Ece& e, const ece::Ece* next) {
    ControlMode mode = NewMode(ModeKind::kSliding, &e, "push", Open(cage_preshape_));
    const Vector3d n = SurfaceNormal(e);
    std::vector<JumpCondition> conditions;
    Vector3d object_target = object_center_;
    double overshoot = 0.0;
    Vector3d direction = Vector3d::Zero();
    const char* failure = "the hand did not reach the next surface";
    bool feels_the_edge = false;
    if (next != nullptr && next->kind == ece::EceKind::kWallGrasp) {
      object_target = ObjectAtWall(*next, &direction);
      overshoot = o_.push_overshoot_m;
      failure = "the object did not meet the wall";
      WrenchChange wall_pushes_back = WrenchSwitch(Minus(next->wrench, e.wrench));
      wall_pushes_back.force_threshold_N = o_.wall_contact_force_N;
      conditions.push_back(wall_pushes_back);
    } else if (next != nullptr && next->kind == ece::EceKind::kEdgeGrasp) {
      // The fingers pass the edge about when the object's front reaches it. Fingers that hang
      // above the support (an object about as tall as they reach, the palm on its top) feel no
      // edge: then the palm's arrival where the object's front is at the edge is the switch.
      object_target = ObjectOverEdge(*next, 0.0, &direction);
      failure = "the object was not pushed to the edge";
      if (FingersTouchTheSupport()) {
        feels_the_edge = true;
        overshoot = o_.push_overshoot_m;
        failure = "the fingers did not pass the edge";
        conditions.push_back(EdgeSwitch(Minus(next->wrench, e.wrench)));
      }
    } else if (next != nullptr) {
      const std::optional<Vector3d> p = NearestInBoth(e.obb, next->obb, object_center_);
      if (p) object_target = *p - (*p - object_center_).dot(n) * n;
    }
    const Vector3d shift = object_target - object_center_;
    bool orientation_ok = false;
    const Matrix3d R = Orientation(e, next, &orientation_ok);
    const Vector3d p = X_hand_.translation() + shift + overshoot * direction;
    const Waypoint target{Pose(R, p), false};
    if (conditions.empty()) conditions.push_back(PoseSwitch(target, n));
    // A push toward a wall or an edge aims past the contact it waits for, out of the region.
    if (next != nullptr)
      mode.target_in_intersection = orientation_ok && InBoth(e.obb, next->obb, p);
    mode.palm = ForceMotion({target}, o_.contact_speed_m_per_s, n, ContactForce(e));
    AddMode(std::move(mode), conditions, o_.wrench_hold_s, 0.0, failure);
    if (feels_the_edge) AddPastTheEdgeSwitch(Pose(R, p - overshoot * direction), n);
    X_hand_.translation() -= overshoot * direction;
    object_center_ = object_target;
  }

  // The object's centre once pushed (along the support, away from the wall's normal) until its
  // side meets the wall of a wall-grasp ECE, kept within the ECE's extent along the edge;
  // *direction is the push direction.
  Vector3d ObjectAtWall(const ece::Ece& wall, Vector3d* direction) const {
    const Vector3d n_wall = wall.wrench.force_N.normalized();
    const Matrix3d& R = wall.obb.rotation();
    const Vector3d& half = wall.obb.half_extents();
    Vector3d away = R.col(1);
    if (away.dot(n_wall) < 0.0) away = -away;
    const Vector3d edge = wall.obb.center() - half.y() * away - half.z() * R.col(2);
    *direction = -Tangent(away, up_);
    // The object's side facing the wall (the push direction) on the wall's line: its centre
    // half its size in front of the wall.
    return PlaceAgainst(edge, R.col(0), half.x(), *direction, 0.0);
  }

  // The object's centre once pushed over the convex edge of an edge-grasp ECE until `fraction`
  // of its extent across the edge protrudes; *direction is "out" (past the edge). Only along
  // "out": a push cannot move the object along the edge (a target shifted along it had the hand
  // slide sideways off the object it pushed).
  Vector3d ObjectOverEdge(const ece::Ece& edge_ece, double fraction, Vector3d* direction) const {
    const Vector3d n = edge_ece.wrench.force_N.normalized();
    const Vector3d out = Tangent(edge_ece.wrench.torque_Nm.normalized().cross(n), up_);
    const Matrix3d& R = edge_ece.obb.rotation();
    const Vector3d edge = edge_ece.obb.center() - edge_ece.obb.half_extents().z() * R.col(2);
    *direction = out;
    const double extent = 2.0 * object_.HalfExtentAlong(out);
    const Vector3d placed =
        PlaceAgainst(edge, R.col(0), edge_ece.obb.half_extents().x(), out, fraction * extent);
    return object_center_ + (placed - object_center_).dot(out) * out;
  }

  // The object's centre with its side facing `toward` at `beyond_m` past the line through
  // `edge` along `along` (in the support's plane), its position along the line clamped to the
  // line's half length.
  Vector3d PlaceAgainst(const Vector3d& edge, const Vector3d& along_W, double half_length,
                        const Vector3d& toward, double beyond_m) const {
    const Vector3d along = Tangent(along_W, up_);
    const Vector3d t = Tangent(toward, up_);
    const Vector3d from_edge = object_center_ - edge;
    const double half_along = object_.HalfExtentAlong(along);
    const double s =
        std::clamp(from_edge.dot(along), -half_length + std::min(half_along, half_length),
                   half_length - std::min(half_along, half_length));
    const double across = beyond_m - object_.HalfExtentAlong(t);
    const Vector3d height = from_edge.dot(up_) * up_;
    return edge + s * along + across * t + height;
  }

  // Close the fingers with the wrist compliant along `n` (pushing with force_N), holding the
  // rest of the pose (force_N = 0: holding all of it).
  void AddClose(const ece::Ece& e, ModeKind kind, const Vector3d& n, double force_N,
                const Matrix3d* rotate_to = nullptr) {
    ControlMode mode;
    mode.kind = kind;
    mode.ece_id = e.id;
    mode.name = ModeName(kind, &e, "close");
    mode.hand = Close();
    Isometry3d hold = Pose(rotate_to != nullptr ? *rotate_to : X_hand_.linear(), Vector3d::Zero());
    mode.palm = force_N > 0.0
                    ? ForceMotion({Waypoint{hold, true}}, o_.contact_speed_m_per_s, n, force_N)
                    : Motion({Waypoint{hold, true}}, o_.contact_speed_m_per_s);
    FingersStalled stalled;
    AddMode(std::move(mode), {stalled}, o_.stall_hold_s, 2.0,
            "the fingers did not close on the object");
  }

  void AddWallGrasp(const ece::Ece& e, const ece::Ece* prev, bool guarded) {
    const Vector3d n_wall = HasForce(e.wrench) ? Vector3d(e.wrench.force_N.normalized()) : up_;
    if (guarded && prev != nullptr) {
      // Caged from free space, not pushed yet: push toward the wall until it pushes back.
      ControlMode mode = NewMode(ModeKind::kWallGrasp, &e, "to the wall", Open(cage_preshape_));
      Vector3d direction = Vector3d::Zero();
      const Vector3d target_object = ObjectAtWall(e, &direction);
      const Vector3d p = X_hand_.translation() + (target_object - object_center_) +
                         o_.push_overshoot_m * direction;
      mode.palm = ForceMotion({Waypoint{Pose(X_hand_.linear(), p), false}},
                              o_.contact_speed_m_per_s, up_, ContactForce(e));
      core::Wrench predicted;
      predicted.force_N = Tangent(n_wall, up_) * ContactForce(e);
      // The wall's threshold, as for a caged slide into it: the box's friction or a gentle
      // slope it climbs is not a wall.
      WrenchChange wall_pushes_back = WrenchSwitch(predicted);
      wall_pushes_back.force_threshold_N = o_.wall_contact_force_N;
      AddMode(std::move(mode), {wall_pushes_back}, o_.wrench_hold_s, 0.0,
              "the object did not meet the wall");
      X_hand_.translation() = p - o_.push_overshoot_m * direction;
      object_center_ = target_object;
    }
    bool orientation_ok = false;
    const Matrix3d R = prev != nullptr ? Orientation(*prev, &e, &orientation_ok) : R_grasp_;
    AddClose(e, ModeKind::kWallGrasp, n_wall, PressForce(e), &R);
    a_.modes.back().target_in_intersection = orientation_ok;
  }

  void AddEdgeGrasp(const ece::Ece& e, const ece::Ece* prev, bool guarded) {
    Vector3d out = Vector3d::Zero();
    if (guarded && HasTorque(e.wrench)) {
      // Caged from free space: push toward the edge until the fingers passing it tilt the
      // wrench as the ECE predicts; fingers above the support feel no edge, and the palm's
      // arrival where the object's front is at the edge is the switch.
      ControlMode mode = NewMode(ModeKind::kEdgeGrasp, &e, "to the edge", Open(cage_preshape_));
      const Vector3d at_edge = ObjectOverEdge(e, 0.0, &out);
      const bool feel = FingersTouchTheSupport();
      const double overshoot = feel ? o_.push_overshoot_m : 0.0;
      const Vector3d p = X_hand_.translation() + (at_edge - object_center_) + overshoot * out;
      const Waypoint target{Pose(X_hand_.linear(), p), false};
      mode.palm = ForceMotion({target}, o_.contact_speed_m_per_s, up_, ContactForce(e));
      core::Wrench predicted;
      predicted.torque_Nm = e.wrench.torque_Nm;
      if (feel) {
        AddMode(std::move(mode), {EdgeSwitch(predicted)}, o_.wrench_hold_s, 0.0,
                "the fingers did not pass the edge");
        AddPastTheEdgeSwitch(Pose(X_hand_.linear(), p - overshoot * out), up_);
      } else {
        AddMode(std::move(mode), {PoseSwitch(target, up_)}, 0.0, 0.0,
                "the object was not pushed to the edge");
      }
      X_hand_.translation() = p - overshoot * out;
      object_center_ = at_edge;
    }
    // How far to push: edge_protrusion_fraction, or for a wrap the finger pair's width.
    ObjectOverEdge(e, 0.0, &out);
    const double extent = 2.0 * object_.HalfExtentAlong(out);
    const double wrap_fraction = o_.min_wrap_protrusion_m / extent;
    const bool wrap = wrap_fraction <= o_.max_protrusion_fraction;
    const double fraction =
        wrap ? std::max(o_.edge_protrusion_fraction, wrap_fraction) : o_.edge_protrusion_fraction;
    const Vector3d target_object = ObjectOverEdge(e, fraction, &out);
    {
      // Push on until the object protrudes.
      ControlMode mode = NewMode(ModeKind::kEdgeGrasp, &e, "protrude", Open(cage_preshape_));
      bool orientation_ok = false;
      const Matrix3d R = prev != nullptr ? Orientation(*prev, &e, &orientation_ok) : R_grasp_;
      // The trailing fingers push the object from behind: it lags the hand by the fingers'
      // gap, so the hand goes that much further.
      const Vector3d p =
          X_hand_.translation() + (target_object - object_center_) + o_.finger_gap_m * out;
      const Waypoint target{Pose(R, p), false};
      mode.target_in_intersection = orientation_ok && e.obb.Contains(p, 1e-3);
      mode.palm = ForceMotion({target}, o_.contact_speed_m_per_s, up_, ContactForce(e));
      AddMode(std::move(mode), {PoseSwitch(target, up_)}, 0.0, 0.0,
              "the object was not pushed over the edge");
      object_center_ = target_object;
    }
    const double protrusion = fraction * extent;
    if (wrap) {
      AddWrap(e, out, protrusion);
    } else {
      // Too little protrudes to wrap: the leading fingers, past the edge, pinch the object's
      // front low (below the support's level) against the trailing ones.
      AddClose(e, ModeKind::kEdgeGrasp, up_, PressForce(e));
    }
  }

  // R_WH rotated about `axis_W` by the middle of the angles (-1.5..1.5 rad, 0.05 steps) at
  // which `e` holds it; R_WH itself when it holds none.
  Matrix3d TiltedInto(const ece::Ece& e, const Matrix3d& R_WH, const Vector3d& axis_W) const {
    double first = 0.0, last = 0.0;
    bool any = false;
    for (double angle = -1.5; angle <= 1.5 + 1e-9; angle += 0.05) {
      const Matrix3d R = Eigen::AngleAxisd(angle, axis_W.normalized()).toRotationMatrix() * R_WH;
      if (!e.orientations.ContainsRotation(Eigen::Quaterniond(R))) continue;
      if (!any) first = angle;
      last = angle;
      any = true;
    }
    if (!any) return R_WH;
    return Eigen::AngleAxisd(0.5 * (first + last), axis_W.normalized()).toRotationMatrix() * R_WH;
  }

  // The palm face above the protruding part's top when the fingers wrap it [m].
  static constexpr double kWrapGap_m = 0.005;

  // The fingers wrap the part of the object that protrudes over the edge: lift off, turn the
  // hand to close along the edge over the protruding part (the fingers pass the edge into the
  // free space beside the support), come down to just above the object's top, close holding
  // the pose (a push down would lever the object over the edge).
  void AddWrap(const ece::Ece& e, const Vector3d& out, double protrusion) {
    const Vector3d along = Tangent(out.cross(up_), up_);
    // Twice the caging gap: the pushed object may have drifted along the edge.
    const double wrap_preshape =
        CagingPreshape(o_.hand, object_.HalfExtentAlong(along), 2.0 * o_.finger_gap_m);
    // H over the middle of the protruding part, the palm face clearance_m above its top.
    const Vector3d over = object_center_ + (object_.HalfExtentAlong(out) - 0.5 * protrusion) * out +
                          (0.5 * height_ + o_.clearance_m) * up_;
    // Close along the edge, turning as little as possible from the pushing orientation, the
    // approach tilted toward the open side by the middle of the tilts the ECE holds (its
    // nominal approach).
    Matrix3d R_down;
    Vector3d y = along;
    if (y.dot(X_hand_.linear().col(0)) < 0.0) y = -y;
    R_down << y.cross(-up_), y, -up_;
    const Matrix3d R = TiltedInto(e, R_down, y.cross(out).dot(up_) >= 0.0 ? y : Vector3d(-y));
    {
      ControlMode mode = NewMode(ModeKind::kEdgeGrasp, &e, "release", Open(cage_preshape_));
      const double rise =
          std::max(0.0, SupportHeight(over) - SupportHeight(X_hand_.translation())) +
          o_.hand.ReachBeyondPalm(cage_preshape_);
      const Waypoint up_by{Pose(X_hand_.linear(), rise * up_), true};
      mode.palm = Motion({up_by}, o_.contact_speed_m_per_s);
      AddMode(std::move(mode), {PoseSwitch(up_by)}, 0.0, 0.0,
              "the hand did not release the object");
    }
    {
      ControlMode mode =
          NewMode(ModeKind::kEdgeGrasp, &e, "over the protrusion", Open(wrap_preshape));
      const Vector3d high = over + (X_hand_.translation() - over).dot(up_) * up_;
      const Waypoint across{Pose(R, high), false};
      const Waypoint down{Pose(R, over), false};
      mode.palm = Motion({across, down}, o_.contact_speed_m_per_s);
      bool orientation_ok = e.orientations.ContainsRotation(Eigen::Quaterniond(R));
      mode.target_in_intersection = orientation_ok && e.obb.Contains(over, 1e-3);
      FingersAt fingers;
      fingers.proximal_rad = wrap_preshape;
      AddMode(std::move(mode), {PoseSwitch(down), fingers}, 0.0, 1.0,
              "the hand did not get over the protruding part");
    }
    {
      // Down to just above the top: pressing on the protruding part would lever the object
      // over the edge (its centre of mass is a few cm inside it).
      ControlMode mode =
          NewMode(ModeKind::kEdgeGrasp, &e, "onto the protrusion", Open(wrap_preshape));
      // A tilted palm plate reaches below H's origin: its lowest corner stays kWrapGap_m above.
      double dip = 0.0;
      for (const double sx : {-1.0, 1.0}) {
        for (const double sy : {-1.0, 1.0}) {
          const Vector3d corner(sx * o_.hand.palm_half_x_m, sy * o_.hand.palm_half_y_m, 0.0);
          dip = std::max(dip, -(R * corner).dot(up_));
        }
      }
      const Waypoint down{Pose(R, over - (o_.clearance_m - kWrapGap_m - dip) * up_), false};
      mode.palm = Motion({down}, o_.contact_speed_m_per_s);
      AddMode(std::move(mode), {PoseSwitch(down)}, 0.0, 0.0,
              "the palm did not come down over the object's top");
      X_hand_ = down.X_WH;
    }
    AddClose(e, ModeKind::kEdgeGrasp, up_, 0.0);
  }

  void AddLiftAndHold() {
    {
      ControlMode mode = NewMode(ModeKind::kLift, nullptr, "", Close());
      const Waypoint up_by{Pose(X_hand_.linear(), o_.lift_m * up_), true};
      mode.palm = Motion({up_by}, o_.contact_speed_m_per_s * 2.0);
      AddMode(std::move(mode), {PoseSwitch(up_by, Vector3d::Zero(), o_.lift_tolerance_m)}, 0.0, 0.0,
              "the hand did not lift the object");
    }
    ControlMode mode = NewMode(ModeKind::kHold, nullptr, "", Close());
    mode.palm = Motion({Waypoint{Pose(X_hand_.linear(), Vector3d::Zero()), true}},
                       o_.contact_speed_m_per_s);
    AddMode(std::move(mode), {Clock{o_.hold_s}}, 0.0, o_.hold_s, "the hold did not end");
    a_.switches[a_.switches.size() - 2].target = kSucceeded;
  }

  const std::vector<const ece::Ece*>& plan_;
  const AutomatonOptions& o_;
  core::Obb object_;
  Vector3d up_;
  Matrix3d R_grasp_;
  Vector3d support_point_;
  double height_ = 0.0;
  double half_pass_ = 0.0;
  double half_close_ = 0.0;
  double cage_preshape_ = 0.0;
  double slide_preshape_ = 0.0;
  bool side_ = false;                        // a side grasp: palm facing the object's face
  Vector3d face_normal_ = Vector3d::Zero();  // that face's outward normal (side_ only)
  // Where the hand and the object are expected to be when the next mode starts.
  Isometry3d X_hand_;
  Vector3d object_center_;
  HybridAutomaton a_;
};

std::vector<const ece::Ece*> PlanEces(const planning::Plan& plan,
                                      const std::vector<ece::Ece>& eces) {
  ECGRASP_THROW_UNLESS(!plan.ece_ids.empty(), "control::BuildAutomaton: the plan is empty");
  std::vector<const ece::Ece*> result;
  for (const int id : plan.ece_ids) result.push_back(&EceById(eces, id));
  return result;
}

void CheckInputs(const core::Obb& object_W, const Eigen::Vector3d& gravity_W,
                 const Eigen::Isometry3d& X_WH_start) {
  ECGRASP_THROW_UNLESS(object_W.center().allFinite() && object_W.half_extents().allFinite(),
                       "control::BuildAutomaton: the object box must be finite");
  ECGRASP_THROW_UNLESS(gravity_W.allFinite() && gravity_W.norm() > 1e-9,
                       "control::BuildAutomaton: gravity must be finite and non-zero");
  ECGRASP_THROW_UNLESS(X_WH_start.matrix().allFinite(),
                       "control::BuildAutomaton: the start pose must be finite");
}

}  // namespace

bool AutomatonOptions::IsValid(std::string* error) const {
  std::string message;
  if (!hand.IsValid(&message)) message = "hand." + message;
  auto check = [&message](double value, const char* name, bool allow_zero) {
    if (message.empty() && !(std::isfinite(value) && (allow_zero ? value >= 0.0 : value > 0.0))) {
      message = std::string(name) +
                (allow_zero ? " must be a finite number >= 0" : " must be a finite number > 0");
    }
  };
  check(free_speed_m_per_s, "free_speed_m_per_s", false);
  check(contact_speed_m_per_s, "contact_speed_m_per_s", false);
  check(angular_speed_rad_per_s, "angular_speed_rad_per_s", false);
  check(clearance_m, "clearance_m", true);
  check(guarded_overshoot_m, "guarded_overshoot_m", false);
  check(finger_gap_m, "finger_gap_m", true);
  check(run_up_m, "run_up_m", true);
  check(push_overshoot_m, "push_overshoot_m", true);
  check(edge_protrusion_fraction, "edge_protrusion_fraction", true);
  check(min_wrap_protrusion_m, "min_wrap_protrusion_m", false);
  check(max_protrusion_fraction, "max_protrusion_fraction", true);
  if (message.empty() && edge_protrusion_fraction >= 0.5) {
    message = "edge_protrusion_fraction must be < 0.5 (the object would fall off the edge)";
  }
  if (message.empty() && max_protrusion_fraction >= 0.5) {
    message = "max_protrusion_fraction must be < 0.5 (the object would fall off the edge)";
  }
  check(contact_force_threshold_N, "contact_force_threshold_N", false);
  check(wall_contact_force_N, "wall_contact_force_N", false);
  check(contact_torque_threshold_Nm, "contact_torque_threshold_Nm", false);
  check(wrench_hold_s, "wrench_hold_s", true);
  check(collision_force_N, "collision_force_N", false);
  check(position_tolerance_m, "position_tolerance_m", false);
  check(angle_tolerance_rad, "angle_tolerance_rad", false);
  check(timeout_factor, "timeout_factor", false);
  check(timeout_margin_s, "timeout_margin_s", true);
  check(grasp_torque_limit_Nm, "grasp_torque_limit_Nm", false);
  check(grasp_press_force_N, "grasp_press_force_N", true);
  check(stall_hold_s, "stall_hold_s", true);
  check(contact_force_N, "contact_force_N", true);
  check(lift_m, "lift_m", false);
  check(lift_tolerance_m, "lift_tolerance_m", false);
  check(hold_s, "hold_s", false);
  if (message.empty() && grasp_orientation < 0) message = "grasp_orientation must be >= 0";
  if (error != nullptr) *error = message;
  return message.empty();
}

std::vector<Eigen::Matrix3d> GraspOrientations(const planning::Plan& plan,
                                               const std::vector<ece::Ece>& eces,
                                               const core::Obb& object_W,
                                               const Eigen::Vector3d& gravity_W,
                                               const Eigen::Isometry3d& X_WH_start) {
  CheckInputs(object_W, gravity_W, X_WH_start);
  const std::vector<const ece::Ece*> plan_eces = PlanEces(plan, eces);
  const Vector3d up = -gravity_W.normalized();
  const core::UprightAxes axes =
      core::UprightAxesOf(object_W.rotation(), object_W.half_extents(), up);
  const ece::Ece* caging = nullptr;
  for (const ece::Ece* e : plan_eces) {
    if (e->kind == ece::EceKind::kCaging) caging = e;
  }
  const Vector3d push = PushDirection(plan_eces, up);
  struct Candidate {
    Matrix3d R;
    double preference;  // smaller first
  };
  std::vector<Candidate> candidates;
  for (const int axis : {axes.shorter, axes.longer}) {
    const Vector3d closing = Tangent(object_W.rotation().col(axis), up);
    for (const double sign : {1.0, -1.0}) {
      const Vector3d y = sign * closing;
      const Vector3d z = -up;
      Matrix3d R;
      R << y.cross(z), y, z;
      if (caging != nullptr && !caging->orientations.ContainsRotation(Eigen::Quaterniond(R))) {
        continue;
      }
      // Closing along the push first (the fingers cage the object where it is pushed), else
      // across the shorter side; then the least rotation from the start.
      const double axis_rank =
          push.norm() > 0.0 ? 1.0 - std::abs(y.dot(push)) : (axis == axes.shorter ? 0.0 : 1.0);
      // A push is led by F3 (on H's +y side) and made by the pair F1, F2 behind the object:
      // two contacts push it straight, one alone lets it turn and drift sideways (the banana
      // drifted 4 cm pushed by F3). The worm drives keep F3 from giving way when the pair
      // closes against it.
      const bool pair_leads = push.norm() > 0.0 && y.dot(push) < 0.0;
      candidates.push_back(
          {R, 10.0 * axis_rank + (pair_leads ? 5.0 : 0.0) + RotationAngle(X_WH_start.linear(), R)});
    }
  }
  // A side pre-grasp (its caging ECE beside the object, holding no approach from above): the
  // palm facing that face, closing along it, either way; the least rotation from the start
  // first. Not checked against the caging ECE's cells: the face's rotations for this object
  // box (the true one, in simulation) may fall in a neighbouring cell of those of the
  // perceived box.
  const Vector3d offset =
      caging != nullptr ? Vector3d(caging->obb.center() - object_W.center()) : Vector3d::Zero();
  const Vector3d n = Tangent(offset, up);
  if (candidates.empty() && caging != nullptr && n.norm() > 0.0 &&
      offset.dot(n) > object_W.HalfExtentAlong(n)) {
    for (const double sign : {1.0, -1.0}) {
      const Vector3d z = -n;
      const Vector3d y = sign * up.cross(n);
      Matrix3d R;
      R << y.cross(z), y, z;
      // Pitched down about the closing axis: the lower fingertip, not the arm's wrist behind
      // the palm (4.5–5.7 cm round the wrist centre, 1–2 cm below the palm's edge), comes down
      // on the support first.
      const Matrix3d pitch = Eigen::AngleAxisd(kSidePitch_rad, y).toRotationMatrix();
      R = (pitch * R).col(2).dot(up) < 0.0 ? Matrix3d(pitch * R) : Matrix3d(pitch.transpose() * R);
      candidates.push_back({R, RotationAngle(X_WH_start.linear(), R)});
    }
  }
  std::stable_sort(
      candidates.begin(), candidates.end(),
      [](const Candidate& a, const Candidate& b) { return a.preference < b.preference; });
  std::vector<Matrix3d> result;
  for (const Candidate& c : candidates) result.push_back(c.R);
  return result;
}

HybridAutomaton BuildAutomaton(const planning::Plan& plan, const std::vector<ece::Ece>& eces,
                               const core::Obb& object_W, const Eigen::Vector3d& gravity_W,
                               const Eigen::Isometry3d& X_WH_start,
                               const AutomatonOptions& options) {
  std::string error;
  ECGRASP_THROW_UNLESS(options.IsValid(&error),
                       "control::BuildAutomaton: AutomatonOptions." << error);
  const std::vector<Eigen::Matrix3d> orientations =
      GraspOrientations(plan, eces, object_W, gravity_W, X_WH_start);
  ECGRASP_THROW_UNLESS(!orientations.empty(),
                       "control::BuildAutomaton: the plan's caging ECE holds no pre-grasp "
                       "orientation of the object box");
  ECGRASP_THROW_UNLESS(options.grasp_orientation < static_cast<int>(orientations.size()),
                       "control::BuildAutomaton: grasp_orientation "
                           << options.grasp_orientation << " but the plan has "
                           << orientations.size() << " pre-grasp orientations");
  const std::vector<const ece::Ece*> plan_eces = PlanEces(plan, eces);
  Builder builder(plan_eces, object_W, gravity_W, X_WH_start,
                  orientations[static_cast<std::size_t>(options.grasp_orientation)], options);
  HybridAutomaton automaton = builder.Build();
  automaton.plan_ece_ids = plan.ece_ids;
  automaton.grasp_kind = plan_eces.back()->kind;
  std::ostringstream name;
  name << "plan";
  for (const int id : plan.ece_ids) name << '_' << id;
  automaton.name = name.str();
  // Degenerate ECEs (a wall-grasp wrench along gravity, two consecutive ECEs with the same
  // wrench: no change to switch on) give no valid automaton.
  ECGRASP_THROW_UNLESS(automaton.IsValid(&error),
                       "control::BuildAutomaton: " << automaton.name << ": the ECEs give no "
                                                   << "valid automaton: " << error);
  return automaton;
}

}  // namespace ecgrasp::control
