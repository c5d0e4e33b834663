#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Malformed configurations: robstrided --check must refuse each with exit 1
# and a message that names the place (file:line:column and key path where
# there is one) and what is wrong, and never crash or start.
set -euo pipefail
daemon=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
head='buses:
  - name: arm
    interface: sim
    motors:'
motor() { printf '%s\n      - {name: a, id: 1, model: rs-00%s}\n' "$head" "$1"; }

declare -a names=() expected=()
case_of() {  # case_of NAME EXPECTED: the file $work/NAME.yaml, already written
  names+=("$1")
  expected+=("$2")
}
: >"$work/empty.yaml"
case_of empty "empty.yaml: the file is empty"
printf 'buses:\n\t- name: arm\n' >"$work/tab.yaml"
case_of tab "tab.yaml:2:2: not valid YAML"
printf '{{{{' >"$work/garbage.yaml"
case_of garbage "garbage.yaml:1:1: not valid YAML"
awk 'BEGIN { srand(7); for (i = 0; i < 300; i++) printf "%c", int(rand() * 255) + 1 }' >"$work/binary.yaml"
case_of binary "binary.yaml"
printf -- '- a\n- b\n' >"$work/list.yaml"
case_of list "list.yaml:1:1: (top level): expected a mapping"
printf 'buses: []\n' >"$work/no_buses.yaml"
case_of no_buses "no_buses.yaml:1:8: buses: expected a list of at least one bus"
printf 'buses:\n  - {name: arm, interface: sim, motors: []}\n' >"$work/no_motors.yaml"
case_of no_motors "buses\[0\].motors: expected a list of at least one motor"
printf 'buses:\n  - name: arm\n    motors: [{name: a, id: 1, model: rs-00}]\n' >"$work/no_interface.yaml"
case_of no_interface "buses\[0\]: missing 'interface'"
printf '%s\n      - {name: a, id: 1, model: rs-00}\n      - {name: b, id: 1, model: rs-00}\n' "$head" >"$work/dup_id.yaml"
case_of dup_id "dup_id.yaml:6:23: buses\[0\].motors\[1\].id: motor id 1 is used twice on bus arm"
printf 'buses:\n  - {name: x, interface: sim, motors: [{name: a, id: 1, model: rs-00}]}\n  - {name: y, interface: sim, motors: [{name: a, id: 2, model: rs-00}]}\n' >"$work/dup_name.yaml"
case_of dup_name "motor name 'a' is used twice"
motor ", id: 0" | sed 's/id: 1, //' >"$work/id_zero.yaml"
case_of id_zero "motor id 0 is outside 1..127"
motor ", id: 128" | sed 's/id: 1, //' >"$work/id_big.yaml"
case_of id_big "motor id 128 is outside 1..127"
motor ", id: 1.5" | sed 's/id: 1, //' >"$work/id_fraction.yaml"
case_of id_fraction "expected a motor id from 1 to 127, got '1.5'"
motor ", rate_hz: 0" >"$work/rate_zero.yaml"
case_of rate_zero "rate_hz: 0 Hz must be from 1 to 2000"
motor ", rate_hz: 1000000000000" >"$work/rate_huge.yaml"
case_of rate_huge "rate_hz: 1000000000000 Hz must be from 1 to 2000"
motor ", rate_hz: fast" >"$work/rate_text.yaml"
case_of rate_text "rate_hz: expected a number, got 'fast'"
motor ", limits: {torque: 1000}" >"$work/torque.yaml"
case_of torque "torque limit 1000 must be from 0 to the model's"
motor ", limits: {velocity: .nan}" >"$work/nan.yaml"
case_of nan "limits.velocity: '.nan' is not a finite number"
motor ", limits: {velocity: 1e999}" >"$work/overflow.yaml"
case_of overflow "limits.velocity: expected a number, got '1e999'"
motor ", limits: {position: [1, -1]}" >"$work/reversed.yaml"
case_of reversed "position limits \[1, -1\] must have min < max"
motor ", model: rs-99" | sed 's/model: rs-00, //' >"$work/model.yaml"
case_of model "unknown model 'rs-99' (known: rs-00"
motor ", mode: turbo" >"$work/mode.yaml"
case_of mode "unknown mode 'turbo' (known: mit"
motor ", rate_hz: 100, command_timeout_ms: 5" >"$work/command_timeout.yaml"
case_of command_timeout "command_timeout_ms: 5 ms is shorter than two periods"
motor ", params: {loc_kp: -5}" >"$work/negative_gain.yaml"
case_of negative_gain "params.loc_kp: -5 value is outside the parameter's range"
motor ", params: {no_such: 1}" >"$work/param_name.yaml"
case_of param_name "params.no_such: unknown parameter"
motor ", rate_hx: 100" >"$work/typo.yaml"
case_of typo "typo.yaml:5:40: buses\[0\].motors\[0\].rate_hx: unknown key"
printf 'buses:\n  - {name: arm, interface: sim, bitrate: 123, motors: [{name: a, id: 1, model: rs-00}]}\n' >"$work/bitrate.yaml"
case_of bitrate "bitrate: RobStride motors run at 1000000, 500000, 250000 or 125000"
printf '%s\n      - name: a\n        ? [id]\n' "$head" >"$work/complex_key.yaml"
case_of complex_key "complex_key.yaml:6:11: buses\[0\].motors\[0\]: a key must be a plain word"
# Both watchdogs off, absurd ranges, NaN rates, a default that cannot work.
motor ", command_timeout_ms: 2147483647, motor_can_timeout_ms: 0" >"$work/watchdogs_off.yaml"
case_of watchdogs_off "command_timeout_ms: 2147483647 ms is longer than 5000 ms"
motor ", motor_can_timeout_ms: 0" >"$work/motor_watchdog_off.yaml"
case_of motor_watchdog_off "motor_can_timeout_ms: 0 turns the motor's own watchdog off.*allow_no_motor_watchdog: true"
motor ", ranges: {velocity: 1e30}" >"$work/ranges_huge.yaml"
case_of ranges_huge "ranges.velocity: 1e+30 is beyond every documented velocity range of the rs-00 (50)"
motor ", rate_hz: .nan" >"$work/rate_nan.yaml"
case_of rate_nan "rate_hz: '.nan' is not a finite number"
motor ", rate_hz: 10" >"$work/rate_slow_default_timeout.yaml"
case_of rate_slow_default_timeout "rate_slow_default_timeout.yaml:5:9: buses\[0\].motors\[0\].command_timeout_ms: 100 ms (the default) is shorter than two periods at 10 Hz (200.0 ms).*set command_timeout_ms to 200 or more"
{ printf '%s\n' "$head"; for id in $(seq 1 33); do printf '      - {name: m%d, id: %d, model: rs-00, rate_hz: 10, command_timeout_ms: 200}\n' "$id" "$id"; done; } >"$work/bus_33.yaml"
printf 'buses:\n  - name: arm\n    interface: ../../etc/passwd\n    motors: [{name: a, id: 1, model: rs-00}]\n' >"$work/iface_path.yaml"
case_of iface_path "buses\[0\].interface: '../../etc/passwd' is not a network interface name"
motor "" | sed "s/name: a,/name: $(printf 'a%.0s' $(seq 1 49)),/" >"$work/long_name.yaml"
case_of long_name "is 49 characters; names are at most 48 (the DDS interface bounds them)"
motor ", store_min_interval_ms: 0" >"$work/store_interval.yaml"
case_of store_interval "store_min_interval_ms: 0 ms must be from 100 to 3600000: every store wears the motor's flash"
motor ", stores_per_hour: 100000" >"$work/stores_per_hour.yaml"
case_of stores_per_hour "stores_per_hour: 100000 must be from 1 to 600"
case_of bus_33 "buses\[0\].motors: 33 motors on one bus; a bus serves at most 32"
{ printf 'buses:\n'; for b in $(seq 1 5); do printf '  - name: b%d\n    interface: sim\n    motors:\n' "$b"; for id in $(seq 1 26); do printf '      - {name: m%d_%d, id: %d, model: rs-00, rate_hz: 10, command_timeout_ms: 200}\n' "$b" "$id" "$id"; done; done; } >"$work/motors_130.yaml"
case_of motors_130 "buses: 130 motors in all; one daemon serves at most 128"
mkdir "$work/directory.yaml"
case_of directory "it is a directory"
case_of missing "cannot read configuration '.*missing.yaml': check the path"

failures=0
for i in "${!names[@]}"; do
  file="$work/${names[$i]}.yaml"
  status=0
  "$daemon" --config "$file" --check >"$work/out" 2>"$work/err" || status=$?
  if [[ $status -ne 1 ]] || ! grep -q -- "${expected[$i]}" "$work/err"; then
    echo "FAILED: ${names[$i]}: exit $status, expected 1 and '${expected[$i]}'; got: $(cat "$work/err")"
    failures=$((failures + 1))
  fi
done
[[ $failures -eq 0 ]] || exit 1
echo "injected: ${#names[@]} malformed configurations; each refused with exit 1 and its place and reason; nothing started"
