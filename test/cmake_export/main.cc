// Uses the installed ecgrasp: two ECEs, one transition, one plan.
#include <cstdio>

#include "ecgrasp/planning/planner.h"

int main() {
  using ecgrasp::core::ContactMode;
  ecgrasp::ece::Ece free_space;
  free_space.id = 0;
  free_space.kind = ecgrasp::ece::EceKind::kCaging;
  free_space.obb = ecgrasp::core::Obb::AxisAligned({0, 0, 0.1}, {0.1, 0.1, 0.1});
  free_space.orientations = ecgrasp::core::OrientationSet::All();
  free_space.modes = {ContactMode::kAway, ContactMode::kCaged};
  ecgrasp::ece::Ece grasp = free_space;
  grasp.id = 1;
  grasp.kind = ecgrasp::ece::EceKind::kSurfaceGrasp;
  grasp.wrench = ecgrasp::core::Wrench::Force({0, 0, 5});
  grasp.modes = {ContactMode::kCaged, ContactMode::kGrasped};
  const auto result =
      ecgrasp::planning::PlanGrasps({free_space, grasp}, Eigen::Isometry3d::Identity());
  const bool ok = result.search.plans.size() == 1 && result.search.plans[0].ece_ids.size() == 2;
  std::printf("consumer: %zu plan(s)\n", result.search.plans.size());
  return ok ? 0 : 1;
}
