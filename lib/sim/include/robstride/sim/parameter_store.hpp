// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "robstride/protocol/models.hpp"
#include "robstride/protocol/parameters.hpp"

namespace robstride::sim {

// The motor's 0x70xx parameters with their RAM and flash copies. Measured
// values (mechPos, iqf, mechVel, VBUS, rotation) are not stored here; the
// motor answers them from its physics.
class ParameterStore {
 public:
  explicit ParameterStore(const protocol::ModelSpec& spec);

  // True when this model has the parameter (the CyberGear stops at 0x7020).
  [[nodiscard]] bool has(std::uint16_t index) const noexcept;
  [[nodiscard]] bool is_stored(std::uint16_t index) const noexcept;
  [[nodiscard]] double get(std::uint16_t index) const noexcept;
  [[nodiscard]] protocol::ParamBytes bytes(std::uint16_t index) const noexcept;

  // A type-18 write: read-only and unknown indices are ignored (false);
  // values are taken as their type and clamped to the model's range.
  bool write(std::uint16_t index, const protocol::ParamBytes& value) noexcept;
  void set(std::uint16_t index, double value) noexcept;

  void save() noexcept;                // type 22: flash = RAM
  void restore_from_flash() noexcept;  // power cycle
  [[nodiscard]] double flash_value(std::uint16_t index) const noexcept;
  // Flash writes since power-on: what wears a real motor's flash.
  [[nodiscard]] std::uint64_t saves() const noexcept { return saves_; }

 private:
  struct Slot {
    const protocol::ParamInfo* info = nullptr;
    double ram = 0;
    double flash = 0;
  };
  Slot* find(std::uint16_t index) noexcept;
  [[nodiscard]] const Slot* find(std::uint16_t index) const noexcept;

  protocol::ModelSpec spec_;
  std::array<Slot, 32> slots_{};
  std::size_t count_ = 0;
  std::uint64_t saves_ = 0;
};

}  // namespace robstride::sim
