#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Turns scripts/bench's raw measurements into bench/results/REPORT.md and PNG plots."""
import json
import pathlib
import re
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# An extended 8-byte frame without stuff bits, and the worst case the daemon budgets.
FRAME_BITS_NOMINAL = 131
FRAME_BITS_WORST = 160
BITRATE = 1_000_000
SERIAL_BAUD = 921_600
SERIAL_FRAME_BITS = 17 * 10  # an AT frame (AT, 4 id bytes, DLC, 8 data bytes, CR LF) at 8N1
# The simulated motor answers this long after a command's frame ends (sim::MotorConfig).
SIM_REPLY_US = 250
# The threads a setpoint wakes on its way, in the latency bench's one process. To the frame: the bus
# thread (the setpoint's wake signal) and the simulated bus's (the frame in its port). To the state,
# also: the simulated bus's at the reply's end, the bus thread's (the reply in its port) and the DDS
# publisher's (the completed cycle). DDS's own wake-ups, and those of the threads that take its
# samples (the daemon's intake, the client), are in ddsperf's round trip: it runs with waitsets.
WAKES_TO_FRAME = 2
WAKES_TO_STATE = 5


def cyclictest(path):
    """Min/avg/max and p50/p99 (from the 1 us histogram) of a cyclictest -q -h run."""
    counts = {}
    summary = {}
    for line in path.read_text().splitlines():
        if line.startswith("# Min Latencies:"):
            summary["min"] = float(line.split(":")[1])
        elif line.startswith("# Avg Latencies:"):
            summary["avg"] = float(line.split(":")[1])
        elif line.startswith("# Max Latencies:"):
            summary["max"] = float(line.split(":")[1])
        elif line and not line.startswith("#"):
            latency, count = line.split()[:2]
            counts[int(latency)] = int(count)
    total = sum(counts.values())

    def percentile(q):
        seen = 0
        for latency in sorted(counts):
            seen += counts[latency]
            if seen >= total * q:
                return float(latency + 1)  # the bucket's upper bound, as the daemon reports
        return summary.get("max", 0.0)

    summary.update(p50=percentile(0.5), p99=percentile(0.99), samples=total, histogram=counts)
    return summary


def ddsperf_rtt(path):
    """ddsperf ping's round trip: count-weighted p50/p90/p99 over its one-second lines, and the max."""
    rows = []
    for line in path.read_text().splitlines():
        m = re.search(r"size \d+ mean [\d.]+us min [\d.]+us 50% ([\d.]+)us 90% ([\d.]+)us 99% ([\d.]+)us "
                      r"max ([\d.]+)us cnt (\d+)", line)
        if m:
            rows.append([float(v) for v in m.groups()])
    count = sum(r[4] for r in rows)
    if count == 0:
        return None

    def weighted(i):
        return sum(r[i] * r[4] for r in rows) / count

    return {"p50": weighted(0), "p90": weighted(1), "p99": weighted(2), "max": max(r[3] for r in rows),
            "count": int(count)}


def cyclictest_cpu_per_wakeup_us(raw):
    """cyclictest's CPU time (bash `times`, its children's user + system) per loop."""
    children = (raw / "cyclictest_250_cpu.txt").read_text().split("\n")[1].split()
    loops = int((raw / "cyclictest_250_loops.txt").read_text())

    def seconds(text):
        minutes, rest = text.rstrip("s").split("m")
        return int(minutes) * 60 + float(rest)

    return (seconds(children[0]) + seconds(children[1])) * 1e6 / loops


def ratio(a, b):
    return f"{a / b:.2f}" if b > 0 else "n/a"


def repeats(raw, stem, suffix):
    """The repeats of one measurement (stem_r1.json, stem_r2.json …), or the single stem.json of a --quick
    or older run."""
    found = sorted(raw.glob(f"{stem}_r*{suffix}"), key=lambda p: int(p.name[len(stem) + 2:-len(suffix)]))
    return found or ([raw / f"{stem}{suffix}"] if (raw / f"{stem}{suffix}").exists() else [])


def median_cell(values):
    """The median of the repeats' ratios, with their spread when there are several: '1.05 (0.98–1.20)'."""
    values = [v for v in values if v is not None]
    if not values:
        return "n/a"
    middle = statistics.median(values)
    return f"{middle:.2f}" if len(values) == 1 else f"{middle:.2f} ({min(values):.2f}–{max(values):.2f})"


def per(a, b):
    return a / b if b > 0 else None


