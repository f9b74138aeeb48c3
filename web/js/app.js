// The studio page: a TF editor over the data and visibility histograms, the engine's rendering, goals and search.
import { get, latestWins, post, searchEvents } from './api.js';
import { HistogramView } from './histogram_view.js';
import { RenderView } from './render_view.js';
import { TfEditor } from './tf_editor.js';
import { History, normalise, presets } from './tf_model.js';

const $ = (id) => document.getElementById(id);
const LINKED_SIDE = 96;   // the linked-view grid (rays per side): a CPU pass per view and TF
const RENDER_SIDE = 256;  // the rendering at rest; half while orbiting

const state = {
  meta: null,
  tf: null,
  view: [30, 20],
  orbiting: false,
  interval: null,
  factor: 2,
  goal: null,
  histogram: null,   // the latest /api/histogram answer
  search: null,      // {job, source, start, result, showing: 'A' | 'B'}
  timings: {},
};
let history = null;

function settings(forSearch = false) {
  const s = {
    bins: Number($('bins').value),
    tf_entries: Number($('tf-entries').value),
    step: Number($('step').value),
    ray_spacing: Number($('ray-spacing').value),
    interpolation: $('interpolation').value,
  };
  // The live run cache re-evaluates TFs at a resting view in ~1 ms; an orbiting view takes the full kernel (its
  // cache would be built for a view the mouse is already leaving).
  if (!forSearch) s.run_cache = $('run-cache').checked && !state.orbiting;
  return s;
}

function status() {
  const t = state.timings;
  const parts = [`view (${state.view[0]}, ${state.view[1]})`];
  if (t.histogram !== undefined) parts.push(`histogram ${t.histogram.toFixed(0)} ms (${t.cache})`);
  if (t.render !== undefined) parts.push(`render ${t.render.toFixed(0)} ms${state.orbiting ? ' (orbiting: caches rebuilt as it moves)' : ''}`);
  $('status').textContent = parts.join(' · ');
}

function showError(e) {
  $('error').textContent = e ? String(e.message || e) : '';
}

// ---- live evaluation: histogram, rendering, linked views (each latest-wins, here and on the server) ----

const refreshHistogram = latestWins(async () => {
  const t0 = performance.now();
  const asked = { tf: JSON.parse(JSON.stringify(state.tf)), view: state.view.slice() };
  const res = await post('/api/histogram', { tf: asked.tf, tf_name: 'studio.tf.json', views: [asked.view], settings: settings() });
  if (!res) return;
  state.histogram = await res.json();
  state.histogramOf = asked;  // what the shown histogram was computed for
  state.timings.histogram = performance.now() - t0;
  const cache = res.headers.get('X-Vishist-Run-Cache');
  state.timings.cache = { off: 'full kernel', built: 'run cache built for this view', hit: 'run cache' }[cache] || cache;
  histView.range = state.histogram.volume.range;
  histView.setVisibility(state.histogram.views[0]);
  document.body.dataset.histograms = String(Number(document.body.dataset.histograms || 0) + 1);
  showError(null);
  status();
  updateGoal();
  updateCommand();
});

const refreshRender = latestWins(async () => {
  const side = state.orbiting ? RENDER_SIDE / 2 : RENDER_SIDE;
  const t0 = performance.now();
  const s = settings(true);
  const res = await post('/api/render', { tf: state.tf, view: state.view, size: [side, side],
    settings: { step: s.step, tf_entries: s.tf_entries, interpolation: s.interpolation } });
  if (!res) return;
  await renderView.setImage(await res.blob());
  state.timings.render = performance.now() - t0;
  status();
});

const refreshLinked = latestWins(async () => {
  if (!$('linked').checked) { renderView.overlay = null; renderView.draw(); return; }
  const res = await post('/api/ray_bins', { tf: state.tf, view: state.view, settings: settings(true), size: [LINKED_SIDE, LINKED_SIDE] });
  if (!res) return;
  renderView.overlay = {
    width: Number(res.headers.get('X-Vishist-Width')),
    height: Number(res.headers.get('X-Vishist-Height')),
    bins: Number(res.headers.get('X-Vishist-Bins')),
    data: new Float32Array(await res.arrayBuffer()),
  };
  renderView.draw();
});

