// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include "robstride/config/config_diff.hpp"

using robstride::config::changed_keys;
using Keys = std::vector<std::string>;

namespace {

const char* const kBase = R"(
dds: {domain: 0}
buses:
  - name: arm
    interface: sim
    motors:
      - {name: shoulder, id: 1, limits: {velocity: 10, torque: 5}}
      - {name: elbow, id: 2}
)";

}  // namespace

TEST_CASE("identical texts, and the same motors in another order, have no changed keys") {
  CHECK(changed_keys(kBase, kBase).empty());
  CHECK(changed_keys(kBase, R"(
dds: {domain: 0}
buses:
  - name: arm
    interface: sim
    motors:
      - {name: elbow, id: 2}
      - {id: 1, name: shoulder, limits: {torque: 5, velocity: 10}}
)")
            .empty());
}

TEST_CASE("a changed value is named by the names on its path") {
  CHECK(changed_keys(kBase, R"(
dds: {domain: 1}
buses:
  - name: arm
    interface: sim
    motors:
      - {name: shoulder, id: 1, limits: {velocity: 8, torque: 5}}
      - {name: elbow, id: 2}
)") == Keys{"buses[arm].motors[shoulder].limits.velocity", "dds.domain"});
}

TEST_CASE("an added or removed key or motor counts as changed") {
  CHECK(changed_keys(kBase, R"(
dds: {domain: 0}
buses:
  - name: arm
    interface: sim
    motors:
      - {name: shoulder, id: 1, limits: {velocity: 10}, rate_hz: 200}
      - {name: wrist, id: 3}
)") == Keys{"buses[arm].motors[elbow]", "buses[arm].motors[shoulder].limits.torque",
            "buses[arm].motors[shoulder].rate_hz", "buses[arm].motors[wrist]"});
}