def loop_table(raw, stem, lines):
    """The loop-timing rows of `stem` (loop, loop_answer) into lines; returns the plot's and the targets' rows."""
    timing_plot = []
    timing_rows = []
    lines += [
        "| rate | motors | buses | robstrided p50 / p99 / max (µs) | cyclictest p50 / p99 / max (µs) | ratio p50 / p99 / max: median (spread) | slots | overruns, each repeat |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for rate in (500, 1000):
        floors = [cyclictest(p) for p in repeats(raw, f"cyclictest_{rate}", ".txt")]
        for motors in (1, 4, 8):
            runs = [json.loads(p.read_text()) for p in repeats(raw, f"{stem}_{rate}_{motors}", ".json")]
            if not runs:
                continue
            for r in runs:
                if r.get("motors_enabled", motors) < motors:
                    sys.exit(f"bench/report.py: {stem} {rate} Hz × {motors}: only {r['motors_enabled']} motor(s) "
                             "enabled at the end of a run: it measured another loop; run scripts/bench again")
            pairs = list(zip(runs, floors))
            med = {k: statistics.median(r[k] for r in runs) for k in ("p50_us", "p99_us", "max_us")}
            fmed = {k: statistics.median(f[k] for f in floors) for k in ("p50", "p99", "max")}
            ratios = {k: [per(r[f"{k}_us"], f[k]) for r, f in pairs] for k in ("p50", "p99", "max")}
            lines.append(
                f"| {rate} Hz | {motors} | {runs[0]['buses']} | {med['p50_us']:.0f} / {med['p99_us']:.0f} / "
                f"{med['max_us']:.0f} | {fmed['p50']:.0f} / {fmed['p99']:.0f} / {fmed['max']:.0f} | "
                f"{median_cell(ratios['p50'])} / {median_cell(ratios['p99'])} / {median_cell(ratios['max'])} | "
                f"{runs[0]['slots']} | {', '.join(str(r['overruns']) for r in runs)} |")
            timing_plot.append((f"{rate} Hz × {motors}", med["p99_us"], fmed["p99"]))
            timing_rows.append((f"{rate} Hz × {motors}", statistics.median(v for v in ratios["p50"] if v),
                                statistics.median(v for v in ratios["p99"] if v)))
    return timing_plot, timing_rows


def main(raw_dir, out_dir):
    raw = pathlib.Path(raw_dir)
    out = pathlib.Path(out_dir)
    machine = dict(line.split(": ", 1) for line in (raw / "machine.txt").read_text().splitlines())
    lines = [
        "# robstrided benchmarks",
        "",
        f"Measured by `scripts/bench` on {machine['cpu']}, kernel {machine['kernel']}, {machine['os']}, "
        f"{machine['date']} (commit {machine['commit']}). Each run lasted {machine['seconds']} s; both the "
        f"daemon's bus threads and cyclictest ran at SCHED_FIFO priority {machine['priority']} "
        "(0: the normal scheduler). Every figure stands next to its floor, measured in the same run.",
        "",
        f"Each loop-timing, cost and latency row ran {machine.get('repeats', '1')} time(s), its repeats "
        "interleaved with the other rows' (cyclictest again before each repeat of the loop rows). A figure is "
        "the median of its repeats; a ratio is the median of the repeats' own ratios, with their spread "
        "(lowest–highest) in brackets, and a target is met or missed on that median.",
        "",
    ]
    if "PREEMPT_RT" not in machine["kernel"]:
        lines += [
            "This kernel is not PREEMPT_RT, so both sides share its scheduling latency; on a shared or "
            "virtual machine a max can also hold a stall of the host (look for it in cyclictest's max of "
            "the same run). Compare p50 and p99; rerun `scripts/bench` on the robot for its own numbers.",
            "",
        ]
    intro_end = len(lines)
    lines += [
        "## Loop timing: period error against cyclictest",
        "",
        "The period error is how late each motor's slot went out after its due time (robstrided's "
        "bus thread waits in ppoll for the CAN socket, its wake signal and the next slot's deadline, "
        "then sends the frame). cyclictest measures the same "
        "wake-up lateness of an absolute sleep with nothing else to do: the floor of this machine. "
        "Ratios are robstrided ÷ cyclictest. Motors go on as many 1 Mbit/s buses as the daemon's "
        "budget needs (it refuses more on one bus), one bus thread each; with several buses the worst "
        "bus is reported.",
        "",
    ]
    timing_plot, timing_rows = loop_table(raw, "loop", lines)
    lines += [
        "",
        "### The same rows without simulator threads",
        "",
        "On a real bus the motors answer from the wire: the host's CPUs run only the bus threads. Above, "
        "each bus also has a simulator thread on the same two CPUs, and it wakes about four times a "
        "motor-cycle (the frame in, its end on the wire, the reply, its end). Here the same bus loop runs "
        "with the motors answering inside its port (`loop_timing --answer-in-port`): each reply is "
        "readable (a timerfd) when the wire and the motor would deliver it, and no simulator thread runs. "
        "The motors' simulation then runs on the bus thread, after its frame is sent (so these runs give no "
        "CPU figure). Same cyclictest floor as above.",
        "",
    ]
    _, answered_rows = loop_table(raw, "loop_answer", lines)

    wake_cpu_us = cyclictest_cpu_per_wakeup_us(raw)
    lines += [
        "",
        "## Cost: CPU time per motor-cycle against one wake-up",
        "",
        "CPU time of the bus thread (not the simulator's) divided by the motor slots it served, one bus "
        "at 250 Hz per motor. The floor is one wake-up's CPU on this machine: cyclictest's own CPU time "
        f"(user + system) over its loops at the same period, in this run: {wake_cpu_us:.1f} µs. A bus thread "
        "that wakes once per motor-cycle costs about one wake-up per motor (spread); grouped wakes once "
        "per tick for every motor due in it.",
        "",
        "| motors | schedule | CPU µs per motor-cycle | ÷ one wake-up: median (spread) | period error p50 / p99 (µs) | overruns, each repeat |",
        "|---|---|---|---|---|---|",
    ]
    cost = {}
    for schedule in ("spread", "grouped"):
        for motors in (1, 4, 8):
            runs = [json.loads(p.read_text()) for p in repeats(raw, f"cost_{schedule}_{motors}", ".json")]
            ratios = [per(r["cpu_us_per_motor_cycle"], wake_cpu_us) for r in runs]
            cost[(schedule, motors)] = statistics.median(v for v in ratios if v is not None)
            cpu = statistics.median(r["cpu_us_per_motor_cycle"] for r in runs)
            lines.append(
                f"| {motors} | {schedule} | {cpu:.2f} | {median_cell(ratios)} | "
                f"{statistics.median(r['p50_us'] for r in runs):.0f} / "
                f"{statistics.median(r['p99_us'] for r in runs):.0f} | "
                f"{', '.join(str(r['overruns']) for r in runs)} |")

    lines += [
        "",
        "## Memory: RSS against buses × motors",
        "",
        "robstrided itself (`bench/daemon_rss.sh`: every motor configured, 250 Hz, DDS up) on in-process "
        "simulated buses, and the simulators' share measured alone (`loop_timing --sims-only`: RSS "
        "after starting them minus before). *Without sims* is the difference: what the daemon takes on "
        "real CAN. RssFile is mapped libraries (libddsc, libstdc++, libcrypto …), shared with every "
        "other process using them; RssAnon is the daemon's own heap, stacks and buffers.",
        "",
        "| buses × motors | RSS with sims (MiB) | RssAnon / RssFile (MiB) | sims' share (MiB) | RSS without sims (MiB) |",
        "|---|---|---|---|---|",
    ]
    memory = {}
    for buses, motors in ((1, 1), (1, 4), (1, 8), (2, 8), (4, 8)):
        daemon = json.loads((raw / f"rss_daemon_{buses}_{motors}.json").read_text())
        sims = json.loads((raw / f"rss_sims_{buses}_{motors}.json").read_text())
        share = max(0, sims["rss_kb"] - sims["baseline_rss_kb"])
        without = daemon["rss_kb"] - share
        memory[(buses, motors)] = without
        lines.append(f"| {buses} × {motors} | {daemon['rss_kb'] / 1024:.1f} | {daemon['rss_anon_kb'] / 1024:.1f} / "
                     f"{daemon['rss_file_kb'] / 1024:.1f} | {share / 1024:.1f} | {without / 1024:.1f} |")

    allocations = (raw / "allocations.txt").read_text()
    lines += [
        "",
        "Heap allocations on the real-time path: "
        + ("**0** (`core_allocation_tests` passed in this run: it counts every `operator new` while bus "
           "loops step)." if allocations.rstrip().endswith("pass") else "**the allocation test FAILED** "
           "in this run; see bench/results/raw/allocations.txt."),
        "",
        "## Codec",
        "",
        f"Google Benchmark, per frame; the floor is the time the frame itself takes on a 1 Mbit/s bus "
        f"({FRAME_BITS_NOMINAL} bits without stuff bits: {FRAME_BITS_NOMINAL} µs).",
        "",
        "| operation | ns per frame | ÷ frame time on the wire |",
        "|---|---|---|",
    ]
    codec = json.loads((raw / "codec.json").read_text())
    for b in codec["benchmarks"]:
        ns = b["cpu_time"] if b.get("time_unit", "ns") == "ns" else b["cpu_time"] * 1000
        lines.append(f"| {b['name']} | {ns:.1f} | {ns / (FRAME_BITS_NOMINAL * 1000):.6f} |")

    lines += [
        "",
        "## Bus load",
        "",
        f"Each motor-cycle is a command and a reply; the daemon budgets {FRAME_BITS_WORST} bits a frame "
        "(worst-case stuffing) and at most 80 % of the bitrate. Measured: frames on each simulated "
        "wire in the 1 kHz runs, per bus; the floor is the bus's bit rate.",
        "",
        "| motors at 1 kHz | buses | frames sent + received per s, per bus | load per bus (nominal bits) | budget per bus (worst-case bits) |",
        "|---|---|---|---|---|",
    ]
    load_points = []
    for motors in (1, 4, 8):
        run = json.loads(repeats(raw, f"loop_1000_{motors}", ".json")[0].read_text())
        frames = (run["frames_sent"] + run["frames_received"]) / run["seconds"] / run["buses"]
        load = frames * FRAME_BITS_NOMINAL / BITRATE
        budget = motors / run["buses"] * 1000 * 2 * FRAME_BITS_WORST / BITRATE
        load_points.append((motors, load, budget))
        lines.append(f"| {motors} | {run['buses']} | {frames:.0f} | {load * 100:.1f} % | {budget * 100:.1f} % |")

    rtt = ddsperf_rtt(raw / "ddsperf_ping.txt")
    # The least one wake-up of a thread costs on this machine: cyclictest's min at 1 kHz.
    wake_min = min(cyclictest(p)["min"] for p in repeats(raw, "cyclictest_1000", ".txt"))
    one_way = rtt["p50"] / 2 if rtt else 0
    serial_us = SERIAL_FRAME_BITS * 1e6 / SERIAL_BAUD

    def wire_parts(run):
        """The command frame, reply frame and reply latency (µs) the run's wire and motor charged; an
        older run without them: the nominal frame and the simulator's default latency."""
        wire = run.get("wire") or {}
        nominal = FRAME_BITS_NOMINAL * 1e6 / BITRATE
        return (wire.get("command_frame_us") or nominal, wire.get("reply_frame_us") or nominal,
                wire.get("reply_latency_us") or SIM_REPLY_US)

    def floors(run, serial=False, one_cpu_one_way=None):
        """The floors of one run's two paths, from what its wire and motor charged: DDS one way (or the
        round trip), the timed motor's command frame (and its reply frame and reply latency), the threads
        the path wakes (WAKES_TO_FRAME, WAKES_TO_STATE) at the least a wake-up costs here, and through the
        adapter one AT frame each way the frame goes. A run on one CPU (`one_cpu_one_way`: DDS one way
        there) charges no wake-up: a switch to a thread on the same CPU is no timer's wake-up, and
        nothing here measures its least."""
        command, reply, reply_latency = wire_parts(run)
        adapter = serial_us if serial else 0
        dds = one_way if one_cpu_one_way is None else one_cpu_one_way
        wake = wake_min if one_cpu_one_way is None else 0
        return {"setpoint_to_wire": dds + command + WAKES_TO_FRAME * wake + adapter,
                "setpoint_to_state": 2 * dds + command + reply + reply_latency + WAKES_TO_STATE * wake
                + 2 * adapter}

    below_floor = []
    example = json.loads(repeats(raw, "latency_1000_setpoint_spread", ".json")[0].read_text())
    example_command, example_reply, example_latency = wire_parts(example)
    example_floors = floors(example)
    lines += [
        "",
        "## Latency: client setpoint → CAN frame, and → state",
        "",
        "One process with robstrided's pieces: a simulated bus on its thread, the bus loop on its bus "
        "thread (two motors, the first timed), the DDS bridge, and a client on its own participant "
        "(loopback, config/cyclonedds.xml). For each setpoint: the time from the client's write until "
        "the MIT frame carrying it ends on the simulated wire (as the sim bus thread sees it, on the "
        "real clock), and until the client takes the first state sample that shows it applied and "
        "holds the motor's reply to that frame. The serial-adapter rows put a SerialPort on a pty between "
        "the bus loop and the simulated wire, the other end speaking RobStride's adapter framing: its floor "
        f"adds one AT frame at 921600 baud (170 bits, {serial_us:.0f} µs) each way the frame goes.",
        "",
        "Each row's floor is what that run's simulated wire and motor charged (the latency bench reports "
        "the timed motor's shortest command and reply frames, stuff bits included, and the motor's reply "
        "latency), plus DDS and the threads the path wakes, each at the least a wake-up costs on this "
        f"machine (cyclictest's min at 1 kHz, {wake_min:.0f} µs). To the frame a setpoint wakes "
        f"{WAKES_TO_FRAME} threads: the bus thread, and the simulated bus's, which starts the frame when it "
        f"takes it (a CAN controller would start it at once). To the state it wakes {WAKES_TO_STATE}: also "
        "the simulated bus's at the reply's end, the bus thread's for the reply and the DDS publisher's. "
        "DDS's part is ddsperf's ping/pong round trip with waitsets, as the daemon's intake and the "
        "client take their samples, so each one-way leg holds the wake of the thread that takes it. "
        "For the 1000 Hz setpoint-triggered run: setpoint → frame = half ddsperf's round trip "
        f"({one_way:.0f} µs) + the command frame ({example_command:.0f} µs) + {WAKES_TO_FRAME} wake-ups "
        f"= **{example_floors['setpoint_to_wire']:.0f} µs**; setpoint → state = the round trip + the command "
        f"and reply frames ({example_reply:.0f} µs) + the motor's reply latency ({example_latency:.0f} µs) "
        f"+ {WAKES_TO_STATE} wake-ups = **{example_floors['setpoint_to_state']:.0f} µs**. No figure may be "
        "below its floor: `bench/report.py` fails when one is. With `trigger: clock` a setpoint also waits for its motor's slot, half a period "
        "on average, which no transport removes; `trigger: setpoint` sends it when it arrives. The rows "
        "*one CPU* run the setpoint-triggered bench with the whole process on one CPU (`taskset`): each "
        "wake-up is then a switch on that CPU, where on two CPUs the intake often wakes the bus thread on "
        "the other, idle one, and a virtual machine pays for bringing it back (docs/reliability.md). Their "
        "floor takes DDS from a ddsperf run on that CPU and charges no wake-up at all.",
        "",
        "| motor rate | trigger / schedule | path | samples | p50 / p90 / p99 / max (µs), median | floor (µs) | "
        "÷ floor p50: median (spread) | ÷ floor p99 |",
        "|---|---|---|---|---|---|---|---|",
    ]
    cdf = []
    latency = {}

    def latency_rows(rate, label_of, runs, serial, where, one_cpu_one_way=None):
        ratios = {}
        for key, label in (("setpoint_to_wire", "setpoint → frame"), ("setpoint_to_state", "setpoint → state")):
            measured = [(r[key], floors(r, serial, one_cpu_one_way)[key]) for r in runs if r[key] is not None]
            if not measured:
                continue
            for k, (d, floor) in enumerate(measured, start=1):
                if d["p50_us"] < floor:
                    below_floor.append(f"{where} {label}, repeat {k}: p50 {d['p50_us']:.0f} µs is below its "
                                       f"floor of {floor:.0f} µs")
            med = {q: statistics.median(d[q] for d, _ in measured) for q in ("p50_us", "p90_us", "p99_us", "max_us")}
            floor = statistics.median(f for _, f in measured)
            ratios[key] = [per(d["p50_us"], f) for d, f in measured]
            lines.append(
                f"| {rate} Hz | {label_of} | {label}{', serial adapter' if serial else ''} | "
                f"{sum(d['count'] for d, _ in measured)} (lost {sum(r['lost'] for r in runs)}) | "
                f"{med['p50_us']:.0f} / {med['p90_us']:.0f} / {med['p99_us']:.0f} / {med['max_us']:.0f} | "
                f"{floor:.0f} | {median_cell(ratios[key])} | "
                f"{median_cell([per(d['p99_us'], f) for d, f in measured])} |")
        return ratios

    for rate in (100, 500, 1000):
        for trigger, schedule in (("clock", "spread"), ("clock", "grouped"), ("setpoint", "spread")):
            runs = [json.loads(p.read_text()) for p in repeats(raw, f"latency_{rate}_{trigger}_{schedule}", ".json")]
            ratios = latency_rows(rate, f"{trigger} / {schedule}", runs, False, f"{rate} Hz {trigger}/{schedule}")
            ages = [r["state_age_at_client"] for r in runs if r.get("state_age_at_client")]
            published = [r["state_age_at_publication"] for r in runs if r.get("state_age_at_publication")]
            latency[(rate, trigger, schedule)] = {"ratios": ratios, "ages": ages, "published": published}
            for key, label in (("setpoint_to_wire", "setpoint → frame"), ("setpoint_to_state", "setpoint → state")):
                if rate == 1000 and schedule == "spread" and runs[0][key]:
                    cdf.append((f"{rate} Hz {trigger}: {label}", sorted(runs[0][key]["samples_us"])))
    for rate in (100, 500, 1000):
        runs = [json.loads(p.read_text()) for p in repeats(raw, f"latency_{rate}_serial", ".json")]
        if runs:
            latency_rows(rate, "clock / spread", runs, True, f"{rate} Hz serial adapter")
    # The same setpoint-triggered rows with the whole process on one CPU (taskset), beside a ddsperf
    # run there: no wake-up crosses to an idle virtual CPU, which is what the rows above pay here.
    rtt_one_cpu = ddsperf_rtt(raw / "ddsperf_one_cpu_ping.txt") if (raw / "ddsperf_one_cpu_ping.txt").exists() else None
    one_cpu = {}
    for rate in (100, 500, 1000):
        runs = [json.loads(p.read_text()) for p in repeats(raw, f"latency_{rate}_setpoint_one_cpu", ".json")]
        if runs and rtt_one_cpu:
            one_cpu[rate] = latency_rows(rate, "setpoint / spread, one CPU", runs, False,
                                         f"{rate} Hz setpoint/spread on one CPU", rtt_one_cpu["p50"] / 2)
    for name, found in (("ddsperf ping/pong round trip", rtt), ("ddsperf round trip, one CPU", rtt_one_cpu)):
        if found:
            lines.append(f"| — | — | {name} | {found['count']} | {found['p50']:.0f} / {found['p90']:.0f} / "
                         f"{found['p99']:.0f} / {found['max']:.0f} | — | — | — |")

    lines += [
        "",
        "### State age",
        "",
        "From the newest reply in a state sample to the client holding that sample (the sample's "
        "`newest_feedback_ns` against the client's clock, one host; the client waits on a waitset): the age "
        "at publication plus DDS's one-way delivery. The age at publication alone is the daemon's own "
        "figure (`BusDiagnostics_.state_age_*`: from the newest reply to the write of the sample), the "
        "median over its 100 ms windows. The bench sets `state_rate_hz` to motors × "
        "rate, one sample per completed cycle: on a spread bus each motor's reply completes a cycle of "
        "its own, and the default cap (the fastest motor's rate) holds every other one back up to half "
        "a period; grouped, one cycle per tick fits the default.",
        "",
        "| motor rate | trigger / schedule | samples | at the client p50 / p99 / max (µs), median | ÷ half the ddsperf "
        "round trip p50 | at publication p50 / p99 / max (µs), the daemon's diagnostics |",
        "|---|---|---|---|---|---|",
    ]
    for (rate, trigger, schedule), found in latency.items():
        ages = found["ages"]
        if not ages:
            continue
        med = {q: statistics.median(d[q] for d in ages) for q in ("p50_us", "p99_us", "max_us")}
        published = found["published"]
        at_publication = "—" if not published else (
            f"{statistics.median(d['p50_us'] for d in published):.0f} / "
            f"{statistics.median(d['p99_us'] for d in published):.0f} / {max(d['max_us'] for d in published):.0f}")
        lines.append(f"| {rate} Hz | {trigger} / {schedule} | {sum(d['count'] for d in ages)} | {med['p50_us']:.0f} / "
                     f"{med['p99_us']:.0f} / {med['max_us']:.0f} | "
                     f"{median_cell([per(d['p50_us'], one_way) for d in ages])} | {at_publication} |")

    lines += [
        "",
        "## What DDS Security costs a setpoint",
        "",
        "The same 1 kHz run with both participants secured (docs/security.md): the governance signs or encrypts "
        "every robstride topic's payload and metadata (AES-GCM, keys from the PKI-DH handshake). The ratio is "
        "against the unsecured run of the three; the difference is the cost of protecting a command "
        "and a state sample. The three runs go back to back, the unsecured one first.",
        "",
        "| protection | samples | setpoint → state p50 / p90 / p99 / max (µs) | ÷ unsecured p50 / p99 |",
        "|---|---|---|---|",
    ]
    clear = [json.loads(p.read_text())["setpoint_to_state"] for p in repeats(raw, "latency_1000_none", ".json")]
    for protection in ("none", "sign", "encrypt"):
        runs = [json.loads(p.read_text()) for p in repeats(raw, f"latency_1000_{protection}", ".json")]
        pairs = [(r["setpoint_to_state"], c) for r, c in zip(runs, clear) if r["setpoint_to_state"] and c]
        if not pairs:
            continue
        med = {q: statistics.median(d[q] for d, _ in pairs) for q in ("p50_us", "p90_us", "p99_us", "max_us")}
        lines.append(f"| {protection} | {sum(d['count'] for d, _ in pairs)} (lost {sum(r['lost'] for r in runs)}) | "
                     f"{med['p50_us']:.0f} / {med['p90_us']:.0f} / {med['p99_us']:.0f} / {med['max_us']:.0f} | "
                     f"{median_cell([per(d['p50_us'], c['p50_us']) for d, c in pairs])} / "
                     f"{median_cell([per(d['p99_us'], c['p99_us']) for d, c in pairs])} |")

    capacity = [json.loads(line) for name in ("capacity.json", "capacity_mit.json") if (raw / name).exists()
                for line in (raw / name).read_text().splitlines() if line.strip()]
    lines += [
        "",
        "## Bus capacity: the highest rate with every motor answered",
        "",
        "On simulated time (so this machine's noise stays out), a bus loop drives N MIT motors on a "
        "1 Mbit/s simulated wire; bisection finds the highest rate (to 5 Hz, at most the daemon's "
        "2000 Hz) at which, over 1.5 s once every motor is configured and enabled, no reply was missed and no frame was "
        "refused. The floor is the wire itself: bitrate ÷ the measured wire bits of one motor-cycle "
        "(command + reply, stuff bits included). The daemon's own budget admits at most 80 % of it. "
        "The private protocol's frames are 29-bit, the MIT protocol's 11-bit: fewer bits a cycle, more "
        "cycles a second.",
        "",
        "| protocol | motors | highest rate (Hz) | motor-cycles per s | wire bits per cycle | theoretical cycles per s | ratio |",
        "|---|---|---|---|---|---|---|",
    ]
    for c in capacity:
        capped = " (rate cap)" if c["rate_capped"] else ""
        lines.append(f"| {c.get('protocol', 'private')} | {c['motors']} | {c['max_rate_hz']:.0f}{capped} | "
                     f"{c['sustained_cycles_per_s']:.0f} | "
                     f"{c['bits_per_cycle']:.0f} | {c['theoretical_cycles_per_s']:.0f} | "
                     f"{ratio(c['sustained_cycles_per_s'], c['theoretical_cycles_per_s'])} |")

    lines[intro_end:intro_end] = targets(timing_rows, answered_rows, latency, one_cpu, cost, memory, below_floor)
    lines += ["", "## Plots", "", "![period error](period_error.png)", "",
              "![cyclictest histogram](cyclictest_histogram.png)", "", "![bus load](bus_load.png)", "",
              "![latency CDF](latency_cdf.png)", ""]
    (out / "REPORT.md").write_text("\n".join(lines))

    labels = [t[0] for t in timing_plot]
    x = range(len(labels))
    fig, ax = plt.subplots(figsize=(9, 4))
    ax.bar([i - 0.2 for i in x], [t[1] for t in timing_plot], width=0.4, label="robstrided p99 (median)")
    ax.bar([i + 0.2 for i in x], [t[2] for t in timing_plot], width=0.4, label="cyclictest p99 (median)")
    ax.set_xticks(list(x), labels)
    ax.set_ylabel("µs late")
    ax.set_title("Period error p99: robstrided bus loop vs cyclictest")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "period_error.png", dpi=100)

    fig, ax = plt.subplots(figsize=(9, 4))
    for rate in (500, 1000):
        hist = cyclictest(repeats(raw, f"cyclictest_{rate}", ".txt")[0])["histogram"]
        keys = [k for k in sorted(hist) if hist[k] > 0]
        ax.semilogy(keys, [hist[k] for k in keys], label=f"cyclictest {rate} Hz")
    ax.set_xlabel("wake-up lateness (µs)")
    ax.set_ylabel("samples")
    ax.set_title("Loop-period histogram of this machine's floor")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "cyclictest_histogram.png", dpi=100)

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot([p[0] for p in load_points], [p[1] * 100 for p in load_points], "o-", label="measured (nominal bits)")
    ax.plot([p[0] for p in load_points], [p[2] * 100 for p in load_points], "s--", label="budget (worst case)")
    ax.axhline(100, color="grey", linewidth=0.8)
    ax.set_xlabel("motors at 1 kHz (over as many buses as the budget needs)")
    ax.set_ylabel("% of 1 Mbit/s, per bus")
    ax.set_title("Bus load vs motors")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "bus_load.png", dpi=100)

    plot_cdf(cdf, rtt, out / "latency_cdf.png")
    if below_floor:
        for problem in below_floor:
            print(f"bench/report.py: {problem}: the measurement or the floor is wrong", file=sys.stderr)
        sys.exit(1)


