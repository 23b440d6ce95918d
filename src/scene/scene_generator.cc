#include "ecgrasp/scene/scene_generator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>

#include "../core/validity.h"
#include "ecgrasp/core/check.h"
#include "ecgrasp/core/obb.h"

namespace ecgrasp::scene {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kOpen = std::numeric_limits<double>::infinity();

// Uniform numbers from std::mt19937_64's raw output only: the engine's sequence is fixed by
// the standard, the distributions of <random> are not, and a seed must give the same scene
// with every standard library.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  /// In [0, 1), 53 random bits.
  double Unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Unit(); }
  /// In [lo, hi]; the modulo bias (< 2^-40 for these ranges) does not matter here.
  int Integer(int lo, int hi) {
    return lo + static_cast<int>(engine_() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  bool Chance(double p) { return Unit() < p; }

 private:
  std::mt19937_64 engine_;
};

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

Eigen::Matrix3d Yaw(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Eigen::Isometry3d Pose(const Eigen::Vector3d& p, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Yaw(yaw);
  X.translation() = p;
  return X;
}

// The bounding box of a box or cylinder primitive; nullopt for a plane.
std::optional<core::Obb> BoundingObb(const Primitive& p) {
  switch (p.type) {
    case PrimitiveType::kBox:
      return core::Obb(p.X_WP.translation(), p.X_WP.linear(), 0.5 * p.extents_m);
    case PrimitiveType::kCylinder:
      return core::Obb(p.X_WP.translation(), p.X_WP.linear(),
                       Eigen::Vector3d(p.radius_m, p.radius_m, 0.5 * p.length_m));
    case PrimitiveType::kPlane:
      return std::nullopt;
  }
  return std::nullopt;
}

bool OverlapsAny(const core::Obb& box, const std::vector<Primitive>& primitives) {
  for (const Primitive& p : primitives) {
    const std::optional<core::Obb> bounds = BoundingObb(p);
    if (bounds && box.Overlaps(*bounds)) return true;
  }
  return false;
}

// Does the segment a-b meet the box? (Slab test in the box frame.)
bool SegmentHits(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const core::Obb& box) {
  const Eigen::Vector3d a_B = box.rotation().transpose() * (a - box.center());
  const Eigen::Vector3d d_B = box.rotation().transpose() * (b - a);
  double t0 = 0.0;
  double t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double h = box.half_extents()[k];
    if (std::abs(d_B[k]) < 1e-12) {
      if (std::abs(a_B[k]) > h) return false;
      continue;
    }
    double lo = (-h - a_B[k]) / d_B[k];
    double hi = (h - a_B[k]) / d_B[k];
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(t0, lo);
    t1 = std::min(t1, hi);
    if (t0 > t1) return false;
  }
  return true;
}

// The camera optical frame C (x right, y down, z forward) at p_WC looking at p_Waim, with
// image "up" towards +W.z. @pre the line of sight is not vertical.
Eigen::Isometry3d LookAt(const Eigen::Vector3d& p_WC, const Eigen::Vector3d& p_Waim) {
  const Eigen::Vector3d z = (p_Waim - p_WC).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear().col(0) = x;
  X_WC.linear().col(1) = y;
  X_WC.linear().col(2) = z;
  X_WC.translation() = p_WC;
  return X_WC;
}

// A horizontal top face of a box primitive, axis-aligned in the layout frame R (the layout is
// built in R: supports face the robot along −R.x, walls stand at their +x side; R is rotated
// into W at the end).
struct Support {
  double x0 = 0.0, x1 = 0.0, y0 = 0.0, y1 = 0.0;  // the face [m]
  double top_z = 0.0;
  double clear_height = kOpen;  // free height above the face [m]
  bool convex_front = true;     // the −x border is a free convex edge
  bool wall_back = false;       // a vertical face stands along the +x border
  bool wall_left = false;       // ... the −y border
  bool wall_right = false;      // ... the +y border
  double area() const { return (x1 - x0) * (y1 - y0); }
};

// A piece of clutter in its own frame I: origin at the center of its footprint on the support,
// z up. Part names are suffixes of the item name ("" for a one-part item).
struct Item {
  std::string prefix;
  std::vector<Primitive> parts;                    // X_WP holds X_IP
  Eigen::Vector3d lo_I = Eigen::Vector3d::Zero();  // bounding box of the parts in I
  Eigen::Vector3d hi_I = Eigen::Vector3d::Zero();
};

class ItemMaker {
 public:
  explicit ItemMaker(std::string prefix) { item_.prefix = std::move(prefix); }

  ItemMaker& Box(const std::string& suffix, const Eigen::Vector3d& bottom_center_I,
                 const Eigen::Vector3d& extents, double yaw = 0.0) {
    Primitive p;
    p.name = suffix;
    p.type = PrimitiveType::kBox;
    p.extents_m = extents;
    p.X_WP = Pose(bottom_center_I + Eigen::Vector3d(0, 0, 0.5 * extents.z()), yaw);
    const Eigen::Vector3d half = (p.X_WP.linear().cwiseAbs() * (0.5 * extents));
    Grow(p.X_WP.translation() - half, p.X_WP.translation() + half);
    item_.parts.push_back(std::move(p));
    return *this;
  }

  ItemMaker& Cylinder(const std::string& suffix, const Eigen::Vector3d& bottom_center_I,
                      double radius, double length) {
    Primitive p;
    p.name = suffix;
    p.type = PrimitiveType::kCylinder;
    p.radius_m = radius;
    p.length_m = length;
    p.X_WP = Pose(bottom_center_I + Eigen::Vector3d(0, 0, 0.5 * length), 0.0);
    const Eigen::Vector3d half(radius, radius, 0.5 * length);
    Grow(p.X_WP.translation() - half, p.X_WP.translation() + half);
    item_.parts.push_back(std::move(p));
    return *this;
  }

  Item Done() { return std::move(item_); }

 private:
  void Grow(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    if (item_.parts.empty()) {
      item_.lo_I = lo;
      item_.hi_I = hi;
    } else {
      item_.lo_I = item_.lo_I.cwiseMin(lo);
      item_.hi_I = item_.hi_I.cwiseMax(hi);
    }
  }
  Item item_;
};

// ----------------------------------------------------------------------------- the catalog

Item StorageBox(Random& rng) {
  return ItemMaker("box")
      .Box("", Eigen::Vector3d::Zero(),
           Eigen::Vector3d(rng.Uniform(0.10, 0.32), rng.Uniform(0.10, 0.30),
                           rng.Uniform(0.06, 0.25)))
      .Done();
}

Item Mug(Random& rng) {
  const double r = rng.Uniform(0.035, 0.045);
  const double h = rng.Uniform(0.08, 0.11);
  return ItemMaker("mug")
      .Cylinder("", Eigen::Vector3d::Zero(), r, h)
      .Box("_handle", Eigen::Vector3d(r + 0.01, 0, 0.25 * h), Eigen::Vector3d(0.02, 0.012, 0.5 * h))
      .Done();
}

Item Can(Random& rng) {
  return ItemMaker("can")
      .Cylinder("", Eigen::Vector3d::Zero(), rng.Uniform(0.032, 0.034), rng.Uniform(0.11, 0.125))
      .Done();
}

Item Bottle(Random& rng) {
  const double r = rng.Uniform(0.03, 0.045);
  const double h = rng.Uniform(0.17, 0.25);
  return ItemMaker("bottle")
      .Cylinder("", Eigen::Vector3d::Zero(), r, h)
      .Cylinder("_neck", Eigen::Vector3d(0, 0, h), rng.Uniform(0.012, 0.016),
                rng.Uniform(0.05, 0.09))
      .Done();
}

Item Jar(Random& rng) {
  return ItemMaker("jar")
      .Cylinder("", Eigen::Vector3d::Zero(), rng.Uniform(0.04, 0.06), rng.Uniform(0.09, 0.18))
      .Done();
}

Item Vase(Random& rng) {
  return ItemMaker("vase")
      .Cylinder("", Eigen::Vector3d::Zero(), rng.Uniform(0.04, 0.07), rng.Uniform(0.14, 0.30))
      .Done();
}

Item PenCup(Random& rng) {
  return ItemMaker("pen_cup")
      .Cylinder("", Eigen::Vector3d::Zero(), rng.Uniform(0.03, 0.045), rng.Uniform(0.09, 0.12))
      .Done();
}

Item Kettle(Random& rng) {
  const double h = rng.Uniform(0.18, 0.24);
  return ItemMaker("kettle")
      .Cylinder("_base", Eigen::Vector3d::Zero(), rng.Uniform(0.08, 0.09), 0.02)
      .Cylinder("", Eigen::Vector3d(0, 0, 0.02), rng.Uniform(0.07, 0.08), h)
      .Done();
}

Item BookStack(Random& rng) {
  ItemMaker maker("book_stack");
  const int n = rng.Integer(1, 4);
  double z = 0.0;
  double length = rng.Uniform(0.18, 0.30);
  double width = rng.Uniform(0.12, 0.22);
  for (int k = 0; k < n; ++k) {
    const double t = rng.Uniform(0.015, 0.05);
    maker.Box("_" + std::to_string(k), Eigen::Vector3d(0, 0, z), Eigen::Vector3d(length, width, t),
              rng.Uniform(-0.15, 0.15));
    z += t;
    length *= rng.Uniform(0.85, 1.0);
    width *= rng.Uniform(0.85, 1.0);
  }
  return maker.Done();
}

Item PaperStack(Random& rng) {
  return ItemMaker("papers")
      .Box("", Eigen::Vector3d::Zero(), Eigen::Vector3d(0.297, 0.21, rng.Uniform(0.005, 0.04)))
      .Done();
}

Item Keyboard(Random& rng) {
  return ItemMaker("keyboard")
      .Box("", Eigen::Vector3d::Zero(),
           Eigen::Vector3d(rng.Uniform(0.13, 0.17), rng.Uniform(0.40, 0.46),
                           rng.Uniform(0.02, 0.035)))
      .Done();
}

Item Mouse(Random&) {
  return ItemMaker("mouse")
      .Box("", Eigen::Vector3d::Zero(), Eigen::Vector3d(0.11, 0.06, 0.035))
      .Done();
}

// A flat screen on a neck on a foot; the screen faces −x.
Item Monitor(Random& rng) {
  const Eigen::Vector3d foot(rng.Uniform(0.16, 0.24), rng.Uniform(0.18, 0.26),
                             rng.Uniform(0.012, 0.02));
  const Eigen::Vector3d screen(rng.Uniform(0.03, 0.06), rng.Uniform(0.45, 0.70),
                               rng.Uniform(0.28, 0.42));
  const double screen_bottom = foot.z() + rng.Uniform(0.05, 0.14);
  const double neck_x = 0.5 * foot.x() - 0.03;
  return ItemMaker("monitor")
      .Box("_foot", Eigen::Vector3d::Zero(), foot)
      .Box("_neck", Eigen::Vector3d(neck_x, 0, foot.z()),
           Eigen::Vector3d(0.03, 0.05, screen_bottom + 0.5 * screen.z() - foot.z()))
      .Box("_screen", Eigen::Vector3d(neck_x - 0.5 * screen.x() - 0.015, 0, screen_bottom), screen)
      .Done();
}

Item Lamp(Random& rng) {
  const double pole = rng.Uniform(0.30, 0.45);
  return ItemMaker("lamp")
      .Cylinder("_foot", Eigen::Vector3d::Zero(), rng.Uniform(0.06, 0.08), 0.02)
      .Cylinder("_pole", Eigen::Vector3d(0, 0, 0.02), 0.01, pole)
      .Box("_head", Eigen::Vector3d(-0.08, 0, 0.02 + pole - 0.02),
           Eigen::Vector3d(0.20, 0.08, 0.06))
      .Done();
}

Item CerealBox(Random& rng) {
  return ItemMaker("cereal_box")
      .Box("", Eigen::Vector3d::Zero(),
           Eigen::Vector3d(rng.Uniform(0.06, 0.09), rng.Uniform(0.18, 0.25),
                           rng.Uniform(0.26, 0.33)))
      .Done();
}

Item Microwave(Random& rng) {
  return ItemMaker("microwave")
      .Box("", Eigen::Vector3d::Zero(),
           Eigen::Vector3d(rng.Uniform(0.34, 0.40), rng.Uniform(0.44, 0.52),
                           rng.Uniform(0.25, 0.30)))
      .Done();
}

Item CuttingBoard(Random& rng) {
  return ItemMaker("cutting_board")
      .Box("", Eigen::Vector3d::Zero(),
           Eigen::Vector3d(rng.Uniform(0.22, 0.30), rng.Uniform(0.32, 0.45),
                           rng.Uniform(0.015, 0.03)))
      .Done();
}

Item Figurine(Random& rng) {
  const double r = rng.Uniform(0.03, 0.05);
  return ItemMaker("figurine")
      .Box("_plinth", Eigen::Vector3d::Zero(), Eigen::Vector3d(2.2 * r, 2.2 * r, 0.02))
      .Cylinder("", Eigen::Vector3d(0, 0, 0.02), r, rng.Uniform(0.06, 0.16))
      .Done();
}

using ItemFactory = Item (*)(Random&);

struct WeightedFactory {
  ItemFactory make;
  double weight;
};

Item Pick(const std::vector<WeightedFactory>& menu, Random& rng) {
  double total = 0.0;
  for (const WeightedFactory& w : menu) total += w.weight;
  double u = rng.Uniform(0.0, total);
  for (const WeightedFactory& w : menu) {
    if (u < w.weight) return w.make(rng);
    u -= w.weight;
  }
  return menu.back().make(rng);
}

// ----------------------------------------------------------------------------- the layout

enum class Spot { kFree, kFront, kBack, kLeft, kRight };

class Layout {
 public:
  explicit Layout(Random* rng) : rng_(*rng) {}

  std::vector<Primitive>& primitives() { return primitives_; }
  std::vector<Support>& supports() { return supports_; }
  Random& rng() { return rng_; }

  std::string UniqueName(const std::string& prefix) {
    return prefix + "_" + std::to_string(counters_[prefix]++);
  }

  // An axis-aligned box [lo, hi] in R.
  void Box(const std::string& prefix, const std::string& label, const Eigen::Vector3d& lo,
           const Eigen::Vector3d& hi) {
    Primitive p;
    p.name = UniqueName(prefix);
    p.label = label;
    p.type = PrimitiveType::kBox;
    p.extents_m = hi - lo;
    p.X_WP.translation() = 0.5 * (lo + hi);
    p.friction = 0.5;
    primitives_.push_back(std::move(p));
  }

  // A box whose top face is a support.
  Support& SupportBox(const std::string& prefix, const std::string& label,
                      const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    Box(prefix, label, lo, hi);
    Support s;
    s.x0 = lo.x();
    s.x1 = hi.x();
    s.y0 = lo.y();
    s.y1 = hi.y();
    s.top_z = hi.z();
    supports_.push_back(s);
    return supports_.back();
  }

  // Puts `item` with its footprint inside `s` where its bounding box (shrunk by 1 mm, so that
  // touching is allowed) meets no primitive; `facing_front` keeps the item's −x towards the
  // robot (monitors). Returns false when no spot was found.
  bool Place(const Item& item, const Support& s, Spot spot, int attempts,
             bool facing_front = false) {
    for (int attempt = 0; attempt < attempts; ++attempt) {
      double yaw = spot == Spot::kFree ? rng_.Uniform(-kPi, kPi)
                                       : 0.5 * kPi * rng_.Integer(0, 3) + rng_.Uniform(-0.03, 0.03);
      if (facing_front) yaw = rng_.Uniform(-0.3, 0.3);
      const Eigen::Matrix3d R = Yaw(yaw);
      const Eigen::Vector3d center_I = 0.5 * (item.lo_I + item.hi_I);
      const Eigen::Vector3d half_I = 0.5 * (item.hi_I - item.lo_I);
      const Eigen::Vector3d half_R = R.cwiseAbs() * half_I;
      const Eigen::Vector3d c_R = R * center_I;  // bounding-box center relative to the origin
      const double gap = rng_.Uniform(0.002, 0.05);
      // Range of the bounding-box center that keeps the footprint on the support.
      const double cx0 = s.x0 + half_R.x();
      const double cx1 = s.x1 - half_R.x();
      const double cy0 = s.y0 + half_R.y();
      const double cy1 = s.y1 - half_R.y();
      if (cx0 > cx1 || cy0 > cy1) return false;
      double cx = rng_.Uniform(cx0, cx1);
      double cy = rng_.Uniform(cy0, cy1);
      if (spot == Spot::kFront) cx = std::min(cx1, cx0 + gap);
      if (spot == Spot::kBack) cx = std::max(cx0, cx1 - gap);
      if (spot == Spot::kLeft) cy = std::min(cy1, cy0 + gap);
      if (spot == Spot::kRight) cy = std::max(cy0, cy1 - gap);
      const Eigen::Vector3d origin(cx - c_R.x(), cy - c_R.y(), s.top_z);
      const core::Obb bounds(origin + c_R, R,
                             (half_I - Eigen::Vector3d::Constant(0.001)).cwiseMax(0.0));
      if (origin.z() + item.hi_I.z() > s.top_z + s.clear_height - 0.005) return false;
      if (OverlapsAny(bounds, primitives_)) continue;
      const std::string name = UniqueName(item.prefix);
      const Eigen::Isometry3d X_RI = Pose(origin, yaw);
      for (const Primitive& part : item.parts) {
        Primitive p = part;
        p.name = name + part.name;
        p.label = "clutter";
        p.X_WP = X_RI * part.X_WP;
        primitives_.push_back(std::move(p));
      }
      return true;
    }
    return false;
  }

  // Clutter from `menu` on `s`, some of it along the front edge and the walls.
  void Clutter(const Support& s, const std::vector<WeightedFactory>& menu, int count) {
    for (int k = 0; k < count; ++k) {
      const Item item = Pick(menu, rng_);
      Place(item, s, RandomSpot(s), 20);
    }
  }

  Spot RandomSpot(const Support& s) {
    std::vector<Spot> spots = {Spot::kFree, Spot::kFree};
    if (s.convex_front) spots.push_back(Spot::kFront);
    if (s.wall_back) spots.push_back(Spot::kBack);
    if (s.wall_left) spots.push_back(Spot::kLeft);
    if (s.wall_right) spots.push_back(Spot::kRight);
    return spots[static_cast<size_t>(rng_.Integer(0, static_cast<int>(spots.size()) - 1))];
  }

  // Books standing side by side along y on `s`, pushed against its back border, from the
  // border at y = y_start towards `direction` (+1 or −1), filling `fraction` of the width.
  void BookRow(const Support& s, double y_start, double direction, double fraction) {
    const double depth_max = s.x1 - s.x0;
    double y = y_start;
    const double y_end = y_start + direction * fraction * (s.y1 - s.y0);
    const double max_height = std::min(0.34, s.clear_height - 0.01);
    if (max_height < 0.12) return;
    while (direction * (y_end - y) > 0.0) {
      const double t = rng_.Uniform(0.015, 0.06);
      const double h = rng_.Uniform(0.12, max_height);
      const double d = std::min(depth_max, rng_.Uniform(0.12, 0.26));
      const double y_lo = direction > 0 ? y : y - t;
      const Eigen::Vector3d lo(s.x1 - d, y_lo, s.top_z);
      const Eigen::Vector3d hi(s.x1, y_lo + t, s.top_z + h);
      const core::Obb bounds = core::Obb::AxisAligned(
          0.5 * (lo + hi), (0.5 * (hi - lo) - Eigen::Vector3d::Constant(0.001)).cwiseMax(0.0));
      if (y_lo < s.y0 || y_lo + t > s.y1 || OverlapsAny(bounds, primitives_)) return;
      Box("book", "clutter", lo, hi);
      y += direction * (t + rng_.Uniform(0.0, 0.004));
    }
  }

  int ItemCount(const SceneGeneratorOptions& options) {
    return rng_.Integer(options.min_items_per_support, options.max_items_per_support);
  }

 private:
  Random& rng_;
  std::vector<Primitive> primitives_;
  std::vector<Support> supports_;
  std::map<std::string, int> counters_;
};

void AddFloor(Layout& layout) {
  Primitive floor;
  floor.name = "floor";
  floor.label = "floor";
  floor.type = PrimitiveType::kPlane;
  layout.primitives().push_back(floor);
}

// A wall standing on the floor behind x = front_x, wider than [y0, y1].
void AddWall(Layout& layout, double front_x, double y0, double y1) {
  Random& rng = layout.rng();
  layout.Box("wall", "wall", Eigen::Vector3d(front_x, y0 - rng.Uniform(0.3, 1.0), 0.0),
             Eigen::Vector3d(front_x + 0.1, y1 + rng.Uniform(0.3, 1.0), rng.Uniform(2.2, 2.6)));
}

const std::vector<WeightedFactory>& DeskMenu() {
  static const std::vector<WeightedFactory> menu = {
      {Mug, 2.0},        {BookStack, 2.0}, {StorageBox, 1.5}, {PenCup, 1.0},
      {PaperStack, 1.0}, {Lamp, 0.7},      {Mouse, 0.7},      {Bottle, 0.7}};
  return menu;
}

const std::vector<WeightedFactory>& ShelfMenu() {
  static const std::vector<WeightedFactory> menu = {
      {BookStack, 2.0}, {StorageBox, 1.5}, {Vase, 1.0}, {Figurine, 1.0}, {Jar, 0.5}};
  return menu;
}

const std::vector<WeightedFactory>& KitchenMenu() {
  static const std::vector<WeightedFactory> menu = {
      {Can, 2.0}, {Bottle, 2.0}, {CerealBox, 1.5},    {Jar, 1.5},
      {Mug, 1.0}, {Kettle, 0.7}, {CuttingBoard, 0.7}, {StorageBox, 0.7}};
  return menu;
}

void BuildOfficeDesk(Layout& layout, const SceneGeneratorOptions& options) {
  Random& rng = layout.rng();
  AddFloor(layout);
  const double width = rng.Uniform(1.0, 1.8);
  const double depth = rng.Uniform(0.6, 0.85);
  const double top = rng.Uniform(0.70, 0.78);
  const double slab = rng.Uniform(0.02, 0.045);
  const double y0 = -0.5 * width;
  const double y1 = 0.5 * width;
  const double wall_gap = rng.Chance(0.6) ? 0.0 : rng.Uniform(0.03, 0.2);
  Support& desk_top = layout.SupportBox("desk", "table", Eigen::Vector3d(0, y0, top - slab),
                                        Eigen::Vector3d(depth, y1, top));
  desk_top.wall_back = wall_gap == 0.0;  // else there is a drop behind the desk, no concave edge
  const Support desk = desk_top;
  if (rng.Chance(0.5)) {
    const double leg = rng.Uniform(0.04, 0.06);
    for (double x : {0.03, depth - 0.03 - leg}) {
      for (double y : {y0 + 0.03, y1 - 0.03 - leg}) {
        layout.Box("desk_leg", "table", Eigen::Vector3d(x, y, 0),
                   Eigen::Vector3d(x + leg, y + leg, top - slab));
      }
    }
  } else {
    const double t = rng.Uniform(0.018, 0.03);
    layout.Box("desk_side", "table", Eigen::Vector3d(0.02, y0, 0),
               Eigen::Vector3d(depth - 0.02, y0 + t, top - slab));
    layout.Box("desk_side", "table", Eigen::Vector3d(0.02, y1 - t, 0),
               Eigen::Vector3d(depth - 0.02, y1, top - slab));
    if (rng.Chance(0.5)) {
      layout.Box("desk_modesty_panel", "table", Eigen::Vector3d(depth - 0.06, y0 + t, 0.25),
                 Eigen::Vector3d(depth - 0.04, y1 - t, top - slab));
    }
  }
  if (rng.Chance(0.5)) {
    const double w = rng.Uniform(0.38, 0.45);
    const double y = rng.Chance(0.5) ? y0 + 0.1 : y1 - 0.1 - w;
    layout.Box("drawer_pedestal", "cabinet", Eigen::Vector3d(0.08, y, 0),
               Eigen::Vector3d(0.08 + rng.Uniform(0.45, 0.55), y + w,
                               top - slab - rng.Uniform(0.01, 0.08)));
  }
  AddWall(layout, depth + wall_gap, y0, y1);
  if (rng.Chance(0.35)) {
    // A board on the wall above the desk.
    const double board_depth = rng.Uniform(0.2, 0.28);
    const double board_width = rng.Uniform(0.6, std::min(1.2, width));
    const double by0 = rng.Uniform(y0, y1 - board_width);
    const double bz = top + rng.Uniform(0.45, 0.6);
    Support& s = layout.SupportBox("wall_shelf", "shelf",
                                   Eigen::Vector3d(depth + wall_gap - board_depth, by0, bz - 0.025),
                                   Eigen::Vector3d(depth + wall_gap, by0 + board_width, bz));
    s.wall_back = true;
  }
  if (rng.Chance(0.4)) {
    // A side table or filing cabinet next to the desk.
    const double w = rng.Uniform(0.4, 0.6);
    const double y =
        rng.Chance(0.5) ? y1 + rng.Uniform(0.05, 0.2) : y0 - rng.Uniform(0.05, 0.2) - w;
    layout.SupportBox(
        "side_table", "table", Eigen::Vector3d(0.0, y, 0.0),
        Eigen::Vector3d(rng.Uniform(0.4, std::min(0.6, depth)), y + w, rng.Uniform(0.5, 0.75)));
  }

  // Clutter: the big things first, then the rest, on every support.
  const int monitors = rng.Integer(0, 2);
  for (int k = 0; k < monitors; ++k) {
    layout.Place(Monitor(rng), desk, desk.wall_back ? Spot::kBack : Spot::kFree, 20,
                 /* facing_front = */ true);
  }
  if (rng.Chance(0.5)) layout.Place(Keyboard(rng), desk, Spot::kFree, 20);
  const std::vector<Support> supports = layout.supports();
  for (const Support& s : supports) layout.Clutter(s, DeskMenu(), layout.ItemCount(options));
}

void BuildBookshelf(Layout& layout, const SceneGeneratorOptions& options) {
  Random& rng = layout.rng();
  AddFloor(layout);
  const int units = rng.Chance(0.4) ? 2 : 1;
  const double depth = rng.Uniform(0.25, 0.40);
  double y = -0.5 * rng.Uniform(0.6, 1.0);
  const double y_first = y;
  for (int u = 0; u < units; ++u) {
    const double width = rng.Uniform(0.6, 1.0);
    const double height = rng.Uniform(0.8, 2.0);
    const double t = rng.Uniform(0.015, 0.025);
    const double plinth = rng.Uniform(0.05, 0.1);
    const double yi0 = y + t;
    const double yi1 = y + t + width;
    layout.Box("shelf_side", "shelf", Eigen::Vector3d(0, y, 0),
               Eigen::Vector3d(depth, yi0, height));
    layout.Box("shelf_side", "shelf", Eigen::Vector3d(0, yi1, 0),
               Eigen::Vector3d(depth, yi1 + t, height));
    layout.Box("shelf_back", "shelf", Eigen::Vector3d(depth - t, yi0, 0),
               Eigen::Vector3d(depth, yi1, height - t));
    layout.Box("shelf_plinth", "shelf", Eigen::Vector3d(0, yi0, 0),
               Eigen::Vector3d(depth - t, yi1, plinth));
    // Boards: the lowest on the plinth, the top panel covering the sides.
    const int boards = std::max(2, static_cast<int>(std::lround(height / rng.Uniform(0.3, 0.42))));
    const double pitch = (height - plinth) / boards;
    for (int b = 0; b < boards; ++b) {
      const double z = plinth + b * pitch;
      Support& s = layout.SupportBox("shelf_board", "shelf", Eigen::Vector3d(0, yi0, z),
                                     Eigen::Vector3d(depth - t, yi1, z + t));
      s.clear_height = pitch - 2 * t;
      s.wall_back = s.wall_left = s.wall_right = true;
    }
    layout.SupportBox("shelf_top", "shelf", Eigen::Vector3d(0, y, height - t),
                      Eigen::Vector3d(depth, yi1 + t, height));
    y = yi1 + t + (rng.Chance(0.5) ? 0.0 : rng.Uniform(0.02, 0.3));
  }
  if (rng.Chance(0.7)) AddWall(layout, depth + rng.Uniform(0.0, 0.05), y_first, y);

  const std::vector<Support> supports = layout.supports();
  for (const Support& s : supports) {
    if (s.clear_height < kOpen) {
      // Rows of books from one or both side panels.
      if (rng.Chance(0.8)) layout.BookRow(s, s.y0, 1.0, rng.Uniform(0.15, 0.6));
      if (rng.Chance(0.4)) layout.BookRow(s, s.y1, -1.0, rng.Uniform(0.1, 0.3));
    }
    layout.Clutter(s, ShelfMenu(), layout.ItemCount(options) / 2 + 1);
  }
}

void BuildKitchenCounter(Layout& layout, const SceneGeneratorOptions& options) {
  Random& rng = layout.rng();
  AddFloor(layout);
  const double width = rng.Uniform(1.2, 2.4);
  const double depth = rng.Uniform(0.58, 0.65);
  const double top = rng.Uniform(0.86, 0.94);
  const double slab = rng.Uniform(0.025, 0.04);
  const double overhang = rng.Uniform(0.02, 0.04);
  const double y0 = -0.5 * width;
  const double y1 = 0.5 * width;
  const bool side_wall = rng.Chance(0.4);
  Support& counter = layout.SupportBox("counter_top", "table", Eigen::Vector3d(0, y0, top - slab),
                                       Eigen::Vector3d(depth, y1, top));
  counter.wall_back = true;
  counter.wall_left = side_wall;
  layout.Box("base_cabinet", "cabinet", Eigen::Vector3d(overhang, y0 + 0.01, 0.1),
             Eigen::Vector3d(depth, y1 - 0.01, top - slab));
  layout.Box("toe_kick", "cabinet", Eigen::Vector3d(overhang + 0.06, y0 + 0.01, 0),
             Eigen::Vector3d(depth, y1 - 0.01, 0.1));
  AddWall(layout, depth, y0, y1);
  if (side_wall) {
    layout.Box("side_wall", "wall", Eigen::Vector3d(-0.3, y0 - 0.1, 0),
               Eigen::Vector3d(depth, y0, 2.4));
  }
  if (rng.Chance(0.7)) {
    const double cabinet_depth = rng.Uniform(0.30, 0.35);
    const double bottom = top + rng.Uniform(0.5, 0.62);
    const double height = rng.Uniform(0.6, 0.75);
    double y = y0;
    while (y < y1 - 0.4) {
      const double w = std::min(y1 - y, rng.Uniform(0.4, 0.8));
      if (rng.Chance(0.75)) {
        layout.Box("upper_cabinet", "cabinet", Eigen::Vector3d(depth - cabinet_depth, y, bottom),
                   Eigen::Vector3d(depth, y + w, bottom + height));
      }
      y += w;
    }
  }
  if (rng.Chance(0.4)) {
    // A fridge beside the counter (on the side without a side wall).
    const double w = rng.Uniform(0.6, 0.75);
    const double y = y1 + 0.02;
    layout.Box("fridge", "cabinet", Eigen::Vector3d(0, y, 0),
               Eigen::Vector3d(depth + 0.05, y + w, rng.Uniform(1.7, 1.9)));
  }
  const Support s = layout.supports().front();
  if (rng.Chance(0.4)) layout.Place(Microwave(rng), s, Spot::kBack, 20);
  layout.Clutter(s, KitchenMenu(), 2 * layout.ItemCount(options) + 2);
}

// ----------------------------------------------------------------------------- the target

struct Placement {
  Eigen::Isometry3d X_RO;
  Eigen::Vector3d extents;
};

std::optional<Placement> PlaceObject(Layout& layout, const SceneGeneratorOptions& options) {
  Random& rng = layout.rng();
  const double length = rng.Uniform(options.min_object_extent_m, options.max_object_length_m);
  const double width =
      rng.Uniform(options.min_object_extent_m, std::min(length, options.max_object_width_m));
  const double height = rng.Uniform(options.min_object_extent_m, options.max_object_height_m);
  const Eigen::Vector3d extents(length, width, height);

  // A support that leaves room above the object, drawn by area.
  std::vector<const Support*> fits;
  double total = 0.0;
  for (const Support& s : layout.supports()) {
    if (s.clear_height > height + 0.03 && s.top_z <= options.max_support_height_m) {
      fits.push_back(&s);
      total += s.area();
    }
  }
  if (fits.empty()) return std::nullopt;
  double u = rng.Uniform(0.0, total);
  const Support* support = fits.back();
  for (const Support* s : fits) {
    if (u < s->area()) {
      support = s;
      break;
    }
    u -= s->area();
  }
  const Support& s = *support;

  // Where: free, along the front edge, or along a wall, long side parallel to it.
  std::vector<Spot> walls;
  if (s.wall_back) walls.push_back(Spot::kBack);
  if (s.wall_left) walls.push_back(Spot::kLeft);
  if (s.wall_right) walls.push_back(Spot::kRight);
  Spot spot = Spot::kFree;
  const double r = rng.Unit();
  if (s.convex_front && r < options.near_edge_probability) {
    spot = Spot::kFront;
  } else if (!walls.empty() && r < options.near_edge_probability + options.near_wall_probability) {
    spot = walls[static_cast<size_t>(rng.Integer(0, static_cast<int>(walls.size()) - 1))];
  }
  double yaw = rng.Uniform(-kPi, kPi);
  if (spot == Spot::kFront || spot == Spot::kBack) yaw = (rng.Chance(0.5) ? 0.5 : -0.5) * kPi;
  if (spot == Spot::kLeft || spot == Spot::kRight) yaw = rng.Chance(0.5) ? 0.0 : kPi;
  const Eigen::Matrix3d R = Yaw(yaw);
  const Eigen::Vector3d half_R = R.cwiseAbs() * (0.5 * extents);
  const double cx0 = s.x0 + half_R.x();
  const double cx1 = s.x1 - half_R.x();
  const double cy0 = s.y0 + half_R.y();
  const double cy1 = s.y1 - half_R.y();
  if (cx0 > cx1 || cy0 > cy1) return std::nullopt;
  double cx = rng.Uniform(cx0, cx1);
  double cy = rng.Uniform(cy0, cy1);
  const double edge_gap = rng.Uniform(0.005, 0.04);
  const double wall_gap = options.object_clearance_m + rng.Uniform(0.01, 0.04);
  if (spot == Spot::kFront) cx = s.x0 + half_R.x() + edge_gap;
  if (spot == Spot::kBack) cx = s.x1 - half_R.x() - wall_gap;
  if (spot == Spot::kLeft) cy = s.y0 + half_R.y() + wall_gap;
  if (spot == Spot::kRight) cy = s.y1 - half_R.y() - wall_gap;
  if (cx < cx0 || cx > cx1 || cy < cy0 || cy > cy1) return std::nullopt;

  Placement placement;
  placement.extents = extents;
  placement.X_RO = Pose(Eigen::Vector3d(cx, cy, s.top_z + 0.5 * height), yaw);
  // Free: the box, lifted 1 mm off its support and grown by the clearance sideways, meets no
  // primitive's bounding box.
  const core::Obb keep_out(
      placement.X_RO.translation() + Eigen::Vector3d(0, 0, 0.001), R,
      0.5 * extents + Eigen::Vector3d(options.object_clearance_m, options.object_clearance_m, 0));
  if (OverlapsAny(keep_out, layout.primitives())) return std::nullopt;
  return placement;
}

// The robot base: a pedestal (0.30 x 0.40 m, standing on the floor, its top 0-20 cm below the
// object's support and at least 0.3 m high) in front of the object, facing it, its top centre
// 0.45-0.70 m from the object horizontally and at most 0.6 rad off R's -x from it: where a WAM
// on it reaches the object from above. The pedestal and the space above it up to 2.5 m (where
// the arm works) meet no primitive's bounding box. Returns X_R(top centre), or nullopt when
// none of 30 spots fits.
std::optional<Eigen::Isometry3d> PlaceRobotBase(Random& rng, const Placement& object,
                                                std::vector<Primitive>* primitives) {
  constexpr double kColumnTop_m = 2.5;
  const Eigen::Vector3d p_RO = object.X_RO.translation();
  const double support_z = p_RO.z() - 0.5 * object.extents.z();
  const double height = std::max(0.3, support_z - rng.Uniform(0.0, 0.2));
  for (int attempt = 0; attempt < 30; ++attempt) {
    const double distance = rng.Uniform(0.45, 0.70);
    const double bearing = rng.Uniform(-0.6, 0.6);
    const Eigen::Vector2d top(p_RO.x() - distance * std::cos(bearing),
                              p_RO.y() - distance * std::sin(bearing));
    const Eigen::Matrix3d R = Yaw(bearing);
    const core::Obb column(
        Eigen::Vector3d(top.x(), top.y(), 0.5 * kColumnTop_m), R,
        Eigen::Vector3d(0.15, 0.20, 0.5 * kColumnTop_m) - Eigen::Vector3d::Constant(0.001));
    if (OverlapsAny(column, *primitives)) continue;
    Primitive base;
    base.name = "robot_base";
    base.label = "robot_base";
    base.type = PrimitiveType::kBox;
    base.extents_m = Eigen::Vector3d(0.30, 0.40, height);
    base.X_WP = Eigen::Isometry3d::Identity();
    base.X_WP.linear() = R;
    base.X_WP.translation() = Eigen::Vector3d(top.x(), top.y(), 0.5 * height);
    Eigen::Isometry3d X_RB = Eigen::Isometry3d::Identity();
    X_RB.linear() = R;
    X_RB.translation() = Eigen::Vector3d(top.x(), top.y(), height);
    primitives->push_back(std::move(base));
    return X_RB;
  }
  return std::nullopt;
}

// A camera pose in R that sees the object's top face (five points on it, unblocked by any
// primitive's bounding box) with every object corner inside the image.
std::optional<Eigen::Isometry3d> PlaceCamera(Random& rng, const Placement& object,
                                             const std::vector<Primitive>& primitives,
                                             const SceneGeneratorOptions& options) {
  const core::CameraIntrinsics& k = options.intrinsics;
  const Eigen::Vector3d p_RO = object.X_RO.translation();
  const Eigen::Vector3d half = 0.5 * object.extents;
  std::vector<Eigen::Vector3d> top_points = {object.X_RO * Eigen::Vector3d(0, 0, half.z() + 0.001)};
  for (double sx : {-0.7, 0.7}) {
    for (double sy : {-0.7, 0.7}) {
      top_points.push_back(object.X_RO *
                           Eigen::Vector3d(sx * half.x(), sy * half.y(), half.z() + 0.001));
    }
  }
  std::vector<core::Obb> obstacles;
  for (const Primitive& p : primitives) {
    if (const std::optional<core::Obb> bounds = BoundingObb(p)) obstacles.push_back(*bounds);
  }
  for (int attempt = 0; attempt < options.max_camera_attempts; ++attempt) {
    const double distance =
        rng.Uniform(options.min_camera_distance_m, options.max_camera_distance_m);
    const double depression =
        rng.Uniform(options.min_camera_depression_rad, options.max_camera_depression_rad);
    const double azimuth =
        rng.Uniform(-options.max_camera_azimuth_rad, options.max_camera_azimuth_rad);
    const Eigen::Vector3d towards_camera(-std::cos(depression) * std::cos(azimuth),
                                         std::cos(depression) * std::sin(azimuth),
                                         std::sin(depression));
    const Eigen::Vector3d p_RC = p_RO + distance * towards_camera;
    // Aim near, not at, the object so that it does not always sit in the image center.
    const Eigen::Vector3d aim =
        p_RO + Eigen::Vector3d(rng.Uniform(-0.06, 0.06), rng.Uniform(-0.06, 0.06),
                               rng.Uniform(-0.03, 0.03));
    const Eigen::Isometry3d X_RC = LookAt(p_RC, aim);

    bool ok = true;
    for (const core::Obb& box : obstacles) {
      const core::Obb grown(
          box.center(), box.rotation(),
          box.half_extents() + Eigen::Vector3d::Constant(options.camera_clearance_m));
      if (grown.Contains(p_RC)) ok = false;
    }
    if (!ok) continue;
    const Eigen::Isometry3d X_CR = X_RC.inverse();
    for (double sx : {-1.0, 1.0}) {
      for (double sy : {-1.0, 1.0}) {
        for (double sz : {-1.0, 1.0}) {
          const Eigen::Vector3d p_C =
              X_CR * (object.X_RO * Eigen::Vector3d(sx * half.x(), sy * half.y(), sz * half.z()));
          const std::optional<Eigen::Vector2d> uv = k.Project(p_C);
          const double m = options.image_margin_px;
          if (!uv || uv->x() < m || uv->y() < m || uv->x() > k.width - 1 - m ||
              uv->y() > k.height - 1 - m) {
            ok = false;
          }
        }
      }
    }
    if (!ok) continue;
    for (const Eigen::Vector3d& p : top_points) {
      for (const core::Obb& box : obstacles) {
        if (SegmentHits(p_RC, p, box)) ok = false;
      }
    }
    if (ok) return X_RC;
  }
  return std::nullopt;
}

std::string DescribeFailure(ClutterSceneKind kind, std::uint64_t seed) {
  std::ostringstream out;
  out << "GenerateClutterScene(" << ToString(kind) << ", seed " << seed
      << "): found no statically stable object placement with a clear camera view; raise "
         "max_object_attempts / max_camera_attempts or loosen the camera ranges";
  return out.str();
}

}  // namespace

