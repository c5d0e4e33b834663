#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The IDL passes fastddsgen, Fast DDS's type generator, which ROS 2 users on
# Fast DDS run on it. Exit 77 (skipped) without fastddsgen, unless
# ROBSTRIDE_REQUIRE_FASTDDSGEN=1 (CI installs it).
set -euo pipefail
idl=$1
if ! command -v fastddsgen >/dev/null; then
  if [[ "${ROBSTRIDE_REQUIRE_FASTDDSGEN:-}" == 1 ]]; then
    echo "FAILED: fastddsgen required but not installed (apt-get install fastddsgen)" >&2
    exit 1
  fi
  echo "SKIPPED: fastddsgen is not installed (apt-get install fastddsgen)"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fastddsgen -d "$work" -replace "$idl" >"$work/log" 2>&1 || { cat "$work/log"; echo "FAILED: fastddsgen refused $idl" >&2; exit 1; }
if grep -qi "error" "$work/log"; then
  cat "$work/log"
  echo "FAILED: fastddsgen reported errors" >&2
  exit 1
fi
ls "$work"/*.h >/dev/null || { echo "FAILED: fastddsgen wrote no headers" >&2; exit 1; }
echo "fastddsgen generated $(ls "$work" | wc -l) files from $(basename "$idl")"
