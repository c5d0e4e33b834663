#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# robstrided end to end on the in-process sim: --check, refused configs, named
# threads, and a SIGTERM that stops every motor. Conditions are polled; timeouts only end a
# failing run.
set -euo pipefail
daemon=$1
source_dir=$2
work=$(mktemp -d)
trap 'kill "${pid:-}" 2>/dev/null || true; rm -rf "$work"' EXIT
fail() { echo "FAILED: $*" >&2; exit 1; }

# --check prints the budget and exits 0.
"$daemon" --config "$source_dir/config/sim.yaml" --check >"$work/check" || fail "--check on config/sim.yaml exited $?"
grep -q "total 432000 bit/s = 43.2 % of 1000000 bit/s; limit 80 %: fits" "$work/check" || fail "no budget in --check"

# A misspelled key: exit 1, naming file, line, column and key.
sed 's/rate_hz: 250/rate_hx: 250/' "$source_dir/config/sim.yaml" >"$work/typo.yaml"
status=0
"$daemon" --config "$work/typo.yaml" --check 2>"$work/typo.err" || status=$?
[[ $status -eq 1 ]] || fail "a misspelled key exited $status, not 1"
grep -q "typo.yaml:28:9: buses\[0\].motors\[2\].rate_hx: unknown key" "$work/typo.err" || { cat "$work/typo.err"; fail "typo not located"; }

# Eight motors at 1 kHz on one 1 Mbit/s bus: refused with the arithmetic.
{
  echo "buses:"
  echo "  - {name: legs, interface: sim, motors: ["
  for i in 1 2 3 4 5 6 7 8; do echo "      {name: m$i, id: $i, model: rs-00, rate_hz: 1000},"; done
  echo "    ]}"
} >"$work/eight.yaml"
status=0
"$daemon" --config "$work/eight.yaml" --check 2>"$work/eight.err" || status=$?
[[ $status -eq 1 ]] || fail "8 x 1 kHz exited $status, not 1"
grep -q "total 2560000 bit/s = 256.0 % of 1000000 bit/s; limit 80 %: over by 1760000 bit/s" "$work/eight.err" ||
  { cat "$work/eight.err"; fail "no arithmetic in the refusal"; }

# An unknown log level is a usage error: exit 2, naming the levels.
status=0
"$daemon" --config "$source_dir/config/sim.yaml" --log-level chatty 2>"$work/level.err" || status=$?
[[ $status -eq 2 ]] || fail "--log-level chatty exited $status, not 2"
grep -q "unknown level; use trace, debug, info" "$work/level.err" || { cat "$work/level.err"; fail "no level list"; }

# --version prints the version and exits 0; a usage error exits 2, as robstridectl's do.
"$daemon" --version >"$work/version" || fail "--version exited $?"
grep -Eq "^[0-9]+\.[0-9]+\.[0-9]+$" "$work/version" || fail "--version printed: $(cat "$work/version")"
status=0
"$daemon" --config "$source_dir/config/sim.yaml" --no-such-flag 2>/dev/null || status=$?
[[ $status -eq 2 ]] || fail "an unknown flag exited $status, not 2"
status=0
"$daemon" 2>/dev/null || status=$?
[[ $status -eq 2 ]] || fail "no --config exited $status, not 2"

# Run on the sim bus, then SIGTERM: every motor stopped and confirmed, exit 0. With --log-level
# debug the log says what each bus and motor was set up with.
"$daemon" --config "$source_dir/config/sim.yaml" --log-level debug >"$work/run" 2>&1 &
pid=$!
for _ in $(seq 1 100); do grep -q "running " "$work/run" && break; sleep 0.05; done
grep -q "running 1 bus(es), 4 motor(s)" "$work/run" || { cat "$work/run"; fail "daemon did not start"; }
# Every motor gets its start-up configuration before anything else.
for _ in $(seq 1 100); do [[ $(grep -c "configure .*: ok" "$work/run") -eq 4 ]] && break; sleep 0.05; done
[[ $(grep -c "configure .*: ok" "$work/run") -eq 4 ]] || { cat "$work/run"; fail "not every motor configured"; }
grep -q "debug bus sim_arm: motor shoulder id 1 rs-03 mode mit at 500 Hz (clock trigger)" "$work/run" ||
  { cat "$work/run"; fail "--log-level debug did not log the motors' setup"; }
# Every thread of the daemon's own has a name top -H and perf show.
threads=$(cat /proc/"$pid"/task/*/comm)
for name in bus:sim_arm sim:sim_arm dds-intake dds-publish log; do
  grep -qx "$name" <<<"$threads" || fail "no thread named $name among: $(tr '\n' ' ' <<<"$threads")"
done
kill -TERM "$pid"
status=0
wait "$pid" || status=$?
pid=
[[ $status -eq 0 ]] || { cat "$work/run"; fail "daemon exited $status after SIGTERM"; }
grep -q "stopped 4 of 4 motor(s)" "$work/run" || { cat "$work/run"; fail "not every motor confirmed stopped"; }
# A clean stop is not a warning: each motor's e-stop on the way out is a debug line.
! grep -q "warning.*-> estop" "$work/run" || { cat "$work/run"; fail "a clean stop logged warnings"; }

# A configured motor that never answers (silent in the sim) is offline at the stop: reported as
# such, and the stop still exits 0 (its own canTimeout stops it); the others are confirmed.
sed 's/^          physics: {load_torque: 0.2, .*}$/&\n          faults: [{at: 0.0, action: silent}]/' "$source_dir/config/sim.yaml" >"$work/silent.yaml"
grep -q "action: silent" "$work/silent.yaml" || fail "config/sim.yaml changed: the gripper's sim block was not found"
"$daemon" --config "$work/silent.yaml" >"$work/silent.run" 2>&1 &
pid=$!
for _ in $(seq 1 200); do grep -q "offline" "$work/silent.run" && [[ $(grep -c "configure .*: ok" "$work/silent.run") -eq 3 ]] && break; sleep 0.05; done
kill -TERM "$pid"
status=0
wait "$pid" || status=$?
pid=
[[ $status -eq 0 ]] || { cat "$work/silent.run"; fail "a stop with an offline motor exited $status"; }
grep -q "one motor was offline when the stop began, not stopped by the daemon .*: gripper" "$work/silent.run" ||
  { cat "$work/silent.run"; fail "the offline motor was not named at the stop"; }
grep -q "stopped 3 of 4 motor(s)" "$work/silent.run" || { cat "$work/silent.run"; fail "the others were not confirmed"; }
echo "robstrided: --check, --version, refusals, usage exit codes and SIGTERM shutdowns as expected"