function refresh(all = true) {
  refreshHistogram();
  if (all) { refreshRender(); refreshLinked(); }
}

// ---- editing ----

function setTf(tf, commit) {
  state.tf = normalise(tf);
  editor.set(state.tf, !commit);
  if (commit && history.commit(state.tf)) undoButtons();
  refresh();
}

function onEdit(tf, final) {
  if (state.search?.result) dropResult();
  state.tf = tf;
  if (final && history.commit(tf)) undoButtons();
  selectionFields();
  refresh();
}

function undoButtons() {
  $('undo').disabled = !history.canUndo();
  $('redo').disabled = !history.canRedo();
}

function undo() { if (history.canUndo()) { dropResult(); setTf(history.undo(), false); undoButtons(); } }
function redo() { if (history.canRedo()) { dropResult(); setTf(history.redo(), false); undoButtons(); } }

function selectionFields() {
  const [i] = [...editor.selected];
  const has = i !== undefined && i < state.tf.opacity.length;
  for (const id of ['point-x', 'point-a', 'point-color', 'point-delete']) $(id).disabled = !has;
  if (has) {
    const [x, a] = state.tf.opacity[i];
    if (document.activeElement !== $('point-x')) $('point-x').value = x.toFixed(4);
    if (document.activeElement !== $('point-a')) $('point-a').value = a.toFixed(4);
  }
  $('selection').textContent = editor.selected.size ? `${editor.selected.size} selected` : 'click to add a point';
}

function applyPointFields() {
  const [i] = [...editor.selected];
  if (i === undefined) return;
  const x = Number($('point-x').value), a = Number($('point-a').value);
  if (!Number.isFinite(x) || !Number.isFinite(a)) return;
  editor.setPoint(i, x, a);
}

// A colour point at the selected opacity point's x (replacing one at the same x).
function applyPointColor() {
  const [i] = [...editor.selected];
  if (i === undefined) return;
  const x = state.tf.opacity[i][0];
  const hex = $('point-color').value;
  const rgb = [1, 3, 5].map((k) => parseInt(hex.slice(k, k + 2), 16) / 255);
  const tf = JSON.parse(JSON.stringify(state.tf));
  tf.color = tf.color.filter((c) => Math.abs(c[0] - x) > 1e-9);
  tf.color.push([x, ...rgb]);
  tf.color.sort((p, q) => p[0] - q[0]);
  setTf(tf, true);
}

// ---- goals and search ----

async function updateGoal() {
  $('goal-interval').textContent = state.interval
    ? `[${state.interval[0].toFixed(3)}, ${state.interval[1].toFixed(3)}]` : 'brush an interval on the histogram';
  $('factor').value !== `×${state.factor}` && document.activeElement !== $('factor') && ($('factor').value = `×${state.factor}`);
  $('run').disabled = !state.interval || !!state.search?.job;
  if (!state.interval || !state.histogram) { state.goal = null; histView.goal = null; histView.draw(); return; }
  const asked = ++goalRequests;
  try {
    const res = await post('/api/goal', { histogram: state.histogram, interval: state.interval, scale: state.factor });
    const goal = (await res.json()).goal;
    if (asked !== goalRequests) return;  // a later interval or factor was asked for meanwhile: its answer wins
    state.goal = goal;
    histView.goal = state.goal;
    histView.draw();
  } catch (e) { showError(e); }
}
let goalRequests = 0;

function setFactor(f) {
  if (!(f >= 0) || !Number.isFinite(f)) return;
  state.factor = Math.round(f * 1000) / 1000;
  $('factor').value = `×${state.factor}`;
  updateGoal();
  updateCommand();
}

