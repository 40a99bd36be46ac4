// The time plots (uPlot): error, per-stage time per frame (stacked), tracked points and planes.
// Every x axis is seconds since the run's first pose, so the plots line up with each other.
import uPlot from 'uplot';

const STAGES = [
  ['tracking', '#4e79a7'], ['propagation', '#59a14f'], ['update', '#f28e2b'],
  ['planes', '#b07aa1'], ['drift', '#e15759'], ['marginalization', '#9c755f'],
];

function none(el, text) {
  const d = document.createElement('div');
  d.className = 'none';
  d.textContent = text;
  el.appendChild(d);
}

function make(el, opts, data) {
  const width = () => Math.max(300, el.clientWidth);
  const plot = new uPlot({ width: width(), height: 260, ...opts }, data, el);
  new ResizeObserver(() => plot.setSize({ width: width(), height: 260 })).observe(el);
  return plot;
}

const xAxis = { label: 'time [s]' };

export function errorPlot(el, error) {
  if (!error) { none(el, 'No ground truth given (pgdvio report --gt FILE), so no error to plot.'); return 0; }
  make(el, {
    scales: { x: { time: false }, m: {}, deg: {} },
    axes: [xAxis, { scale: 'm', label: 'position error [m]' },
      { scale: 'deg', side: 1, label: 'rotation error [deg]', grid: { show: false } }],
    series: [{ label: 't [s]' },
      { label: 'position [m]', scale: 'm', stroke: '#e6550d', width: 1.5 },
      { label: 'rotation [deg]', scale: 'deg', stroke: '#756bb1', width: 1.2 }],
  }, [error.t, error.translation_m, error.rotation_deg]);
  return error.translation_m.filter((v) => v !== null).length;
}

/// Stacked: each stage is drawn on top of the ones before it; the legend shows its own time.
export function timingPlot(el, frames) {
  if (!frames) { none(el, 'This run wrote no timings.txt (pgdvio run writes it since the report exists).'); return 0; }
  const present = STAGES.filter(([name]) => frames[name] && frames[name].some((v) => v > 0));
  const n = frames.t.length;
  const stacked = [];
  let acc = new Array(n).fill(0);
  for (const [name] of present) {
    acc = acc.map((v, i) => v + frames[name][i]);
    stacked.push(acc);
  }
  const series = [{ label: 't [s]' }];
  const bands = [];
  present.forEach(([name, color], k) => {
    series.push({ label: name, stroke: color, fill: color + '99', width: 1,
      value: (u, v, si, i) => (i == null ? '' : frames[name][i].toFixed(2) + ' ms') });
    if (k > 0) bands.push({ series: [k + 1, k], fill: color + '99' });
  });
  series.push({ label: 'total (wall)', stroke: '#222', width: 1,
    value: (u, v) => (v == null ? '' : v.toFixed(2) + ' ms') });
  // The first stage fills down to zero; later ones only down to the stage below (bands).
  series.slice(2, -1).forEach((s) => { s.fill = undefined; });
  make(el, {
    scales: { x: { time: false } },
    axes: [xAxis, { label: 'ms per frame' }],
    series, bands,
  }, [frames.t, ...stacked, frames.total]);
  return n;
}

export function trackingPlot(el, frames) {
  if (!frames) { none(el, 'This run wrote no timings.txt.'); return 0; }
  make(el, {
    scales: { x: { time: false }, n: {}, planes: {} },
    axes: [xAxis, { scale: 'n', label: 'points' },
      { scale: 'planes', side: 1, label: 'planes', grid: { show: false } }],
    series: [{ label: 't [s]' },
      { label: 'tracked points', scale: 'n', stroke: '#4e79a7', width: 1 },
      { label: 'SLAM points', scale: 'n', stroke: '#59a14f', width: 1 },
      { label: 'planes in state', scale: 'planes', stroke: '#b07aa1', width: 1.5 }],
  }, [frames.t, frames.tracked_points, frames.slam_points, frames.planes_in_state]);
  return frames.t.length;
}
