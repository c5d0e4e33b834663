# SPDX-License-Identifier: Apache-2.0
# shellcheck shell=bash
# Sourced by the tests that run robstridectl against a robstrided of their own: a work directory
# removed at exit (the daemon, $pid, killed), fail(), and robstridectl under the test's topic prefix.
# Needs $ctl (robstridectl), $source_dir and $prefix.
work=$(mktemp -d)
trap 'kill "${pid:-}" 2>/dev/null || true; rm -rf "$work"' EXIT
fail() { echo "FAILED: $*" >&2; cat "$work/daemon.out" >&2 || true; exit 1; }
export CYCLONEDDS_URI="file://$source_dir/config/cyclonedds.xml"
# A generous --timeout: it only bounds a failing wait (DDS discovery on a loaded CI machine).
ctl() { "$ctl" --prefix "$prefix" --timeout 20 "$@"; }
# expect PATTERN ARGS…: runs robstridectl ARGS (exit 0) and greps its whole output (-E).
expect() {
  local pattern=$1 out
  shift
  out=$(ctl "$@") || fail "robstridectl $* exited $?: $out"
  grep -Eq "$pattern" <<<"$out" || fail "robstridectl $*: $out"
}