std::string ToString(ClutterSceneKind kind) {
  switch (kind) {
    case ClutterSceneKind::kOfficeDesk:
      return "desk";
    case ClutterSceneKind::kBookshelf:
      return "shelf";
    case ClutterSceneKind::kKitchenCounter:
      return "kitchen";
  }
  throw std::invalid_argument("unknown ClutterSceneKind " + std::to_string(static_cast<int>(kind)));
}

bool SceneGeneratorOptions::IsValid(std::string* error) const {
  using core::internal::Invalid;
  using core::internal::Positive;
  if (min_items_per_support < 0 || max_items_per_support < min_items_per_support ||
      max_items_per_support > 100) {
    return Invalid(error, "need 0 <= min_items_per_support <= max_items_per_support <= 100");
  }
  if (!Positive(min_object_extent_m) || !(max_object_length_m >= min_object_extent_m) ||
      !(max_object_width_m >= min_object_extent_m) ||
      !(max_object_height_m >= min_object_extent_m) || !(max_object_length_m <= 1.0) ||
      !(max_object_width_m <= 1.0) || !(max_object_height_m <= 1.0)) {
    return Invalid(error,
                   "need 0 < min_object_extent_m <= max_object_{length,width,height}_m <= 1 m");
  }
  if (!Positive(object_density_kg_per_m3)) {
    return Invalid(error, "object_density_kg_per_m3 must be finite and positive");
  }
  if (!Positive(min_object_mass_kg) || !(max_object_mass_kg >= min_object_mass_kg) ||
      !std::isfinite(max_object_mass_kg)) {
    return Invalid(error, "need 0 < min_object_mass_kg <= max_object_mass_kg");
  }
  if (!(std::isfinite(object_friction) && object_friction >= 0.0)) {
    return Invalid(error, "object_friction must be finite and >= 0");
  }
  if (!(max_support_height_m > 0.0 && std::isfinite(max_support_height_m))) {
    return Invalid(error, "max_support_height_m must be finite and positive");
  }
  if (!(object_clearance_m >= 0.0 && object_clearance_m <= 0.1)) {
    return Invalid(error, "object_clearance_m must be in [0, 0.1] m");
  }
  if (!(near_edge_probability >= 0.0 && near_wall_probability >= 0.0 &&
        near_edge_probability + near_wall_probability <= 1.0)) {
    return Invalid(error,
                   "near_edge_probability and near_wall_probability must be >= 0 with a sum <= 1");
  }
  if (!Positive(min_camera_distance_m) || !(max_camera_distance_m >= min_camera_distance_m) ||
      !std::isfinite(max_camera_distance_m)) {
    return Invalid(error, "need 0 < min_camera_distance_m <= max_camera_distance_m");
  }
  if (!(min_camera_depression_rad > 0.0 && max_camera_depression_rad >= min_camera_depression_rad &&
        max_camera_depression_rad < 0.5 * kPi)) {
    return Invalid(error, "need 0 < min_camera_depression_rad <= max_camera_depression_rad < pi/2");
  }
  if (!(max_camera_azimuth_rad >= 0.0 && max_camera_azimuth_rad < 0.5 * kPi)) {
    return Invalid(error, "max_camera_azimuth_rad must be in [0, pi/2)");
  }
  if (!(camera_clearance_m >= 0.0 && std::isfinite(camera_clearance_m))) {
    return Invalid(error, "camera_clearance_m must be finite and >= 0");
  }
  if (!(image_margin_px >= 0.0 && std::isfinite(image_margin_px))) {
    return Invalid(error, "image_margin_px must be finite and >= 0");
  }
  std::string why;
  if (!intrinsics.IsValid(&why)) return Invalid(error, "intrinsics: " + why);
  if (!sensor.IsValid(&why)) return Invalid(error, "sensor: " + why);
  if (max_object_attempts < 1 || max_camera_attempts < 1) {
    return Invalid(error, "max_object_attempts and max_camera_attempts must be >= 1");
  }
  return true;
}

