// The browser HMI as an operator uses it: Debian's Chromium (headless, WebGL through
// SwiftShader) driven by playwright-core, against `stewartctl serve --twin`. It loads the
// page, sees the banner go live, takes control, sees an injected fault named with its
// meaning and clears it, arms through the confirmation, runs the step and sees the view,
// the pose table and the charts follow the twin, disarms with Space, streams a trajectory
// file, goes home from the pose fields, runs the calibration wizard and discards its result, edits a parameter and restores it from a backup file,
// records and replays; a second tab watches and cannot command; a stopped twin makes the
// page say the data is stale and grey its controls; without WebGL the page says so.
// Screenshots of each state go to OUT_DIR, and each is checked not to be blank.
//
//   node hmi_browser.mjs STEWARTCTL OUT_DIR      prints "hmi browser: N passed, M failed"
import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '../..');
const { launchBrowser, scratch, serve: startServe, sleep, until } = await import(path.join(root, 'tools/node/hmi_driver.mjs'));

const [stewartctl, outDir] = process.argv.slice(2);
if (!stewartctl || !outDir) {
  console.error('usage: node hmi_browser.mjs STEWARTCTL OUT_DIR');
  process.exit(2);
}
fs.mkdirSync(outDir, { recursive: true });
const work = scratch('hmi-');
const tmp = work.dir, keyFile = work.keyFile;
const recDir = path.join(tmp, 'recordings');

let passed = 0, failed = 0;
const failures = [];
function check(ok, what) {
  if (ok) passed++; else { failed++; failures.push(what); }
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  return ok;
}

// stewartctl serve --twin on a free port, with this test's key and recordings folder.
const serve = (extra, twinArgs) => startServe(stewartctl, {
  global: ['--key', keyFile, '--twin', '--twin-args', twinArgs], serveArgs: ['--recordings', recDir, ...extra] });

// The twin under this stewartctl: its pid, to stop and continue it.
function twinPid(parent) {
  const out = execFileSync('pgrep', ['-P', String(parent), '-f', 'stewart_sim']).toString().trim().split('\n');
  return Number(out[0]);
}