async function runSearch() {
  if (!state.interval) return;
  const start = JSON.parse(JSON.stringify(state.tf));
  const body = { tf: start, view: state.view, settings: settings(true), method: $('method').value,
    interval: state.interval, scale: state.factor, seed: 1 };
  try {
    const { job } = await (await post('/api/optimize', body)).json();
    state.search = { job, start, result: null, showing: 'A' };
    $('run').disabled = true;
    $('cancel').disabled = false;
    $('progress').value = 0;
    $('search-status').textContent = `${body.method}: running`;
    document.body.dataset.search = 'running';
    const events = searchEvents(job);
    events.addEventListener('progress', (e) => {
      const { done, total } = JSON.parse(e.data);
      $('progress').value = total > 0 ? done / total : 0;
      $('search-status').textContent = `${body.method}: ${done} / ${total} evaluations`;
    });
    const finish = (text) => {
      events.close();
      $('cancel').disabled = true;
      state.search.job = null;
      $('search-status').textContent = text;
      updateGoal();
    };
    events.addEventListener('result', (e) => {
      const r = JSON.parse(e.data);
      state.search.result = normalise(r.tf);
      state.search.report = r;
      $('progress').value = 1;
      finish(`${body.method}: distance ${r.start_distance.toPrecision(4)} → ${r.result_distance.toPrecision(4)}, ` +
        `increase ${r.increase_reached === null ? '–' : r.increase_reached.toPrecision(3)} of ${r.increase_asked === null ? '–' : r.increase_asked.toPrecision(3)} asked, ` +
        `${r.evaluations} evaluations, ${r.wall_seconds.toFixed(2)} s` + (r.rows > 1 ? ' (a depth TF: shown by its deepest row)' : ''));
      showAB('B');
      document.body.dataset.search = 'done';
    });
    events.addEventListener('cancelled', () => { finish('search cancelled'); state.search = null; document.body.dataset.search = 'cancelled'; });
    events.addEventListener('error', (e) => {
      if (e.data) { finish('search failed'); showError(JSON.parse(e.data).error); state.search = null; }
    });
  } catch (e) { showError(e); }
}

async function cancelSearch() {
  if (state.search?.job) await post('/api/optimize/cancel', { job: state.search.job });
}

// A/B: the start TF (A) and the search's result (B), compared before accepting one as an undo step.
function showAB(which) {
  const s = state.search;
  if (!s?.result) return;
  s.showing = which;
  state.tf = JSON.parse(JSON.stringify(which === 'B' ? s.result : s.start));
  editor.ghost = which === 'B' ? s.start : s.result;
  editor.set(state.tf);
  $('ab').textContent = which === 'B' ? 'showing B (result): show A' : 'showing A (start): show B';
  for (const id of ['ab', 'accept', 'revert']) $(id).disabled = false;
  refresh();
}

function dropResult() {
  if (!state.search?.result) return;
  state.search = null;
  editor.ghost = null;
  for (const id of ['ab', 'accept', 'revert']) $(id).disabled = true;
  $('ab').textContent = 'A/B';
}

function accept() {
  const s = state.search;
  if (!s?.result) return;
  const result = s.result;
  dropResult();
  setTf(result, true);
}

function revert() {
  const s = state.search;
  if (!s?.result) return;
  const start = s.start;
  dropResult();
  setTf(start, false);
}

// ---- files ----

async function loadFile(file) {
  try {
    const text = await file.text();
    const r = await (await post('/api/tf/import', { text, name: file.name })).json();
    setTf(r.tf, true);
    $('file-status').textContent = `${file.name}: ${r.format}` + (r.warnings.length ? ` (${r.warnings.join('; ')})` : '');
  } catch (e) { showError(e); }
}

const SUFFIX = { vishist: '.tf.json', paraview: '.json', slicer: '.vp', itf: '.itf', tfi: '.tfi' };

async function saveFile() {
  const to = $('save-format').value;
  try {
    const text = await (await post('/api/tf/export', { tf: state.tf, to, name: 'vishist studio' })).text();
    const a = document.createElement('a');
    a.href = URL.createObjectURL(new Blob([text], { type: 'application/octet-stream' }));
    a.download = 'studio' + SUFFIX[to];
    document.body.append(a);
    a.click();
    a.remove();
    $('file-status').textContent = `saved studio${SUFFIX[to]} (${to})`;
  } catch (e) { showError(e); }
}

// ---- linked views: a clicked pixel's ray ----

