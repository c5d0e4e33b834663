#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""robstrided from Python through robstride-web's WebSocket API (docs/web.md).

Needs only Debian's python3-websockets:

  web_client.py status                                  every motor once
  web_client.py watch --rate 10                         state lines until Ctrl-C
  web_client.py param-get shoulder loc_kp
  web_client.py --token-file /etc/robstrided/web-token param-set shoulder limit_spd 4.5
  web_client.py --token-file ... enable shoulder        (also disable, clear-fault, estop, estop-release)

Exit codes: 0 done; 1 the gateway or the daemon said no; 2 the command line is wrong;
3 robstride-web could not be reached.
"""
import argparse
import asyncio
import json
import sys

import websockets


async def receive(ws, wanted):
    """The next message of type `wanted`; events and states meanwhile are skipped."""
    while True:
        message = json.loads(await ws.recv())
        if message["type"] == wanted or message["type"] == "error":
            return message


def protocols(token_file):
    """The API's subprotocol, and the token as one (hex): with it the gateway counts this client
    among those with the token from the handshake on, and answers with an "auth" message."""
    if token_file is None:
        return ["robstride.v1"]
    with open(token_file, encoding="utf-8") as f:
        return ["robstride.v1", "robstride.token." + f.read().strip().encode("utf-8").hex()]


async def authorize(ws, token_file):
    if token_file is None:
        return
    answer = await receive(ws, "auth")
    if not answer.get("ok"):
        raise SystemExit(f"web_client: the gateway refused the token: {answer.get('reason')}")


async def operate(ws, op, **fields):
    await ws.send(json.dumps({"type": "request", "id": 1, "op": op, **fields}))
    reply = await receive(ws, "reply")
    if reply["type"] == "error":
        print(f"web_client: {reply['reason']}", file=sys.stderr)
        return 1
    if not reply["ok"]:
        print(f"web_client: {reply['message']}", file=sys.stderr)
        return 1
    print(reply["message"])
    return 0


def state_lines(state):
    for bus in state["buses"]:
        for m in bus["motors"]:
            faults = ",".join(m["faults"]) or "-"
            yield (f"{m['name']:<12} {bus['bus']}:{m['id']:<3} {m['model']:<6} {m['mode']:<9} {m['state']:<9} "
                   f"pos {m['position']:+8.3f} vel {m['velocity']:+8.3f} torque {m['torque']:+7.3f} "
                   f"temp {m['temperature']:5.1f} faults {faults}")


async def run(args):
    async with websockets.connect(args.url, max_size=2**22, subprotocols=protocols(args.token_file)) as ws:
        welcome = await receive(ws, "welcome")
        await authorize(ws, args.token_file)
        if args.command in ("status", "watch"):
            rate = args.rate if args.command == "watch" else 20
            await ws.send(json.dumps({"type": "subscribe", "state_hz": rate}))
            while True:
                state = await receive(ws, "state")
                if state["type"] == "error":
                    print(f"web_client: {state['reason']}", file=sys.stderr)
                    return 1
                if not state["buses"]:
                    continue  # the gateway has not heard from the daemon yet
                for line in state_lines(state):
                    print(line, flush=True)
                if args.command == "status":
                    return 0
        if welcome["writes"] == "read-only" and args.command != "param-get":
            print("web_client: this gateway is read-only (started without --token-file)", file=sys.stderr)
            return 1
        if args.command == "param-get":
            return await operate(ws, "param_get", motor=args.motor, param=args.param)
        if args.command == "param-set":
            return await operate(ws, "param_set", motor=args.motor, param=args.param, value=args.value,
                                 verify=True, store=args.store)
        if args.command in ("estop", "estop-release"):
            return await operate(ws, args.command.replace("-", "_"))
        return await operate(ws, args.command.replace("-", "_"), motor=args.motor)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--url", default="ws://127.0.0.1:8080/ws", help="robstride-web's WebSocket")
    parser.add_argument("--token-file", help="the token that unlocks writes")
    commands = parser.add_subparsers(dest="command", required=True)
    commands.add_parser("status", help="every motor once")
    watch = commands.add_parser("watch", help="state lines until Ctrl-C")
    watch.add_argument("--rate", type=int, default=10, help="states a second (1..200)")
    get = commands.add_parser("param-get")
    get.add_argument("motor")
    get.add_argument("param")
    put = commands.add_parser("param-set")
    put.add_argument("motor")
    put.add_argument("param")
    put.add_argument("value", type=float)
    put.add_argument("--store", action="store_true", help="also store it to the motor's flash")
    for name in ("enable", "disable", "clear-fault"):
        commands.add_parser(name).add_argument("motor")
    commands.add_parser("estop")
    commands.add_parser("estop-release")
    args = parser.parse_args()
    try:
        return asyncio.run(run(args))
    except (OSError, websockets.exceptions.WebSocketException) as e:
        print(f"web_client: cannot talk to robstride-web at {args.url}: {e}", file=sys.stderr)
        return 3
    except KeyboardInterrupt:
        return 0


if __name__ == "__main__":
    sys.exit(main())
