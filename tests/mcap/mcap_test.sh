#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The MCAP writer's sample file through an independent reader (@mcap/core): the schemas, channels,
# statistics and every message as written, the chunks indexed, every CRC valid.
# Without node or the npm packages it skips (exit 77) unless ROBSTRIDE_REQUIRE_NODE=1.
set -euo pipefail
writer=$1 node_modules=$2 here=$3
source "$here/../node/need_node.sh"
need_node "$node_modules"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$writer" "$work/sample.mcap"
NODE_PATH=$node_modules node "$here/read_mcap.cjs" "$work/sample.mcap" >"$work/read.json"
/usr/bin/python3 "$here/check_sample.py" "$work/read.json"
