# SPDX-License-Identifier: Apache-2.0
"""The dashboard in headless Chromium, driven over the DevTools protocol: it loads with no
console errors, shows every motor of config/sim.yaml, its plots move, a parameter read through
the page matches robstridectl's, the token unlocks writes once per browser session, a jog from
the page moves the elbow, clamped at its limit, and stops when the page goes, the parameter table
comes into view with the daemon's own parameters read-only and enums named, a plot shows the
channel chosen (its CSV too), an axis per motor, bus load on 0..100 %, an outage as a gap, the audit filter
hides GUIDs behind a click, at 390 px nothing overflows and the plots follow the window, and a
stopped daemon (SIGSTOP) greys the page out, counts feedback ages up and holds writes until it
runs again; a screenshot goes to SCREENSHOT.

usage: web_browser_test.py URL SCREENSHOT ROBSTRIDECTL_PARAM_GET_JSON TOKEN_FILE DAEMON_PID

Waits are on conditions in the page, bounded only to end a failing run. The frame rate is
measured and printed, not asserted: this machine's timing is not the user's.
"""
import asyncio
import base64
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import urllib.request

import websockets

URL, SCREENSHOT, EXPECTED, TOKEN_FILE = sys.argv[1], sys.argv[2], json.loads(sys.argv[3]), sys.argv[4]
DAEMON_PID = int(sys.argv[5])
WAIT = 60  # seconds: ends a failing run only
MOTORS = ["shoulder", "elbow", "wrist", "gripper"]
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print(f"FAILED: {what}", file=sys.stderr)