// The pixels of a canvas (WebGL drawn with preserveDrawingBuffer, or uPlot's 2D): the
// variance of their luminance, 0 for a blank one.
async function canvasVariance(page, selector) {
  return page.evaluate((sel) => {
    const src = document.querySelector(sel);
    if (!src || src.width === 0) return 0;
    const c = document.createElement('canvas');
    c.width = src.width; c.height = src.height;
    const g = c.getContext('2d');
    g.drawImage(src, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    let s = 0, s2 = 0, n = 0;
    for (let i = 0; i < d.length; i += 16) {
      const y = 0.2126 * d[i] + 0.7152 * d[i + 1] + 0.0722 * d[i + 2];
      s += y; s2 += y * y; n++;
    }
    return s2 / n - (s / n) ** 2;
  }, selector);
}

async function shot(page, name, what) {
  const file = path.join(outDir, `hmi-${name}.png`);
  await page.screenshot({ path: file });
  const view = await canvasVariance(page, '#view-canvas');
  const chart = await canvasVariance(page, '.chart canvas');
  check(view > 20 && chart > 20, `screenshot ${name} (${what}): 3D view variance ${view.toFixed(0)}, charts ${chart.toFixed(0)}, not blank`);
}

const text = (page, sel) => page.locator(sel).innerText();
const hmi = (page, expr) => page.evaluate(expr);
const mode = (page) => hmi(page, () => window.__hmi.telemetry && window.__hmi.telemetry.mode);

const browser = await launchBrowser();

// Pot 3 (channel 2) reads open for half a second, 9 s after the twin's boot.
// Pots 20 codes and 0.5 % of span off nominal: enough for a calibration to change something,
// little enough that the step before it runs on a platform that is where it thinks it is.
const s = serve([], '--pot-error 20,0.005 --faults open_pot:2@9+0.5');
let url;
try {
  url = await s.url;
  check(/^http:\/\/127\.0\.0\.1:\d+\/$/.test(url), `serve prints its address (${url})`);
  const ctx = await browser.newContext({ viewport: { width: 1600, height: 1400 }, acceptDownloads: true });
  const page = await ctx.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(url);

  // ---- live --------------------------------------------------------------------------------
  check(await until(async () => (await text(page, '#b-state')).endsWith('live'), 10000), 'the banner goes live');
  check(await until(async () => (await hmi(page, () => window.__hmi.stats.telemetry)) > 50, 5000), 'telemetry reaches the page');
  check(await page.locator('#btn-arm').isDisabled(), 'not in control: Arm is disabled');
  check((await text(page, '#b-owner')) === 'nobody', 'in control: nobody');
  await shot(page, 'live', 'live, idle, nobody in control');

  // A second tab watches; it cannot command while the first is in control.
  const watcher = await ctx.newPage();
  await watcher.goto(url);
  await until(async () => (await text(watcher, '#b-state')).endsWith('live'), 10000);
  await page.click('#btn-control');
  check(await until(async () => (await text(page, '#b-owner')) === 'YOU', 3000), 'take control: the page says YOU');
  check(await until(async () => (await text(watcher, '#b-owner')).startsWith('tab '), 3000), 'the other tab sees who is in control');
  const refused = await watcher.evaluate(() => window.__hmi.link.request('arm', { confirmed: true }));
  check(!refused.ok && refused.text.includes('is in control'), `a watching tab's arm is refused (${refused.text})`);
  check(await watcher.locator('#btn-arm').isDisabled(), 'the watching tab greys Arm');

  // ---- an injected fault --------------------------------------------------------------------
  check(await until(async () => !(await page.locator('#faults').isHidden()), 20000), 'the injected fault appears');
  const faults = await text(page, '#faults-list');
  check(faults.includes('pot_open_2') && faults.includes('broken wiper'), `it is named with its meaning (${faults.split('\n')[0]})`);
  check((await text(page, '#b-mode')).startsWith('FAULT'), 'the mode shows FAULT');
  await shot(page, 'fault', 'pot_open_2 latched');
  await sleep(700);  // the pot reads again
  await page.click('#btn-clear');
  check(await until(async () => page.locator('#faults').isHidden(), 5000), 'clear faults: the fault goes') || console.log(await text(page, '#log'));
  check(await until(async () => (await mode(page)) === 'idle', 20000), 'and the platform is IDLE') || console.log(await mode(page), await text(page, '#log'));

  // ---- arm, step, Space ---------------------------------------------------------------------
  await page.click('#btn-arm');
  check(await page.locator('#confirm').isVisible(), 'arm asks for confirmation first');
  await page.click('#confirm button[value=cancel]');
  await sleep(300);
  check((await mode(page)) === 'idle', 'cancel: not armed');
  await page.click('#btn-arm');
  await page.click('#confirm-ok');
  check(await until(async () => (await mode(page)) === 'run', 3000), 'arm confirmed: RUN');
  const before = await hmi(page, () => window.__hmi.telemetry.reference.slice());
  await page.click('[data-scenario=step]');
  check(await until(async () => (await hmi(page, () => window.__hmi.telemetry.scenario)) === 'step', 3000), 'the step runs');
  await sleep(6000);  // the step's first rise and its settling
  const now = await hmi(page, () => ({ ref: window.__hmi.telemetry.reference, pose: window.__hmi.telemetry.pose }));
  const rise = now.ref[2] - before[2];
  check(rise > 0.05, `the reference rose to the step's height (${(rise * 1e3).toFixed(1)} mm)`);
  check(Math.abs(now.pose[2] - now.ref[2]) < 0.01, `and the platform followed it (${((now.pose[2] - now.ref[2]) * 1e3).toFixed(1)} mm off)`);
  const shown = await page.locator('#pose-table tbody tr:first-child td').allInnerTexts();
  const zShown = Number(shown[2]);
  const zNow = (await hmi(page, () => window.__hmi.telemetry.pose[2])) * 1e3;
  check(Math.abs(zShown - zNow) < 5, `the pose table follows the estimate (z ${zShown} mm shown, ${zNow.toFixed(1)} mm now)`);
  const points = await page.evaluate(() => document.querySelectorAll('.chart')[0].querySelector('canvas') !== null);
  check(points, 'the charts are drawn');
  const v1 = await canvasVariance(page, '#view-canvas');
  await shot(page, 'step', 'armed, the step scenario running');
  await page.keyboard.press('Space');
  check(await until(async () => (await mode(page)) === 'idle', 3000), 'Space disarms');
  check(await until(async () => (await text(page, '#log')).includes('disarm (Space key): ack'), 3000), 'the event log says so') || console.log(await text(page, '#log'));
  check(v1 > 20, `the 3D view is drawn while running (variance ${v1.toFixed(0)})`);

  // ---- calibration wizard -------------------------------------------------------------------
  await page.click('[data-panel=calibrate]');
  check(await page.locator('#btn-cal-start').isDisabled(), 'calibration: Start waits for the checklist');
  for (const c of await page.locator('.cal-check').all()) await c.check();
  // The step left the platform 80 mm up: the calibration starts from anywhere (it ends at home).
  check(await until(async () => page.locator('#btn-cal-start').isEnabled(), 3000),
    'with the checklist ticked, Start is enabled, 80 mm above home too');
  await shot(page, 'checklist', 'the calibration checklist ticked, 80 mm above home, Start enabled');

  // ---- goto home, from the Operate panel's fields ---------------------------------------------
  await page.click('[data-panel=operate]');
  await page.click('#btn-arm');
  await page.click('#confirm-ok');
  check(await until(async () => (await mode(page)) === 'run', 3000), 'armed again');
  // A trajectory file from the page, streamed by stewartctl as `stewartctl stream` streams it.
  await page.setInputFiles('#traj-file', path.join(here, 'data/circle.csv'));
  await page.click('#btn-stream');
  check(await until(async () => /^streaming circle\.csv: [0-9.]+ of 8\.0 s/.test(await text(page, '#stream-state')), 3000),
    `a trajectory file streams, with its progress (${await text(page, '#stream-state')})`);
  check(await until(async () => (await hmi(page, () => window.__hmi.telemetry.scenario)) === 'stream', 1000), 'the platform follows the stream');
  check(await until(async () => /stream circle\.csv: done, [1-9][0-9]* points/.test(await text(page, '#log')), 25000),
    'and the stream ends, every point taken');
  check(await until(async () => /^circle\.csv: streamed [0-9.]+ of 8\.0 s, [1-9]\d* points, then ended$/.test(await text(page, '#stream-state')), 3000),
    `the stream's line says how far it went (${await text(page, '#stream-state')})`);
  await page.click('#btn-goto-home');
  await page.fill('#goto-time', '6');
  check(await until(async () => page.locator('#btn-goto').isEnabled(), 3000),
    `the home pose is checked against the workspace before Go is enabled (${await text(page, '#goto-check')})`);
  await page.click('#btn-goto', { timeout: 3000 });
  check(await until(async () => (await text(page, '#goto-check')).startsWith('going to'), 3000),
    `goto home is sent (${await text(page, '#goto-check')})`);
  const homeZ = await hmi(page, () => window.__hmi.hello.geometry.home[2]);
  check(await until(async () => Math.abs((await hmi(page, () => window.__hmi.telemetry.pose[2])) - homeZ) < 0.002, 15000),
    'and the platform comes down to home (within 2 mm)');
  await page.click('#btn-disarm');
  check(await until(async () => (await mode(page)) === 'idle', 3000), 'the DISARM button disarms');
  await page.click('[data-panel=calibrate]');
  check(await until(async () => page.locator('#btn-cal-start').isEnabled(), 3000),
    'at home, with the checklist ticked, Start is enabled');
  await page.click('#btn-cal-start');
  check(await until(async () => (await text(page, '#cal-steps')).length > 0 && (await mode(page)) === 'calibrate', 3000), 'calibration starts');
  let sawPhase = false;
  await until(async () => { sawPhase = sawPhase || (await page.locator('#cal-steps li.now').count()) > 0; return sawPhase; }, 5000);
  check(sawPhase, 'each phase is shown as it happens');
  await shot(page, 'calibrating', 'the calibration wizard, a phase running');
  check(await until(async () => page.locator('#cal-result').isVisible(), 90000, 250), 'the result is shown');
  const rows = await page.locator('#cal-rows tr').count();
  const summary = await text(page, '#cal-summary');
  check(rows === 6 && summary.includes('Every leg passed'), `a result per leg, passed (${rows} rows)`);
  await shot(page, 'calibrated', 'the calibration result, waiting for save or discard');
  await page.click('#btn-cal-discard');
  check(await until(async () => /discarded: [1-9]\d* parameters put back/.test(await text(page, '#cal-summary')), 5000),
    `discard puts the previous values back (${await text(page, '#cal-summary')})`);

  // ---- parameters ---------------------------------------------------------------------------
  await page.click('[data-panel=params]');
  check(await until(async () => (await page.locator('#params-rows tr').count()) > 20, 5000), 'the parameter table is read');
  const dl = page.waitForEvent('download');
  await page.click('#btn-params-backup');
  const backupFile = path.join(tmp, 'backup.json');
  await (await dl).saveAs(backupFile);
  const backup = JSON.parse(fs.readFileSync(backupFile, 'utf8'));
  check(backup.format === 'stewart-params' && Object.keys(backup.params).length > 20, 'backup downloads the table as JSON');
  const name = 'tracking_error_limit_m';
  const input = page.locator(`#params-rows input[data-name=${name}]`);
  const old = Number(await input.inputValue());
  await input.fill(String(old * 1.5));
  await input.press('Enter');
  check(await until(async () => (await page.locator('#params-rows tr.modified td.name', { hasText: name }).count()) === 1, 3000),
    `edit ${name}: marked modified`);
  await input.fill('1e9');
  await input.press('Enter');
  check(await until(async () => (await text(page, '#log')).includes('out_of_range'), 3000), 'a value out of range is refused, in words');
  await shot(page, 'params', 'the parameter editor with a modified value');
  await page.setInputFiles('#params-restore', backupFile);
  await page.click('#confirm-ok');
  check(await until(async () => (await text(page, '#params-state')).includes('1 changed, 0 refused'), 5000),
    `restore from the backup file (${await text(page, '#params-state')})`);
  check(await until(async () => Math.abs(Number(await page.locator(`#params-rows input[data-name=${name}]`).inputValue()) - old) < 1e-9, 3000),
    'and the value is back');
  const bad = path.join(tmp, 'bad.json');
  fs.writeFileSync(bad, JSON.stringify({ format: 'stewart-params', version: 1, params: { no_such: 1, [name]: 'x' } }));
  await page.setInputFiles('#params-restore', bad);
  await page.click('#confirm-ok');
  check(await until(async () => (await text(page, '#params-state')).includes('nothing was sent'), 5000), 'a bad backup is refused whole');

  // ---- the user's frames: set in IDLE from the editor, drawn, and the sliders in them --------
  const setParam = async (pname, v) => {
    const box = page.locator(`#params-rows input[data-name=${pname}]`);
    await box.fill(String(v));
    await box.press('Enter');
  };
  await setParam('pivot_x_m', 0.1);
  await setParam('pivot_z_m', 0.05);
  await setParam('work_z_m', 0.02);
  await setParam('tool_yaw_rad', 0.5);
  // Every one of the four, not only the first: each is its own request, and a slow machine's
  // telemetry can show the first before the last is taken.
  const framesIn = () => hmi(page, () => {
    const f = window.__hmi.telemetry.frames, near = (a, b) => Math.abs(a - b) < 1e-6;  // floats on the link
    return !f.default && near(f.pivot[0], 0.1) && near(f.pivot[2], 0.05) && near(f.work[2], 0.02) && near(f.tool[5], 0.5);
  });
  check(await until(framesIn, 5000), 'frames set from the editor reach telemetry');
  check(await until(async () => page.locator('#pose-table tbody tr:nth-child(3)').isVisible(), 2000),
    'the pose table shows the pose in the user\'s frames');
  const user = await hmi(page, () => ({ u: window.__hmi.telemetry.pose_user, p: window.__hmi.telemetry.pose }));
  check(Math.abs(user.u[2] - (user.p[2] - 0.02)) < 2e-4, `in the work frame 20 mm lower (${(user.u[2] * 1e3).toFixed(1)} mm)`);
  await page.click('[data-panel=operate]');
  await page.click('#btn-goto-home');
  const homeUser = await hmi(page, () => window.__hmi.hello.geometry.home[2] - 0.02);
  check(await until(async () => Math.abs(Number(await page.locator('#goto-axes input[type=number]').nth(2).inputValue()) - homeUser * 1e3) < 0.2, 3000),
    'Home puts the sliders at home in the work frame');
  // The sliders' ends are the reach about that home in the user's frames: a translation there
  // moves the platform by as much, so z ends 20 mm lower than the base frame's.
  const zEnds = await hmi(page, () => window.__hmi.hello.geometry.axis_range[2]);
  check(await until(async () => Math.abs(Number(await page.locator('#goto-axes input[type=range]').nth(2).getAttribute('max')) - (zEnds[1] - 0.02) * 1e3) < 0.6, 3000),
    'the sliders end at the reach in the user\'s frames');
  // The workspace slice through that pose, in the user's frames: inside at the centre, the
  // base joints' 40 deg bounding x and y at about 240 mm (docs/workspace.md).
  await page.click('#btn-slice');
  check(await until(async () => (await text(page, '#slice-legend')).includes('% inside'), 5000),
    `the workspace slice is drawn (${await text(page, '#slice-legend')})`);
  const legendText = await text(page, '#slice-legend');
  check(legendText.includes('green: inside') && legendText.includes('base_joint'),
    'its legend names the inside and the base joints\' limit');
  check(await canvasVariance(page, '#slice-canvas') > 20, 'and the slice is not blank');
  await page.selectOption('#sel-slice', 'roll,yaw');
  await page.click('#btn-slice');
  check(await until(async () => (await text(page, '#slice-legend')).startsWith('roll'), 5000),
    `a roll-yaw slice too (${await text(page, '#slice-legend')})`);
  await page.selectOption('#sel-slice', 'x,y');
  await page.click('#btn-slice');
  await until(async () => (await text(page, '#slice-legend')).startsWith('x '), 5000);
  await sleep(400);
  await shot(page, 'frames', 'a work frame, a tool frame and an off-centre pivot drawn; the x-y slice');
  await page.click('[data-panel=params]');
  for (const pname of ['pivot_x_m', 'pivot_z_m', 'work_z_m', 'tool_yaw_rad']) await setParam(pname, 0);
  check(await until(async () => (await hmi(page, () => window.__hmi.telemetry.frames.default)) === true, 3000),
    'and back to the defaults');

  // ---- motion from the world: fitted by the station, drawn, and refused in words -------------
  await page.click('[data-panel=operate]');
  await page.selectOption('#sel-motion', 'vehicle');
  await page.click('#btn-motion-make');
  check(await until(async () => (await text(page, '#motion-state')) === 'choose a record first', 2000),
    'a vehicle without a record: asked for one, nothing fitted');
  await page.selectOption('#sel-motion', 'sea');
  await page.fill('#motion-duration', '20');
  await page.click('#btn-motion-make');
  check(await until(async () => (await text(page, '#motion-state')).includes('every point accepted'), 5000),
    `a sea state is fitted (${await text(page, '#motion-state')})`);
  check(await canvasVariance(page, '#motion-canvas') > 5 && !(await page.locator('#btn-motion-stream').isDisabled()),
    'drawn as the ship against the platform, and ready to stream');
  await page.fill('#motion-hs', '-1');
  await page.click('#btn-motion-make');
  check(await until(async () => (await text(page, '#motion-state')).startsWith('no motion: a sea state wants'), 3000),
    `a sea of negative height is refused in words (${await text(page, '#motion-state')})`);
  await page.fill('#motion-hs', '1');
  await page.click('#btn-motion-make');
  await until(async () => (await text(page, '#motion-state')).includes('every point accepted'), 5000);
  await page.locator('#motion-state').scrollIntoViewIfNeeded();
  check(await page.locator('#motion-earthquake').isHidden() && await page.locator('#motion-vehicle').isHidden(),
    'only the sea\'s fields are shown');
  await shot(page, 'motion', 'a sea state fitted to the workspace: the ship\'s heave against the platform\'s');

  // A vehicle's cues with the washout filter's parameters, a field each from the station's table.
  await page.selectOption('#sel-motion', 'vehicle');
  const tableRows = await hmi(page, () => window.__hmi.hello.washout_parameters.length);
  check(tableRows === 15 && (await page.locator('#motion-washout-rows input').count()) === tableRows,
    `the washout filter's parameters, a field each from the station's table (${tableRows})`);
  const drive = path.join(tmp, 'drive.csv');
  execFileSync('/usr/bin/python3', [path.join(root, 'tools/synthetic_drive.py'), drive, '--duration', '12']);
  await page.setInputFiles('#motion-vehicle-file', drive);
  await page.click('#motion-washout summary');
  const washoutField = (n) => page.locator(`#motion-washout-rows input[data-name=${n}]`);
  await washoutField('margin').fill('5');
  await page.click('#btn-motion-make');
  check(await until(async () => /^no motion: .*margin/.test(await text(page, '#motion-state')), 5000),
    `a margin of 5 is refused in the filter's words (${await text(page, '#motion-state')})`);
  await washoutField('margin').fill('0.2');
  await washoutField('tilt_max_deg').fill('2');
  await page.click('#btn-motion-make');
  check(await until(async () => (await text(page, '#motion-state')).includes('every point accepted'), 5000),
    `with a 2 degree tilt the cues are fitted (${await text(page, '#motion-state')})`);
  await page.locator('#motion-state').scrollIntoViewIfNeeded();
  await shot(page, 'washout', 'a vehicle\'s cues through the washout filter, its parameters open');

  // ---- recording and replay -----------------------------------------------------------------
  await page.click('[data-panel=recordings]');
  await page.click('#btn-rec-start');
  check(await until(async () => (await text(page, '#rec-state')).startsWith('● recording'), 3000), 'recording starts');
  await sleep(2500);
  await shot(page, 'recording', 'recording');
  await page.click('#btn-rec-stop');
  check(await until(async () => (await page.locator('#rec-list button').count()) === 1, 3000), 'it stops, and is listed');
  const recs = fs.readdirSync(recDir).filter((f) => f.endsWith('.mcap'));
  const mcapCheck = path.join(root, 'tools/node/mcap_check.mjs');
  let summaryLine = '';
  try { summaryLine = execFileSync('node', [mcapCheck, path.join(recDir, recs[0])]).toString(); } catch (e) { summaryLine = String(e); }
  check(recs.length === 1 && /telemetry/.test(summaryLine), `the recording opens in an independent MCAP reader (${summaryLine.trim().split('\n')[0]})`);
  await page.click('#rec-list button');
  check(await until(async () => page.locator('#replay-note').isVisible(), 3000), 'replay: the page says REPLAY');
  check(await until(async () => (await hmi(page, () => window.__hmi.stats.telemetry)) > 0, 3000), 'and draws the recording');
  // At its end: the recording's own length (the log says it; how long the recording ran
  // depends on how busy the machine was) and some margin.
  const replayS = Number(((await text(page, '#log')).match(/replaying [^\n]*\(([0-9.]+) s\)/) || [0, 10])[1]);
  check(await until(async () => page.locator('#replay-note').isHidden(), (replayS + 10) * 1000),
    `and goes back to live at its end (${replayS} s)`);

  // ---- stale data ---------------------------------------------------------------------------
  const twin = twinPid(s.child.pid);
  process.kill(twin, 'SIGSTOP');
  check(await until(async () => (await text(page, '#b-state')).includes('STALE'), 3000), 'a silent platform: the banner says STALE');
  check(await page.locator('#stale-note').isVisible(), 'and says plainly that the data is not live');
  check(await page.locator('#btn-clear').isDisabled() && await page.locator('[data-panel=operate]').isEnabled(), 'the controls are greyed');
  check(await page.locator('#btn-disarm').isEnabled(), 'DISARM stays');
  await page.click('[data-panel=operate]');
  await shot(page, 'stale', 'the twin stopped: stale data, controls greyed');
  process.kill(twin, 'SIGCONT');
  check(await until(async () => (await text(page, '#b-state')).endsWith('live'), 5000), 'live again when it answers');

  // ---- the tab in control closes while armed -------------------------------------------------
  await page.click('#btn-arm');
  await page.click('#confirm-ok');
  await until(async () => (await mode(page)) === 'run', 3000);
  await page.close();
  check(await until(async () => (await mode(watcher)) === 'idle', 5000), 'the tab in control closes while armed: disarmed');
  // The event comes after the disarm's ack, which the telemetry's mode may beat to the page.
  const told = await until(async () => (await text(watcher, '#log')).includes('was in control and closed: disarm ack'), 5000);
  check(told, 'and the other tab is told why' +
    (told ? '' : ` (its log ends: ${(await text(watcher, '#log')).trim().split('\n').slice(-3).join(' | ')})`));
  check(errors.length === 0, `no script errors on the page (${errors.join('; ')})`);

  // ---- no WebGL -----------------------------------------------------------------------------
  const plain = await browser.newContext({ viewport: { width: 1280, height: 900 } });
  await plain.addInitScript(() => {
    const get = HTMLCanvasElement.prototype.getContext;
    HTMLCanvasElement.prototype.getContext = function (kind, ...rest) {
      return kind.startsWith('webgl') ? null : get.call(this, kind, ...rest);
    };
  });
  const nogl = await plain.newPage();
  await nogl.goto(url);
  check(await until(async () => nogl.locator('#view-fallback').isVisible(), 5000), 'without WebGL: the page says so');
  check(await until(async () => (await text(nogl, '#b-state')).endsWith('live'), 5000), 'and everything else works');
  await nogl.screenshot({ path: path.join(outDir, 'hmi-no-webgl.png') });

  // ---- what the server refuses ------------------------------------------------------------
  const port = new URL(url).port;
  // node:http, not fetch: fetch will not send a Host of our choosing.
  const status = (p, headers = {}) => new Promise((resolve, reject) => {
    http.get({ host: '127.0.0.1', port, path: p, headers }, (res) => { res.resume(); resolve(res.statusCode); }).on('error', reject);
  });
  check((await status('/vendor/three/../../../etc/passwd')) === 404, 'a path out of the page\'s folders: 404');
  check((await status('/', { Host: 'attacker.example' })) === 421, 'a Host that is a name (DNS rebinding): 421');
  const ws = await status('/ws', { Connection: 'Upgrade', Upgrade: 'websocket', 'Sec-WebSocket-Version': '13',
    'Sec-WebSocket-Key': 'dGhlIHNhbXBsZSBub25jZQ==', Origin: 'http://evil.example' });
  check(ws === 403, `a WebSocket from another site's page: 403 (${ws})`);
  await watcher.close();
  await plain.close();
} catch (e) {
  check(false, `the test ran to its end (${e.stack || e})`);
}
await s.stop();
check(/a moving platform is disarmed/.test(s.stderr()), 'serve stops on Ctrl-C');

// Off loopback only with --allow-remote, and then with a token.
const remote = spawn(stewartctl, ['--key', keyFile, '--twin', 'serve', '--listen', '0.0.0.0:0'], { stdio: ['ignore', 'pipe', 'pipe'] });
let remoteErr = '';
remote.stderr.on('data', (d) => { remoteErr += d; });
const rc = await new Promise((r) => remote.on('exit', r));
check(rc === 2 && remoteErr.includes('--allow-remote'), `another address without --allow-remote: refused (exit ${rc})`);
const t = serve(['--allow-remote'], '');
try {
  const turl = await t.url;
  const token = new URL(turl).searchParams.get('token');
  const port = new URL(turl).port;
  check(/^[0-9a-f]{32}$/.test(token || ''), 'with --allow-remote the address carries a token');
  check((await fetch(`http://127.0.0.1:${port}/`)).status === 403, 'without the token: 403');
  check((await fetch(`http://127.0.0.1:${port}/?token=${token}`)).status === 200, 'with it: the page');
} catch (e) {
  check(false, `--allow-remote (${e})`);
}
await t.stop();
await browser.close();
work.remove();
// Again at the end, where a log's tail shows it.
for (const what of failures) console.log(`failed: ${what}`);
console.log(`hmi browser: ${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