async function pickRay([u, v]) {
  if (!$('linked').checked) return;
  const pixel = [Math.min(LINKED_SIDE - 1, Math.floor(u * LINKED_SIDE)), Math.min(LINKED_SIDE - 1, Math.floor(v * LINKED_SIDE))];
  try {
    const r = await (await post('/api/ray', { tf: state.tf, view: state.view, settings: settings(true), size: [LINKED_SIDE, LINKED_SIDE], pixel })).json();
    histView.rayBins = r.visibility_sum;
    histView.draw();
    const total = r.visibility_sum.reduce((s, x) => s + x, 0);
    const order = [];
    for (const s of r.samples) if (s[5] > 0 && order[order.length - 1] !== s[2]) order.push(s[2]);
    $('ray-info').textContent = r.samples.length
      ? `ray (${pixel}): ${r.samples.length} samples, opacity ${total.toFixed(3)}; visible bins front to back: ${order.slice(0, 24).join(', ')}`
      : `ray (${pixel}) misses the volume`;
  } catch (e) { showError(e); }
}

// ---- copy as command ----

function updateCommand() {
  if (!state.meta) return;
  const s = settings(true), vol = state.meta.volume.path;
  const q = (t) => (/^[\w./-]+$/.test(t) ? t : `'${t.replace(/'/g, "'\\''")}'`);
  const cli = [
    `# the TF: Save as vishist (studio.tf.json)`,
    `vishist histogram ${q(vol)} --tf studio.tf.json --yaw ${state.view[0]} --pitch ${state.view[1]} ` +
      `--bins ${s.bins} --tf-entries ${s.tf_entries} --step ${s.step} --ray-spacing ${s.ray_spacing} --interpolation ${s.interpolation} --json histogram.json`,
    `vishist render ${q(vol)} --tf studio.tf.json --yaw ${state.view[0]} --pitch ${state.view[1]} --step ${s.step} --size ${RENDER_SIDE} ${RENDER_SIDE} -o render.png`,
  ];
  if (state.interval)
    cli.push(`vishist optimize ${q(vol)} --tf studio.tf.json --yaw ${state.view[0]} --pitch ${state.view[1]} --bins ${s.bins} ` +
      `--interval ${state.interval[0].toFixed(4)} ${state.interval[1].toFixed(4)} --scale ${state.factor} --method ${$('method').value} --metric emd-hat --seed 1 -o result.tf.json`);
  const tf = JSON.stringify({ opacity: state.tf.opacity, color: state.tf.color });
  const py = [
    'import vishist',
    `session = vishist.Session(${JSON.stringify(vol)})`,
    `tf = ${tf}`,
    `h = session.histogram(tf, views=[(${state.view[0]}, ${state.view[1]})], bins=${s.bins}, tf_entries=${s.tf_entries}, ` +
      `step=${s.step}, ray_spacing=${s.ray_spacing}, interpolation=${JSON.stringify(s.interpolation)}${$('run-cache').checked ? ', run_cache=True' : ''})`,
    'print(h.visibility)',
  ];
  if (state.interval)
    py.push(`result = session.optimize(tf, goal=None, interval=(${state.interval[0].toFixed(4)}, ${state.interval[1].toFixed(4)}), ` +
      `scale=${state.factor}, view=(${state.view[0]}, ${state.view[1]}), bins=${s.bins}, method=${JSON.stringify($('method').value)}, metric="emd-hat", seed=1)`);
  $('command-cli').value = cli.join('\n');
  $('command-py').value = py.join('\n');
}

// ---- the page ----

const editor = new TfEditor($('tf-canvas'), onEdit);
editor.onSelect = selectionFields;
const histView = new HistogramView($('hist-canvas'), $('tooltip'),
  (bin) => { renderView.overlayBin = bin; renderView.draw(); },
  (interval) => { state.interval = interval; updateGoal(); updateCommand(); });
const renderView = new RenderView($('render-canvas'),
  (view, final) => {
    state.view = view;
    state.orbiting = !final;
    $('yaw').value = view[0];
    $('pitch').value = view[1];
    refresh();
    updateCommand();
  },
  pickRay);

function isTyping() {
  const t = document.activeElement;
  return t && (t.tagName === 'INPUT' || t.tagName === 'TEXTAREA' || t.tagName === 'SELECT');
}

