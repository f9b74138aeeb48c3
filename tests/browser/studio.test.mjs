// The studio in Debian's headless Chromium: load, edit -> histogram, brush + goal + search -> TF, undo, save/load,
// orbit and linked views. Each test is one CTest entry (tests/browser/browser_tests.cmake); a bounded run each.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { after, before, test } from 'node:test';
import path from 'node:path';
import { launchBrowser, openStudio, root, startServer, stopServer, until } from './studio_harness.mjs';

let server, browser;
before(async () => {
  server = await startServer('data/neghip.nhdr', ['--tf', 'data/neghip.tf.json']);
  browser = await launchBrowser();
});
after(async () => {
  await browser?.close();
  if (server) await stopServer(server);
});

// A request of the API from the test itself (loopback, the run's token).
async function api(path, body) {
  const res = await fetch(`http://127.0.0.1:${server.port}${path}`, {
    method: 'POST', headers: { 'X-Vishist-Token': server.token, 'Content-Type': 'application/json' }, body: JSON.stringify(body),
  });
  assert.equal(res.status, 200, await res.clone().text());
  return res;
}

const tfOf = (page) => page.evaluate(() => JSON.parse(JSON.stringify(window.vishistStudio.state.tf)));
const histogramCount = (page) => page.evaluate(() => Number(document.body.dataset.histograms));
const visibility = (page) => page.evaluate(() => window.vishistStudio.state.histogram.views[0].visibility);

// The page's histogram is the server's for the page's TF, view and settings (once no request is in flight).
async function assertHistogramMatchesTheServer(page) {
  // Settled: the histogram shown is the one of the TF and view shown.
  await until(page, () => {
    const s = window.vishistStudio.state;
    return s.histogramOf && JSON.stringify(s.histogramOf) === JSON.stringify({ tf: s.tf, view: s.view });
  });
  const { tf, view, settings, shown } = await page.evaluate(() => {
    const s = window.vishistStudio.state;
    return { tf: s.histogramOf.tf, view: s.histogramOf.view, settings: s.histogram.settings, shown: s.histogram.views[0] };
  });
  const answer = await (await api('/api/histogram', { tf, views: [view], settings: { bins: settings.bins, step: settings.step,
    ray_spacing: settings.ray_spacing, tf_entries: settings.tf_entries, interpolation: settings.interpolation, run_cache: true } })).json();
  assert.deepEqual(shown.count, answer.views[0].count);
  // The run cache equals the full kernel to 1e-12 of the view's largest bin (docs/semantics.md, "run cache"): the
  // page's answer may come from either, as the view's cache was being built or after.
  const scale = Math.max(...answer.views[0].visibility);
  shown.visibility.forEach((v, b) => assert.ok(Math.abs(v - answer.views[0].visibility[b]) <= 1e-12 * scale, `bin ${b}: ${v} vs ${answer.views[0].visibility[b]}`));
}

test('load', async () => {
  const { page, errors } = await openStudio(browser, server);
  assert.match(await page.textContent('#volume'), /data\/neghip\.nhdr · 66×66×66 uint8/);
  assert.match(await page.textContent('#status'), /histogram \d+ ms/);
  const tf = await tfOf(page);
  assert.deepEqual(tf.opacity, JSON.parse(readFileSync(path.join(root, 'data/neghip.tf.json'), 'utf8')).opacity);
  // The rendering arrived: the canvas has lit pixels.
  await until(page, () => window.vishistStudio.renderView.image !== null);
  const lit = await page.evaluate(() => {
    const c = document.getElementById('render-canvas');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] + d[i + 1] + d[i + 2] > 60) n++;
    return n;
  });
  assert.ok(lit > 1000, `only ${lit} lit pixels`);
  const counts = await page.evaluate(() => window.vishistStudio.histView.counts.length);
  assert.equal(counts, 256);
  await assertHistogramMatchesTheServer(page);
  assert.deepEqual(errors, []);
  await page.close();
});

