# SPDX-License-Identifier: Apache-2.0
"""robstride-web's JSON API against robstrided on the simulated bus: every message type, bad
input answered with a reason, writes refused without the token, the browser-facing guards.

usage: web_api_test.py URL TOKEN_FILE ROBSTRIDECTL [ARGS...]

Waits are on messages, bounded only to end a failing run.
"""
import asyncio
import http.client
import json
import os
import socket
import statistics
import subprocess
import sys
import urllib.parse

import websockets

URL, TOKEN_FILE, CTL = sys.argv[1], sys.argv[2], sys.argv[3:]
WS = URL.replace("http://", "ws://") + "ws"
HOST = urllib.parse.urlparse(URL).netloc
WAIT = 30  # seconds: ends a failing run only
MOTORS = {"shoulder", "elbow", "wrist", "gripper"}
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print(f"FAILED: {what}", file=sys.stderr)


class Client:
    def __init__(self, ws):
        self.ws = ws
        self.seen = []  # every message, in order

    async def send(self, message):
        await self.ws.send(message if isinstance(message, str) else json.dumps(message))

    async def seen_or_until(self, since, predicate, what):
        """The first message from index `since` of those seen that satisfies `predicate`, or the next one."""
        for message in self.seen[since:]:
            if predicate(message):
                return message
        return await self.until(predicate, what)

    async def until(self, predicate, what):
        """Reads until a message satisfies `predicate`; returns it."""
        async def read():
            while True:
                message = json.loads(await self.ws.recv())
                self.seen.append(message)
                if predicate(message):
                    return message
        try:
            return await asyncio.wait_for(read(), WAIT)
        except asyncio.TimeoutError:
            raise AssertionError(f"no message in {WAIT} s: {what}")

    async def reply(self, request_id):
        # Among all seen: replies need not come in the order asked (a disable overtakes an enable
        # sent before it), and waiting for one may read the other. Ids are unique per client.
        return await self.seen_or_until(0, lambda m: m["type"] in ("reply", "error") and m.get("id") == request_id,
                                        f"the reply to request {request_id}")

    async def request(self, request_id, op, **fields):
        await self.send({"type": "request", "id": request_id, "op": op, **fields})
        return await self.reply(request_id)

    async def motor_state(self, name, predicate, what):
        def matches(m):
            if m["type"] != "state":
                return False
            motors = [x for bus in m["buses"] for x in bus["motors"] if x["name"] == name]
            return bool(motors) and predicate(motors[0])
        return await self.until(matches, what)


def ctl_json(*args):
    return json.loads(subprocess.run([*CTL, *args, "--json"], check=True, capture_output=True, text=True).stdout)


def token():
    with open(TOKEN_FILE, encoding="utf-8") as f:
        return f.read().strip()


async def connect(local=None, **kwargs):
    """A client of the API; from the loopback address `local` (127.0.0.N) when given."""
    if local:
        kwargs["local_addr"] = (local, 0)
    ws = await websockets.connect(WS, max_size=2**22, **kwargs)
    client = Client(ws)
    welcome = await client.until(lambda m: m["type"] == "welcome", "the welcome")
    return client, welcome


def token_protocols(secret=None):
    """The subprotocols that carry a token in the handshake (docs/web.md)."""
    return ["robstride.v1", "robstride.token." + (token() if secret is None else secret).encode().hex()]


def upgrade(local, protocols=None):
    """A WebSocket upgrade from `local` by hand: (status, body), for the refusals' words."""
    host, port = HOST.split(":")
    connection = http.client.HTTPConnection(host, int(port), timeout=WAIT, source_address=(local, 0))
    headers = {"Upgrade": "websocket", "Connection": "Upgrade", "Sec-WebSocket-Version": "13",
               "Sec-WebSocket-Key": "dGhlIHNhbXBsZSBub25jZQ=="}
    if protocols:
        headers["Sec-WebSocket-Protocol"] = ", ".join(protocols)
    connection.request("GET", "/ws", headers=headers)
    response = connection.getresponse()
    body = response.read() if response.status != 101 else b""
    connection.close()
    return response.status, body.decode()