class Page:
    def __init__(self, ws):
        self.ws = ws
        self.next_id = 0
        self.answers = {}
        self.errors = []  # console errors and uncaught exceptions
        self.reader = asyncio.create_task(self.read())

    async def read(self):
        async for text in self.ws:
            message = json.loads(text)
            if "id" in message:
                self.answers[message["id"]] = message
                continue
            method, params = message.get("method"), message.get("params", {})
            if method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
                self.errors.append(" ".join(str(a.get("value", a.get("description", ""))) for a in params["args"]))
            elif method == "Runtime.exceptionThrown":
                self.errors.append(params["exceptionDetails"].get("exception", {}).get("description", "exception"))
            elif method == "Log.entryAdded" and params["entry"]["level"] == "error":
                self.errors.append(f"{params['entry']['text']} {params['entry'].get('url', '')}")

    async def call(self, method, **params):
        self.next_id += 1
        call_id = self.next_id
        await self.ws.send(json.dumps({"id": call_id, "method": method, "params": params}))
        deadline = time.monotonic() + WAIT
        while call_id not in self.answers:
            if time.monotonic() > deadline:
                raise AssertionError(f"Chromium did not answer {method}")
            await asyncio.sleep(0.01)
        answer = self.answers.pop(call_id)
        if "error" in answer:
            raise AssertionError(f"{method}: {answer['error']}")
        return answer["result"]

    async def js(self, expression):
        result = await self.call("Runtime.evaluate", expression=expression, returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in result:
            raise AssertionError(f"{expression[:80]}: {result['exceptionDetails']}")
        return result["result"].get("value")

    async def until(self, expression, what):
        deadline = time.monotonic() + WAIT
        while time.monotonic() < deadline:
            value = await self.js(expression)
            if value:
                return value
            await asyncio.sleep(0.05)
        raise AssertionError(f"not within {WAIT} s: {what} ({expression[:100]})")


def start_chromium(profile):
    chromium = subprocess.Popen(
        ["chromium", "--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run", "--no-default-browser-check",
         "--disable-extensions", "--disable-background-networking", "--disable-component-update",
         "--remote-debugging-port=0", f"--user-data-dir={profile}", "--window-size=1500,1900", "about:blank"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    port_file = os.path.join(profile, "DevToolsActivePort")
    deadline = time.monotonic() + WAIT
    while not (os.path.exists(port_file) and open(port_file, encoding="utf-8").read().count("\n") >= 1):
        if time.monotonic() > deadline or chromium.poll() is not None:
            raise AssertionError("Chromium did not start its DevTools endpoint")
        time.sleep(0.05)
    port = open(port_file, encoding="utf-8").read().split("\n")[0]
    targets = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=WAIT))
    page = next(t for t in targets if t["type"] == "page")
    return chromium, page["webSocketDebuggerUrl"]


async def run(debugger_url):
    async with websockets.connect(debugger_url, max_size=2**27) as ws:
        page = Page(ws)
        for domain in ("Runtime", "Log", "Page"):
            await page.call(f"{domain}.enable")
        await page.call("Page.navigate", url=URL)
        await page.until("document.readyState === 'complete' && !!window.robstrideDashboard", "the page loaded")
        await page.until("window.robstrideDashboard.motors.length === 4 && window.robstrideDashboard.renders > 0",
                         "the four motors")
        cards = await page.js("[...document.querySelectorAll('article.motor')].map((e) => e.dataset.motor)")
        check(cards == MOTORS, f"motor cards: {cards}")
        states = await page.js("[...document.querySelectorAll('article.motor .f-state')].map((e) => e.textContent)")
        check(all(s for s in states), f"motor states shown: {states}")

        # The plots move: the newest time on them grows, and the sine shows on the shoulder.
        first_end = await page.js("window.robstrideDashboard.plotEnd()")
        await page.until(f"window.robstrideDashboard.plotEnd() > {first_end} + 1", "the plots advancing")
        first = await page.js("document.querySelector('article[data-motor=shoulder] .f-position').textContent")
        await page.until("document.querySelector('article[data-motor=shoulder] .f-position').textContent !== "
                         f"{json.dumps(first)}", "the shoulder's position changing")

        # At the fastest state rate the page still renders at most once per frame.
        await page.js("(() => { const s = document.getElementById('state-hz'); s.value = '200';"
                      " s.dispatchEvent(new Event('change')); })()")
        before = await page.js("({f: robstrideDashboard.frames, s: robstrideDashboard.states, t: performance.now()})")
        await page.until(f"robstrideDashboard.frames > {before['f']} + 60", "60 more frames")
        after = await page.js("({f: robstrideDashboard.frames, s: robstrideDashboard.states, r: robstrideDashboard.renders,"
                              " t: performance.now()})")
        check(after["r"] <= after["f"], f"more renders ({after['r']}) than frames ({after['f']})")
        seconds = (after["t"] - before["t"]) / 1000
        print(f"dashboard: {(after['f'] - before['f']) / seconds:.0f} frames/s while taking "
              f"{(after['s'] - before['s']) / seconds:.0f} states/s of 4 motors (measured, not asserted)")

        # A parameter read through the page equals robstridectl's.
        await page.js("[...document.querySelectorAll('article[data-motor=shoulder] button')]"
                      ".find((b) => b.textContent === 'Parameters').click()")
        await page.until("!!document.querySelector('tr[data-param=loc_kp]')", "the parameter table")
        # A starved host can make the simulated bus look offline for a moment, and the daemon then
        # refuses the read (the page shows its status): the read is asked again, a few times. Each
        # attempt forgets the value an earlier read (the table's own, on opening) left, and waits for
        # this read's value or a refusal's text, not for a number an earlier read still shows.
        value = None
        for _ in range(5):
            await page.js("(() => { const row = document.querySelector('tr[data-param=loc_kp]');"
                          " delete robstrideDashboard.params['shoulder/loc_kp'];"
                          " row.querySelector('td.value').textContent = ''; row.querySelector('.buttons button').click(); })()")
            value = await page.until("robstrideDashboard.params['shoulder/loc_kp'] ?? "
                                     "((t) => (t && Number.isNaN(Number(t)) ? t : null))("
                                     "document.querySelector('tr[data-param=loc_kp] td.value').textContent)",
                                     "loc_kp read through the page")
            if not isinstance(value, str):
                break
            print(f"the daemon refused the page's read of loc_kp ({value}); asked again")
        check(not isinstance(value, str) and abs(value - EXPECTED["value"]) < 1e-6,
              f"the page read loc_kp = {value!r}, robstridectl {EXPECTED['value']}")
        cell = await page.js("document.querySelector('tr[data-param=loc_kp] td.value').textContent")
        check(cell == f"{EXPECTED['value']:g}", f"the table shows loc_kp as {cell!r}")
        ranges = await page.js("document.querySelector('tr[data-param=limit_spd]').children[4].textContent")
        check(".." in ranges, f"limit_spd's range in the table: {ranges!r}")
        # The table comes into view; the daemon's own parameters offer no write and say why; enums
        # are named; each parameter has its description.
        await page.until("(() => { const r = document.getElementById('params').getBoundingClientRect();"
                         " return r.top >= 0 && r.top < window.innerHeight; })()", "the parameter table in view")
        owned = await page.js("(() => { const r = document.querySelector('tr[data-param=run_mode]');"
                              " return {buttons: [...r.querySelectorAll('button')].map((b) => b.textContent),"
                              " cell: r.children[6].textContent, why: r.children[6].title}; })()")
        check(owned["buttons"] == ["Get"] and owned["cell"] == "read-only here" and "set-mode" in owned["why"],
              f"run_mode, owned by the daemon, in the table: {owned}")
        await page.js("document.querySelector('tr[data-param=run_mode] .buttons button').click()")
        named = await page.until("(() => { const t = document.querySelector('tr[data-param=run_mode] td.value')"
                                 ".textContent; return t.includes('(') ? t : null; })()", "run_mode read, by name")
        check(named == "0 (operation control (MIT))", f"the shoulder's run_mode shown as {named!r}")
        described = await page.js("document.querySelector('tr[data-param=loc_kp] td.description').textContent")
        check(len(described) > 5, f"loc_kp's description: {described!r}")
        # Dump to file and Load file need the token (a dump holds the gateway's one backup slot).
        backup_buttons = await page.js("['params-dump', 'params-load'].map((id) => document.getElementById(id).disabled)")
        check(backup_buttons == [True, True], f"Dump to file and Load file… usable before the token: {backup_buttons}")

        # Writes: locked until the token is given once; the page keeps it for the session.
        locked = await page.js("({badge: document.getElementById('writes').textContent,"
                               " enable: document.querySelector('article[data-motor=shoulder] button').disabled,"
                               " estop: document.getElementById('estop').disabled})")
        check(locked == {"badge": "writes locked", "enable": True, "estop": False},
              f"before the token (E-STOP usable, Enable not): {locked}")
        with open(TOKEN_FILE, encoding="utf-8") as f:
            token = f.read().strip()
        await page.js("document.getElementById('unlock').click()")
        await page.js(f"document.getElementById('token-input').value = {json.dumps(token)};"
                      " document.querySelector('#token-dialog button[value=ok]').click()")
        await page.until("document.getElementById('writes').textContent === 'writes unlocked'", "writes unlocked")
        await page.until("!document.querySelector('article[data-motor=shoulder] button').disabled",
                         "the Enable button usable")
        await page.call("Page.reload")
        await page.until("document.readyState === 'complete' && !!window.robstrideDashboard && "
                         "document.getElementById('writes').textContent === 'writes unlocked'",
                         "still unlocked after a reload, without asking again")
        await page.until("window.robstrideDashboard.motors.length === 4 && "
                         "window.robstrideDashboard.plotEnd() !== null", "the motors after the reload")
        start = await page.js("window.robstrideDashboard.plotEnd()")
        await page.until(f"window.robstrideDashboard.plotEnd() > {start} + 6", "six seconds of plots")

        # Record: the gateway writes a second of MCAP, then the list offers it for download.
        await page.until("!document.getElementById('recordings').hidden", "the recordings section")
        await page.js("document.getElementById('rec-seconds').value = '1';"
                      " document.getElementById('rec-start').click()")
        link = await page.until("(() => { const a = document.querySelector('#rec-files a');"
                                " return a ? a.getAttribute('href') : null; })()", "a finished recording listed")
        check(re.fullmatch(r"recordings/robstride-\d{8}T\d{6}Z\.mcap", link) is not None, f"the download link: {link}")
        with urllib.request.urlopen(URL + link) as response:
            head = response.read(8)
        check(head == b"\x89MCAP0\r\n", f"the download starts with {head!r}")

        # Load file: the wrist's dump with loc_kp changed goes into the (disabled) wrist, and the
        # table shows it; the dump as it was goes back.
        await page.js("[...document.querySelectorAll('article[data-motor=wrist] button')]"
                      ".find((b) => b.textContent === 'Parameters').click()")
        await page.until("document.getElementById('params-motor').textContent === 'wrist' && "
                         "!!document.querySelector('tr[data-param=loc_kp]')", "the wrist's parameter table")
        await page.js("document.getElementById('params-dump').click()")
        wrist = await page.until("(robstrideDashboard.lastDump || '').includes('motor: wrist') && "
                                 "robstrideDashboard.lastDump", "the wrist's parameter dump")
        said = await page.until("(() => { const p = document.getElementById('params-backup');"
                                " return !p.hidden && p.textContent.includes('parameters of wrist') ?"
                                " p.textContent : null; })()", "the dump's line above the table")
        check("read" in said, f"the dump's line: {said!r}")
        wrist_kp = re.search(r"\n  loc_kp: (\S+)\n", wrist)
        check(wrist_kp is not None, f"the wrist's dump has loc_kp: {wrist!r}")
        changed = wrist.replace(wrist_kp.group(0), "\n  loc_kp: 44\n") if wrist_kp else wrist
        loaded = await page.js(f"robstrideDashboard.loadParams({json.dumps(changed)}, 'changed.yaml')")
        check(loaded["ok"] and "written and read back" in loaded["message"], f"the page's load: {loaded}")
        await page.until("document.querySelector('tr[data-param=loc_kp] td.value').textContent === '44'",
                         "the loaded loc_kp in the table")
        restored = await page.js(f"robstrideDashboard.loadParams({json.dumps(wrist)}, 'dump.yaml')")
        check(restored["ok"], f"the page's load of the dump as it was: {restored}")

        shot = await page.call("Page.captureScreenshot", format="png")
        with open(SCREENSHOT, "wb") as f:
            f.write(base64.b64decode(shot["data"]))
        print(f"dashboard: screenshot in {SCREENSHOT}")
        # Jog: the elbow (position mode) streams from the gateway, moves, is clamped at its configured
        # limit (2.5 rad), and stops being driven when the page goes away.
        elbow = "document.querySelector('article[data-motor=elbow]')"
        await page.js(f"{elbow}.querySelector('details.control').open = true")
        await page.until(f"{elbow}.querySelector('.c-mode').value === 'position' && "
                         f"{elbow}.querySelector('.c-target').value !== ''", "the elbow's control panel")
        set_target = ("(v) => { const t = " + elbow + ".querySelector('.c-target'); t.value = String(v);"
                      " t.dispatchEvent(new Event('change')); }")
        # A starved page can go quiet past the gateway's 200 ms keep-alive, and the gateway then
        # (rightly) ends the stream: the page says so, and the jog is streamed again, a few times.
        outcome = None
        for _ in range(3):
            await page.js(f"[...{elbow}.querySelectorAll('button')].find((b) => b.textContent === 'Stream').click()")
            await page.until("robstrideDashboard.jogging.elbow === true", "the gateway streaming the elbow's jog")
            if await page.js(f"{elbow}.querySelector('.f-state').textContent") != "enabled":
                await page.js(f"[...{elbow}.querySelectorAll('button')].find((b) => b.textContent === 'Enable').click()")
                await page.js("document.getElementById('confirm-ok').click()")
            await page.js(f"({set_target})(1.0)")
            outcome = await page.until(f"parseFloat({elbow}.querySelector('.f-position').textContent) > 0.9 ? 'moved' : "
                                       "(robstrideDashboard.jogging.elbow === false ? 'ended' : null)",
                                       "the jogged elbow moving to 1 rad")
            if outcome == "moved":
                break
            status = await page.js(f"{elbow}.querySelector('.c-status').textContent")
            print(f"the gateway ended the elbow's jog stream ({status}); streamed again")
        check(outcome == "moved", "every jog stream of the elbow ended before it moved to 1 rad")
        await page.js(f"({set_target})(3.0)")
        await page.until(f"{elbow}.querySelector('.c-status').textContent.includes('clamped to the configured limits')",
                         "the jog shown clamped beyond the elbow's limit")
        await page.until(f"parseFloat({elbow}.querySelector('.f-position').textContent) > 2.3",
                         "the elbow at its limit")
        held = await page.js(f"parseFloat({elbow}.querySelector('.f-position').textContent)")
        check(held <= 2.55, f"the elbow went to {held} rad, beyond its 2.5 rad limit")
        check(await page.js(f"{elbow}.querySelector('.f-state').textContent") == "enabled",
              "the elbow stayed enabled while the page streamed")
        await page.call("Page.reload")  # the page goes: nothing may keep driving the elbow
        await page.until("document.readyState === 'complete' && !!window.robstrideDashboard && "
                         "window.robstrideDashboard.motors.length === 4", "the page after the jog")
        await page.until(f"{elbow}.querySelector('.f-state').textContent === 'timeout'",
                         "the elbow's command watchdog acting once the page went (no stream left)")

        # Plots: any channel in any plot, an axis per motor, bus load on 0..100 %, the CSV of the window.
        await page.js("(() => { const s = document.querySelector('#plot-1').parentElement.querySelector('.p-channel');"
                      " s.value = 'feedback_age_ms'; s.dispatchEvent(new Event('change')); })()")
        title = await page.until("robstrideDashboard.plotTitle('plot-1') === 'feedback age (ms)' && "
                                 "robstrideDashboard.plotTitle('plot-1')", "the first plot showing feedback age")
        csv = await page.until("(() => { const c = robstrideDashboard.csv(0); return c.split('\\n').length > 4 ? c : null; })()",
                               "feedback ages in the first plot's CSV")
        lines = csv.strip().split("\n")
        check(lines[0] == "time,shoulder,elbow,wrist,gripper", f"the CSV's header: {lines[0]!r} ({title})")
        ages = [float(v) for v in lines[-1].split(",")[1:] if v]
        check(ages and all(0 <= a < 1000 for a in ages), f"the CSV's last row of feedback ages: {lines[-1]!r}")
        # What the daemon sends the shoulder (sine_client's setpoints, after the limits) and the
        # shoulder's error against it: from the state, whoever sends them.
        await page.js("(() => { const s = document.querySelector('#plot-1').parentElement.querySelector('.p-channel');"
                      " s.value = 'position_error'; s.dispatchEvent(new Event('change')); })()")
        errors = await page.until("(() => { const rows = robstrideDashboard.csv(0).trim().split('\\n').slice(1)"
                                  ".map((r) => r.split(',')[1]).filter((v) => v !== ''); return rows.length > 4 ?"
                                  " rows.map(Number) : null; })()", "the shoulder's position error plotted")
        check(all(abs(e) < 0.8 for e in errors) and any(e != 0 for e in errors),
              f"the shoulder's position error against what the daemon sent: {errors[-5:]}")
        await page.js("(() => { const b = document.querySelector('#plot-2').parentElement.querySelector('.p-axes');"
                      " b.checked = true; b.dispatchEvent(new Event('change')); })()")
        axes = await page.until("robstrideDashboard.plotAxes('plot-2') === 5 && 5", "an axis per motor on the second plot")
        check(axes == 5, f"axes of the second plot with one per motor: {axes}")
        load_range = await page.until("(() => { const r = robstrideDashboard.plotRange('plot-bus-load');"
                                      " return r && r[1] !== null ? r : null; })()", "the bus load plot's range")
        check(load_range == [0, 100], f"bus load's range: {load_range}")

        # The event log: the audit filter shows only audit lines, their GUIDs behind a click.
        await page.js("(() => { const f = document.getElementById('log-filter'); f.value = 'audit';"
                      " f.dispatchEvent(new Event('change')); })()")
        audit = await page.until("(() => { const shown = [...document.querySelectorAll('#log li')]"
                                 ".filter((li) => !li.hidden); return shown.length ? shown.map((li) =>"
                                 " ({category: li.dataset.category, text: li.querySelector('span').textContent,"
                                 " ids: !!li.querySelector('details.ids')})) : null; })()", "audit lines in the log")
        check(all(a["category"] == "audit" and a["ids"] and "participant" not in a["text"] and "  " not in a["text"]
                  for a in audit), f"the audit filter's lines: {audit[:3]}")
        check(any("enable elbow" in a["text"] for a in audit), f"the elbow's enable in the audit lines: {audit[:3]}")
        await page.js("(() => { const f = document.getElementById('log-filter'); f.value = 'all';"
                      " f.dispatchEvent(new Event('change')); })()")

        # A phone: at 390 px nothing overflows sideways, and the plots follow the window both ways.
        plot_width = "document.querySelector('#plot-1 .uplot').getBoundingClientRect().width"
        await page.call("Emulation.setDeviceMetricsOverride", width=390, height=844, deviceScaleFactor=2, mobile=True)
        await page.until(f"{plot_width} <= 390", "the plots narrowed to the phone's width")
        overflow = await page.js("document.documentElement.scrollWidth")
        check(overflow <= 390, f"at 390 px the page is {overflow} px wide")
        await page.call("Emulation.clearDeviceMetricsOverride")
        await page.until(f"{plot_width} > 500", "the plots widened again with the window")

        # The daemon stops answering (SIGSTOP: hung, not gone): the page must not look live.
        enable = "document.querySelector('article[data-motor=shoulder] button')"
        os.kill(DAEMON_PID, signal.SIGSTOP)
        try:
            await page.until("robstrideDashboard.stale && !document.getElementById('stale-banner').hidden",
                             "the page marked stale once the daemon stopped")
            seen = await page.js("({banner: document.getElementById('stale-banner').textContent,"
                                 " grey: document.body.classList.contains('stale'), enable: " + enable + ".disabled,"
                                 " estop: document.getElementById('estop').disabled,"
                                 " writes: document.getElementById('writes').textContent,"
                                 " age: document.querySelector('article[data-motor=shoulder] .f-age').textContent})")
            check(seen["banner"].startswith("No fresh state from robstrided since"), f"the stale banner: {seen}")
            check(seen["grey"] and seen["enable"] and not seen["estop"] and seen["writes"] == "writes held: no fresh state",
                  f"stale: cards grey, Enable held, E-STOP usable, the badge says so: {seen}")
            first_age = seen["age"]
            check(first_age.endswith("s (stale)"), f"the stale feedback age: {first_age!r}")
            await page.until("document.querySelector('article[data-motor=shoulder] .f-age').textContent !== "
                             f"{json.dumps(first_age)}", "the stale feedback age counting up")
        finally:
            os.kill(DAEMON_PID, signal.SIGCONT)
        await page.until(f"!robstrideDashboard.stale && document.getElementById('stale-banner').hidden && !{enable}.disabled",
                         "the page live again, writes back, once the daemon runs")
        check(await page.js("robstrideDashboard.plotHasGap('plot-3')"), "the outage is not drawn as a gap in the plots")
        check(not page.errors, f"console errors: {page.errors}")
        page.reader.cancel()


def main():
    profile = tempfile.mkdtemp(prefix="robstride-web-chromium-")
    chromium = None
    try:
        chromium, debugger_url = start_chromium(profile)
        asyncio.run(run(debugger_url))
    except (AssertionError, OSError, websockets.exceptions.WebSocketException) as e:
        check(False, repr(e))
    finally:
        if chromium is not None:
            chromium.terminate()
            try:
                chromium.wait(timeout=WAIT)
            except subprocess.TimeoutExpired:
                chromium.kill()
        shutil.rmtree(profile, ignore_errors=True)
    return 1 if failures else 0


sys.exit(main())
