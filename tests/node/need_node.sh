# SPDX-License-Identifier: Apache-2.0
# Sourced by the tests that use the npm peers: need_node NODE_MODULES returns when node and the
# packages of tests/node are there; otherwise the test skips (exit 77) saying why, or fails when
# ROBSTRIDE_REQUIRE_NODE=1 (CI).
need_node() {
  local why=
  if ! command -v node >/dev/null; then
    why="node is not installed (apt-get install npm)"
  elif [[ ! -d $1/@mcap/core ]]; then
    why="no $1/@mcap/core: npm was not found when the build was configured"
  else
    return 0
  fi
  [[ ${ROBSTRIDE_REQUIRE_NODE:-0} == 1 ]] && { echo "FAILED: $why" >&2; exit 1; }
  echo "SKIPPED: $why"
  exit 77
}