test('edit_updates_histogram', async () => {
  const { page, errors } = await openStudio(browser, server);
  const before = await visibility(page), n0 = await histogramCount(page), tf0 = await tfOf(page);
  // Click on an empty spot of the editor: a point at x = 0.3, alpha = 0.8.
  const box = await page.locator('#tf-canvas').boundingBox();
  const [px, py] = await page.evaluate(() => window.vishistStudio.editor.toPixel([0.3, 0.8]));
  await page.mouse.click(box.x + px, box.y + py);
  await until(page, (n) => Number(document.body.dataset.histograms) > n, n0);
  await page.waitForTimeout(500);
  const tf1 = await tfOf(page);
  assert.equal(tf1.opacity.length, tf0.opacity.length + 1);
  const added = tf1.opacity.find((p) => Math.abs(p[0] - 0.3) < 0.01);
  assert.ok(added && Math.abs(added[1] - 0.8) < 0.01, JSON.stringify(tf1.opacity));
  const after = await visibility(page);
  assert.notDeepEqual(after, before);
  assert.ok(await page.evaluate(() => window.vishistStudio.histView.previous !== null), 'the previous TF is ghosted');
  // Exact values typed into the fields.
  await page.fill('#point-x', '0.3125');
  await page.fill('#point-a', '0.4375');
  await page.press('#point-a', 'Enter');
  await page.locator('#point-x').dispatchEvent('change');
  await until(page, () => window.vishistStudio.state.tf.opacity.some((p) => p[0] === 0.3125 && p[1] === 0.4375));
  // Arrow keys nudge the selection by 0.01 (Shift: 0.001).
  await page.locator('#tf-canvas').focus();
  await page.keyboard.press('ArrowUp');
  await until(page, () => window.vishistStudio.state.tf.opacity.some((p) => p[0] === 0.3125 && Math.abs(p[1] - 0.4475) < 1e-12));
  await assertHistogramMatchesTheServer(page);
  assert.deepEqual(errors, []);
  await page.close();
});