async def streams_and_reads():
    client, welcome = await connect()
    check(welcome["api"] == 1 and welcome["writes"] == "token" and not welcome["authorized"], f"welcome: {welcome}")
    # State at the client's rate: 10 Hz of the daemon's 500 Hz is every 50th sample or so.
    await client.send({"type": "subscribe", "state_hz": 10, "events": True, "diagnostics": True})
    ack = await client.until(lambda m: m["type"] == "subscribed", "the subscription's answer")
    check(ack["state_hz"] == 10 and ack["events"] and ack["diagnostics"], f"subscribed: {ack}")
    states = []
    while len(states) < 6:
        states.append(await client.until(lambda m: m["type"] == "state" and m["buses"], "a state"))
    names = {m["name"] for bus in states[-1]["buses"] for m in bus["motors"]}
    check(names == MOTORS, f"the state lists {names}")
    shoulder = next(m for m in states[-1]["buses"][0]["motors"] if m["name"] == "shoulder")
    for field in ("id", "model", "mode", "state", "faults", "warnings", "position", "velocity", "torque",
                  "temperature", "feedback_age_ms", "configured"):
        check(field in shoulder, f"a motor's state has no '{field}'")
    check(shoulder["model"] == "rs-03" and shoulder["faults"] == [], f"shoulder: {shoulder}")
    gaps = [b["buses"][0]["sequence"] - a["buses"][0]["sequence"] for a, b in zip(states, states[1:])]
    check(statistics.median(gaps) >= 5, f"10 Hz of a 500 Hz stream is not decimated: sequence gaps {gaps}")
    diagnostics = await client.until(lambda m: m["type"] == "diagnostics", "diagnostics")
    check(diagnostics["bus"] == "sim_arm" and 0 <= diagnostics["bus_load"] < 1, f"diagnostics: {diagnostics}")
    check({"period_error_ns", "overruns", "frames_dropped", "motors", "time"} <= diagnostics.keys(),
          f"diagnostics fields: {sorted(diagnostics)}")

    # The parameter table for the motor's own model, and a read that matches robstridectl's.
    await client.send({"type": "params", "motor": "shoulder"})
    table = await client.until(lambda m: m["type"] in ("params", "error"), "the parameter table")
    check(table.get("model") == "rs-03", f"params: {str(table)[:200]}")
    limit_spd = next((p for p in table.get("params", []) if p["name"] == "limit_spd"), None)
    check(limit_spd is not None and limit_spd["range"] is not None and limit_spd["access"] == "rw",
          f"limit_spd in the table: {limit_spd}")
    await client.send({"type": "params", "motor": "nosuch"})
    unknown = await client.until(lambda m: m["type"] in ("params", "error"), "params of an unknown motor")
    check(unknown["type"] == "error" and "nosuch" in unknown["reason"], f"params nosuch: {unknown}")
    read = await client.request(1, "param_get", motor="shoulder", param="loc_kp")
    expected = ctl_json("param", "get", "shoulder", "loc_kp")["value"]
    check(read["ok"] and abs(read["value"] - expected) < 1e-6 and read["param"] == "loc_kp",
          f"param_get loc_kp {read}, robstridectl says {expected}")
    by_index = await client.request(2, "param_get", motor="sim_arm:1", param=0x701E)
    check(by_index["ok"] and abs(by_index["value"] - expected) < 1e-6, f"param_get by BUS:ID and index: {by_index}")
    nosuch = await client.request(3, "param_get", motor="nosuch", param="loc_kp")
    check(not nosuch["ok"] and nosuch["status"] == "rejected" and "nosuch" in nosuch["message"],
          f"the daemon's answer for an unknown motor: {nosuch}")

    # state_hz 0: no state after the answer.
    await client.send({"type": "subscribe", "state_hz": 0, "events": True})
    await client.until(lambda m: m["type"] == "subscribed", "the second subscription's answer")
    mark = len(client.seen)
    await client.request(4, "param_get", motor="elbow", param="loc_kp")
    check(not any(m["type"] == "state" for m in client.seen[mark:]), "a state came after state_hz 0")
    await client.ws.close()