def targets(timing_rows, answered_rows, latency, one_cpu, cost, memory, below_floor):
    """The summary at the top: each of the control path's targets, the median of its repeats, met or not."""

    def verdict(ok):
        return "met" if ok else "**missed**"

    rows = []
    for found, where in ((timing_rows, ""), (answered_rows, "the same, the motors answered in the port (no "
                                                          "simulator thread on the CPUs): ")):
        if not found:
            continue
        worst_p99 = max(found, key=lambda t: t[2])
        rows.append((f"{where}period error p99 ≤ 1.3 × cyclictest's p99, every row",
                     f"worst {worst_p99[2]:.2f} ({worst_p99[0]})", verdict(worst_p99[2] <= 1.3)))
        worst_p50 = max(found, key=lambda t: t[1])
        rows.append((f"{where}period error p50 ≤ 1.0 × cyclictest's p50, every row",
                     f"worst {worst_p50[1]:.2f} ({worst_p50[0]})", verdict(worst_p50[1] <= 1.0)))
    for key, label in (("setpoint_to_wire", "frame"), ("setpoint_to_state", "state")):
        ratios = [(statistics.median(v for v in found["ratios"][key] if v), rate)
                  for (rate, trigger, _), found in latency.items() if trigger == "setpoint" and found["ratios"].get(key)]
        if ratios:
            worst = max(ratios)
            rows.append((f"setpoint trigger: setpoint → {label} p50 ≤ 1.2 × its floor at every rate",
                         f"worst {worst[0]:.2f} at {worst[1]} Hz", verdict(worst[0] <= 1.2)))
        alone = [(statistics.median(v for v in found[key] if v), rate) for rate, found in one_cpu.items()
                 if found.get(key)]
        if alone:
            worst = max(alone)
            rows.append((f"the same, the process on one CPU (no wake of an idle virtual CPU): setpoint → {label}",
                         f"worst {worst[0]:.2f} at {worst[1]} Hz", verdict(worst[0] <= 1.2)))
    rows.append(("no latency figure below its floor", f"{len(below_floor)} below" if below_floor else "none below",
                 verdict(not below_floor)))
    ages = [(statistics.median(d["p50_us"] for d in found["ages"]), f"{rate} Hz {trigger}/{schedule}")
            for (rate, trigger, schedule), found in latency.items() if found["ages"]]
    if ages:
        worst_age = max(ages)
        rows.append(("state age p50 ≤ 100 µs", f"worst {worst_age[0]:.0f} µs ({worst_age[1]}; at the client: an upper "
                     "bound)", verdict(worst_age[0] <= 100)))
    grouped = cost[("grouped", 8)]
    rows.append(("grouped CPU per motor-cycle ≤ 0.3 × one wake-up at 8 motors", f"{grouped:.2f}",
                 verdict(grouped <= 0.3)))
    rss = memory[(4, 8)] / 1024
    rows.append(("RSS ≤ 20 MB for 4 × 8 without sims", f"{rss:.1f} MiB", verdict(rss <= 20 * 1e6 / 2**20)))
    lines = ["## Summary: the targets", "", "| target | this run | |", "|---|---|---|"]
    lines += [f"| {t} | {v} | {ok} |" for t, v, ok in rows]
    return lines + [""]


def plot_cdf(cdf, rtt, path):
    fig, ax = plt.subplots(figsize=(9, 4))
    for label, samples in cdf:
        n = len(samples)
        ax.plot(samples, [(i + 1) / n for i in range(n)], label=label)
    if rtt:
        ax.plot([rtt["p50"], rtt["p90"], rtt["p99"]], [0.5, 0.9, 0.99], "ko", label="ddsperf round trip p50/p90/p99")
    ax.set_xscale("log")
    ax.set_xlabel("µs from the client's write")
    ax.set_ylabel("fraction of setpoints")
    ax.set_title("Latency CDF: setpoint → frame, setpoint → state")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