test('brush_goal_search', async () => {
  const { page, errors } = await openStudio(browser, server);
  const start = await tfOf(page);
  const box = await page.locator('#hist-canvas').boundingBox();
  const xOf = async (x) => box.x + (await page.evaluate((v) => { const p = window.vishistStudio.histView.plot(); return p.x0 + v * (p.x1 - p.x0); }, x));
  await page.mouse.move(await xOf(0.2), box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(await xOf(0.3), box.y + box.height / 2, { steps: 4 });
  await page.mouse.move(await xOf(0.4), box.y + box.height / 2, { steps: 4 });
  await page.mouse.up();
  const interval = await page.evaluate(() => window.vishistStudio.state.interval);
  assert.ok(Math.abs(interval[0] - 0.2) < 0.01 && Math.abs(interval[1] - 0.4) < 0.01, JSON.stringify(interval));
  await page.locator('body').press('+');  // the factor: 2 -> 2.5
  // The goal drawn becomes 2.5 M on the bins the interval meets, M elsewhere (docs/semantics.md, Goals).
  await until(page, (iv) => {
    const s = window.vishistStudio.state, g = window.vishistStudio.histView.goal;
    if (s.factor !== 2.5 || !g) return false;
    const m = s.histogram.views[0].visibility, bins = m.length;
    return g.every((v, b) => {
      const inside = b / bins <= iv[1] && ((b + 1) / bins > iv[0] || b === bins - 1);
      return v === (inside ? 2.5 * m[b] : m[b]);
    });
  }, interval, 20000);
  await page.selectOption('#method', 'gradient');
  await page.click('#run');
  await until(page, () => document.body.dataset.search === 'done', undefined, 240000);
  const result = await tfOf(page);
  assert.notDeepEqual(result.opacity, start.opacity);
  assert.match(await page.textContent('#search-status'), /distance .* → /);
  // A/B: A shows the start again, B the result.
  await page.click('#ab');
  assert.deepEqual((await tfOf(page)).opacity, start.opacity);
  await page.click('#ab');
  assert.deepEqual((await tfOf(page)).opacity, result.opacity);
  await page.click('#accept');
  assert.deepEqual((await tfOf(page)).opacity, result.opacity);
  // Accepting is one undo step.
  await page.locator('body').press('Control+z');
  assert.deepEqual((await tfOf(page)).opacity, start.opacity);
  await page.locator('body').press('Control+Shift+z');
  assert.deepEqual((await tfOf(page)).opacity, result.opacity);
  await assertHistogramMatchesTheServer(page);
  assert.deepEqual(errors, []);
  await page.close();
});

test('undo_redo', async () => {
  const { page, errors } = await openStudio(browser, server);
  const tf0 = await tfOf(page);
  const box = await page.locator('#tf-canvas').boundingBox();
  const at = async (pt) => { const [x, y] = await page.evaluate((p) => window.vishistStudio.editor.toPixel(p), pt); return [box.x + x, box.y + y]; };
  // Add a point, then drag it: two undo steps (a drag is one).
  const [ax, ay] = await at([0.15, 0.5]);
  await page.mouse.click(ax, ay);
  const tf1 = await tfOf(page);
  await page.mouse.move(ax, ay);
  await page.mouse.down();
  const [bx, by] = await at([0.18, 0.7]);
  await page.mouse.move(bx, by, { steps: 6 });
  await page.mouse.up();
  const tf2 = await tfOf(page);
  assert.notDeepEqual(tf2, tf1);
  await page.locator('body').press('Control+z');
  assert.deepEqual(await tfOf(page), tf1);
  await page.locator('body').press('Control+z');
  assert.deepEqual(await tfOf(page), tf0);
  assert.ok(await page.isDisabled('#undo'));
  await page.locator('body').press('Control+Shift+z');
  assert.deepEqual(await tfOf(page), tf1);
  await page.click('#redo');
  assert.deepEqual(await tfOf(page), tf2);
  // Delete removes the selected point (one more step), undo brings it back.
  await page.locator('#tf-canvas').focus();
  await page.keyboard.press('Delete');
  assert.equal((await tfOf(page)).opacity.length, tf2.opacity.length - 1);
  await page.click('#undo');
  assert.deepEqual(await tfOf(page), tf2);
  await assertHistogramMatchesTheServer(page);
  assert.deepEqual(errors, []);
  await page.close();
});

test('save_load_round_trip', async () => {
  const { page, errors } = await openStudio(browser, server);
  await page.selectOption('#preset', 'two peaks');
  const tf = await tfOf(page);
  for (const format of ['vishist', 'paraview', 'slicer', 'itf', 'tfi']) {
    await page.selectOption('#save-format', format);
    const [download] = await Promise.all([page.waitForEvent('download'), page.click('#save')]);
    const file = await download.path();
    const text = readFileSync(file, 'utf8');
    // The file is what the API (and `vishist tf convert`) writes for this TF.
    const expected = await (await api('/api/tf/export', { tf, to: format, name: 'vishist studio' })).text();
    assert.equal(text, expected, format);
    // Load it back: the same opacity points (Voreen keeps 8-bit opacities).
    await page.selectOption('#preset', 'ramp');
    await page.setInputFiles('#load', { name: download.suggestedFilename(), mimeType: 'application/octet-stream', buffer: Buffer.from(text) });
    await until(page, (n) => window.vishistStudio.state.tf.opacity.length >= n, tf.opacity.length);
    const back = await tfOf(page);
    for (const [x, a] of tf.opacity)
      assert.ok(back.opacity.some(([bx, ba]) => Math.abs(bx - x) < 1e-6 && Math.abs(ba - a) < (format === 'tfi' ? 3e-3 : 1e-9)),
        `${format}: (${x}, ${a}) not in ${JSON.stringify(back.opacity)}`);
    assert.match(await page.textContent('#file-status'), new RegExp(download.suggestedFilename().replace('.', '\\.')));
  }
  assert.deepEqual(errors, []);
  await page.close();
});

test('orbit_and_linked_views', async () => {
  const { page, errors } = await openStudio(browser, server);
  const box = await page.locator('#render-canvas').boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 - 60, box.y + box.height / 2 + 20, { steps: 5 });
  assert.ok(await page.evaluate(() => window.vishistStudio.state.orbiting));
  await page.mouse.up();
  const view = await page.evaluate(() => window.vishistStudio.state.view);
  assert.deepEqual(view, [60, 30]);
  await until(page, () => /run cache (built|hit)|run cache$/.test(document.getElementById('status').textContent) &&
    window.vishistStudio.state.histogram.views[0].yaw === 60);
  assert.equal(await page.inputValue('#yaw'), '60');
  await assertHistogramMatchesTheServer(page);
  // Linked views: the per-pixel bin image arrives; hovering a bin overlays it; a click lists the bins along the ray.
  await page.check('#linked');
  await until(page, () => window.vishistStudio.renderView.overlay !== null);
  const hist = await page.locator('#hist-canvas').boundingBox();
  const peak = await page.evaluate(() => { const v = window.vishistStudio.state.histogram.views[0].visibility; return v.indexOf(Math.max(...v)); });
  const hx = await page.evaluate((b) => { const p = window.vishistStudio.histView.plot(); return p.x0 + ((b + 0.5) / 32) * (p.x1 - p.x0); }, peak);
  await page.mouse.move(hist.x + hx, hist.y + hist.height / 2);
  assert.equal(await page.evaluate(() => window.vishistStudio.renderView.overlayBin), peak);
  assert.match(await page.textContent('#tooltip'), new RegExp(`bin ${peak}: values`));
  await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
  await until(page, () => /visible bins front to back|misses the volume/.test(document.getElementById('ray-info').textContent));
  assert.ok(await page.evaluate(() => window.vishistStudio.histView.rayBins !== null));
  // The ring figure on demand.
  await page.click('#ring');
  await until(page, () => !document.getElementById('ring-image').hidden && document.getElementById('ring-image').complete &&
    document.getElementById('ring-image').naturalWidth > 0, undefined, 120000);
  // Copy as command names the view and the volume.
  assert.match(await page.inputValue('#command-cli'), /vishist histogram data\/neghip\.nhdr --tf studio\.tf\.json --yaw 60 --pitch 30/);
  assert.match(await page.inputValue('#command-py'), /session\.histogram\(tf, views=\[\(60, 30\)\]/);
  assert.deepEqual(errors, []);
  await page.close();
});
