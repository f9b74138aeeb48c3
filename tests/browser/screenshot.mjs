// The README's picture of the studio (docs/images/studio.png): shipped neghip, an interval brushed, a gradient
// search's result shown against its start, linked views on with a bin hovered.
// Usage: node tests/browser/screenshot.mjs [OUTPUT]
import path from 'node:path';
import { launchBrowser, openStudio, root, startServer, stopServer, until } from './studio_harness.mjs';

const output = process.argv[2] || path.join(root, 'docs/images/studio.png');
const server = await startServer('data/neghip.nhdr', ['--tf', 'data/neghip.tf.json']);
let browser = null;
try {
  browser = await launchBrowser({ width: 1440, height: 1000 });
  const { page } = await openStudio(browser, server);
  const box = await page.locator('#hist-canvas').boundingBox();
  const xOf = (x) => page.evaluate((v) => { const p = window.vishistStudio.histView.plot(); return p.x0 + v * (p.x1 - p.x0); }, x);
  await page.mouse.move(box.x + (await xOf(0.19)), box.y + 60);
  await page.mouse.down();
  await page.mouse.move(box.x + (await xOf(0.34)), box.y + 60, { steps: 5 });
  await page.mouse.up();
  await page.click('#run');
  await until(page, () => document.body.dataset.search === 'done', undefined, 240000);
  await page.check('#linked');
  await until(page, () => window.vishistStudio.renderView.overlay !== null);
  await page.waitForTimeout(1500);
  const bin = 8;
  const hx = await page.evaluate((b) => { const p = window.vishistStudio.histView.plot(); return p.x0 + ((b + 0.5) / 32) * (p.x1 - p.x0); }, bin);
  await page.mouse.move(box.x + hx, box.y + 90);
  await page.waitForTimeout(300);
  await page.screenshot({ path: output });
  console.log(`wrote ${output}`);
} finally {
  await browser?.close();
  await stopServer(server);
}