document.addEventListener('keydown', (e) => {
  const mod = e.ctrlKey || e.metaKey;
  if (mod && e.key.toLowerCase() === 'z' && !isTyping()) { e.preventDefault(); e.shiftKey ? redo() : undo(); return; }
  if (mod && e.key.toLowerCase() === 'y' && !isTyping()) { e.preventDefault(); redo(); return; }
  if (isTyping() || mod) return;
  if (e.key === '+' || e.key === '=') setFactor(state.factor * 1.25);
  if (e.key === '-' || e.key === '_') setFactor(state.factor / 1.25);
});

$('undo').onclick = undo;
$('redo').onclick = redo;
$('point-x').onchange = applyPointFields;
$('point-a').onchange = applyPointFields;
$('point-color').onchange = applyPointColor;
$('point-delete').onclick = () => editor.deleteSelected();
$('alpha-max').onchange = () => { editor.alphaMax = Number($('alpha-max').value); editor.draw(); };
$('data-scale').onchange = () => { histView.dataScale = $('data-scale').value; histView.draw(); };
$('vis-scale').onchange = () => { histView.visScale = $('vis-scale').value; histView.draw(); };
$('factor').onchange = () => setFactor(Number($('factor').value.replace(/^[×x*]/, '')));
$('run').onclick = runSearch;
$('cancel').onclick = cancelSearch;
$('ab').onclick = () => showAB(state.search?.showing === 'B' ? 'A' : 'B');
$('accept').onclick = accept;
$('revert').onclick = revert;
$('load').onchange = (e) => { if (e.target.files[0]) loadFile(e.target.files[0]); e.target.value = ''; };
$('save').onclick = saveFile;
$('linked').onchange = () => refreshLinked();
$('method').onchange = updateCommand;
for (const id of ['bins', 'tf-entries', 'step', 'ray-spacing', 'interpolation', 'run-cache'])
  $(id).onchange = () => { refresh(); updateCommand(); };
for (const id of ['yaw', 'pitch'])
  $(id).onchange = () => {
    state.view = [Number($('yaw').value) || 0, Number($('pitch').value) || 0];
    renderView.view = state.view.slice();
    refresh();
    updateCommand();
  };
$('ring').onclick = async () => {
  $('ring').disabled = true;
  try {
    const s = settings(true);
    const res = await post('/api/ring', { tf: state.tf, settings: s, views: 36, pitch: state.view[1], yaw: state.view[0], figure_size: 600 });
    $('ring-image').src = URL.createObjectURL(await res.blob());
    $('ring-image').hidden = false;
  } catch (e) { showError(e); }
  $('ring').disabled = false;
};
for (const [id, target] of [['copy-cli', 'command-cli'], ['copy-py', 'command-py']])
  $(id).onclick = () => navigator.clipboard.writeText($(target).value).catch(() => $(target).select());

async function start() {
  state.meta = await (await get('/api/state')).json();
  $('volume').textContent = `${state.meta.volume.path} · ${state.meta.volume.dims.join('×')} ${state.meta.volume.type} · ${state.meta.device}`;
  for (const f of state.meta.export_formats) { const o = new Option(f.name, f.name); o.title = f.description; $('save-format').append(o); }
  for (const name of state.meta.interpolations) $('interpolation').append(new Option(name, name));
  const info = await (await get('/api/info?bins=256')).json();
  histView.counts = info.histogram.counts;
  histView.range = info.range;
  presets[`start: ${state.meta.tf_name}`] = state.meta.tf;
  for (const name of Object.keys(presets).reverse()) $('preset').prepend(new Option(name, name));
  $('preset').value = `start: ${state.meta.tf_name}`;
  $('preset').onchange = () => setTf(presets[$('preset').value], true);
  state.tf = normalise(state.meta.tf);
  history = new History(state.tf);
  undoButtons();
  editor.set(state.tf);
  renderView.view = state.view.slice();
  $('yaw').value = state.view[0];
  $('pitch').value = state.view[1];
  selectionFields();
  updateGoal();
  updateCommand();
  refresh();
  document.body.dataset.ready = 'true';
}

// For scripted checks (the browser tests): the page's state and views, read only by them.
window.vishistStudio = { state, editor, histView, renderView, history: () => history };

start().catch(showError);
