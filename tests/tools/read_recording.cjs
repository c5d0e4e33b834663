// SPDX-License-Identifier: Apache-2.0
// Reads a recording of robstridectl record --format mcap with readers independent of robstrided:
// @mcap/core's indexed reader (CRCs checked) and the ROS 2 CDR decoder of
// @foxglove/rosmsg2-serialization, driven by the ros2msg schema the file carries. Prints one JSON
// object: the header, schemas, channels and statistics, how many messages each channel held, and
// every state sample decoded (positions as numbers, times as strings).
// Usage: node read_recording.cjs FILE (NODE_PATH holds the test's node_modules).
'use strict';
const fs = require('fs');
const { McapIndexedReader } = require('@mcap/core');
const { parse } = require('@foxglove/rosmsg');
const { MessageReader } = require('@foxglove/rosmsg2-serialization');

const plain = (value) => JSON.parse(JSON.stringify(value, (k, v) => (typeof v === 'bigint' ? v.toString()
  : (typeof v === 'number' && !Number.isFinite(v) ? String(v) : v))));

async function main() {
  const bytes = fs.readFileSync(process.argv[2]);
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => new Uint8Array(bytes.buffer, bytes.byteOffset + Number(offset), Number(length)),
  };
  const reader = await McapIndexedReader.Initialize({ readable });
  const decoders = new Map();
  const out = {
    profile: reader.header.profile,
    schemas: [...reader.schemasById.values()].map((s) => ({ name: s.name, encoding: s.encoding })),
    channels: [...reader.channelsById.values()].map((c) => ({ id: c.id, topic: c.topic,
      encoding: c.messageEncoding, qos: c.metadata.get('offered_qos_profiles') || '' })),
    statistics: { messageCount: Number(reader.statistics.messageCount),
      channelMessageCounts: Object.fromEntries([...reader.statistics.channelMessageCounts].map(([k, v]) =>
        [reader.channelsById.get(k).topic, Number(v)])) },
    read: {},
    trailing: 0,
    states: [],
    events: [],
    parameters: [],
  };
  for (const [id, channel] of reader.channelsById) {
    const schema = reader.schemasById.get(channel.schemaId);
    decoders.set(id, new MessageReader(parse(Buffer.from(schema.data).toString('utf8'), { ros2: true })));
  }
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    const channel = reader.channelsById.get(m.channelId);
    out.read[channel.topic] = (out.read[channel.topic] || 0) + 1;
    const decoder = decoders.get(m.channelId);
    const sample = decoder.readMessage(m.data);
    if (decoder.lastReadHadTrailingBytes()) out.trailing += 1;
    if (channel.topic.endsWith('/state')) out.states.push(plain(sample));
    if (channel.topic.endsWith('/events')) out.events.push(plain(sample));
    if (channel.topic.endsWith('/parameters')) out.parameters.push(plain(sample));
  }
  process.stdout.write(`${JSON.stringify(out)}\n`);
}

main().catch((e) => {
  process.stderr.write(`read_recording: ${e.stack || e}\n`);
  process.exit(1);
});
