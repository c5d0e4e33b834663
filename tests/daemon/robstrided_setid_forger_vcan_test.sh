#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# A set-id on vcan0 that a forger answers: a second node sniffs the motor's uid from its type-0
# answer and, when it sees the set-id, answers from the new id with that uid, while the real
# motor (robstride-sim with ignore_set_id) keeps its id. robstrided must refuse to follow: the
# reply says the motor still answers at its old id, and the motor stays where it is. Exit 77
# (skipped) without vcan0, unless ROBSTRIDE_REQUIRE_CAN=1.
set -euo pipefail
daemon=$1
sim=$2
ctl=$3
source_dir=$4
source "$(dirname "$0")/../lib/require_vcan.sh"
require_vcan "robstrided set-id forger vcan test"
source "$(dirname "$0")/../lib/vcan_rig.sh"
prefix="rt/forger$$/"

cat >"$work/motors.yaml" <<'YAML'
motors:
  - {id: 2, model: rs-00, quirks: {ignore_set_id: true}}
YAML
cat >"$work/daemon.yaml" <<YAML
dds: {topic_prefix: $prefix}
buses:
  - name: arm
    interface: vcan0
    motors:
      - {name: wrist, id: 2, model: rs-00, rate_hz: 100}
YAML
start_sim "$sim" "$work/motors.yaml"

# The forger: learns the uid from motor 2's type-0 answers (000002FE#UID), answers a set-id of
# motor 2 (07NNxx02) from the new id NN with it, and then claims a position there.
# candump and the loop are separate processes with their own output, so the trap ends both and
# neither holds the test's output open after it.
mkfifo "$work/bus"
candump -L vcan0 >"$work/bus" 2>"$work/candump.err" &
(
  uid=
  while read -r _ _ frame; do
    id=${frame%%#*}
    data=${frame#*#}
    if [[ $id == 000002FE ]]; then
      uid=$data
    elif [[ $id == 07??????  && ${id:6:2} == 02 && -n "$uid" ]]; then
      new=${id:2:2}
      cansend vcan0 "0000${new}FE#${uid}"
      echo "forged 0000${new}FE#${uid}" >>"$work/forger.log"
    fi
  done <"$work/bus"
) >"$work/forger.out" 2>&1 &

start_daemon "$daemon" "$work/daemon.yaml" "ready: 1 bus\(es\), 1/1 motor\(s\) online"

status=0
"$ctl" --prefix "$prefix" set-id wrist 9 --confirm >"$work/setid.out" 2>&1 || status=$?
grep -q "forged 00000" "$work/forger.log" 2>/dev/null || { cat "$work/setid.out"; fail "the forger never answered"; }
[[ $status -eq 1 ]] || { cat "$work/setid.out" "$work/daemon.out"; fail "set-id with a forger exited $status, not 1"; }
grep -q "still answers" "$work/setid.out" || { cat "$work/setid.out"; fail "the refusal does not say the motor still answers"; }
"$ctl" --prefix "$prefix" status --json >"$work/status.json"
grep -q '"id":2' "$work/status.json" || { cat "$work/status.json"; fail "the daemon no longer has wrist at id 2"; }
"$ctl" --prefix "$prefix" param get wrist loc_kp >"$work/read.out" 2>&1 || { cat "$work/read.out"; fail "wrist no longer answers at id 2"; }
kill -TERM "$daemon_pid"
wait "$daemon_pid"
grep -q "stopped 1 of 1 motor(s)" "$work/daemon.out" || { cat "$work/daemon.out"; fail "stop not confirmed"; }
echo "robstrided on vcan0: a forged set-id answer with the sniffed uid was refused; wrist stays at id 2"
