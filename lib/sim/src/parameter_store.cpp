// SPDX-License-Identifier: Apache-2.0
#include "robstride/sim/parameter_store.hpp"

#include <algorithm>

#include "robstride/protocol/firmware.hpp"

namespace robstride::sim {

namespace {

using protocol::Model;
namespace idx = protocol::param_index;

bool measured(std::uint16_t index) noexcept {
  return index == idx::mech_pos || index == idx::iqf || index == idx::mech_vel || index == idx::vbus ||
         index == idx::rotation;
}

// Command values do not survive a power cycle, saved or not.
bool volatile_command(std::uint16_t index) noexcept {
  return index == idx::run_mode || index == idx::iq_ref || index == idx::spd_ref || index == idx::loc_ref;
}

double default_value(std::uint16_t index, const protocol::ModelSpec& spec) noexcept {
  const protocol::Ranges& r = spec.ranges;
  const Model m = spec.model;
  switch (index) {
    case idx::limit_torque:
      return r.torque_max;
    case idx::cur_kp:
      return m == Model::rs04 ? 0.05 : 0.17;
    case idx::cur_ki:
      return m == Model::rs04 ? 0.05 : 0.012;
    case idx::cur_filt_gain:
    case idx::spd_filt_gain:
      return 0.1;
    case idx::limit_spd:
      return 2.0;
    case idx::limit_cur:
      return r.current_max;
    case idx::loc_kp:
      return m == Model::rs03 ? 60.0 : m == Model::rs04 ? 80.0 : m == Model::cybergear ? 30.0 : 40.0;
    case idx::spd_kp:
      return m == Model::cybergear ? 1.0 : 6.0;
    case idx::spd_ki:
      return m == Model::cybergear ? 0.002 : 0.02;
    case idx::acc_rad:
      return 20.0;
    case idx::vel_max:
    case idx::acc_set:
    case idx::dcc_set:
      return 10.0;
    case idx::epscan_time:
      return 1.0;
    default:
      return 0.0;
  }
}

}  // namespace

ParameterStore::ParameterStore(const protocol::ModelSpec& spec) : spec_(spec) {
  for (const protocol::ParamInfo& info : protocol::parameter_table()) {
    const bool on_model = spec.model == Model::cybergear ? info.index <= idx::spd_ki : !info.cybergear_only;
    if (!on_model || measured(info.index)) {
      continue;
    }
    const double value = default_value(info.index, spec);
    slots_[count_++] = Slot{&info, value, value};
  }
}

bool ParameterStore::has(std::uint16_t index) const noexcept {
  if (spec_.model == Model::cybergear) {
    return find(index) != nullptr || (measured(index) && index <= idx::rotation);
  }
  return find(index) != nullptr || (measured(index) && index != idx::rotation);
}

bool ParameterStore::is_stored(std::uint16_t index) const noexcept { return find(index) != nullptr; }

double ParameterStore::get(std::uint16_t index) const noexcept {
  const Slot* slot = find(index);
  return slot == nullptr ? 0.0 : slot->ram;
}

protocol::ParamBytes ParameterStore::bytes(std::uint16_t index) const noexcept {
  const Slot* slot = find(index);
  if (slot == nullptr) {
    return {};
  }
  const auto packed = protocol::pack_param_value(slot->info->type, slot->ram);
  return packed.ok() ? packed.value() : protocol::ParamBytes{};
}

bool ParameterStore::write(std::uint16_t index, const protocol::ParamBytes& value) noexcept {
  Slot* slot = find(index);
  if (slot == nullptr || slot->info->access == protocol::ParamAccess::read_only) {
    return false;
  }
  set(index, protocol::unpack_param_value(slot->info->type, value));
  return true;
}

void ParameterStore::set(std::uint16_t index, double value) noexcept {
  Slot* slot = find(index);
  if (slot == nullptr) {
    return;
  }
  if (const auto range = protocol::param_range(*slot->info, spec_)) {
    value = std::clamp(value, range->min, range->max);
  }
  slot->ram = value;
}

void ParameterStore::save() noexcept {
  ++saves_;
  for (std::size_t i = 0; i < count_; ++i) {
    slots_[i].flash = slots_[i].ram;
  }
}

void ParameterStore::restore_from_flash() noexcept {
  for (std::size_t i = 0; i < count_; ++i) {
    Slot& slot = slots_[i];
    slot.ram = volatile_command(slot.info->index) ? 0.0 : slot.flash;
  }
}

double ParameterStore::flash_value(std::uint16_t index) const noexcept {
  const Slot* slot = find(index);
  return slot == nullptr ? 0.0 : slot->flash;
}

ParameterStore::Slot* ParameterStore::find(std::uint16_t index) noexcept {
  auto* end = slots_.begin() + static_cast<std::ptrdiff_t>(count_);
  auto* found = std::find_if(slots_.begin(), end, [index](const Slot& s) { return s.info->index == index; });
  return found == end ? nullptr : found;
}

const ParameterStore::Slot* ParameterStore::find(std::uint16_t index) const noexcept {
  return const_cast<ParameterStore*>(this)->find(index);  // NOLINT(cppcoreguidelines-pro-type-const-cast)
}

}  // namespace robstride::sim
