#include "ecgrasp/planning/transition_rule.h"

namespace ecgrasp::planning {

using core::ContactMode;
using core::ContactModes;

std::string TransitionTerms::DescribeFailures() const {
  std::string text;
  auto add = [&text](bool ok, const char* failure) {
    if (ok) return;
    if (!text.empty()) text += ", ";
    text += failure;
  };
  add(obb_overlap, "obb_i ∩ obb_j = ∅");
  add(orientation_overlap, "R_i ∩ R_j = ∅");
  add(wrench_changes, "w_j − w_i = 0");
  add(modes_shared, "C_i ∩ C_j = ∅");
  add(not_retraction, "C_j \\ C_i = {away}");
  return text;
}

bool TransitionRule::ModesAllow(ContactModes from, ContactModes to) {
  return !from.And(to).Empty() && to.Minus(from) != ContactModes{ContactMode::kAway};
}

bool TransitionRule::Holds(const ece::Ece& from, const ece::Ece& to) const {
  return ModesAllow(from.modes, to.modes) &&
         core::Differs(from.wrench, to.wrench, options_.wrench_tolerance) &&
         from.orientations.Intersects(to.orientations) && from.obb.Overlaps(to.obb);
}

TransitionTerms TransitionRule::Explain(const ece::Ece& from, const ece::Ece& to) const {
  TransitionTerms terms;
  terms.obb_overlap = from.obb.Overlaps(to.obb);
  terms.orientation_overlap = from.orientations.Intersects(to.orientations);
  terms.wrench_changes = core::Differs(from.wrench, to.wrench, options_.wrench_tolerance);
  terms.modes_shared = !from.modes.And(to.modes).Empty();
  terms.not_retraction = to.modes.Minus(from.modes) != ContactModes{ContactMode::kAway};
  return terms;
}

}  // namespace ecgrasp::planning
