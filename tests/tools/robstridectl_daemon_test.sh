#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# robstridectl's daemon commands end to end against robstrided on
# config/sim.yaml (a topic prefix of its own). Conditions are polled;
# timeouts only end a failing run.
set -euo pipefail
daemon=$1 ctl=$2 source_dir=$3
prefix="rt/ctl_test_$$/"
source "$source_dir/tests/lib/ctl_daemon.sh"

sed "s|topic_prefix: .*|topic_prefix: $prefix|" "$source_dir/config/sim.yaml" >"$work/sim.yaml"
"$daemon" --config "$work/sim.yaml" >"$work/daemon.out" 2>&1 &
pid=$!
for _ in $(seq 1 200); do [[ $(grep -c "configure .*: ok" "$work/daemon.out") -eq 4 ]] && break; sleep 0.05; done

# status --json lists every configured motor.
ctl status --json >"$work/status.json" || fail "status --json exited $?"
for motor in shoulder elbow wrist gripper; do
  grep -q "\"name\":\"$motor\"" "$work/status.json" || fail "status --json has no $motor"
done
grep -q '"stale":true' "$work/status.json" && fail "a running daemon's state shows stale: $(cat "$work/status.json")"
grep -q '"sample_age_ms":' "$work/status.json" || fail "status --json does not give each sample's age"
python3 -c 'import json, sys; sys.exit(0 if all(isinstance(m["faults"], list) and isinstance(m["warnings"], list) for m in json.load(open(sys.argv[1]))) else 1)' "$work/status.json" ||
  fail "status --json gives faults or warnings not as an array: $(cat "$work/status.json")"
expect "^bus sim_arm: state sample [0-9.]+ ms old" status
expect "shoulder +sim_arm:1 +rs-[0-9]+ +mode mit" list

# The acceptance pair: set with --verify, then get --json returns the value.
ctl param set shoulder limit_spd 3.5 --verify >"$work/set.out" || fail "param set exited $?"
grep -q "param set shoulder: ok: limit_spd (0x7017) = 3.5, read back (in RAM until a save)" "$work/set.out" ||
  fail "param set: $(cat "$work/set.out")"
ctl param get shoulder limit_spd --json >"$work/get.json" || fail "param get exited $?"
grep -q '"value":3.5' "$work/get.json" || fail "param get --json: $(cat "$work/get.json")"
expect "loc_kp \(0x701E\) = " param get sim_arm:2 0x701E
status=0; ctl param set shoulder limit_spd 3.5 --type u8 2>"$work/type.err" || status=$?
[[ $status -eq 2 ]] && grep -q "disagrees with the table: limit_spd (0x7017) is f32" "$work/type.err" || fail "--type mismatch"
expect "^0x7017  limit_spd" param list
expect "range \(rs-03\)" --model rs-03 param list
rs00=$(ctl param list --json) && rs03=$(ctl --model rs-03 param list --json) || fail "param list --json"
[[ $rs00 != "$rs03" ]] || fail "param list --json gives the same ranges for rs-00 and rs-03"
status=0; ctl --model rs-99 param list 2>/dev/null || status=$?
[[ $status -eq 2 ]] || fail "param list with an unknown model exited $status"
# A range refusal gives the value and the range for this motor's model.
status=0; ctl param set shoulder EPScan_time 0 2>"$work/range.err" || status=$?
[[ $status -eq 1 ]] && grep -qF "EPScan_time (0x7026) the value does not fit the parameter: 0 value is outside the parameter's range for this motor model (range 1 .. 65535 step)" "$work/range.err" ||
  fail "param set out of range exited $status: $(cat "$work/range.err")"
# A refused request is the client's to fix: the daemon logs it as a warning, not an error.
for _ in $(seq 1 100); do grep -q "EPScan_time" "$work/daemon.out" && break; sleep 0.05; done
grep "EPScan_time" "$work/daemon.out" | grep -q " warning " || fail "a refused request is not a warning in the log"
# Values read as typed, at the parameter's precision (not 0.17000000178813934).
expect "limit_spd \(0x7017\) = 0\.17, read back" param set shoulder limit_spd 0.17 --verify

