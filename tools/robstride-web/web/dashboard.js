// SPDX-License-Identifier: Apache-2.0
// The robstrided dashboard: one WebSocket to robstride-web (docs/web.md). Messages only update
// data; drawing happens once per animation frame, so a fast state stream costs the page one
// render per frame however many states arrive.
'use strict';

(() => {
  const $ = (id) => document.getElementById(id);
  // Counters the browser test reads; nothing here depends on them.
  const dash = (window.robstrideDashboard = {
    states: 0, renders: 0, frames: 0, connected: false, writes: '?', authorized: false, stale: false,
    estop: 'open', // 'open': E-STOP needs no token (the gateway's default, as at the daemon)
    motors: [], params: {}, lastReply: null,
    lastDump: null, // the newest parameter dump's file text, as Dump to file saved it
    recordings: null, // the newest `recordings` message
    // Loads a dump's text into the table's motor, as Load file does with a file's.
    loadParams: (text, name) => loadParams(text, name),
    jogging: {}, jogReason: {}, // motor -> whether the gateway streams its jog; why it stopped
    // The newest time on the position plot: it grows while the plots move.
    plotEnd: () => (charts['plot-1'] ? charts['plot-1'].data[0].at(-1) ?? null : null),
    // The CSV of what motor plot `slot` (0..3) shows now, as its CSV button downloads it.
    csv: (slot) => robstridePlots.csvOf(charts[`plot-${slot + 1}`]),
    plotTitle: (id) => (charts[id] ? charts[id].root.querySelector('.u-title').textContent : null),
    plotAxes: (id) => (charts[id] ? charts[id].axes.length : 0),
    plotRange: (id) => (charts[id] ? [charts[id].scales.y.min, charts[id].scales.y.max] : null),
    plotHasGap: (id) => (charts[id] ? charts[id].data.slice(1).some((series) => series.includes(null)) : false),
  });

  const { CHANNELS } = robstridePlots;
  // The four motor plots: each shows one channel of every motor, on one axis or one per motor.
  const slots = ['position', 'velocity', 'torque', 'temperature'].map((channel) => ({ channel, ownAxes: false }));
  const GAP_AFTER_S = 1.0; // no sample for this long: drawn as a gap, not a line across it
  const COLOURS = ['#1565c0', '#c62828', '#2e7d32', '#6a1b9a', '#ef6c00', '#00838f', '#5d4037', '#ad1457'];

  let ws = null;
  let nextId = 1;
  const waiting = new Map();
  let motors = [];        // [{bus, name, id, model}] in the daemon's order
  let latest = new Map(); // name -> newest motor state
  let layoutKey = '';
  let times = [];
  let values = {};        // quantity -> [per motor array]
  let buses = [];
  let busTimes = [];
  let busLoad = [];       // per bus array
  let busError = [];
  let dirty = false;
  let busDirty = false;
  let paused = false;
  let windowSeconds = Number($('window-seconds').value);
  const charts = {};
  const zoomed = {};
  let paramsMotor = null;
  const knownValues = new Map(); // motor -> Map(parameter name -> the daemon's known value)
  // Stale: the gateway says the daemon is silent, the gateway is gone, or no fresh state came for
  // STALE_AFTER_MS. The cards grey out, their feedback ages count on from the last fresh sample, a
  // banner says since when, and writes wait for fresh state (the E-STOP stays: harmless, and
  // wanted if the daemon comes back).
  const STALE_AFTER_MS = 1500;
  let lastFreshAt = null;  // Date.now() of the newest fresh state
  let saysStale = false;   // the newest state message's own flag

  // The log's lines by what an operator looks for: faults and stops, refusals, the audit trail.
  const FAULT_KINDS = new Set(['fault', 'timeout', 'offline', 'estop', 'position_limit', 'implausible_feedback',
    'duplicate_id', 'wrong_protocol', 'setup_failed', 'bus']);
  const REFUSAL_KINDS = new Set(['rejected_command', 'rejected_request', 'refused_request']);
  const categoryOf = (kind, refused) => (kind === 'audit' ? 'audit'
    : FAULT_KINDS.has(kind) ? 'faults' : (refused || REFUSAL_KINDS.has(kind) ? 'refusals' : 'other'));

  function log(text, refused, kind = '') {
    const item = document.createElement('li');
    item.dataset.category = categoryOf(kind, refused);
    const time = document.createElement('time');
    time.textContent = new Date().toLocaleTimeString();
    item.append(time, ' ');
    // The audit trail's writer and participant GUIDs are for a later search, not for reading: behind a click.
    const ids = / \((?:identity [^)]*, )?writer [0-9a-f:.x-]+, participant [^)]*\)$/i.exec(text);
    const shown = document.createElement('span');
    shown.textContent = ids ? text.slice(0, ids.index) : text;
    item.append(shown);
    if (ids) {
      const more = document.createElement('details');
      more.className = 'ids';
      more.innerHTML = '<summary>who</summary>';
      more.append(ids[0].trim().replace(/^\(|\)$/g, ''));
      item.append(' ', more);
    }
    if (refused) item.classList.add('refused');
    item.hidden = !shownCategory(item.dataset.category);
    const list = $('log');
    list.prepend(item);
    while (list.children.length > 200) list.lastChild.remove();
  }

  const shownCategory = (category) => {
    const filter = $('log-filter').value;
    return filter === 'all' || filter === category;
  };

  // ---- the connection ----
  // The token goes in the handshake (hex, as a subprotocol): the gateway then counts this page among
  // the clients with the token, whose places others cannot take. The answer comes as an 'auth'.
  function protocols() {
    const token = sessionStorage.getItem('robstride-web-token');
    if (!token) return ['robstride.v1'];
    const hex = Array.from(new TextEncoder().encode(token), (b) => b.toString(16).padStart(2, '0')).join('');
    return ['robstride.v1', `robstride.token.${hex}`];
  }

  function connect() {
    ws = new WebSocket(`ws://${location.host}/ws`, protocols());
    ws.onopen = () => {
      dash.connected = true;
      send({ type: 'subscribe', state_hz: Number($('state-hz').value), events: true, diagnostics: true, parameters: true });
      send({ type: 'recordings' });
      showConnection('connected', 'good');
    };
    ws.onmessage = (event) => handle(JSON.parse(event.data));
    ws.onclose = () => {
      dash.connected = false;
      dash.authorized = false;
      showWrites();
      showConnection('disconnected: retrying', 'bad');
      for (const [, done] of waiting) done({ ok: false, status: 'unreachable', message: 'connection lost' });
      waiting.clear();
      setTimeout(connect, 1000);
    };
  }

  function send(message) {
    if (ws && ws.readyState === WebSocket.OPEN) ws.send(JSON.stringify(message));
  }

  function showConnection(text, kind) {
    const badge = $('connection');
    badge.textContent = text;
    badge.className = `badge ${kind}`;
  }

  function showWrites() {
    const badge = $('writes');
    const unlock = $('unlock');
    if (dash.writes === 'read-only') {
      badge.textContent = 'read-only';
      badge.className = 'badge';
      unlock.hidden = true;
    } else if (dash.authorized && dash.stale) {
      badge.textContent = 'writes held: no fresh state';
      badge.className = 'badge warn';
      unlock.hidden = true;
    } else if (dash.authorized) {
      badge.textContent = 'writes unlocked';
      badge.className = 'badge good';
      unlock.hidden = true;
    } else {
      badge.textContent = 'writes locked';
      badge.className = 'badge warn';
      unlock.hidden = false;
    }
    const allowed = dash.authorized;
    for (const button of document.querySelectorAll('button[data-writes]')) {
      const estop = button.id === 'estop';
      const mayWrite = allowed || (estop && dash.estop === 'open');
      const waitsForState = dash.stale && !estop;
      button.disabled = !mayWrite || waitsForState;
      button.title = !mayWrite ? (dash.writes === 'read-only'
        ? 'robstride-web runs read-only (no --token-file)' : 'unlock writes with the token first')
        : (waitsForState ? 'no fresh state from robstrided: writes wait until it is back' : '');
    }
  }

  function checkStale() {
    const now = Date.now();
    const stale = lastFreshAt !== null && (!dash.connected || saysStale || now - lastFreshAt > STALE_AFTER_MS);
    const banner = $('stale-banner');
    if (stale) {
      const since = new Date(lastFreshAt).toLocaleTimeString();
      banner.textContent = `No fresh state from robstrided since ${since} (${((now - lastFreshAt) / 1000).toFixed(0)} s): ` +
        'the cards show the last it sent; writes wait until it is back. Is it running (systemctl status robstrided)?';
    }
    if (stale !== dash.stale) {
      if (stale && times.length && values[CHANNELS[0].key]) {
        pushGap(Date.now() / 1000);
        dirty = true;
      }
      dash.stale = stale;
      banner.hidden = !stale;
      document.body.classList.toggle('stale', stale);
      showWrites();
    }
    if (stale) updateMotorCards();
  }

  function handle(message) {
    switch (message.type) {
      case 'welcome':
        dash.writes = message.writes;
        dash.estop = message.estop;
        showWrites();
        break;
      case 'state':
        onState(message);
        break;
      case 'event':
        log(`${[message.bus, message.motor, message.kind].filter(Boolean).join(' ')}: ${message.message}`,
          message.kind.startsWith('rejected') || message.kind.startsWith('refused'), message.kind);
        break;
      case 'diagnostics':
        onDiagnostics(message);
        break;
      case 'params':
        showParams(message);
        break;
      case 'recordings':
        showRecordings(message);
        break;
      case 'parameters':
        onKnownParameters(message);
        break;
      case 'reply': {
        dash.lastReply = message;
        const done = waiting.get(message.id);
        waiting.delete(message.id);
        if (done) done(message);
        break;
      }
      case 'jog':
        onJog(message);
        break;
      case 'auth':
        dash.authorized = message.ok;
        if (!message.ok) {
          sessionStorage.removeItem('robstride-web-token');
          log(`unlock refused: ${message.reason}`, true);
        }
        showWrites();
        break;
      case 'error':
        log(`refused: ${message.reason}`, true);
        break;
      default:
        break;
    }
  }

  // ---- state and plots ----
  function onState(message) {
    dash.states += 1;
    saysStale = message.stale;
    if (!message.stale) lastFreshAt = Date.now();
    checkStale();
    showConnection(message.stale ? 'daemon silent (stale state)' : 'connected', message.stale ? 'warn' : 'good');
    const listed = [];
    for (const bus of message.buses) {
      for (const m of bus.motors) listed.push({ bus: bus.bus, name: m.name, id: m.id, model: m.model, state: m });
    }
    const key = listed.map((m) => `${m.bus}/${m.name}/${m.id}`).join(',');
    if (key !== layoutKey) {
      layoutKey = key;
      motors = listed.map(({ bus, name, id, model }) => ({ bus, name, id, model }));
      dash.motors = motors.map((m) => m.name);
      buildMotorCards();
      resetSeries();
      buildCharts();
    }
    for (const m of listed) latest.set(m.name, m.state);
    if (paused) return;
    const now = Date.now() / 1000;
    if (times.length && now - times[times.length - 1] > GAP_AFTER_S) pushGap(times[times.length - 1] + 0.001);
    times.push(now);
    for (const c of CHANNELS) {
      listed.forEach((m, i) => values[c.key][i].push(message.stale || m.state.state === 'offline' ? null : channelValue(c.key, m)));
    }
    dirty = true;
  }

  // One row of nulls: uPlot draws a gap there instead of joining the samples on either side.
  function pushGap(time) {
    times.push(time);
    for (const c of CHANNELS) for (const series of values[c.key]) series.push(null);
  }

  // The daemon's state says what it sent each motor, whoever asked for it (null: nothing).
  const ERRORS = { position_error: ['position', 'sent_position'], velocity_error: ['velocity', 'sent_velocity'] };
  function channelValue(key, m) {
    if (ERRORS[key]) {
      const [measured, sent] = ERRORS[key];
      return m.state[sent] === null || m.state[sent] === undefined ? null : m.state[measured] - m.state[sent];
    }
    return m.state[key] ?? null;
  }

  function onDiagnostics(d) {
    let index = buses.indexOf(d.bus);
    if (index < 0) {
      buses.push(d.bus);
      busTimes = [];
      busLoad = buses.map(() => []);
      busError = buses.map(() => []);
      buildBusCharts();
      index = buses.length - 1;
    }
    if (paused) return;
    // One sample per arrival: a bus's newest load and p99, the others' carried forward.
    busTimes.push(Date.now() / 1000);
    buses.forEach((_, i) => {
      const last = (series, fallback) => (series.length ? series[series.length - 1] : fallback);
      busLoad[i].push(i === index ? d.bus_load * 100 : last(busLoad[i], null));
      busError[i].push(i === index ? d.period_error_ns.p99 / 1000 : last(busError[i], null));
    });
    busDirty = true;
  }

  function resetSeries() {
    times = [];
    values = {};
    for (const c of CHANNELS) values[c.key] = motors.map(() => []);
  }

  function trim(timeArray, arrays) {
    const oldest = Date.now() / 1000 - windowSeconds;
    let drop = 0;
    while (drop < timeArray.length && timeArray[drop] < oldest) drop += 1;
    if (drop > 0) {
      timeArray.splice(0, drop);
      for (const a of arrays) a.splice(0, drop);
    }
  }

  // `ownAxes`: each series on its own scale, its axis in its colour (a ±12 rad sawtooth no longer
  // flattens a ±0.5 rad sine); `range`: a fixed y range (bus load on 0..100 %).
  function chartOptions(title, unit, names, element, { ownAxes = false, range = null } = {}) {
    const scaleOf = (i) => (ownAxes ? `m${i}` : 'y');
    const valueAxis = (scale, i) => ({
      scale, size: 60, values: robstridePlots.valueTicks,
      ...(ownAxes ? { stroke: COLOURS[i % COLOURS.length], side: i % 2 ? 1 : 3, grid: { show: i === 0 } } : {}),
    });
    const scales = { x: { time: true } };
    if (range) scales.y = { range: () => range };
    return {
      title: `${title} (${unit})`,
      width: plotWidth(element),
      height: 200,
      scales,
      series: [{}, ...names.map((name, i) => ({ label: name, stroke: COLOURS[i % COLOURS.length], width: 1.5, scale: scaleOf(i) }))],
      axes: [{ values: robstridePlots.timeTicks }, ...(ownAxes ? names.map((_, i) => valueAxis(scaleOf(i), i)) : [valueAxis('y', 0)])],
      cursor: { drag: { x: true, y: false } },
      hooks: { setSelect: [(u) => { if (u.select.width > 0) zoomed[element.id] = true; }] },
    };
  }

  const plotWidth = (element) => Math.max(element.clientWidth - 10, 200);

  function makeChart(id, title, unit, names, options) {
    const element = $(id);
    if (charts[id]) charts[id].destroy();
    element.textContent = '';
    const chart = new uPlot(chartOptions(title, unit, names, element, options), [[], ...names.map(() => [])], element);
    chart.over.addEventListener('dblclick', () => { zoomed[id] = false; });
    charts[id] = chart;
    return chart;
  }

  // Plots follow their box: a phone's width, a rotated screen, a resized window.
  const resizer = new ResizeObserver((entries) => {
    for (const entry of entries) {
      const chart = charts[entry.target.id];
      if (chart && Math.abs(chart.width - plotWidth(entry.target)) > 1) {
        chart.setSize({ width: plotWidth(entry.target), height: chart.height });
      }
    }
  });
  for (const element of document.querySelectorAll('.plot')) resizer.observe(element);

  const channelOf = (key) => CHANNELS.find((c) => c.key === key);

  function buildChart(index) {
    const c = channelOf(slots[index].channel);
    makeChart(`plot-${index + 1}`, c.title, c.unit, motors.map((m) => m.name), { ownAxes: slots[index].ownAxes });
    dirty = true;
  }

  function buildCharts() {
    slots.forEach((_, i) => buildChart(i));
  }

  function buildBusCharts() {
    makeChart('plot-bus-load', 'bus load', '%', buses, { range: [0, 100] });
    makeChart('plot-period-error', 'period error p99', 'µs', buses);
  }

  // Each plot's own controls: its channel, one axis per motor, and the CSV of its visible window.
  function plotToolbar(box, chartId, onChannel, onAxes) {
    const bar = document.createElement('div');
    bar.className = 'plot-tools';
    if (onChannel) {
      const select = document.createElement('select');
      select.className = 'p-channel';
      for (const c of CHANNELS) select.append(new Option(c.title, c.key));
      select.value = slots[Number(chartId.slice(5)) - 1].channel;
      select.addEventListener('change', () => onChannel(select.value));
      const axes = document.createElement('label');
      axes.innerHTML = '<input type="checkbox" class="p-axes"> an axis per motor';
      axes.querySelector('input').addEventListener('change', (e) => onAxes(e.target.checked));
      bar.append(select, axes);
    }
    bar.append(button('CSV', () => {
      const chart = charts[chartId];
      if (!chart) return;
      const stamp = new Date().toISOString().replace(/[:.]/g, '-');
      const title = chart.root.querySelector('.u-title').textContent;
      robstridePlots.download(`robstrided-${title.replace(/[^a-z0-9]+/gi, '-')}-${stamp}.csv`,
        robstridePlots.csvOf(chart));
    }, false));
    box.prepend(bar);
  }

  slots.forEach((slot, i) => plotToolbar($(`plot-${i + 1}`).parentElement, `plot-${i + 1}`,
    (channel) => { slot.channel = channel; buildChart(i); },
    (own) => { slot.ownAxes = own; buildChart(i); }));
  plotToolbar($('plot-bus-load').parentElement, 'plot-bus-load');
  plotToolbar($('plot-period-error').parentElement, 'plot-period-error');

  function render() {
    dash.frames += 1;
    if (!paused && dirty && values[CHANNELS[0].key]) {
      trim(times, CHANNELS.flatMap((c) => values[c.key]));
      slots.forEach((slot, i) => {
        const chart = charts[`plot-${i + 1}`];
        if (chart) chart.setData([times, ...values[slot.channel]], !zoomed[`plot-${i + 1}`]);
      });
      updateMotorCards();
      dash.renders += 1;
      dirty = false;
    }
    if (!paused && busDirty) {
      trim(busTimes, [...busLoad, ...busError]);
      if (charts['plot-bus-load']) charts['plot-bus-load'].setData([busTimes, ...busLoad], !zoomed['plot-bus-load']);
      if (charts['plot-period-error']) {
        charts['plot-period-error'].setData([busTimes, ...busError], !zoomed['plot-period-error']);
      }
      busDirty = false;
    }
    requestAnimationFrame(render);
  }

  // ---- motor cards ----
  function button(label, onClick, writes) {
    const b = document.createElement('button');
    b.type = 'button';
    b.textContent = label;
    b.addEventListener('click', onClick);
    if (writes) b.dataset.writes = '1';
    return b;
  }

  function buildMotorCards() {
    const container = $('motors');
    container.textContent = '';
    for (const m of motors) {
      const card = document.createElement('article');
      card.className = 'motor';
      card.dataset.motor = m.name;
      card.innerHTML = `<h3><span class="name"></span><span class="where"></span></h3>
        <dl><dt>state</dt><dd class="f-state"></dd><dt>mode</dt><dd class="f-mode"></dd>
        <dt>faults</dt><dd class="f-faults"></dd><dt>feedback age</dt><dd class="f-age"></dd>
        <dt>position</dt><dd class="f-position"></dd><dt>velocity</dt><dd class="f-velocity"></dd>
        <dt>torque</dt><dd class="f-torque"></dd><dt>temperature</dt><dd class="f-temperature"></dd></dl>
        <div class="actions"></div>`;
      card.querySelector('.name').textContent = m.name;
      card.querySelector('.where').textContent = `${m.bus}:${m.id} ${m.model}`;
      const actions = card.querySelector('.actions');
      actions.append(
        button('Enable', () => confirmThen(`Enable ${m.name}? It will hold or move to its setpoint.`,
          () => operate('enable', m.name)), true),
        button('Disable', () => operate('disable', m.name), true),
        button('Clear fault', () => operate('clear_fault', m.name), true),
        button('Zero…', () => confirmThen(`Make where ${m.name} stands now its zero position?`,
          () => operate('zero', m.name, { confirm: true })), true),
        button('Save…', () => confirmThen(`Save ${m.name}'s parameters to its flash?`,
          () => operate('save', m.name)), true),
        button('Parameters', () => send({ type: 'params', motor: m.name }), false),
      );
      card.append(controlPanel(m));
      container.append(card);
    }
    showWrites();
  }

  function updateMotorCards() {
    for (const card of $('motors').children) {
      const s = latest.get(card.dataset.motor);
      if (!s) continue;
      card.className = `motor state-${s.state}`;
      card.querySelector('.f-state').textContent = s.configured ? s.state : `${s.state} (not configured)`;
      card.querySelector('.f-mode').textContent = s.mode;
      const faults = card.querySelector('.f-faults');
      faults.textContent = s.faults.length ? s.faults.join(', ') : (s.warnings.length ? `warn: ${s.warnings.join(', ')}` : 'none');
      faults.className = s.faults.length ? 'f-faults faults' : 'f-faults';
      // Stale: the age the daemon last gave, plus the time since it gave it.
      const since = dash.stale && lastFreshAt !== null ? Date.now() - lastFreshAt : 0;
      card.querySelector('.f-age').textContent = s.feedback_age_ms === null ? 'never'
        : (since > 0 ? `${((s.feedback_age_ms + since) / 1000).toFixed(1)} s (stale)` : `${s.feedback_age_ms.toFixed(1)} ms`);
      card.querySelector('.f-position').textContent = `${s.position.toFixed(3)} rad`;
      card.querySelector('.f-velocity').textContent = `${s.velocity.toFixed(3)} rad/s`;
      card.querySelector('.f-torque').textContent = `${s.torque.toFixed(3)} N·m`;
      card.querySelector('.f-temperature').textContent = `${s.temperature.toFixed(1)} °C`;
      updateControl(card, s);
    }
  }

  // ---- jog: the gateway streams the panel's setpoint while the page keeps it alive ----
  // The page sends its target every KEEP_ALIVE_MS; the gateway stops streaming 200 ms after the
  // last one, when the connection drops, on a disable or an e-stop, and when the motor stops
  // being enabled. The daemon clamps every setpoint to the configured limits; the panel says so.
  const KEEP_ALIVE_MS = 100;
  const JOG = {
    mit: { unit: 'rad', step: 0.1, span: 3.2, field: 'position' },
    position: { unit: 'rad', step: 0.1, span: 3.2, field: 'position' },
    velocity: { unit: 'rad/s', step: 0.5, span: 10, field: 'velocity' },
    current: { unit: 'A', step: 0.2, span: 5, field: 'current' },
  };
  const jogs = new Map(); // motor -> {timer, clampedAtStart}

  function controlPanel(m) {
    const panel = document.createElement('details');
    panel.className = 'control';
    panel.innerHTML = `<summary>Control</summary>
      <div class="row"><label>mode <select class="c-mode">
        <option>mit</option><option>position</option><option>velocity</option><option>current</option></select></label></div>
      <div class="row"><button type="button" class="c-minus">−</button>
        <input class="c-slider" type="range"><input class="c-target" type="number" step="any">
        <span class="c-unit"></span><button type="button" class="c-plus">+</button></div>
      <div class="row c-gains"><label>kp <input class="c-kp" type="number" step="any" min="0" value="20"></label>
        <label>kd <input class="c-kd" type="number" step="any" min="0" value="1"></label></div>
      <div class="row c-buttons"></div>
      <div class="c-status">not streaming</div>`;
    const q = (selector) => panel.querySelector(selector);
    const setTarget = (value) => {
      const spec = JOG[q('.c-mode').value];
      const v = Math.max(-spec.span, Math.min(spec.span, value));
      q('.c-target').value = String(Number(v.toFixed(4)));
      q('.c-slider').value = String(v);
      if (jogs.has(m.name)) sendJog(m.name, panel);
    };
    const shape = () => {
      const spec = JOG[q('.c-mode').value];
      Object.assign(q('.c-slider'), { min: -spec.span, max: spec.span, step: spec.step / 10 });
      q('.c-unit').textContent = spec.unit;
      q('.c-gains').hidden = q('.c-mode').value !== 'mit';
    };
    q('.c-mode').addEventListener('change', () => { shape(); setTarget(startingTarget(m.name, q('.c-mode').value)); });
    q('.c-slider').addEventListener('input', () => setTarget(Number(q('.c-slider').value)));
    q('.c-target').addEventListener('change', () => {
      if (Number.isFinite(Number(q('.c-target').value))) setTarget(Number(q('.c-target').value));
    });
    q('.c-minus').addEventListener('click', () => setTarget(Number(q('.c-target').value) - JOG[q('.c-mode').value].step));
    q('.c-plus').addEventListener('click', () => setTarget(Number(q('.c-target').value) + JOG[q('.c-mode').value].step));
    q('.c-buttons').append(
      button('Set mode', () => operate('set_mode', m.name, { mode: q('.c-mode').value }), true),
      button('Stream', () => startJog(m.name, panel), true),
      button('Stop', () => stopJog(m.name, panel), false),
    );
    panel.addEventListener('toggle', () => {
      if (!panel.open) return;
      const s = latest.get(m.name);
      if (s && JOG[s.mode] && !jogs.has(m.name)) q('.c-mode').value = s.mode;
      shape();
      if (!jogs.has(m.name)) setTarget(startingTarget(m.name, q('.c-mode').value));
    });
    shape();
    return panel;
  }

  // Where a stream starts: where the motor is (position modes), at rest otherwise.
  function startingTarget(motor, mode) {
    const s = latest.get(motor);
    return s && JOG[mode].field === 'position' ? s.position : 0;
  }

  function jogMessage(motor, panel) {
    const q = (selector) => panel.querySelector(selector);
    const mode = q('.c-mode').value;
    const message = { type: 'jog', motor, mode, [JOG[mode].field]: Number(q('.c-target').value) || 0 };
    if (mode === 'mit') Object.assign(message, { kp: Number(q('.c-kp').value) || 0, kd: Number(q('.c-kd').value) || 0 });
    return message;
  }

  function sendJog(motor, panel, start = false) {
    const message = jogMessage(motor, panel);
    const jog = jogs.get(motor);
    if (jog) Object.assign(jog, { target: message[JOG[message.mode].field], mode: message.mode });
    send({ ...message, ...(start ? { start } : {}) });
  }

  function startJog(motor, panel) {
    if (jogs.has(motor)) return;
    const s = latest.get(motor);
    jogs.set(motor, {
      timer: setInterval(() => sendJog(motor, panel), KEEP_ALIVE_MS), clampedAtStart: s ? s.clamped_setpoints : 0,
      target: null, mode: null,
    });
    sendJog(motor, panel, true);
  }

  function stopJog(motor, panel) {
    const jog = jogs.get(motor);
    if (jog) clearInterval(jog.timer);
    jogs.delete(motor);
    send({ type: 'jog_stop', motor });
    if (panel) panel.querySelector('.c-status').textContent = 'not streaming';
  }

  function onJog(message) {
    dash.jogging[message.motor] = message.active;
    if (!message.active) {
      dash.jogReason[message.motor] = message.reason || '';
      const jog = jogs.get(message.motor);
      if (jog) clearInterval(jog.timer);
      jogs.delete(message.motor);
      log(`jog ${message.motor}: ${message.reason || 'stopped'}`, true);
    }
    const card = document.querySelector(`article.motor[data-motor="${CSS.escape(message.motor)}"]`);
    if (card) {
      card.querySelector('.c-status').textContent = message.active
        ? 'streaming from the gateway' : `not streaming: ${message.reason || 'stopped'}`;
    }
  }

  function updateControl(card, s) {
    const jog = jogs.get(card.dataset.motor);
    if (!jog || !dash.jogging[card.dataset.motor]) return;
    const clamped = s.clamped_setpoints - jog.clampedAtStart;
    card.querySelector('.c-status').textContent = clamped > 0
      ? `streaming; clamped to the configured limits (${clamped} setpoints)` : 'streaming from the gateway';
    card.querySelector('.c-status').classList.toggle('clamped', clamped > 0);
  }

  // A page going away stops its streams at once rather than 200 ms later.
  window.addEventListener('pagehide', () => { for (const motor of [...jogs.keys()]) stopJog(motor, null); });
  document.addEventListener('visibilitychange', () => {
    if (document.hidden) for (const motor of [...jogs.keys()]) stopJog(motor, null);
  });

  // ---- operations ----
  function request(op, motor, extra) {
    const id = nextId++;
    return new Promise((resolve) => {
      waiting.set(id, resolve);
      send({ type: 'request', id, op, ...(motor ? { motor } : {}), ...extra });
    });
  }

  async function operate(op, motor, extra = {}) {
    const reply = await request(op, motor, extra);
    log(reply.message, !reply.ok);
    return reply;
  }

  function confirmThen(text, action) {
    const dialog = $('confirm');
    $('confirm-text').textContent = text;
    dialog.returnValue = '';
    dialog.onclose = () => { if (dialog.returnValue === 'ok') action(); };
    dialog.showModal();
  }

  // ---- parameters ----
  function formatRange(p) {
    if (p.allowed.length) return p.allowed.join(', ');
    if (!p.range) return '';
    const lo = p.range.min === null ? '' : p.range.min;
    const hi = p.range.max === null ? '' : p.range.max;
    return `${lo} .. ${hi}`;
  }

  function showParams(message) {
    paramsMotor = message.motor;
    $('params').hidden = false;
    $('params-motor').textContent = message.motor;
    $('params-model').textContent = message.model;
    $('params-backup').hidden = true;
    const body = $('params-body');
    body.textContent = '';
    for (const p of message.params) {
      const row = document.createElement('tr');
      row.dataset.param = p.name;
      row.names = p.value_names || {};
      const hex = `0x${p.index.toString(16).toUpperCase().padStart(4, '0')}`;
      row.innerHTML = '<td></td><td></td><td></td><td></td><td></td><td class="value"></td><td></td>' +
        '<td class="buttons"></td><td class="description"></td>';
      row.children[0].textContent = hex;
      row.children[1].textContent = p.name;
      row.children[2].textContent = p.unit;
      row.children[3].textContent = p.owner ? 'daemon' : p.access;
      row.children[4].textContent = formatRange(p);
      row.children[8].textContent = p.description;
      const valueCell = row.children[5];
      const buttons = row.querySelector('.buttons');
      row.fetch = async () => {
        const reply = await request('param_get', message.motor, { param: p.name });
        valueCell.textContent = reply.ok ? formatNamed(reply.value, row.names) : reply.status;
        if (reply.ok) dash.params[`${message.motor}/${p.name}`] = reply.value;
        if (!reply.ok) log(reply.message, true);
      };
      buttons.append(button('Get', row.fetch, false));
      if (p.owner) {
        // The daemon sets it (run_mode, the refs, canTimeout): a write here would be refused, so none is offered.
        row.classList.add('owned');
        row.children[6].textContent = 'read-only here';
        row.children[6].title = p.owner;
        row.children[3].title = p.owner;
      } else if (p.access === 'rw') {
        row.children[6].append(valueInput(p));
        const input = row.children[6].firstChild;
        const set = (store) => async () => {
          const value = Number(input.value);
          if (input.value === '' || !Number.isFinite(value)) { log(`${p.name}: type a number first`, true); return; }
          const reply = await operate('param_set', message.motor, { param: p.name, value, verify: true, store });
          if (reply.ok) valueCell.textContent = formatNamed(reply.value, row.names);
        };
        buttons.append(button('Set', set(false), true),
          button('Store…', () => confirmThen(`Write ${p.name} = ${input.value} on ${message.motor} and store it to flash?`,
            set(true)), true));
      }
      body.append(row);
    }
    fillKnownValues();
    showWrites();
    $('params').scrollIntoView({ block: 'start' });
  }

  // A number, or for an enum or switch a choice of its named values.
  function valueInput(p) {
    const named = Object.entries(p.value_names || {});
    if (named.length) {
      const select = document.createElement('select');
      select.innerHTML = '<option value="">…</option>';
      for (const [value, name] of named) select.append(new Option(`${value}: ${name}`, value));
      return select;
    }
    const input = document.createElement('input');
    input.type = 'number';
    input.step = 'any';
    return input;
  }

  const formatNamed = (value, names) => {
    const text = formatValue(value);
    return names && names[text] ? `${text} (${names[text]})` : text;
  };

  const formatValue = (value) => String(Number(value.toPrecision(7)));

  // The daemon's known values (read, written or configured): shown until a Get reads anew.
  function onKnownParameters(message) {
    for (const m of message.motors) {
      knownValues.set(m.motor, new Map(m.values.map((v) => [v.name, v.value])));
    }
    fillKnownValues();
  }

  function fillKnownValues() {
    const known = paramsMotor ? knownValues.get(paramsMotor) : null;
    if (!known) return;
    for (const row of $('params-body').children) {
      if (known.has(row.dataset.param)) {
        row.querySelector('td.value').textContent = formatNamed(known.get(row.dataset.param), row.names);
      }
    }
  }

  // One at a time: the gateway serves a few operations per client at once.
  async function getAllParams() {
    const motor = paramsMotor;
    for (const row of [...$('params-body').children]) {
      if (paramsMotor !== motor) return;
      await row.fetch();
    }
  }

  // ---- parameter backups: the files of robstridectl param dump, made and read by the gateway ----
  function showBackup(text, refused) {
    const line = $('params-backup');
    line.hidden = false;
    line.textContent = text;
    line.classList.toggle('refused', refused);
  }

  async function dumpParams() {
    const motor = paramsMotor;
    showBackup(`Reading every parameter of ${motor}…`, false);
    const reply = await request('param_dump', motor);
    log(reply.message, !reply.ok);
    showBackup([reply.message, ...(reply.notes || [])].join('; '), !reply.ok);
    if (reply.file === undefined) return;
    dash.lastDump = reply.file;
    const stamp = new Date().toISOString().replace(/[-:]/g, '').replace(/\..*/, 'Z');
    robstridePlots.download(`${motor}-params-${stamp}.yaml`, reply.file, 'text/yaml');
  }

  // The gateway checks the whole file before the first write; a dump of another model is refused
  // unless asked again with force, after a second confirmation.
  async function loadParams(text, name, force = false) {
    const motor = paramsMotor;
    showBackup(`Writing ${name} into ${motor}…`, false);
    const reply = await operate('param_load', motor, { file: text, force });
    showBackup([reply.message, ...(reply.notes || [])].join('; '), !reply.ok);
    if (!reply.ok && !force && reply.status === 'refused' && reply.message.includes('"force": true')) {
      confirmThen(`${reply.message.replace(/ \(.*loads it anyway\)$/, '')}. Load it anyway?`,
        () => loadParams(text, name, true));
    }
    return reply;
  }

  $('params-dump').dataset.writes = '1';
  $('params-dump').addEventListener('click', dumpParams);
  $('params-load').dataset.writes = '1';
  $('params-load').addEventListener('click', () => { $('params-file').value = ''; $('params-file').click(); });
  $('params-file').addEventListener('change', async (e) => {
    const file = e.target.files[0];
    if (!file) return;
    const text = await file.text();
    confirmThen(`Write the parameters of ${file.name} into ${paramsMotor}? Each is read back; Save… on its card `
      + 'stores them to flash.', () => loadParams(text, file.name));
  });

  // ---- recordings: MCAP files the gateway writes (docs/web.md, "Recordings") ----
  const formatBytes = (n) => (n >= 1048576 ? `${(n / 1048576).toFixed(1)} MiB` : `${(n / 1024).toFixed(1)} KiB`);
  function showRecordings(message) {
    dash.recordings = message;
    $('recordings').hidden = !message.enabled;
    if (!message.enabled) return;
    $('rec-room').textContent = `${formatBytes(message.used_bytes)} of ${formatBytes(message.max_bytes)} used`;
    $('rec-seconds').max = String(message.max_seconds);
    $('rec-now').textContent = message.recording
      ? `recording ${message.recording.name} (${formatBytes(message.recording.bytes)})` : '';
    $('rec-last').textContent = message.last ? `last: ${message.last}` : '';
    const list = $('rec-files');
    list.replaceChildren(...message.files.map((f) => {
      const item = document.createElement('li');
      if (f.recording) {
        item.textContent = `${f.name} (being written)`;
      } else {
        const link = document.createElement('a');
        link.href = `recordings/${encodeURIComponent(f.name)}`;
        link.download = f.name;
        link.textContent = f.name;
        item.append(link, ` ${formatBytes(f.bytes)}`);
      }
      return item;
    }));
  }
  $('rec-start').dataset.writes = '1';
  $('rec-stop').dataset.writes = '1';
  $('rec-start').addEventListener('click', async () => {
    await operate('record_start', null, { seconds: Number($('rec-seconds').value) });
    send({ type: 'recordings' });
  });
  $('rec-stop').addEventListener('click', async () => {
    await operate('record_stop', null);
    send({ type: 'recordings' });
  });
  setInterval(() => { if (dash.connected) send({ type: 'recordings' }); }, 2000);

  // ---- header controls ----
  $('estop').dataset.writes = '1';
  $('estop-release').dataset.writes = '1';
  $('estop').addEventListener('click', () => operate('estop'));
  $('estop-release').addEventListener('click', () => confirmThen(
    'Release the e-stop on every bus? Motors stay disabled until enabled.', () => operate('estop_release')));
  $('pause').addEventListener('click', () => {
    paused = !paused;
    $('pause').textContent = paused ? 'Resume' : 'Pause';
  });
  $('window-seconds').addEventListener('change', (e) => { windowSeconds = Number(e.target.value); });
  $('state-hz').addEventListener('change', (e) => {
    send({ type: 'subscribe', state_hz: Number(e.target.value), events: true, diagnostics: true, parameters: true });
  });
  $('params-close').addEventListener('click', () => { $('params').hidden = true; paramsMotor = null; });
  $('log-filter').addEventListener('change', () => {
    for (const item of $('log').children) item.hidden = !shownCategory(item.dataset.category);
  });
  $('params-get-all').addEventListener('click', getAllParams);
  $('unlock').addEventListener('click', () => {
    const dialog = $('token-dialog');
    $('token-input').value = '';
    dialog.returnValue = '';
    dialog.onclose = () => {
      const token = $('token-input').value.trim();
      if (dialog.returnValue === 'ok' && token) {
        sessionStorage.setItem('robstride-web-token', token);
        send({ type: 'auth', token });
      }
    };
    dialog.showModal();
  });

  connect();
  setInterval(checkStale, 250);
  requestAnimationFrame(render);
})();
