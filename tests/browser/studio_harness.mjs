// Starts `vishist serve` on a free port and Debian's headless Chromium (playwright-core, no browser download),
// for the browser tests and the screenshot script (docs/studio.md).
import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

export const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
export const vishist = process.env.VISHIST_BINARY || path.join(root, 'build/vishist');
export const chromiumPath = process.env.VISHIST_CHROMIUM || '/usr/bin/chromium';

// `vishist serve VOLUME --port 0 --no-browser`; resolves once it printed its URL.
export function startServer(volume = 'data/neghip.nhdr', extra = []) {
  return new Promise((resolve, reject) => {
    const child = spawn(vishist, ['serve', volume, '--port', '0', '--no-browser', ...extra], { cwd: root, stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '', err = '';
    const timer = setTimeout(() => { child.kill('SIGTERM'); reject(new Error(`vishist serve printed no URL in 60 s: ${err}`)); }, 60000);
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/^(http:\/\/127\.0\.0\.1:(\d+)\/\?token=([0-9a-f]+))$/m);
      if (m) { clearTimeout(timer); resolve({ child, url: m[1], port: Number(m[2]), token: m[3], stderr: () => err }); }
    });
    child.stderr.on('data', (d) => { err += d; });
    child.on('exit', (code) => { clearTimeout(timer); reject(new Error(`vishist serve exited ${code}: ${err}`)); });
  });
}

export async function stopServer(server) {
  if (server.child.exitCode !== null) return;
  const exited = new Promise((r) => server.child.once('exit', r));
  server.child.kill('SIGTERM');
  await exited;
}

// Chromium from Debian, headless, a fresh profile (--user-data-dir, which playwright passes for a persistent
// context), nothing that reaches the network.
export async function launchBrowser(viewport = { width: 1400, height: 950 }) {
  const profile = mkdtempSync(path.join(tmpdir(), 'vishist-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: chromiumPath,
    headless: true,
    viewport,
    acceptDownloads: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  return { context, close: async () => { await context.close(); rmSync(profile, { recursive: true, force: true }); } };
}

// The page of `server`, loaded and ready (its first histogram drawn).
export async function openStudio(browser, server) {
  const page = await browser.context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  await page.goto(server.url);
  await until(page, () => document.body.dataset.ready === 'true' && Number(document.body.dataset.histograms || 0) > 0);
  return { page, errors };
}

// Polls `predicate` in the page until it is truthy (page.waitForFunction evaluates strings, which the page's
// Content-Security-Policy forbids); resolves to its value, rejects after `timeout` ms.
export async function until(page, predicate, arg, timeout = 60000) {
  const t0 = Date.now();
  for (;;) {
    const value = await page.evaluate(predicate, arg);
    if (value) return value;
    if (Date.now() - t0 > timeout) throw new Error(`timed out after ${timeout} ms waiting for ${predicate}`);
    await new Promise((r) => setTimeout(r, 50));
  }
}
