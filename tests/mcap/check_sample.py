# SPDX-License-Identifier: Apache-2.0
"""Checks what read_mcap.cjs read from write_sample's file against what write_sample wrote."""
import base64
import json
import sys

with open(sys.argv[1], encoding="utf-8") as f:
    got = json.load(f)
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)


check(got["profile"] == "ros2" and got["library"] == "robstride mcap test", f"the header: {got['profile']!r}")
schemas = {s["id"]: s for s in got["schemas"]}
check(schemas.get(1, {}).get("name") == "test/msg/Text" and schemas[1]["data"] == "string data\n"
      and schemas[1]["encoding"] == "ros2msg", f"schema 1: {schemas.get(1)}")
check(schemas.get(2, {}).get("name") == "test/msg/Empty", f"schema 2: {schemas.get(2)}")
channels = {c["id"]: c for c in got["channels"]}
check([channels[i]["topic"] for i in sorted(channels)] == ["/a", "/b", "/never"], f"channels: {channels}")
check(channels[2]["metadata"] == {"offered_qos_profiles": "", "note": "second"} and channels[3]["schemaId"] == 2
      and channels[1]["messageEncoding"] == "cdr", f"channel metadata and schemas: {channels}")
stats = got["statistics"]
check(stats and stats["messageCount"] == 100 and stats["channelMessageCounts"] == {"1": 66, "2": 34},
      f"statistics: {stats}")
check(got["chunks"] > 1 and stats["chunkCount"] == got["chunks"], f"chunks: {got['chunks']}, statistics {stats}")
messages = got["messages"]
check(len(messages) == 100, f"{len(messages)} messages read, 100 written")
sequences = {1: 0, 2: 0}
for i, m in enumerate(messages):
    channel = 2 if i % 3 == 0 else 1
    sequences[channel] += 1
    data = base64.b64decode(m["data"])
    text = data[8:-1].decode()
    check(m["channelId"] == channel and m["sequence"] == sequences[channel], f"message {i}: {m}")
    check(m["logTime"] == 1_000_000_000 + i * 1_000_000 and m["publishTime"] == m["logTime"] - 500,
          f"message {i}'s times: {m}")
    check(data[:4] == b"\0\1\0\0" and text == f"message {i}", f"message {i}'s data: {data!r}")
check(got["streamDone"] and got["streamRecords"] > 100, f"read from the start: {got['streamRecords']} records, "
      f"done {got['streamDone']}")
for failure in failures:
    print(f"FAILED: {failure}", file=sys.stderr)
print(f"mcap: {len(messages)} messages in {got['chunks']} chunks read back" if not failures else "", end="")
sys.exit(1 if failures else 0)
