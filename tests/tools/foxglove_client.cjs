// SPDX-License-Identifier: Apache-2.0
// A Foxglove WebSocket client independent of robstrided (@foxglove/ws-protocol's FoxgloveClient on
// the ws package, the ROS 2 CDR decoder of @foxglove/rosmsg2-serialization driven by the schemas
// the server advertises) against robstride-web: the channels advertised, subscriptions to each,
// samples decoded, an unsubscribe that holds, the refusals (client publishing, an unknown channel,
// an id in use, a message past the size limit), the Origin rule, the per-address client limit, and
// the warning while the daemon is stopped (SIGSTOP), taken away when it goes on (SIGCONT).
// Prints one JSON object: what it saw, for the shell test to compare with robstridectl.
// Usage: node foxglove_client.cjs WS_URL TOPIC_ROOT CLIENTS_PER_ADDRESS DAEMON_PID
// (NODE_PATH: the tests' node_modules).
'use strict';
const { FoxgloveClient } = require('@foxglove/ws-protocol');
const { parse } = require('@foxglove/rosmsg');
const { MessageReader } = require('@foxglove/rosmsg2-serialization');
const WebSocket = require('ws');

const [url, topicRoot, perAddressText, daemonPidText] = process.argv.slice(2);
const perAddress = Number(perAddressText);
const daemonPid = Number(daemonPidText);
const WAIT_MS = 60000;  // only a failing run waits this long
const failures = [];
const check = (ok, what) => { if (!ok) failures.push(what); };
const plain = (value) => JSON.parse(JSON.stringify(value, (k, v) => (typeof v === 'bigint' ? v.toString()
  : (typeof v === 'number' && !Number.isFinite(v) ? String(v) : v))));

// Resolves when `condition()` holds, checked at each event; rejects after WAIT_MS saying `what`.
function until(emitter, events, condition, what) {
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`not within ${WAIT_MS / 1000} s: ${what}`)), WAIT_MS);
    const look = () => {
      if (!condition()) return;
      clearTimeout(timer);
      for (const e of events) emitter.off(e, look);
      resolve();
    };
    for (const e of events) emitter.on(e, look);
    look();
  });
}

// A connection that is refused at the handshake: resolves with the HTTP status.
function refusedStatus(options) {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL], options);
    ws.on('unexpected-response', (req, res) => { resolve(res.statusCode); req.destroy(); });
    ws.on('open', () => { ws.close(); reject(new Error(`a connection with ${JSON.stringify(options)} was accepted`)); });
    ws.on('error', () => {});
  });
}

// A session: the raw socket, the Foxglove client on it, and everything it received.
function open(options = {}) {
  const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL], options);
  const client = new FoxgloveClient({ ws });
  const seen = { serverInfo: null, channels: [], statuses: [], removed: [], messages: [], closed: null };
  client.on('serverInfo', (info) => { seen.serverInfo = info; });
  client.on('advertise', (channels) => { seen.channels.push(...channels); });
  client.on('status', (status) => { seen.statuses.push(status); });
  client.on('removeStatus', (event) => { seen.removed.push(...event.statusIds); });
  client.on('message', (m) => { seen.messages.push(m); });
  client.on('close', (event) => { seen.closed = { code: event.code, reason: event.reason }; });
  client.on('error', () => {});
  return { ws, client, seen };
}

const events = ['serverInfo', 'advertise', 'status', 'removeStatus', 'message', 'close'];

// A session that the server accepts: opened again while it refuses for want of places (503),
// which sessions just closed free once the server has ended them.
async function openAccepted(options = {}) {
  const deadline = Date.now() + WAIT_MS;
  for (;;) {
    const m = open(options);
    const outcome = await new Promise((resolve) => {
      m.ws.on('unexpected-response', (req, res) => { resolve(res.statusCode); req.destroy(); });
      m.client.on('serverInfo', () => resolve('accepted'));
      m.client.on('close', () => resolve('closed'));
    });
    if (outcome === 'accepted') return m;
    if (outcome !== 503 || Date.now() > deadline) throw new Error(`a session with ${JSON.stringify(options)}: ${outcome}`);
    await new Promise((resolve) => { setTimeout(resolve, 100); });
  }
}