async def writes():
    client, _ = await connect()
    await client.send({"type": "subscribe", "state_hz": 50, "events": True, "parameters": True})
    ack = await client.until(lambda m: m["type"] == "subscribed", "subscribed")
    check(ack["parameters"], f"subscribed: {ack}")
    # Without the token nothing is sent, and the motor stays as it was.
    for request_id, op, fields in ((10, "enable", {"motor": "shoulder"}), (11, "estop_release", {}),
                                   (12, "param_set", {"motor": "shoulder", "param": "loc_kp", "value": 1}),
                                   (13, "zero", {"motor": "shoulder", "confirm": True})):
        refused = await client.request(request_id, op, **fields)
        check(not refused["ok"] and refused["status"] == "refused" and "writes need the token" in refused["message"],
              f"{op} without the token: {refused}")
    await client.motor_state("shoulder", lambda m: m["state"] == "disabled", "shoulder still disabled")
    check(abs(ctl_json("param", "get", "shoulder", "loc_kp")["value"] - 1) > 1e-6, "a token-less param_set arrived")

    await client.send({"type": "auth", "token": "not-the-token-at-all"})
    wrong = await client.until(lambda m: m["type"] == "auth", "the wrong token's answer")
    check(not wrong["ok"] and wrong["reason"] == "wrong token", f"a wrong token: {wrong}")
    await client.send({"type": "auth", "token": token()})
    right = await client.until(lambda m: m["type"] == "auth", "the token's answer")
    check(right["ok"], f"the right token: {right}")

    mark = len(client.seen)
    enabled = await client.request(20, "enable", motor="shoulder")
    check(enabled["ok"] and enabled["message"] == "enable shoulder: ok", f"enable: {enabled}")
    await client.seen_or_until(mark, lambda m: m["type"] == "event" and m["motor"] == "shoulder" and
                               m["kind"] == "enabled", "the enabled event")
    disabled = await client.request(21, "disable", motor="shoulder")
    check(disabled["ok"], f"disable: {disabled}")
    await client.motor_state("shoulder", lambda m: m["state"] == "disabled", "shoulder disabled again")

    # Enable then disable at once: the disable is never overtaken.
    await client.send({"type": "request", "id": 22, "op": "enable", "motor": "elbow"})
    await client.send({"type": "request", "id": 23, "op": "disable", "motor": "elbow"})
    await client.reply(22)
    await client.reply(23)
    await client.motor_state("elbow", lambda m: m["state"] == "disabled", "elbow disabled after enable+disable")

    too_fast = await client.request(24, "param_set", motor="shoulder", param="limit_spd", value=999)
    check(not too_fast["ok"] and too_fast["status"] == "rejected" and "range" in too_fast["message"],
          f"limit_spd 999: {too_fast}")
    written = await client.request(25, "param_set", motor="shoulder", param="loc_kp", value=55, verify=True)
    check(written["ok"] and "read back" in written["message"] and abs(written["value"] - 55) < 1e-6,
          f"param_set loc_kp 55: {written}")
    check(abs(ctl_json("param", "get", "shoulder", "loc_kp")["value"] - 55) < 1e-6, "robstridectl does not read 55")

    def knows_55(m):
        return m["type"] == "parameters" and any(
            v["name"] == "loc_kp" and abs(v["value"] - 55) < 1e-6
            for motor in m["motors"] if motor["motor"] == "shoulder" for v in motor["values"])
    known = await client.seen_or_until(0, knows_55, "the daemon's known parameters with loc_kp = 55")
    check(all({"bus", "motor", "values"} <= motor.keys() for motor in known["motors"]), f"parameters: {known}")
    await client.request(26, "param_set", motor="shoulder", param="loc_kp", value=60)

    no_confirm = await client.request(27, "zero", motor="wrist")
    check(no_confirm["type"] == "error" and "confirm" in no_confirm["reason"], f"zero without confirm: {no_confirm}")
    zeroed = await client.request(28, "zero", motor="wrist", confirm=True)
    check(zeroed["ok"] and "the position here is 0" in zeroed["message"], f"zero: {zeroed}")
    saved = await client.request(29, "save", motor="gripper")
    check(saved["ok"], f"save: {saved}")
    cleared = await client.request(30, "clear_fault", motor="gripper")
    check(cleared["ok"], f"clear_fault: {cleared}")

    stopped = await client.request(31, "estop")
    check(stopped["ok"], f"estop: {stopped}")
    await client.motor_state("shoulder", lambda m: m["state"] == "estop", "shoulder in e-stop")
    during = await client.request(32, "enable", motor="shoulder")
    check(not during["ok"] and "e-stop" in during["message"], f"enable during the e-stop: {during}")
    released = await client.request(33, "estop_release")
    check(released["ok"], f"estop_release: {released}")
    await client.motor_state("shoulder", lambda m: m["state"] == "disabled", "shoulder released")

    # The e-stop needs no token, as at the daemon: a page that never unlocked stops every motor,
    # and cannot release it.
    stranger, welcome = await connect()
    check(welcome["estop"] == "open", f"welcome: the e-stop is not open to every page: {welcome}")
    stopped = await stranger.request(40, "estop")
    check(stopped["ok"], f"estop without the token: {stopped}")
    await client.motor_state("shoulder", lambda m: m["state"] == "estop", "shoulder in e-stop from a token-less page")
    refused = await stranger.request(41, "estop_release")
    check(not refused["ok"] and "writes need the token" in refused["message"], f"estop_release without the token: {refused}")
    released = await client.request(42, "estop_release")
    check(released["ok"], f"estop_release with the token: {released}")
    await client.motor_state("shoulder", lambda m: m["state"] == "disabled", "shoulder released again")
    await stranger.ws.close()
    await client.ws.close()


