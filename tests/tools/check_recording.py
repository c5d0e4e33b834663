# SPDX-License-Identifier: Apache-2.0
"""Checks what read_recording.cjs decoded from an MCAP recording against the CSV that robstridectl
recorded of the same seconds through its typed DDS reader: same samples, same values.
Usage: check_recording.py RECORDING.json PREFIX [RECORDING.csv]"""
import csv
import json
import sys
from decimal import Decimal

with open(sys.argv[1], encoding="utf-8") as f:
    got = json.load(f)
topic_root = "/" + sys.argv[2].removeprefix("rt/")
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)


check(got["profile"] == "ros2", f"profile: {got['profile']!r}")
check({(s["name"], s["encoding"]) for s in got["schemas"]} == {
    ("robstride_msgs/msg/BusState", "ros2msg"), ("robstride_msgs/msg/Event", "ros2msg"),
    ("robstride_msgs/msg/BusDiagnostics", "ros2msg"), ("robstride_msgs/msg/Parameters", "ros2msg")},
      f"schemas: {got['schemas']}")
topics = {c["topic"] for c in got["channels"]}
check(topics == {topic_root + t for t in ("state", "events", "diagnostics", "parameters")},
      f"channels: {got['channels']}")
check(all(c["encoding"] == "cdr" and "reliability:" in c["qos"] for c in got["channels"]),
      f"channel encodings and offered_qos_profiles: {got['channels']}")
check(got["statistics"]["channelMessageCounts"] == got["read"], f"statistics {got['statistics']} but read {got['read']}")
check(got["read"].get(topic_root + "state", 0) > 10 and got["read"].get(topic_root + "diagnostics", 0) >= 1,
      f"messages read per topic: {got['read']}")
check(got["trailing"] == 0, f"{got['trailing']} samples decoded with bytes left over: the schema does not fit the CDR")
states = got["states"]
check(all(s["bus"] == "sim_arm" and [m["name"] for m in s["motors"]] == ["shoulder", "elbow", "wrist", "gripper"]
          for s in states), f"a state sample's bus and motors: {states[:1]}")
check(all(m["model"] in ("rs-00", "rs-01", "rs-02", "rs-03", "rs-04", "el-05") for s in states for m in s["motors"]),
      f"models: {[m['model'] for m in states[0]['motors']]}")
check(any(e["kind"] for e in got["events"]) or not got["events"], f"events: {got['events'][:2]}")

if len(sys.argv) > 3:
    # The same samples through robstridectl's CSV: wall_time_s (µs) and bus identify a sample.
    rows = {}
    with open(sys.argv[3], encoding="utf-8") as f:
        for row in csv.DictReader(f):
            key = (int(Decimal(row["wall_time_s"]) * 1_000_000), row["bus"], row["motor"])
            rows[key] = row
    matched = 0
    for s in states:
        for m in s["motors"]:
            row = rows.get((int(s["wall_ns"]) // 1000, s["bus"], m["name"]))
            if row is None:
                continue
            matched += 1
            for field in ("position", "velocity", "torque"):
                check(abs(float(row[field]) - m[field]) < 2e-6,
                      f"{m['name']} at {s['wall_ns']}: {field} {m[field]} decoded, {row[field]} in the CSV")
            check(int(row["id"]) == m["id"], f"{m['name']}'s id: {m['id']} decoded, {row['id']} in the CSV")
    check(matched >= 20, f"only {matched} motor samples of the MCAP recording are in the CSV of the same seconds")
    print(f"recording: {len(states)} state samples decoded, {matched} motor samples equal to the CSV's")

for failure in failures:
    print(f"FAILED: {failure}", file=sys.stderr)
sys.exit(1 if failures else 0)
