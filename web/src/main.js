// Entry of the report page: reads the embedded data and builds the view, the plots and the tables.
// When done, <body data-status="ready"> carries what was drawn and how long it took, for tests.
import { View3D, COLORS } from './view3d.js';
import { errorPlot, timingPlot, trackingPlot } from './plots.js';
import { summaryTable, configText } from './tables.js';

function toolbar(view, el) {
  const reset = document.createElement('button');
  reset.textContent = 'reset view';
  reset.addEventListener('click', () => view.resetView());
  el.appendChild(reset);
  for (const name of Object.keys(view.layers)) {
    const label = document.createElement('label');
    const box = document.createElement('input');
    box.type = 'checkbox';
    box.checked = view.layers[name].visible;
    box.addEventListener('change', () => view.setVisible(name, box.checked));
    label.append(box, ' ' + name);
    el.appendChild(label);
  }
}

function legend(view, el) {
  const items = [['estimate', COLORS.est], ['ground truth', COLORS.gt]];
  if (view.view.drift && view.view.drift.length > 0) items.push(['drift detection, matched planes', COLORS.drift]);
  if (view.planeCounts.ghosts > 0) items.push(['merged (ghost) planes', COLORS.ghost]);
  for (const [text, color] of items) {
    if (text === 'ground truth' && !view.view.gt) continue;
    const s = document.createElement('span');
    s.className = 'swatch';
    s.style.background = color;
    el.append(s, text);
  }
  const pc = view.planeCounts;
  el.append(` · ${pc.planes + pc.ceiling} planes` + (pc.ceiling > 0 ? ` (${pc.ceiling} ceiling, hidden at first)` : ''));
}

function main() {
  const started = performance.now();  // the page parsed and the bundle evaluated
  const data = JSON.parse(document.getElementById('pgdvio-data').textContent);
  const v = data.view;
  if (location.hash === '#3d') document.body.classList.add('only-3d');
  document.getElementById('title').textContent = 'pgdvio report: ' + data.title;
  document.getElementById('view-frame').textContent = '(frame: ' + v.frame + ')';
  summaryTable(document.getElementById('summary'), data.summary);
  configText(document.getElementById('config'), data.config, data.warnings);
  const parsed = performance.now();
  const view = new View3D(document.getElementById('view3d'), v);
  const viewDrawn = performance.now();
  toolbar(view, document.getElementById('view-toolbar'));
  legend(view, document.getElementById('view-legend'));
  const b = document.body.dataset;
  b.errorPoints = errorPlot(document.getElementById('plot-error'), v.error);
  b.timingPoints = timingPlot(document.getElementById('plot-timing'), v.frames);
  b.trackingPoints = trackingPlot(document.getElementById('plot-tracking'), v.frames);
  const d = v.decimation;
  document.getElementById('footer').textContent =
    `${d.poses} poses (${d.poses_drawn} drawn), ${d.frames} frames (${d.frames_plotted} plotted per series).`;
  b.pathPoints = d.poses_drawn;
  b.planes = v.planes.length;
  b.readyMs = Math.round(performance.now());
  // Where the time went, ms since navigation start: script start, data parsed, view drawn.
  b.timesMs = [started, parsed, viewDrawn].map(Math.round).join(' ');
  b.errors = window.pgdvioErrors.length;
  b.status = 'ready';
}

try {
  main();
} catch (e) {
  window.pgdvioShowError('report failed: ' + (e && e.stack ? e.stack : e));
  document.body.dataset.status = 'failed';
}