async def bad_input():
    client, _ = await connect()
    cases = [
        ("not json", "not a JSON object"),
        ("[1, 2]", "not a JSON object"),
        ('{"op": "enable"}', "no 'type'"),
        ('{"type": "launch"}', "unknown type 'launch'"),
        ('{"type": "subscribe", "state_hz": 1000}', "'state_hz' must be an integer 0..200"),
        ('{"type": "subscribe", "state_hz": 2.5}', "'state_hz' must be an integer"),
        ('{"type": "subscribe", "events": "yes"}', "'events' must be true or false"),
        ('{"type": "auth"}', "'auth' needs 'token'"),
        ('{"type": "params"}', "params: 'motor' must be a non-empty string"),
        ('{"type": "request", "id": 1, "op": "launch"}', "'op' must be one of: param_get"),
        ('{"type": "request", "id": 2, "op": "enable"}', "enable: 'motor' must be a non-empty string"),
        ('{"type": "request", "id": 3, "op": "enable", "motor": "' + "m" * 80 + '"}', "longer than 63"),
        ('{"type": "request", "id": 4, "op": "param_get", "motor": "shoulder", "param": "nosuch"}',
         "'param' must name a parameter"),
        ('{"type": "request", "id": 5, "op": "param_set", "motor": "shoulder", "param": "loc_kp"}',
         "'value' must be a finite number"),
        ('{"type": "request", "id": 6, "op": "param_set", "motor": "shoulder", "param": "loc_kp", "value": "7"}',
         "'value' must be a finite number"),
        ('{"type": "request", "id": {"a": 1}, "op": "enable", "motor": "shoulder"}', "'id' must be a number"),
    ]
    for text, reason in cases:
        await client.send(text)
        answer = await client.until(lambda m: m["type"] == "error", f"the answer to {text[:60]}")
        check(reason in answer["reason"], f"{text[:60]} answered '{answer['reason']}', expected '{reason}'")
    await client.ws.send(b"\x00\x01")
    binary = await client.until(lambda m: m["type"] == "error", "the answer to a binary frame")
    check("binary" in binary["reason"], f"a binary frame: {binary}")
    # Still served after all that.
    alive = await client.request(40, "param_get", motor="shoulder", param="loc_kp")
    check(alive["ok"], f"param_get after bad input: {alive}")
    # A message beyond 16 KiB closes the connection (1009).
    await client.send('{"type": "auth", "token": "' + "x" * 20000 + '"}')
    try:
        await asyncio.wait_for(client.ws.wait_closed(), WAIT)
    except asyncio.TimeoutError:
        pass
    check(client.ws.close_code == 1009, f"a 20 kB message: close code {client.ws.close_code}")

    # Five wrong tokens close the connection (1008): guessing is not a way in.
    client, _ = await connect()
    for _ in range(5):
        await client.send({"type": "auth", "token": "guess-guess-guess"})
    try:
        await asyncio.wait_for(client.ws.wait_closed(), WAIT)
    except asyncio.TimeoutError:
        pass
    check(client.ws.close_code == 1008, f"after five wrong tokens: close code {client.ws.close_code}")


def http_get(path, host=HOST, method="GET"):
    connection = http.client.HTTPConnection(HOST.split(":")[0], int(HOST.split(":")[1]), timeout=WAIT)
    connection.putrequest(method, path, skip_host=True)
    connection.putheader("Host", host)
    connection.endheaders()
    response = connection.getresponse()
    body = response.read()
    connection.close()
    return response.status, dict(response.getheaders()), body


async def browser_guards():
    status, headers, body = http_get("/")
    check(status == 200 and b"robstrided dashboard" in body, f"GET /: {status}")
    check("default-src 'self'" in headers.get("Content-Security-Policy", ""), f"no CSP on /: {headers}")
    status, _, _ = http_get("/vendor/uPlot.iife.min.js")
    check(status == 200, f"the bundled uPlot: {status}")
    for path in ("/../../etc/passwd", "/vendor/../../CMakeCache.txt", "/%2e%2e/etc/passwd", "/nosuch.html"):
        status, _, _ = http_get(path)
        check(status == 404, f"GET {path}: {status}")
    status, _, _ = http_get("/", method="POST")
    check(status == 405, f"POST /: {status}")
    # DNS rebinding: a page of another name that resolves to 127.0.0.1 is refused.
    status, _, _ = http_get("/", host="attacker.example:" + HOST.split(":")[1])
    check(status == 403, f"a foreign Host header: {status}")
    # Another site's page may not open the WebSocket.
    try:
        ws = await websockets.connect(WS, origin="http://attacker.example")
        await ws.close()
        check(False, "a WebSocket from another origin was accepted")
    except websockets.exceptions.InvalidStatusCode as e:
        check(e.status_code == 403, f"a foreign Origin: {e.status_code}")
    own, _ = await connect(origin="http://" + HOST)
    await own.ws.close()