# zero and set-id refuse without --confirm, and nothing reaches the bus.
status=0; ctl zero shoulder 2>"$work/zero.err" || status=$?
[[ $status -eq 2 ]] && grep -q "nothing was sent" "$work/zero.err" || fail "zero without --confirm exited $status"
status=0; ctl set-id shoulder 9 2>/dev/null || status=$?
[[ $status -eq 2 ]] || fail "set-id without --confirm exited $status"
! grep -q "zero shoulder\|set-id shoulder" "$work/daemon.out" || fail "an unconfirmed zero or set-id reached the daemon"
expect "zero shoulder: ok: the position here is 0; zero_sta = 1 \(positions read -π..π\) \(in RAM until a save\)" \
  zero shoulder --confirm

# Motor operations, estop, version, scan.
expect "enable shoulder: ok" enable shoulder
expect "shoulder +1 mit +(enabled|timeout) " status shoulder
expect "disable shoulder: ok" disable shoulder
expect "stop elbow: ok: the motor is disabled and holds no torque" stop elbow
expect "clear-fault wrist: ok" clear-fault wrist
expect "save gripper: ok" save gripper
# Several motors in one call, as words or as a comma list (moteus_tool's -t 1,2).
versions=$(ctl version shoulder,elbow) || fail "version shoulder,elbow exited $?"
grep -q "^version shoulder: ok: firmware " <<<"$versions" && grep -q "^version elbow: ok: firmware " <<<"$versions" ||
  fail "version shoulder,elbow: $versions"
# events: the newest the daemon kept (shoulder was enabled above), per motor, JSON, and -f follows.
expect "Z sim_arm shoulder enabled: " events shoulder
expect '"kind":"enabled","message":".*","motor":"shoulder"' events shoulder --json
ctl events -f --duration 4 >"$work/follow.out" &
follow_pid=$!
for _ in $(seq 1 400); do [[ -s "$work/follow.out" ]] && break; sleep 0.05; done  # the kept ones are out
expect "enable wrist: ok" enable wrist
wait "$follow_pid" || fail "events -f exited $?"
grep -q "sim_arm wrist enabled: " "$work/follow.out" || fail "events -f missed wrist's enable: $(cat "$work/follow.out")"
expect "disable wrist: ok" disable wrist
# diagnostics: every bus, text and JSON; an unknown bus names the known ones.
expect "bus sim_arm \(sim\) at .*: error_active, load [0-9.]+ %" diagnostics
expect "  shoulder +replies [0-9]+ missed" diagnostics sim_arm
expect '"bus":"sim_arm".*"motors":\[\{' diagnostics --json
status=0; ctl diagnostics nosuch 2>"$work/diag.err" || status=$?
[[ $status -eq 1 ]] && grep -q "unknown bus 'nosuch'; the daemon has: sim_arm" "$work/diag.err" || fail "diagnostics nosuch exited $status"
expect '"version":"0\.3\.3\.41"' version shoulder --json
expect "e-stop set" estop
# Colour only on a terminal: red for the e-stop under a pseudo-terminal, none through a pipe.
# The reply comes when the e-stop is requested; the state shows it from the bus's next step.
for _ in $(seq 1 100); do
  piped=$(ctl status shoulder) || fail "status exited $?"
  [[ $piped == *" estop "* ]] && break
done
[[ $piped == *" estop "* ]] || fail "status never showed the e-stop: $piped"
[[ $piped != *$'\x1b'* ]] || fail "status through a pipe has colour codes"
on_terminal=$(script -qec "$ctl --prefix $prefix --timeout 20 status shoulder" /dev/null) || fail "status exited $?"
[[ $on_terminal == *$'\x1b[31mestop'* ]] || fail "status on a terminal does not show the e-stop in red: $on_terminal"
status=0; ctl enable shoulder 2>"$work/estop.err" || status=$?
[[ $status -eq 1 ]] && grep -q "e-stop is active" "$work/estop.err" || fail "enable during e-stop exited $status"
expect "e-stop released" estop --release
expect '"id":4,.*"model":"el-05","name":"gripper"' scan sim_arm --end-id 6 --json
expect "id +1 +shoulder +rs-03 +firmware [0-9]+\.[0-9]+\.[0-9]+\.[0-9]+ +host id 0xFD" scan sim_arm --end-id 6
status=0; ctl scan sim_arm --start-id 100 --end-id 105 >/dev/null 2>"$work/scan-none.err" || status=$?
[[ $status -eq 1 ]] && grep -q "no motor answered on sim_arm (ids 100..105): check the motors' power" "$work/scan-none.err" ||
  fail "a scan that found nothing exited $status: $(cat "$work/scan-none.err")"