async function main() {
  const out = {};
  const s = await openAccepted();
  const on = (what, condition) => until(s.client, events, condition, what);
  await on('serverInfo and the advertised channels', () => s.seen.serverInfo && s.seen.channels.length >= 4);

  // The clients without the token from one address: this one and perAddress - 1 more; the next is refused.
  const more = [];
  for (let i = 1; i < perAddress; i += 1) more.push(await openAccepted());
  out.over_limit_status = await refusedStatus({});
  for (const m of more) m.ws.close();
  check(s.ws.protocol === 'foxglove.websocket.v1', `subprotocol chosen: ${s.ws.protocol}`);
  check(Array.isArray(s.seen.serverInfo.capabilities) && s.seen.serverInfo.capabilities.length === 0,
    `capabilities (none: read-only): ${JSON.stringify(s.seen.serverInfo.capabilities)}`);
  out.channels = s.seen.channels.map((c) => ({ id: c.id, topic: c.topic, encoding: c.encoding,
    schemaName: c.schemaName, schemaEncoding: c.schemaEncoding }));
  const byTopic = new Map(s.seen.channels.map((c) => [c.topic, c]));
  const decoders = new Map(s.seen.channels.map((c) => [c.id, new MessageReader(parse(c.schema, { ros2: true }))]));
  const channelOf = new Map();
  for (const name of ['state', 'events', 'diagnostics', 'parameters']) {
    const channel = byTopic.get(topicRoot + name);
    check(channel, `no channel ${topicRoot}${name}: ${[...byTopic.keys()]}`);
    if (channel) channelOf.set(channel.id, name);
  }
  if (failures.length) throw new Error(failures.join('; '));

  const subscriptionOf = new Map();  // subscription id -> topic name
  for (const [channelId, name] of channelOf) subscriptionOf.set(s.client.subscribe(channelId), name);
  const decoded = (name) => s.seen.messages.filter((m) => subscriptionOf.get(m.subscriptionId) === name);
  await on('20 state samples, diagnostics and parameters',
    () => decoded('state').length >= 20 && decoded('diagnostics').length >= 1 && decoded('parameters').length >= 1);
  const decode = (m) => {
    const channelId = [...channelOf].find(([, n]) => n === subscriptionOf.get(m.subscriptionId))[0];
    const decoder = decoders.get(channelId);
    const sample = decoder.readMessage(new Uint8Array(m.data.buffer, m.data.byteOffset, m.data.byteLength));
    return plain(sample);
  };
  const states = decoded('state').map(decode);
  out.states = states.length;
  out.last_state = states[states.length - 1];
  out.state_stamps_rise = decoded('state').every((m, i, all) => i === 0 || m.timestamp >= all[i - 1].timestamp);
  out.diagnostics = decoded('diagnostics').map(decode).slice(-1)[0];
  out.parameters = decoded('parameters').map(decode).slice(-1)[0];
  out.events = decoded('events').map(decode).map((e) => e.kind);

  // The refusals each come back as an error status, and nothing else changes.
  const statusCount = () => s.seen.statuses.length;
  const refusal = async (send, what) => {
    const before = statusCount();
    send();
    await on(`a status answering ${what}`, () => statusCount() > before);
    return s.seen.statuses[before];
  };
  const publish = await refusal(() => s.client.advertise({ topic: '/cmd', encoding: 'json', schemaName: 'x' }),
    'a client advertise');
  check(publish.level === 2 && /client publishing is not offered/.test(publish.message), `advertise: ${JSON.stringify(publish)}`);
  const unknown = await refusal(() => s.ws.send(JSON.stringify({ op: 'subscribe', subscriptions: [{ id: 90, channelId: 99 }] })),
    'a subscription to channel 99');
  check(unknown.level === 2 && /channel/.test(unknown.message), `unknown channel: ${JSON.stringify(unknown)}`);
  const stateSubscription = [...subscriptionOf].find(([, n]) => n === 'state')[0];
  const reused = await refusal(() => s.ws.send(JSON.stringify({ op: 'subscribe',
    subscriptions: [{ id: stateSubscription, channelId: [...channelOf].find(([, n]) => n === 'events')[0] }] })),
  'a subscription id in use');
  check(reused.level === 2 && /in use/.test(reused.message), `id in use: ${JSON.stringify(reused)}`);
  const setParameters = await refusal(() => s.ws.send(JSON.stringify({ op: 'setParameters', parameters: [] })),
    'setParameters');
  check(setParameters.level === 2 && /nothing was read or written/.test(setParameters.message),
    `setParameters: ${JSON.stringify(setParameters)}`);

  // Unsubscribed from state: once a later status has come back, no state sample follows, while the
  // diagnostics go on (two more of them, about two seconds).
  s.client.unsubscribe(stateSubscription);
  await refusal(() => s.ws.send(JSON.stringify({ op: 'nothing' })), 'a marker after the unsubscribe');
  const statesAtMarker = decoded('state').length;
  const diagnosticsAtMarker = decoded('diagnostics').length;
  await on('two more diagnostics after the unsubscribe', () => decoded('diagnostics').length >= diagnosticsAtMarker + 2);
  check(decoded('state').length === statesAtMarker,
    `${decoded('state').length - statesAtMarker} state samples after the unsubscribe was answered`);

  // The Origin rule: another site's page may not, the one --foxglove-origin names may.
  out.foreign_origin_status = await refusedStatus({ origin: 'https://evil.example' });
  const listed = await openAccepted({ origin: 'https://app.foxglove.dev' });
  listed.ws.close();
  await until(listed.client, events, () => listed.seen.closed, 'that session closed');

  // A message past the 16 KiB limit closes the session (1009).
  const big = await openAccepted();
  big.ws.send(JSON.stringify({ op: 'subscribe', subscriptions: [], pad: 'x'.repeat(20000) }));
  await until(big.client, events, () => big.seen.closed, 'the oversized message closing its session');
  out.oversized_close = big.seen.closed.code;
  // The daemon stopped: a warning with the id "robstrided" (its state writer's 1 s lease lapses);
  // going on, the warning is removed. The daemon always goes on, whatever happens here.
  const warned = () => s.seen.statuses.find((st) => st.id === 'robstrided');
  check(!warned(), `a daemon warning while it ran: ${JSON.stringify(warned())}`);
  process.kill(daemonPid, 'SIGSTOP');
  try {
    await on('the warning of a stopped daemon', () => warned());
  } finally {
    process.kill(daemonPid, 'SIGCONT');
  }
  out.daemon_warning = warned();
  await on('the warning removed once the daemon goes on', () => s.seen.removed.includes('robstrided'));
  s.ws.close();
  out.failures = failures;
  process.stdout.write(`${JSON.stringify(out)}\n`);
}

main().then(() => process.exit(0)).catch((e) => {
  process.stderr.write(`foxglove_client: ${e.stack || e}\n`);
  process.exit(1);
});
