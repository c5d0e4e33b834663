// SPDX-License-Identifier: Apache-2.0
// Reads an MCAP file with @mcap/core's indexed reader (independent of the project's writer) and
// prints what it found as one JSON object: the summary's schemas, channels and statistics, every
// message in order of log time, and whether each chunk's CRC and the data section's matched.
// Usage: node read_mcap.cjs FILE (NODE_PATH holds the test's node_modules).
'use strict';
const fs = require('fs');
const { McapIndexedReader, McapStreamReader } = require('@mcap/core');

async function main() {
  const file = process.argv[2];
  const bytes = fs.readFileSync(file);
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => new Uint8Array(bytes.buffer, bytes.byteOffset + Number(offset), Number(length)),
  };
  const reader = await McapIndexedReader.Initialize({ readable });
  const out = {
    profile: reader.header.profile,
    library: reader.header.library,
    schemas: [...reader.schemasById.values()].map((s) => ({ id: s.id, name: s.name, encoding: s.encoding,
      data: Buffer.from(s.data).toString('utf8') })),
    channels: [...reader.channelsById.values()].map((c) => ({ id: c.id, topic: c.topic, schemaId: c.schemaId,
      messageEncoding: c.messageEncoding, metadata: Object.fromEntries(c.metadata) })),
    statistics: reader.statistics ? { messageCount: Number(reader.statistics.messageCount),
      chunkCount: reader.statistics.chunkCount,
      channelMessageCounts: Object.fromEntries([...reader.statistics.channelMessageCounts].map(([k, v]) =>
        [k, Number(v)])) } : null,
    chunks: reader.chunkIndexes.length,
    messages: [],
  };
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    out.messages.push({ channelId: m.channelId, sequence: m.sequence, logTime: Number(m.logTime),
      publishTime: Number(m.publishTime), data: Buffer.from(m.data).toString('base64') });
  }
  // The whole file once more from the start, as a reader without the index sees it: every
  // record in order, the chunks' and the data section's CRCs checked.
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(bytes);
  let records = 0;
  for (let r; (r = stream.nextRecord()); ) records += 1;
  out.streamRecords = records;
  out.streamDone = stream.done();
  process.stdout.write(`${JSON.stringify(out)}\n`);
}

main().catch((e) => {
  process.stderr.write(`read_mcap: ${e.stack || e}\n`);
  process.exit(1);
});