# set-id: the daemon follows the motor to its new id, refuses an id another device answers at, and can move it back.
expect "set-id wrist: ok: the motor now answers as id 9; a running daemon follows it there" set-id wrist 9 --confirm
expect '"id":9,.*"name":"wrist"' status sim_arm:9 --json
expect "param get wrist: ok: loc_kp" param get wrist loc_kp
status=0; ctl set-id wrist 2 --confirm 2>"$work/taken.err" || status=$?
[[ $status -eq 1 ]] && grep -q "ids must be 1..127 and not taken" "$work/taken.err" || fail "set-id to elbow's id exited $status"
expect "set-id wrist: ok: the motor now answers as id 3" set-id sim_arm:9 3 --confirm
expect '"id":3,.*"name":"wrist"' status wrist --json
ctl watch --duration 1 >"$work/watch.out" || fail "watch exited $?"
grep -q "bus sim_arm (sim): load" "$work/watch.out" || fail "watch shows no bus line"

# A stopped daemon is seen as stale (no state, liveliness lost), and fresh again once it runs.
"$ctl" --prefix "$prefix" --timeout 20 watch --json --duration 120 >"$work/watch.json" 2>&1 &
watch_pid=$!
for _ in $(seq 1 400); do grep -q '"stale":false' "$work/watch.json" && break; sleep 0.05; done
grep -q '"stale":false' "$work/watch.json" || fail "watch --json never showed fresh state: $(tail -3 "$work/watch.json")"
grep -q '"faults":\[' "$work/watch.json" || fail "watch --json gives faults not as an array: $(tail -1 "$work/watch.json")"
kill -STOP "$pid"
for _ in $(seq 1 400); do grep -q '"stale":true' "$work/watch.json" && break; sleep 0.05; done
stale_line=$(grep -n '"stale":true' "$work/watch.json" | head -n 1 | cut -d: -f1)
kill -CONT "$pid"
[[ -n $stale_line ]] || fail "watch did not notice the stopped daemon: $(tail -3 "$work/watch.json")"
for _ in $(seq 1 400); do tail -n +"$stale_line" "$work/watch.json" | grep -q '"stale":false' && break; sleep 0.05; done
tail -n +"$stale_line" "$work/watch.json" | grep -q '"stale":false' || fail "watch stayed stale after SIGCONT"
kill "$watch_pid"
wait "$watch_pid" 2>/dev/null || true

# What the daemon owns is refused with the key that controls it.
for args in "shoulder canTimeout 0" "shoulder loc_ref 100" "sim_arm:2 limit_spd 30"; do
  status=0; ctl param set $args 2>"$work/owned.err" || status=$?
  [[ $status -eq 1 ]] && grep -Eq "motor_can_timeout_ms in the configuration|send a position setpoint|above the configured limit" "$work/owned.err" ||
    fail "param set $args exited $status: $(cat "$work/owned.err")"
done

# A move ends with the motor disabled, whatever ends it.
status=0; ctl move wrist --mode velocity --velocity nan 2>"$work/nan.err" || status=$?
[[ $status -eq 2 ]] && grep -q "not a finite number; nothing was sent" "$work/nan.err" || fail "move with NaN exited $status"
status=0; ctl move wrist --mode velocity --velocity 1 --kp 5 --duration 10 2>"$work/refused.err" || status=$?
[[ $status -eq 1 ]] && grep -q "the daemon refused a setpoint: .*kp is not used in velocity mode" "$work/refused.err" ||
  fail "move with a refused setpoint exited $status: $(cat "$work/refused.err")"
grep -q "disable wrist: ok" "$work/refused.err" || fail "the refused move did not disable wrist: $(cat "$work/refused.err")"
# Not through ctl(): $! must be robstridectl itself, not a subshell that ignores SIGINT.
"$ctl" --prefix "$prefix" --timeout 20 move elbow --mode position --position 0.3 --duration 30 >"$work/move.out" 2>"$work/move.err" &
move_pid=$!
for _ in $(seq 1 400); do grep -q "enable elbow: ok" "$work/move.out" && break; sleep 0.05; done
grep -q "enable elbow: ok" "$work/move.out" || fail "move elbow never enabled: $(cat "$work/move.err")"
kill -INT "$move_pid"
status=0; wait "$move_pid" || status=$?
[[ $status -eq 130 ]] && grep -q "interrupted (SIGINT); disabling elbow" "$work/move.err" && grep -q "disable elbow: ok" "$work/move.err" ||
  fail "move interrupted by SIGINT exited $status: $(cat "$work/move.err")"
