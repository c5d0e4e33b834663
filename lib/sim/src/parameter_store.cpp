#include "robstride/sim/parameter_store.hpp"

#include <algorithm>

namespace robstride::sim {

namespace {

using protocol::Model;

bool measured(std::uint16_t index) noexcept {
  return index == 0x7019 || index == 0x701A || index == 0x701B || index == 0x701C || index == 0x701D;
}

// Command values do not survive a power cycle, saved or not.
bool volatile_command(std::uint16_t index) noexcept {
  return index == 0x7005 || index == 0x7006 || index == 0x700A || index == 0x7016;
}

double default_value(std::uint16_t index, const protocol::ModelSpec& spec) noexcept {
  const protocol::Ranges& r = spec.ranges;
  const Model m = spec.model;
  switch (index) {
    case 0x700B:
      return r.torque_max;
    case 0x7010:
      return m == Model::rs04 ? 0.05 : 0.17;
    case 0x7011:
      return m == Model::rs04 ? 0.05 : 0.012;
    case 0x7014:
    case 0x7021:
      return 0.1;
    case 0x7017:
      return 2.0;
    case 0x7018:
      return r.current_max;
    case 0x701E:
      return m == Model::rs03 ? 60.0 : m == Model::rs04 ? 80.0 : m == Model::cybergear ? 30.0 : 40.0;
    case 0x701F:
      return m == Model::cybergear ? 1.0 : 6.0;
    case 0x7020:
      return m == Model::cybergear ? 0.002 : 0.02;
    case 0x7022:
      return 20.0;
    case 0x7024:
    case 0x7025:
    case 0x702E:
      return 10.0;
    case 0x7026:
      return 1.0;
    default:
      return 0.0;
  }
}

}  // namespace

ParameterStore::ParameterStore(const protocol::ModelSpec& spec) : spec_(spec) {
  for (const protocol::ParamInfo& info : protocol::parameter_table()) {
    const bool on_model = spec.model == Model::cybergear ? info.index <= 0x7020 : !info.cybergear_only;
    if (!on_model || measured(info.index)) {
      continue;
    }
    const double value = default_value(info.index, spec);
    slots_[count_++] = Slot{&info, value, value};
  }
}

bool ParameterStore::has(std::uint16_t index) const noexcept {
  if (spec_.model == Model::cybergear) {
    return find(index) != nullptr || (measured(index) && index <= 0x701D);
  }
  return find(index) != nullptr || (measured(index) && index != 0x701D);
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
