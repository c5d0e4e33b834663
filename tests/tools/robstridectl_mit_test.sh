#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# A bus that mixes the private and the MIT protocol, end to end: robstrided drives an MIT-protocol
# motor, names a motor that answers in the wrong protocol, scans in both protocols, and
# robstridectl set-protocol switches one at its power cycle. Conditions are polled; timeouts only
# end a failing run.
set -euo pipefail
daemon=$1 ctl=$2 source_dir=$3
prefix="rt/mit_test_$$/"
source "$source_dir/tests/lib/ctl_daemon.sh"

cat >"$work/mixed.yaml" <<YAML
dds:
  topic_prefix: $prefix
buses:
  - name: mixed
    interface: sim
    motors:
      - {name: hip, id: 1, model: rs-03, mode: mit}
      - {name: knee, id: 2, model: rs-02, protocol: mit, mode: position, limits: {velocity: 4}}
      # Configured private, but the motor was switched: it must be named, not left "offline".
      - {name: ankle, id: 3, model: rs-00, sim: {protocol: mit}}
YAML
"$daemon" --check --config "$work/mixed.yaml" >"$work/check.out" 2>&1 || fail "--check: $(cat "$work/check.out")"
grep -q "knee .* x 135 bits" "$work/check.out" || fail "--check does not count the knee's 11-bit frames: $(cat "$work/check.out")"
sed 's/mode: position, limits/mode: current, limits/' "$work/mixed.yaml" >"$work/current.yaml"
status=0; "$daemon" --check --config "$work/current.yaml" >"$work/current.out" 2>&1 || status=$?
[[ $status -ne 0 ]] && grep -q "no current mode" "$work/current.out" || fail "mode current with protocol mit: $status"

"$daemon" --config "$work/mixed.yaml" >"$work/daemon.out" 2>&1 &
pid=$!
for _ in $(seq 1 400); do
  [[ $(grep -c "configure .*: ok" "$work/daemon.out") -eq 2 ]] && grep -q "wrong_protocol\|answers in the MIT protocol" "$work/daemon.out" && break
  sleep 0.05
done
grep -q "configure knee (mixed:2): ok" "$work/daemon.out" || fail "the MIT-protocol knee was not configured"
grep -q "ankle.*answers in the MIT protocol; set protocol: mit" "$work/daemon.out" ||
  fail "the ankle, answering in the MIT protocol, was not named"

# Parameters through the MIT protocol, and what it lacks refused with the way out.
expect "param set knee: ok: loc_kp \(0x701E\) = 31, read back" param set knee loc_kp 31 --verify
status=0; ctl set-id knee 9 --confirm >"$work/setid.out" 2>&1 || status=$?
[[ $status -ne 0 ]] && grep -q "MIT protocol, which has no frame for this" "$work/setid.out" ||
  fail "set-id of an MIT motor: $status $(cat "$work/setid.out")"
ctl param dump knee -o "$work/knee.yaml" >"$work/dump.out" 2>&1 || fail "param dump of the MIT knee: $(cat "$work/dump.out")"
grep -q "firmware: unknown (MIT protocol)" "$work/knee.yaml" && grep -q "loc_kp: 31" "$work/knee.yaml" ||
  fail "param dump of the MIT knee: $(cat "$work/knee.yaml")"
expect "enable knee: ok" enable knee
expect "knee +2 +position +(enabled|timeout) " status
expect "disable knee: ok" disable knee

# A scan in both protocols says which each motor speaks.
ctl scan mixed --end-id 5 >"$work/scan.out" 2>&1 || fail "scan: $(cat "$work/scan.out")"
grep -Eq "id +1 +hip .*uid" "$work/scan.out" || fail "scan: hip: $(cat "$work/scan.out")"
grep -Eq "id +2 +knee .*MIT protocol" "$work/scan.out" || fail "scan: knee: $(cat "$work/scan.out")"
grep -Eq "id +3 +ankle .*MIT protocol" "$work/scan.out" || fail "scan: ankle: $(cat "$work/scan.out")"
ctl scan mixed --end-id 5 --protocol private --json >"$work/scan.json" || fail "scan --protocol private"
grep -q '"id":2' "$work/scan.json" && fail "scan --protocol private found the MIT knee: $(cat "$work/scan.json")"
grep -q '"protocol":"private"' "$work/scan.json" || fail "scan --json has no protocol: $(cat "$work/scan.json")"

# set-protocol: nothing without --confirm; with it, the way back is said.
status=0; ctl set-protocol hip mit 2>"$work/noconfirm.err" || status=$?
[[ $status -eq 2 ]] && grep -q "nothing was sent" "$work/noconfirm.err" || fail "set-protocol without --confirm: $status"
expect "set-protocol hip: ok: the motor speaks the MIT protocol after its next power cycle.*set-protocol hip private --confirm" \
  set-protocol hip mit --confirm
expect "hip +1 +mit +disabled " status
