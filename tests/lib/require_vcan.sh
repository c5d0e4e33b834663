# SPDX-License-Identifier: Apache-2.0
# Sourced by the vcan test scripts: `require_vcan "what the test is"` exits 77
# (ctest: skipped) when there is no vcan0, or fails when ROBSTRIDE_REQUIRE_CAN=1
# (CI inside ../shared/vcan-vm, where vcan0 must exist).
require_vcan() {
  [[ -e /sys/class/net/vcan0 ]] && return 0
  if [[ "${ROBSTRIDE_REQUIRE_CAN:-}" == 1 ]]; then
    echo "FAILED: $1 required but there is no vcan0" >&2
    exit 1
  fi
  echo "SKIPPED: $1 needs vcan0 (runs for real in CI inside ../shared/vcan-vm)"
  exit 77
}