def idle_connection(local):
    host, port = HOST.split(":")
    return socket.create_connection((host, int(port)), timeout=WAIT, source_address=(local, 0))


def closed_at_once(connection):
    """True when the gateway closed `connection` without answering its request."""
    try:
        connection.sendall(b"GET / HTTP/1.1\r\nHost: " + HOST.encode() + b"\r\n\r\n")
        return connection.recv(64) == b""
    except (ConnectionResetError, BrokenPipeError):
        return True
    finally:
        connection.close()


async def connection_limit():
    # Slowloris. One address holds at most 8 connections that have not sent their request; its 9th
    # is closed at once, while another address is served.
    idle = [idle_connection("127.0.0.2") for _ in range(8)]
    check(closed_at_once(idle_connection("127.0.0.2")), "a 9th idle connection from one address was served")
    check(http_get("/")[0] == 200, "another address was not served while one held its 8 idle connections")
    # From many addresses, 64 in all; the 65th is closed at once.
    idle += [idle_connection(f"127.0.0.{n}") for n in range(3, 10) for _ in range(8)]
    check(closed_at_once(idle_connection("127.0.0.10")), "a 65th idle connection was served")
    # Each must send its request within seconds: the gateway closes every one of them by itself.
    for connection in idle:
        try:
            still_open = connection.recv(64) != b""
        except ConnectionResetError:
            still_open = False
        except socket.timeout:
            still_open = True
        check(not still_open, f"the gateway did not close an idle connection within {WAIT} s")
        connection.close()
    served = False
    for _ in range(200):
        try:
            served = http_get("/")[0] == 200
        except (ConnectionResetError, http.client.RemoteDisconnected):
            served = False
        if served:
            break
        await asyncio.sleep(0.05)
    check(served, "the gateway did not serve again after the idle connections closed")
    # A client that sends its headers a line every half second is cut off, long before 30 s of it.
    slow = idle_connection("127.0.0.11")
    lines = 0
    try:
        slow.sendall(b"GET / HTTP/1.1\r\nHost: " + HOST.encode() + b"\r\n")
        while lines < 60:
            await asyncio.sleep(0.5)  # the attacker's pace, not a wait for the gateway
            slow.sendall(b"X-Slow: 1\r\n")
            lines += 1
    except (ConnectionResetError, BrokenPipeError):
        pass
    slow.close()
    check(lines < 60, "a client sending a header line every 0.5 s held its connection for 30 s")


async def session_limit():
    # --max-clients 6: one place kept for clients that send the token in the handshake, and at most
    # 2 without the token from one address. Each subscribes, so none is closed as idle meanwhile.
    opened = []

    async def viewer(local):
        client, _ = await connect(local)
        await client.send({"type": "subscribe", "state_hz": 0, "events": True})
        await client.until(lambda m: m["type"] == "subscribed", "subscribed")
        opened.append(client)

    await viewer("127.0.0.21")
    await viewer("127.0.0.21")
    status, body = upgrade("127.0.0.21")
    check(status == 503 and "from 127.0.0.21" in body, f"a 3rd client without the token from one address: {status} {body}")
    await viewer("127.0.0.22")
    await viewer("127.0.0.22")
    await viewer("127.0.0.23")
    status, body = upgrade("127.0.0.24")
    check(status == 503 and "kept for clients that send the token" in body,
          f"a 6th client without the token: {status} {body}")
    # The attack of idle viewers that took every place: the operator, with the token, still gets in.
    operator, welcome = await connect("127.0.0.24", subprotocols=token_protocols())
    check(welcome["authorized"], f"the operator's welcome with the token in the handshake: {welcome}")
    opened.append(operator)
    status, body = upgrade("127.0.0.25", token_protocols())
    check(status == 503 and "--max-clients" in body, f"a 7th client: {status} {body}")
    for client in opened:
        await client.ws.close()
    admitted = False
    for _ in range(200):
        try:
            client, _ = await connect("127.0.0.21")
            await client.ws.close()
            admitted = True
            break
        except websockets.exceptions.InvalidStatusCode:
            await asyncio.sleep(0.05)
    check(admitted, "no client admitted after the others left")


