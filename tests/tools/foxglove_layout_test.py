#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The shipped Foxglove layout (tools/robstride-web/foxglove-layout.json) against the interface it
is for: every panel placed is configured and every configured one placed, every message path
names a channel robstride-web advertises (and a recording holds) under the default prefix, every
field and filter along it exists in the shipped .msg files, and every variable is defined.
Usage: foxglove_layout_test.py LAYOUT MSG_DIR"""
import json
import pathlib
import re
import sys

layout_file, msg_dir = sys.argv[1], pathlib.Path(sys.argv[2])
layout = json.loads(pathlib.Path(layout_file).read_text(encoding="utf-8"))
failures = []
TOPICS = {"/robstride/state": "BusState", "/robstride/events": "Event",
          "/robstride/diagnostics": "BusDiagnostics", "/robstride/parameters": "Parameters"}


def fields_of(type_name):
    """A .msg type's fields: name -> (element type, is a sequence)."""
    fields = {}
    for line in (msg_dir / f"{type_name}.msg").read_text(encoding="utf-8").splitlines():
        line = line.split("#")[0].strip()
        if not line or "=" in line.split()[-1]:
            continue
        kind, name = line.split()[:2]
        sequence = "[" in kind
        fields[name] = (re.sub(r"\[.*\]|<=\d+", "", kind), sequence)
    return fields


def placed(node):
    if isinstance(node, str):
        return [node]
    return placed(node["first"]) + placed(node["second"])


def check_path(path, where):
    topic = path.split(".", 1)[0].split("{", 1)[0]
    if topic not in TOPICS:
        failures.append(f"{where}: {path!r} names no advertised channel ({', '.join(TOPICS)})")
        return
    current, sequence = TOPICS[topic], False
    for token in re.findall(r"\.[A-Za-z_]\w*|\[:\]|\{[^}]*\}", path[len(topic):]):
        fields = fields_of(current) if current[0].isupper() else {}
        if token == "[:]":
            if not sequence:
                failures.append(f"{where}: {path!r}: [:] on a field that is not a sequence")
            sequence = False
        elif token.startswith("{"):
            field, _, value = token[1:-1].partition("==")
            if field not in fields:
                failures.append(f"{where}: {path!r}: filter on {field!r}, not a field of {current}")
            if value.startswith("$") and value[1:] not in layout["globalVariables"]:
                failures.append(f"{where}: {path!r}: variable {value} is not defined")
        else:
            name = token[1:]
            if sequence or name not in fields:
                failures.append(f"{where}: {path!r}: {name!r} is not a field of {current}")
                return
            current, sequence = fields[name]


configured = set(layout["configById"])
in_tree = placed(layout["layout"])
if sorted(in_tree) != sorted(configured):
    failures.append(f"panels placed {sorted(in_tree)} but configured {sorted(configured)}")
paths = 0
for panel, config in layout["configById"].items():
    for entry in config.get("paths", []):
        check_path(entry["value"], panel)
        paths += 1
    if "topicPath" in config:
        check_path(config["topicPath"], panel)
        paths += 1
    for variable in re.findall(r"\$(\w+)", config.get("title", "")):
        if variable not in layout["globalVariables"]:
            failures.append(f"{panel}: its title's ${variable} is not defined")
if failures:
    print("FAILED: " + "\nFAILED: ".join(failures), file=sys.stderr)
    sys.exit(1)
print(f"foxglove layout: {len(configured)} panels, {paths} message paths, all on the advertised channels and fields")