Scene GenerateClutterScene(ClutterSceneKind kind, std::uint64_t seed,
                           const SceneGeneratorOptions& options) {
  std::string error;
  ECGRASP_THROW_UNLESS(options.IsValid(&error), "GenerateClutterScene: invalid options: " << error);
  const std::string prefix = ToString(kind);  // throws on an unknown kind
  Random rng(seed);
  constexpr int kLayoutAttempts = 20;
  for (int layout_attempt = 0; layout_attempt < kLayoutAttempts; ++layout_attempt) {
    Layout layout(&rng);
    switch (kind) {
      case ClutterSceneKind::kOfficeDesk:
        BuildOfficeDesk(layout, options);
        break;
      case ClutterSceneKind::kBookshelf:
        BuildBookshelf(layout, options);
        break;
      case ClutterSceneKind::kKitchenCounter:
        BuildKitchenCounter(layout, options);
        break;
    }
    for (int attempt = 0; attempt < options.max_object_attempts; ++attempt) {
      const std::optional<Placement> object = PlaceObject(layout, options);
      if (!object) continue;
      std::vector<Primitive> primitives = layout.primitives();
      const std::optional<Eigen::Isometry3d> X_RBase = PlaceRobotBase(rng, *object, &primitives);
      if (!X_RBase) continue;
      const std::optional<Eigen::Isometry3d> X_RC = PlaceCamera(rng, *object, primitives, options);
      if (!X_RC) continue;

      // R → W: a random yaw, the robot base at the origin of W.
      const Eigen::Matrix3d R_WR = Yaw(rng.Uniform(-kPi, kPi));
      Eigen::Isometry3d X_WR = Eigen::Isometry3d::Identity();
      X_WR.linear() = R_WR;
      X_WR.translation() =
          -(R_WR * Eigen::Vector3d(X_RBase->translation().x(), X_RBase->translation().y(), 0.0));
      Scene scene;
      scene.name = prefix + "_" + std::to_string(seed);
      scene.seed = seed;
      for (Primitive& p : primitives) {
        // The floor (z = 0, unbounded) is the same plane in R and W.
        if (p.type != PrimitiveType::kPlane) p.X_WP = X_WR * p.X_WP;
      }
      scene.primitives = std::move(primitives);
      scene.object.X_WO = X_WR * object->X_RO;
      scene.object.extents_m = object->extents;
      scene.object.mass_kg = std::clamp(options.object_density_kg_per_m3 * object->extents.prod(),
                                        options.min_object_mass_kg, options.max_object_mass_kg);
      scene.object.friction = options.object_friction;
      scene.camera.intrinsics = options.intrinsics;
      scene.camera.X_WC = X_WR * *X_RC;
      scene.sensor = options.sensor;
      scene.X_WRobotBase = X_WR * *X_RBase;
      if (CheckStaticStability(scene).empty()) return scene;
    }
  }
  throw std::runtime_error(DescribeFailure(kind, seed));
}