async def handshake_token():
    # The token as a subprotocol: authorized from the welcome on, and writes go through.
    client, welcome = await connect("127.0.0.5", subprotocols=token_protocols())
    check(client.ws.subprotocol == "robstride.v1", f"the subprotocol chosen: {client.ws.subprotocol}")
    check(welcome["authorized"], f"welcome with the right token: {welcome}")
    answer = await client.until(lambda m: m["type"] == "auth", "the handshake token's answer")
    check(answer["ok"], f"auth with the right token in the handshake: {answer}")
    reply = await client.request(500, "disable", motor="wrist")
    check(reply["ok"], f"a write after the handshake token: {reply}")
    await client.ws.close()
    # A wrong one (or one that is not hex) is weighed like a wrong auth message: no writes.
    for protocols in (token_protocols("x" * 40), ["robstride.v1", "robstride.token.not-hex"]):
        client, welcome = await connect("127.0.0.5", subprotocols=protocols)
        answer = await client.until(lambda m: m["type"] == "auth", "the wrong token's answer")
        check(not welcome["authorized"] and not answer["ok"] and answer["reason"] == "wrong token",
              f"a wrong token in the handshake: {welcome}, {answer}")
        refused = await client.request(501, "disable", motor="wrist")
        check(refused["status"] == "refused", f"a write after a wrong handshake token: {refused}")
        await client.ws.close()


async def idle_sessions_close():
    # A client without the token that subscribes to nothing is closed after 10 s; one that
    # subscribed stays.
    idle, _ = await connect("127.0.0.31")
    viewer, _ = await connect("127.0.0.31")
    await viewer.send({"type": "subscribe", "state_hz": 1})
    await viewer.until(lambda m: m["type"] == "subscribed", "subscribed")
    try:
        await asyncio.wait_for(idle.ws.wait_closed(), WAIT)
    except asyncio.TimeoutError:
        pass
    check(idle.ws.close_code == 1008 and "within 10 s" in (idle.ws.close_reason or ""),
          f"an idle client without the token: close {idle.ws.close_code} {idle.ws.close_reason!r}")
    await viewer.send({"type": "params", "motor": "shoulder"})
    table = await viewer.until(lambda m: m["type"] in ("params", "error"), "params after the idle one closed")
    check(table["type"] == "params", f"the subscribed client after the idle one closed: {str(table)[:200]}")
    await viewer.ws.close()


async def jogs():
    """The gateway's jog streams: the token, one page per motor, and every stop ends them."""
    client, _ = await connect()
    await client.send({"type": "subscribe", "state_hz": 20})
    jog = {"type": "jog", "motor": "wrist", "mode": "velocity", "velocity": 0.0}
    start = dict(jog, start=True)

    def jog_of(active, reason=""):
        return lambda m: m["type"] == "jog" and m["motor"] == "wrist" and m["active"] == active and \
            reason in m.get("reason", "")

    await client.send(start)
    refused = await client.until(jog_of(False), "a jog without the token refused")
    check("writes need the token" in refused["reason"], f"jog without the token: {refused}")
    await client.send({"type": "auth", "token": token()})
    await client.until(lambda m: m["type"] == "auth" and m["ok"], "the token's answer")
    other, _ = await connect()
    await other.send({"type": "auth", "token": token()})
    await other.until(lambda m: m["type"] == "auth" and m["ok"], "the second page's token")

    async def keep(until_event):
        while not until_event.is_set():
            await client.send(jog)
            await asyncio.sleep(0.05)

    for stop, reason in (("estop", "the e-stop"), ("disable", "disabled")):
        mark = len(client.seen)
        await client.send(start)
        done = asyncio.Event()
        keeper = asyncio.create_task(keep(done))
        await client.seen_or_until(mark, jog_of(True), f"the jog streaming before the {stop}")
        if stop == "estop":
            await other.send(dict(start, velocity=5.0))
            taken = await other.until(jog_of(False), "a second page's jog of the same motor")
            check("being jogged from another page" in taken["reason"], f"the second page's jog: {taken}")
            await other.send({"type": "request", "id": 70, "op": "estop"})
        else:
            await other.send({"type": "request", "id": 71, "op": "disable", "motor": "sim_arm:3"})
        ended = await client.seen_or_until(mark, jog_of(False, reason), f"the jog ended by the {stop}")
        check(reason in ended["reason"], f"the jog ended by the {stop}: {ended}")
        done.set()
        await keeper
        if stop == "estop":
            released = await client.request(72, "estop_release")
            check(released["ok"], f"estop_release after the jog: {released}")

    mark = len(client.seen)
    await client.send(start)  # and then nothing more
    quiet = await client.seen_or_until(mark, jog_of(False, "no keep-alive"), "the jog ended once the page went quiet")
    check("no keep-alive from the page within 200 ms" in quiet["reason"], f"a quiet page's jog: {quiet}")

    bad = await client.request(73, "set_mode", motor="wrist", mode="damp")
    check(bad["type"] == "error" and "mit, position, velocity or current" in bad["reason"], f"set_mode damp: {bad}")
    moded = await client.request(74, "set_mode", motor="wrist", mode="velocity")
    check(moded["ok"], f"set_mode wrist velocity: {moded}")
    await client.motor_state("wrist", lambda m: m["state"] == "disabled", "the wrist disabled after the jogs")
    await other.ws.close()
    await client.ws.close()


