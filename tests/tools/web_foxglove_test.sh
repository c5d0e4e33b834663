#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# robstride-web's Foxglove WebSocket protocol against robstrided on config/sim.yaml, through a
# client independent of the project (foxglove_client.cjs: @foxglove/ws-protocol and the ROS 2 CDR
# decoder): the channels, subscriptions, refusals and bounds; the positions it decodes are those
# robstridectl status reads. Without node or the npm packages it skips (exit 77) unless
# ROBSTRIDE_REQUIRE_NODE=1. Conditions are polled; timeouts only end a failing run.
set -euo pipefail
daemon=$1 web=$2 ctl=$3 source_dir=$4 node_modules=$5
here=$source_dir/tests/tools
source "$source_dir/tests/node/need_node.sh"
need_node "$node_modules"
[[ -d $node_modules/@foxglove/ws-protocol ]] || need_node /nonexistent
work=$(mktemp -d)
cleanup() {
  [[ -z ${pid:-} ]] || kill -CONT "$pid" 2>/dev/null || true  # the client stops the daemon for a moment
  for p in ${web_pid:-} ${pid:-}; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "FAILED: $*" >&2
  echo "--- robstride-web:" >&2; cat "$work/web.out" >&2 || true
  echo "--- robstrided:" >&2; tail -n 20 "$work/daemon.out" >&2 || true
  exit 1
}
source "$source_dir/tests/lib/sim_daemon.sh"
prefix="rt/foxglove_test_$$/"
start_sim_daemon "$daemon" "$prefix"
ctl=("$ctl" --prefix "$prefix" --timeout 20)
# The parameters channel has a sample once the daemon knows a value; the events channel's kept
# events (sent to a new subscriber first) hold the gripper's enable and disable.
"${ctl[@]}" param get shoulder loc_kp >/dev/null || fail "param get shoulder loc_kp"
"${ctl[@]}" enable gripper >/dev/null || fail "enable gripper"
"${ctl[@]}" disable gripper >/dev/null || fail "disable gripper"

per_address=3
"$web" --listen 127.0.0.1:0 --prefix "$prefix" --max-clients 12 --max-clients-per-address "$per_address" \
  --foxglove-origin https://APP.foxglove.dev/ >"$work/web.out" 2>&1 &
web_pid=$!
for _ in $(seq 1 400); do grep -q "serving http://127.0.0.1:[0-9]*/" "$work/web.out" && break; sleep 0.05; done
url=$(grep -o "http://127.0.0.1:[0-9]*/" "$work/web.out" | head -n 1)
[[ -n $url ]] || fail "robstride-web did not say where it serves"

NODE_PATH=$node_modules node "$here/foxglove_client.cjs" "${url/http/ws}ws" "/${prefix#rt/}" "$per_address" "$pid" \
  >"$work/seen.json" || fail "the Foxglove client failed"
"${ctl[@]}" status --json >"$work/status.json" || fail "robstridectl status --json"
/usr/bin/python3 - "$work/seen.json" "$work/status.json" "/${prefix#rt/}" <<'PY' || fail "what the Foxglove client saw"
import json, sys
seen = json.load(open(sys.argv[1]))
status = json.load(open(sys.argv[2]))
root = sys.argv[3]
failures = list(seen["failures"])
def check(ok, what):
    if not ok:
        failures.append(what)
names = {"state": "BusState", "events": "Event", "diagnostics": "BusDiagnostics", "parameters": "Parameters"}
check(sorted((c["topic"], c["schemaName"], c["encoding"], c["schemaEncoding"]) for c in seen["channels"]) ==
      sorted((root + t, "robstride_msgs/msg/" + n, "cdr", "ros2msg") for t, n in names.items()),
      f"channels: {seen['channels']}")
check(seen["states"] >= 20 and seen["state_stamps_rise"], f"{seen['states']} states, stamps rising: {seen['state_stamps_rise']}")
state = seen["last_state"]
check(state["bus"] == "sim_arm", f"the state's bus: {state['bus']}")
decoded = {m["name"]: m for m in state["motors"]}
motors = {m["name"]: m for m in (status if isinstance(status, list) else status["motors"])}
check(sorted(decoded) == sorted(motors), f"motors: {sorted(decoded)} decoded, {sorted(motors)} in robstridectl status")
for name, m in motors.items():
    got = decoded.get(name, {})
    check(abs(got.get("position", float("nan")) - m["position"]) < 1e-3,
          f"{name}: position {got.get('position')} decoded, {m['position']} from robstridectl status")
    check(got.get("model") == m["model"], f"{name}: model {got.get('model')} decoded, {m['model']} from status")
check(seen["diagnostics"]["bus"] == "sim_arm" and seen["diagnostics"]["can_interface"] == "sim",
      f"diagnostics: {seen['diagnostics']}")
values = [(p["motor"], v["name"], v["value"]) for p in seen["parameters"]["motors"] for v in p["values"]]
check(any(motor == "shoulder" and param == "loc_kp" for motor, param, _ in values), f"parameters: {values}")
check("enabled" in seen["events"] and "disabled" in seen["events"], f"event kinds: {seen['events']}")
check(seen["daemon_warning"]["level"] == 1 and "not publishing" in seen["daemon_warning"]["message"],
      f"the stopped daemon's warning: {seen['daemon_warning']}")
check(seen["foreign_origin_status"] == 403, f"a page of another site got {seen['foreign_origin_status']}, not 403")
check(seen["oversized_close"] == 1009, f"a message past 16 KiB closed with {seen['oversized_close']}, not 1009")
check(seen["over_limit_status"] == 503, f"client {len(motors)} past the per-address limit got {seen['over_limit_status']}")
if failures:
    print("\n".join(failures), file=sys.stderr)
    sys.exit(1)
print(f"foxglove: {seen['states']} states decoded, positions equal to robstridectl status; "
      f"{len(seen['events'])} events, refusals and bounds as documented")
PY
echo "robstride-web's Foxglove protocol: channels, subscriptions, refusals, Origin and client limits as documented"
