#include "ecgrasp/core/contact_modes.h"

#include <array>

#include "ecgrasp/core/check.h"

namespace ecgrasp::core {
namespace {

constexpr std::array<std::string_view, 3> kNames = {"away", "caged", "grasped"};

}  // namespace

std::string_view ToString(ContactMode mode) { return kNames[static_cast<size_t>(mode)]; }

ContactMode ContactModeFromString(std::string_view name) {
  for (size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i] == name) return static_cast<ContactMode>(i);
  }
  ECGRASP_THROW_UNLESS(false, "unknown contact mode \"" << std::string(name)
                                                        << "\" (expected away, caged or grasped)");
  return ContactMode::kAway;
}

std::vector<ContactMode> ContactModes::Modes() const {
  std::vector<ContactMode> modes;
  for (ContactMode m : {ContactMode::kAway, ContactMode::kCaged, ContactMode::kGrasped}) {
    if (Contains(m)) modes.push_back(m);
  }
  return modes;
}

std::string ContactModes::ToString() const {
  std::string text = "{";
  for (ContactMode m : Modes()) {
    if (text.size() > 1) text += ", ";
    text += core::ToString(m);
  }
  return text + "}";
}

}  // namespace ecgrasp::core
