#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The example clients against robstrided on config/sim.yaml (its own topic
# prefix, so parallel tests do not meet): the C client prints state of every
# configured motor; the C++ client enables a motor, drives it along a sine and
# disables it. Conditions are polled; timeouts only end a failing run.
set -euo pipefail
daemon=$1 print_state=$2 sine_client=$3 source_dir=$4
work=$(mktemp -d)
trap 'kill "${pid:-}" 2>/dev/null || true; rm -rf "$work"' EXIT
fail() { echo "FAILED: $*" >&2; cat "$work/daemon.out" >&2 || true; exit 1; }
source "$source_dir/tests/lib/sim_daemon.sh"
prefix="rt/examples_test_$$/"
start_sim_daemon "$daemon" "$prefix"

"$print_state" --help | grep -q "^usage: print_state \[--domain N\]" || fail "print_state --help prints no usage"
status=0; "$print_state" many 2>/dev/null || status=$?
[[ $status -eq 2 ]] || fail "print_state with a bad COUNT exited $status"
"$print_state" --domain 0 3 "$prefix" >"$work/state.out" || fail "print_state exited $?"
for motor in shoulder elbow wrist gripper; do
  grep -q "^sim_arm #[0-9]* $motor id " "$work/state.out" || { cat "$work/state.out"; fail "no state of $motor"; }
done

"$sine_client" --domain 0 --prefix "$prefix" --motor shoulder --duration 2 >"$work/sine.out" || { cat "$work/sine.out"; fail "sine_client exited $?"; }
grep -q "^enable shoulder: ok" "$work/sine.out" || { cat "$work/sine.out"; fail "no enable"; }
grep -q "position" "$work/sine.out" || { cat "$work/sine.out"; fail "no state printed"; }
grep -q "^disable shoulder: ok" "$work/sine.out" || { cat "$work/sine.out"; fail "no disable"; }
"$sine_client" --prefix "$prefix" --motor shoulder --duration 1 --phase-lock >"$work/locked.out" ||
  { cat "$work/locked.out"; fail "sine_client --phase-lock exited $?"; }
grep -q "position" "$work/locked.out" && grep -q "^disable shoulder: ok" "$work/locked.out" ||
  { cat "$work/locked.out"; fail "sine_client --phase-lock did not drive and stop the motor"; }

kill -TERM "$pid"
wait "$pid" || fail "daemon exited $? after SIGTERM"
pid=
echo "examples: print_state saw every motor; sine_client drove shoulder and stopped it, on its clock and phase-locked"