async def backups():
    """The dashboard's parameter dump and load: robstridectl's files, checked whole before a write."""
    client, welcome = await connect()
    check({"param_dump", "param_load"} <= set(welcome["ops"]), f"the welcome's ops: {welcome['ops']}")
    # Both need the token: a dump holds the gateway's one backup slot, which a page without it must
    # not be able to keep busy.
    for request_id, op, fields in ((60, "param_dump", {}), (61, "param_load", {"file": "params: {}"})):
        refused = await client.request(request_id, op, motor="shoulder", **fields)
        check(not refused["ok"] and "writes need the token" in refused["message"], f"{op} without the token: {refused}")

    await client.send({"type": "auth", "token": token()})
    await client.until(lambda m: m["type"] == "auth" and m["ok"], "the token's answer")
    dumped = await client.request(59, "param_dump", motor="shoulder")
    check(dumped["ok"] and dumped["status"] == "ok" and dumped["written"] > 10,
          f"param_dump: { {k: v for k, v in dumped.items() if k != 'file'} }")
    text = dumped.get("file", "")
    model = next(m["model"] for bus in welcome["buses"] for m in bus["motors"] if m["name"] == "shoulder")
    check(f"model: {model}" in text and "\nparams:\n" in text and "motor: shoulder" in text, f"the dump: {text!r}")
    loc_kp = ctl_json("param", "get", "shoulder", "loc_kp")["value"]
    check(f"  loc_kp: {loc_kp:g}\n" in text, f"the dump's loc_kp against robstridectl's {loc_kp:g}: {text!r}")
    changed = text.replace(f"  loc_kp: {loc_kp:g}\n", "  loc_kp: 42\n")
    loaded = await client.request(62, "param_load", motor="shoulder", file=changed)
    check(loaded["ok"] and loaded["written"] == dumped["written"] and "written and read back" in loaded["message"],
          f"param_load of the shoulder's own dump: {loaded}")
    check(abs(ctl_json("param", "get", "shoulder", "loc_kp")["value"] - 42) < 1e-6, "robstridectl does not read 42")

    # Refused whole: nothing of these files is written.
    gripper_kp = ctl_json("param", "get", "gripper", "loc_kp")["value"]
    other = await client.request(63, "param_load", motor="gripper", file=changed)
    check(not other["ok"] and other["status"] == "refused" and "do not carry over between models" in other["message"]
          and '"force": true' in other["message"], f"the shoulder's dump into the gripper: {other}")
    owned = await client.request(64, "param_load", motor="shoulder", file=changed + "  run_mode: 1\n")
    check(not owned["ok"] and "'run_mode' is not a parameter a backup can restore" in owned["message"],
          f"a dump with a daemon-owned parameter: {owned}")
    check(ctl_json("param", "get", "gripper", "loc_kp")["value"] == gripper_kp, "the refused load wrote the gripper")
    too_big = await client.request(65, "param_load", motor="shoulder", file="x" * (12 * 1024 + 1))
    check(too_big["type"] == "error" and "longer than 12288" in too_big["reason"], f"a 12 KiB file: {too_big}")

    # A disable of the motor stops its load before the next write (the disable comes right behind
    # it). Only a load that finished before the disable was even read may end whole: its reply then
    # comes first.
    await client.send({"type": "request", "id": 66, "op": "param_load", "motor": "shoulder", "file": text})
    await client.send({"type": "request", "id": 67, "op": "disable", "motor": "shoulder"})
    stopped = await client.reply(66)
    disabled = await client.reply(67)
    order = [m.get("id") for m in client.seen if m["type"] == "reply" and m.get("id") in (66, 67)]
    check((not stopped["ok"] and "shoulder was disabled" in stopped["message"] and stopped["written"] < dumped["written"])
          or (stopped["ok"] and order == [66, 67]), f"a load with a disable behind it: {stopped}, then {disabled}")
    restored = await client.request(68, "param_load", motor="shoulder", file=text)
    check(restored["ok"], f"the shoulder's dump loaded back: {restored}")
    busy = [await client.request(69, "param_dump", motor="wrist")]
    check(busy[0]["ok"], f"a dump after the load: {busy[0]}")
    await client.ws.close()


