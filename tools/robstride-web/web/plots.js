// SPDX-License-Identifier: Apache-2.0
// What the dashboard's plots can show, how their axes read, and the CSV of what a plot shows.
'use strict';

window.robstridePlots = (() => {
  // The channels a motor plot may show, from each state sample (`key`) or computed from two of them.
  const CHANNELS = [
    { key: 'position', title: 'position', unit: 'rad' },
    { key: 'velocity', title: 'velocity', unit: 'rad/s' },
    { key: 'torque', title: 'torque', unit: 'N·m' },
    { key: 'temperature', title: 'temperature', unit: '°C' },
    { key: 'feedback_age_ms', title: 'feedback age', unit: 'ms' },
    { key: 'clamped_setpoints', title: 'clamped setpoints', unit: 'count' },
    { key: 'sent_position', title: 'position sent', unit: 'rad' },
    { key: 'sent_velocity', title: 'velocity sent', unit: 'rad/s' },
    { key: 'sent_current', title: 'current sent', unit: 'A' },
    { key: 'position_error', title: 'position error (position − sent)', unit: 'rad' },
    { key: 'velocity_error', title: 'velocity error (velocity − sent)', unit: 'rad/s' },
  ];

  // As many decimals as the tick step needs, and never "-0".
  function tickText(value, step) {
    const decimals = Math.min(6, Math.max(0, Math.ceil(-Math.log10(Math.abs(step) || 1))));
    const text = value.toFixed(decimals);
    return Number(text) === 0 ? '0' : text;
  }
  const valueTicks = (u, splits, axis, space, step) => splits.map((v) => (v === null ? '' : tickText(v, step)));

  // Wall-clock ticks, HH:MM:SS, each second once.
  function timeTicks(u, splits) {
    let previous = '';
    return splits.map((t) => {
      const text = new Date(t * 1000).toLocaleTimeString([], { hour12: false });
      const shown = text === previous ? '' : text;
      previous = text;
      return shown;
    });
  }

  // The samples inside the plot's visible time window, one row each: ISO time, then each series.
  function csvOf(chart) {
    const [times, ...series] = chart.data;
    const { min, max } = chart.scales.x;
    const quote = (text) => (/[",\n]/.test(text) ? `"${text.replace(/"/g, '""')}"` : text);
    const rows = [['time', ...chart.series.slice(1).map((s) => quote(String(s.label)))].join(',')];
    for (let i = 0; i < times.length; i += 1) {
      if (times[i] < min || times[i] > max) continue;
      rows.push([new Date(times[i] * 1000).toISOString(),
        ...series.map((s) => (s[i] === null || s[i] === undefined ? '' : String(s[i])))].join(','));
    }
    return `${rows.join('\n')}\n`;
  }

  function download(name, text, type = 'text/csv') {
    const url = URL.createObjectURL(new Blob([text], { type }));
    const link = document.createElement('a');
    link.href = url;
    link.download = name;
    document.body.append(link);
    link.click();
    link.remove();
    setTimeout(() => URL.revokeObjectURL(url), 10000);
  }

  return { CHANNELS, valueTicks, timeTicks, csvOf, download };
})();
