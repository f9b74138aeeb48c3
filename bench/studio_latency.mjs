// Edit latency of `vishist serve` measured from the client (docs/studio.md, "Speed"): starts the server on a volume
// (default engine, 256x256x128), then times POST /api/histogram for a sequence of TF edits at one view, default
// settings, through the live run cache (the page's default) and through the full kernel; and a rendering.
// Usage: node bench/studio_latency.mjs [VOLUME] [EDITS]   (loopback only; every loop is bounded)
import { spawn } from 'node:child_process';
import { cpus, loadavg } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const volume = process.argv[2] || path.join(root, '../shared/data/engine/engine.nhdr');
const edits = Number(process.argv[3] || 100);
const binary = process.env.VISHIST_BINARY || path.join(root, 'build/vishist');

function start() {
  return new Promise((resolve, reject) => {
    const child = spawn(binary, ['serve', volume, '--port', '0', '--no-browser'], { stdio: ['ignore', 'pipe', 'inherit'] });
    let out = '';
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/127\.0\.0\.1:(\d+)\/\?token=([0-9a-f]+)/);
      if (m) resolve({ child, port: Number(m[1]), token: m[2] });
    });
    child.on('exit', (code) => reject(new Error(`vishist serve exited ${code}`)));
  });
}

const quantile = (xs, q) => { const s = [...xs].sort((a, b) => a - b); return s[Math.min(s.length - 1, Math.floor(q * s.length))]; };
const summary = (xs) => `median ${quantile(xs, 0.5).toFixed(1)} ms, p90 ${quantile(xs, 0.9).toFixed(1)} ms, ` +
  `min ${Math.min(...xs).toFixed(1)} ms, max ${Math.max(...xs).toFixed(1)} ms (n = ${xs.length})`;

const server = await start();
const url = (p) => `http://127.0.0.1:${server.port}${p}`;
async function request(p, body) {
  const t0 = performance.now();
  const res = await fetch(url(p), { method: 'POST', headers: { 'X-Vishist-Token': server.token, 'Content-Type': 'application/json' }, body: JSON.stringify(body) });
  const bytes = await res.arrayBuffer();
  if (res.status !== 200) throw new Error(`${p}: HTTP ${res.status} ${Buffer.from(bytes).toString()}`);
  return { ms: performance.now() - t0, compute: Number(res.headers.get('X-Vishist-Compute-Ms')), cache: res.headers.get('X-Vishist-Run-Cache') };
}
// The i-th edit: one control point of a bump moved, as a drag would.
const tf = (i) => ({ opacity: [[0, 0], [0.3, 0], [0.45 + 0.002 * (i % 50), 0.2 + 0.006 * (i % 100)], [0.6, 0], [0.8, 0.7], [1, 0.9]] });
const view = [[30, 20]];
try {
  console.log(`vishist serve ${volume}; ${edits} edits at view (30, 20), default settings, from a client on loopback`);
  console.log(`machine: ${cpus()[0].model}, ${cpus().length} cores, load average ${loadavg().map((x) => x.toFixed(2)).join(' ')}`);
  for (const [label, runCache] of [['live run cache', true], ['full kernel', false]]) {
    const first = await request('/api/histogram', { tf: tf(0), views: view, settings: { run_cache: runCache } });
    const times = [], computes = [];
    const n = runCache ? edits : Math.max(10, Math.floor(edits / 5));
    for (let i = 1; i <= n; i++) {
      const r = await request('/api/histogram', { tf: tf(i), views: view, settings: { run_cache: runCache } });
      times.push(r.ms);
      computes.push(r.compute);
    }
    console.log(`${label}: first ${first.ms.toFixed(1)} ms (${first.cache}); edits: ${summary(times)}; of which compute: median ${quantile(computes, 0.5).toFixed(1)} ms`);
  }
  const renders = [];
  for (let i = 0; i < 10; i++) renders.push((await request('/api/render', { tf: tf(i), view: view[0], size: [256, 256] })).ms);
  console.log(`render 256x256 (the page's at rest): ${summary(renders)}`);
  console.log(`load average after: ${loadavg().map((x) => x.toFixed(2)).join(' ')}`);
} finally {
  server.child.kill('SIGTERM');
}