async def recordings():
    """The dashboard's recorder: MCAP files in --recordings DIR, one at a time, offered once finished."""
    client, welcome = await connect()
    check({"record_start", "record_stop"} <= set(welcome["ops"]), f"the welcome's ops: {welcome['ops']}")

    async def status():
        await client.send({"type": "recordings"})
        return await client.until(lambda m: m["type"] == "recordings", "the recordings message")
    first = await status()
    check(first["enabled"] and first["files"] == [] and first["recording"] is None and first["max_seconds"] == 600,
          f"recordings before any: {first}")
    refused = await client.request(70, "record_start", seconds=1)
    check(not refused["ok"] and "writes need the token" in refused["message"], f"record_start without the token: {refused}")
    await client.send({"type": "auth", "token": token()})
    await client.until(lambda m: m["type"] == "auth" and m["ok"], "the token's answer")
    too_long = await client.request(71, "record_start", seconds=601)
    check(not too_long["ok"] and "at most 600" in too_long["message"], f"a recording beyond the limit: {too_long}")
    bad_topic = await client.request(72, "record_start", seconds=1, topics=["commands"])
    check(bad_topic["type"] == "error" and "'topics' must be a list of state, events, diagnostics" in bad_topic["reason"],
          f"an unknown topic: {bad_topic}")

    started = await client.request(73, "record_start", seconds=2)
    check(started["ok"] and started["message"].startswith("recording 2 s to robstride-"), f"record_start: {started}")
    name = started["message"].rsplit(" ", 1)[-1]
    again = await client.request(74, "record_start", seconds=2)
    check(not again["ok"] and "is being recorded" in again["message"], f"a second recording at once: {again}")
    status_code, _, _ = http_get(f"/recordings/{name}")
    check(status_code == 404, f"the recording being written was offered ({status_code})")
    done = None
    for _ in range(400):
        done = await status()
        if done["recording"] is None and done["files"]:
            break
        await asyncio.sleep(0.05)
    check(done["files"] and done["files"][0]["name"] == name and done["files"][0]["bytes"] > 1000
          and "ended because its time was up" in done["last"], f"after the recording: {done}")
    status_code, _, body = http_get(f"/recordings/{name}")
    check(status_code == 200 and body[:8] == b"\x89MCAP0\r\n" and body[-8:] == b"\x89MCAP0\r\n"
          and len(body) == done["files"][0]["bytes"], f"the download: {status_code}, {len(body)} bytes")

    # Stopped from the page: ended at once, the file whole.
    started = await client.request(75, "record_start", seconds=300)
    check(started["ok"], f"a long recording: {started}")
    stopped = await client.request(76, "record_stop")
    check(stopped["ok"] and "ending robstride-" in stopped["message"], f"record_stop: {stopped}")
    for _ in range(400):
        done = await status()
        if done["recording"] is None:
            break
        await asyncio.sleep(0.05)
    check("stopped from the page" in done["last"] and len(done["files"]) == 2, f"after record_stop: {done}")
    for path in ("/recordings/../token", "/recordings/other.mcap", "/recordings/robstride-x.mcap"):
        status_code, _, _ = http_get(path)
        check(status_code == 404, f"{path} answered {status_code}")
    # However many files the directory holds, the message lists the newest 100.
    directory = os.environ["ROBSTRIDE_TEST_RECORDINGS"]
    old = [os.path.join(directory, f"robstride-20000101T{n // 60:02}{n % 60:02}00Z.mcap") for n in range(120)]
    for path in old:
        with open(path, "wb") as f:
            f.write(b"x")
    listed = await status()
    check(len(listed["files"]) == 100 and listed["unlisted"] == 22 and listed["files"][0]["name"] == done["files"][0]["name"],
          f"122 recordings: {len(listed['files'])} listed, {listed['unlisted']} unlisted, newest {listed['files'][0]}")
    for path in old:
        os.remove(path)
    await client.ws.close()


async def main():
    for test in (streams_and_reads, writes, backups, recordings, jogs, bad_input, browser_guards, handshake_token, connection_limit,
                 session_limit, idle_sessions_close):
        try:
            await test()
        except (AssertionError, websockets.exceptions.WebSocketException, OSError) as e:
            check(False, f"{test.__name__}: {e!r}")
    return 1 if failures else 0


sys.exit(asyncio.run(main()))
