#!/usr/bin/env bash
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

# An unknown log level: exit 1, naming the levels.
status=0
"$daemon" --config "$source_dir/config/sim.yaml" --log-level chatty 2>"$work/level.err" || status=$?
[[ $status -eq 1 ]] || fail "--log-level chatty exited $status, not 1"
grep -q "unknown level; use trace, debug, info" "$work/level.err" || { cat "$work/level.err"; fail "no level list"; }

# Run on the sim bus, then SIGTERM: every motor stopped and confirmed, exit 0.
"$daemon" --config "$source_dir/config/sim.yaml" >"$work/run" 2>&1 &
pid=$!
for _ in $(seq 1 100); do grep -q "running " "$work/run" && break; sleep 0.05; done
grep -q "running 1 bus(es), 4 motor(s)" "$work/run" || { cat "$work/run"; fail "daemon did not start"; }
# Every motor gets its start-up configuration before anything else.
for _ in $(seq 1 100); do [[ $(grep -c "configure .*: ok" "$work/run") -eq 4 ]] && break; sleep 0.05; done
[[ $(grep -c "configure .*: ok" "$work/run") -eq 4 ]] || { cat "$work/run"; fail "not every motor configured"; }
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
echo "robstrided: --check, refusals and SIGTERM shutdown as expected"
