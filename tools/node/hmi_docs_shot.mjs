// The README's picture of the browser HMI (make docs-hmi): `stewartctl serve --twin` in
// headless Chromium, taken control of, armed, and 7 s into the step scenario, so that the
// view, the charts and the pose table all show motion.
//
//   node hmi_docs_shot.mjs STEWARTCTL OUT.png
import { launchBrowser, scratch, serve, sleep, until, takeControlAndArm } from './hmi_driver.mjs';

const [stewartctl, out] = process.argv.slice(2);
if (!stewartctl || !out) {
  console.error('usage: node hmi_docs_shot.mjs STEWARTCTL OUT.png');
  process.exit(2);
}
const tmp = scratch('hmi-docs-');
const server = serve(stewartctl, { global: ['--key', tmp.keyFile, '--twin'], serveArgs: ['--recordings', tmp.dir] });
const browser = await launchBrowser();
let status = 0;
try {
  const page = await (await browser.newContext({ viewport: { width: 1600, height: 1000 } })).newPage();
  await page.goto(await server.url);
  if (!await until(async () => (await page.locator('#b-state').innerText()).endsWith('live'), 15000)) throw new Error('not live');
  if (!await takeControlAndArm(page)) throw new Error('could not arm the twin');
  await page.click('[data-scenario=step]');
  await sleep(7000);
  await page.screenshot({ path: out });
  console.log(`hmi_docs_shot: wrote ${out}`);
} catch (e) {
  console.error(`hmi_docs_shot: ${e.stack || e}`);
  status = 1;
}
await browser.close();
await server.stop();
tmp.remove();
process.exit(status);
