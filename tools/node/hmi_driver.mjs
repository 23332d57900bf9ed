// What the browser HMI's test, its benchmark and its documentation screenshot share: Debian's
// Chromium driven by playwright-core (never a browser it downloads), WebGL through
// SwiftShader, and `stewartctl serve` started on a free port with the address it prints.
import { spawn } from 'node:child_process';
import crypto from 'node:crypto';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const { chromium } = await import(path.join(here, 'node_modules/playwright-core/index.mjs'));

// A scratch folder with a fresh link key in it (mode 600, as stewartctl asks): `dir`,
// `keyFile`, and `remove()` at the end.
export function scratch(prefix) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), prefix));
  const keyFile = path.join(dir, 'key');
  fs.writeFileSync(keyFile, crypto.randomBytes(32).toString('hex') + '\n', { mode: 0o600 });
  return { dir, keyFile, remove: () => fs.rmSync(dir, { recursive: true, force: true }) };
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// True as soon as fn() is, false after ms; a throwing fn() counts as not yet.
export async function until(fn, ms, step = 100) {
  const end = Date.now() + ms;
  while (Date.now() < end) {
    try { if (await fn()) return true; } catch { /* not yet */ }
    await sleep(step);
  }
  return false;
}

// Headless, software GL. Without --disable-gpu the compositor waits on a GPU process that
// does not exist here, and two tabs drop the page to about one frame a second.
export function launchBrowser(extraArgs = []) {
  return chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
      '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run',
      ...extraArgs],
  });
}

// `stewartctl [global] serve --listen 127.0.0.1:0 [serveArgs]` with --json: resolves `url`
// with the address from its first stdout line; `stderr()` is what it said so far.
export function serve(stewartctl, { global = [], serveArgs = [] } = {}) {
  const args = ['--json', ...global, 'serve', '--listen', '127.0.0.1:0', ...serveArgs];
  const child = spawn(stewartctl, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  let err = '';
  child.stderr.on('data', (d) => { err += d; });
  const url = new Promise((resolve, reject) => {
    let out = '';
    child.stdout.on('data', (d) => {
      out += d;
      if (!out.includes('\n')) return;
      try { resolve(JSON.parse(out.split('\n')[0]).url); } catch (e) { reject(e); }
    });
    child.on('exit', (code) => reject(new Error(`stewartctl serve exited ${code}: ${err}`)));
  });
  const stop = async () => {
    if (child.exitCode !== null) return child.exitCode;
    child.kill('SIGINT');
    return new Promise((r) => child.once('exit', r));
  };
  return { child, url, stop, stderr: () => err };
}

// Arms the platform from a page that has taken control, through the confirmation.
export async function takeControlAndArm(page) {
  await page.click('#btn-control');
  await until(async () => (await page.locator('#b-owner').innerText()) === 'YOU', 3000);
  await page.click('#btn-arm');
  await page.click('#confirm-ok');
  return until(async () => (await page.evaluate(() => window.__hmi.telemetry && window.__hmi.telemetry.mode)) === 'run', 3000);
}

export function percentile(sorted, p) {
  if (sorted.length === 0) return NaN;
  return sorted[Math.min(sorted.length - 1, Math.floor(p * sorted.length))];
}
