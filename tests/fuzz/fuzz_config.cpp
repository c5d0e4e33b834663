// SPDX-License-Identifier: Apache-2.0
// Feeds arbitrary text to robstrided's configuration loader. A bad file must
// end in a ConfigError (which names the place and what to do), never in any
// other exception or a crash; a file that loads must hold every promise the
// loader makes: ids 1..127 unique per bus, names unique across buses, rates
// in 1..2000 Hz, limits inside the model's ranges, every bus within budget.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>

#include "robstride/config/daemon_config.hpp"
#include "robstride/config/yaml_reader.hpp"
#include "robstride/core/limits.hpp"

namespace rc = robstride::config;

namespace {

void require(bool promise) {
  if (!promise) {
    __builtin_trap();
  }
}

void check_promises(const rc::DaemonConfig& config) {
  require(config.budgets.size() == config.buses.size());
  std::set<std::string> names;
  for (std::size_t b = 0; b < config.buses.size(); ++b) {
    const auto& bus = config.buses[b];
    require(config.budgets[b].load <= bus.max_load);
    std::set<int> ids;
    for (const auto& m : bus.motors) {
      require(m.id >= 1 && m.id <= 127);
      require(ids.insert(m.id).second);
      require(names.insert(m.name).second);
      require(m.rate_hz >= 1 && m.rate_hz <= 2000);
      require(!robstride::core::limits_problem(m.limits, m.spec.ranges));
      require(std::isfinite(m.damp_kd));
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    check_promises(rc::parse_daemon_config(text, "fuzz.yaml"));
  } catch (const rc::ConfigError&) {
    return 0;  // refused with a reason: what a bad file should get
  }
  return 0;
}