expect "elbow +2 position +disabled " status elbow
# set-mode switches the mode (run_mode written and read back), and the param policy points at it.
expect "set-mode elbow: ok" set-mode elbow velocity
expect "elbow +2 velocity +disabled " status elbow
expect "set-mode elbow: ok" set-mode elbow position
status=0; ctl set-mode elbow sideways 2>"$work/mode.err" || status=$?
[[ $status -eq 2 ]] || fail "set-mode with an unknown mode exited $status"
status=0; ctl param set elbow run_mode 2 2>"$work/runmode.err" || status=$?
[[ $status -eq 1 ]] && grep -q "robstridectl set-mode" "$work/runmode.err" || fail "param set run_mode: $(cat "$work/runmode.err")"

# Bring-up: move, record, param dump and load.
expect "wrist after 1 s of velocity: enabled, position [0-9.]+ rad, velocity 2\.[0-9]+ rad/s" \
  move wrist --mode velocity --velocity 2 --duration 1
expect "disable elbow: ok" move elbow --mode position --position 0.5 --velocity-limit 3 --duration 0.5
# elbow's limits are ±2.5 rad: a move to 5 is clamped, and said so; one inside them is not.
ctl move elbow --mode position --position 5 --velocity-limit 3 --duration 0.5 >/dev/null 2>"$work/clamp.err" ||
  fail "move beyond the limits exited $?: $(cat "$work/clamp.err")"
grep -q "note: the daemon clamps these setpoints into elbow's configured limits" "$work/clamp.err" ||
  fail "a clamped move said nothing: $(cat "$work/clamp.err")"
ctl move elbow --mode position --position 0.5 --velocity-limit 3 --duration 0.5 >/dev/null 2>"$work/noclamp.err" ||
  fail "move exited $?"
grep -q "clamps" "$work/noclamp.err" && fail "a move inside the limits was said to be clamped"
expect "[0-9]+ rows written to $work/rec.csv" record shoulder -o "$work/rec.csv" --duration 0.5
head -n 1 "$work/rec.csv" | grep -q "^wall_time_s,bus,motor,id,state,mode,position" || fail "record header"
! grep -v "^wall_time_s" "$work/rec.csv" | grep -qv ",shoulder," || fail "record wrote other motors"
(cd "$work" && ctl record shoulder -o - --duration 0.3 >"$work/rec.stdout" 2>"$work/rec.stderr") || fail "record -o - exited $?"
head -n 1 "$work/rec.stdout" | grep -q "^wall_time_s" && [[ ! -e "$work/-" ]] || fail "record -o - did not write standard output"
grep -q "rows written to standard output" "$work/rec.stderr" || fail "record -o -: $(cat "$work/rec.stderr")"
# Ctrl-C ends a recording with every row taken on disk: rows reach the file as they come, not at exit.
# Not through ctl(): $! must be robstridectl itself, and the signal for it.
"$ctl" --prefix "$prefix" --timeout 20 record shoulder -o "$work/long.csv" --duration 300 >"$work/long.out" 2>&1 &
record_pid=$!
for _ in $(seq 1 400); do [[ $(wc -l <"$work/long.csv" 2>/dev/null || echo 0) -gt 1 ]] && break; sleep 0.05; done
[[ $(wc -l <"$work/long.csv") -gt 1 ]] || fail "a running record wrote no row to its file"
kill -INT "$record_pid"
status=0; wait "$record_pid" || status=$?
[[ $status -eq 130 ]] && grep -q "rows written to $work/long.csv; interrupted (SIGINT)" "$work/long.out" ||
  fail "record after SIGINT exited $status: $(cat "$work/long.out")"