Scene GenerateClutterSceneAt(int index, std::uint64_t seed, const SceneGeneratorOptions& options) {
  ECGRASP_THROW_UNLESS(index >= 0 && index < 100000,
                       "GenerateClutterSceneAt: index must be in [0, 100000), got " << index);
  std::string error;
  ECGRASP_THROW_UNLESS(options.IsValid(&error),
                       "GenerateClutterScenes: invalid options: " << error);
  constexpr std::array<ClutterSceneKind, 3> kKinds = {ClutterSceneKind::kOfficeDesk,
                                                      ClutterSceneKind::kBookshelf,
                                                      ClutterSceneKind::kKitchenCounter};
  const ClutterSceneKind kind = kKinds[static_cast<size_t>(index % 3)];
  Scene scene =
      GenerateClutterScene(kind, SplitMix64(seed + static_cast<std::uint64_t>(index)), options);
  std::ostringstream name;
  name << ToString(kind) << "_" << std::setw(3) << std::setfill('0') << index;
  scene.name = name.str();
  return scene;
}

std::vector<Scene> GenerateClutterScenes(int count, std::uint64_t seed,
                                         const SceneGeneratorOptions& options) {
  ECGRASP_THROW_UNLESS(count >= 0 && count <= 100000,
                       "GenerateClutterScenes: count must be in [0, 100000], got " << count);
  std::string error;
  ECGRASP_THROW_UNLESS(options.IsValid(&error),
                       "GenerateClutterScenes: invalid options: " << error);
  std::vector<Scene> scenes;
  scenes.reserve(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) scenes.push_back(GenerateClutterSceneAt(i, seed, options));
  return scenes;
}

}  // namespace ecgrasp::scene
