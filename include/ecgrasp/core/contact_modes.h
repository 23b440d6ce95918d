#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace ecgrasp::core {

/// One object–hand relation of the paper (Section III).
enum class ContactMode : std::uint8_t { kAway = 0, kCaged = 1, kGrasped = 2 };

/// JSON name of a mode: "away", "caged", "grasped".
std::string_view ToString(ContactMode mode);
/// @throws std::invalid_argument for any other name.
ContactMode ContactModeFromString(std::string_view name);

/// A subset of {away, caged, grasped}, as 3 bits.
class ContactModes {
 public:
  constexpr ContactModes() = default;
  constexpr ContactModes(std::initializer_list<ContactMode> modes) {
    for (ContactMode m : modes) bits_ = static_cast<std::uint8_t>(bits_ | Bit(m));
  }
  static constexpr ContactModes FromBits(std::uint8_t bits) {
    ContactModes c;
    c.bits_ = static_cast<std::uint8_t>(bits & 0b111u);
    return c;
  }

  constexpr std::uint8_t bits() const { return bits_; }
  constexpr bool Empty() const { return bits_ == 0; }
  constexpr bool Contains(ContactMode m) const { return (bits_ & Bit(m)) != 0; }

  /// ∩, ∪ and \ (set difference).
  constexpr ContactModes And(ContactModes o) const { return FromBits(bits_ & o.bits_); }
  constexpr ContactModes Or(ContactModes o) const { return FromBits(bits_ | o.bits_); }
  constexpr ContactModes Minus(ContactModes o) const {
    return FromBits(static_cast<std::uint8_t>(bits_ & ~o.bits_));
  }

  constexpr bool operator==(ContactModes o) const { return bits_ == o.bits_; }
  constexpr bool operator!=(ContactModes o) const { return bits_ != o.bits_; }

  /// Modes in the order away, caged, grasped.
  std::vector<ContactMode> Modes() const;
  /// "{away, caged}" style, for messages.
  std::string ToString() const;

 private:
  static constexpr std::uint8_t Bit(ContactMode m) {
    return static_cast<std::uint8_t>(1u << static_cast<unsigned>(m));
  }
  std::uint8_t bits_ = 0;
};

}  // namespace ecgrasp::core