rows=$(grep -c ",shoulder," "$work/long.csv")
grep -q "^$rows rows written" "$work/long.out" || fail "record said $(cat "$work/long.out"), the file holds $rows rows"
status=0; ctl record nosuch -o "$work/none.csv" --duration 0.3 2>"$work/rec-unknown.err" || status=$?
[[ $status -eq 1 ]] && grep -q "record: unknown motor 'nosuch'; the daemon has: shoulder" "$work/rec-unknown.err" ||
  fail "record of an unknown motor exited $status: $(cat "$work/rec-unknown.err")"
expect "parameters of gripper \(sim_arm:4, el-05\) written to $work/gripper.yaml" param dump gripper -o "$work/gripper.yaml"
for key in "motor: gripper" "where: sim_arm:4" "model: el-05" "firmware: [0-9]+\.[0-9]+\.[0-9]+\.[0-9]+" "date: 20[0-9-]+T"; do
  grep -Eq "^$key" "$work/gripper.yaml" || fail "the dump does not record $key: $(head -8 "$work/gripper.yaml")"
done
# A dump of another model is refused before anything is written.
status=0; ctl param load wrist "$work/gripper.yaml" 2>"$work/model.err" || status=$?
[[ $status -eq 2 ]] && grep -q "is a dump of an el-05 (gripper at sim_arm:4); wrist is an rs-00: .*nothing was written (--force" "$work/model.err" ||
  fail "param load of another model's dump exited $status: $(cat "$work/model.err")"
grep -q "^  limit_spd: 3.5" "$work/gripper.yaml" && fail "dump of gripper shows shoulder's value"
sed -i 's/^  loc_kp: .*/  loc_kp: 42/' "$work/gripper.yaml"
expect "parameters of gripper written and read back from $work/gripper.yaml" param load gripper "$work/gripper.yaml" --store
expect "loc_kp \(0x701E\) = 42" param get gripper loc_kp
printf 'params: {run_mode: 2}\n' >"$work/bad.yaml"
status=0; ctl param load gripper "$work/bad.yaml" 2>"$work/bad.err" || status=$?
[[ $status -eq 2 ]] && grep -q "nothing was written" "$work/bad.err" || fail "param load of a daemon-owned parameter exited $status"

# calibrate: the plan without --confirm (nothing sent), iq_test stored with it, refused on a running
# motor, the check, cogging compensation.
status=0; ctl calibrate gripper >"$work/plan.out" || status=$?
[[ $status -eq 2 ]] && grep -q "Nothing was sent: add --confirm" "$work/plan.out" && grep -q "unloaded" "$work/plan.out" ||
  fail "calibrate without --confirm exited $status: $(cat "$work/plan.out")"
expect "iq_test \(0x702D\) = 0" param get gripper iq_test
expect "param set gripper: ok: iq_test \(0x702D\) = 1, read back, stored to flash" calibrate gripper --confirm
expect "iq_test \(0x702D\) = 1" param get gripper iq_test
expect "the encoder reads calibrated .*iq_test is still 1" calibrate gripper --check
expect "enable elbow: ok" enable elbow
status=0; ctl calibrate elbow --confirm 2>"$work/running.err" || status=$?
[[ $status -eq 1 ]] && grep -q "refused, nothing was sent: its state is .*: disable it first" "$work/running.err" ||
  fail "calibrate of an enabled motor exited $status: $(cat "$work/running.err")"
expect "iq_test \(0x702D\) = 0" param get elbow iq_test
expect "disable elbow: ok" disable elbow
expect "alveolous_open \(0x702C\) = 1, read back, stored" calibrate gripper --cogging on --confirm

# Errors: an unknown motor lists the known ones, exit 1 whichever command found it; no daemon: exit 3.
for command in enable status watch; do
  status=0; ctl "$command" nosuch 2>"$work/unknown.err" || status=$?
  [[ $status -eq 1 ]] && grep -q "unknown motor 'nosuch'; the daemon has: shoulder, elbow, wrist, gripper" "$work/unknown.err" ||
    fail "$command of an unknown motor: $status $(cat "$work/unknown.err")"
done
status=0; "$ctl" --prefix rt/nobody_here/ --timeout 0.5 status 2>"$work/none.err" || status=$?
[[ $status -eq 3 ]] && grep -q "no robstrided answered on DDS domain 0" "$work/none.err" || fail "no daemon exited $status"

kill -TERM "$pid"
wait "$pid" || fail "daemon exited $? after SIGTERM"
pid=
echo "robstridectl: every daemon command answered as expected"
