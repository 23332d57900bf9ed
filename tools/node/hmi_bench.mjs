// The browser HMI's figures (make bench-hmi): three tabs of the page in headless Chromium on
// `stewartctl serve --twin`, one in control running the sine scenario again and again, for
// SECONDS (default 1800). Prints, per tab and over all three:
//   - telemetry to pixels: from stewartctl's receipt of a frame to the start of the display
//     frame after the one that drew it (p50, p99, max, in ms);
//   - the page's frame rate (requestAnimationFrame callbacks a second; median and lowest of
//     the 10 s samples);
//   - the JavaScript heap (CDP Performance.getMetrics, JSHeapUsedSize) one minute in and at
//     the end, and the largest, in MB;
//   - the frames stewartctl dropped for slow tabs, and the telemetry frames each tab drew.
// The last line is the JSON of it all.
//
//   node hmi_bench.mjs STEWARTCTL [SECONDS] [tabs|windows]
import { launchBrowser, scratch, serve, sleep, until, takeControlAndArm, percentile } from './hmi_driver.mjs';

const [stewartctl, secondsArg, layout = 'tabs'] = process.argv.slice(2);
if (!stewartctl || !['tabs', 'windows'].includes(layout)) {
  console.error('usage: node hmi_bench.mjs STEWARTCTL [SECONDS] [tabs|windows]');
  process.exit(2);
}
const seconds = Number(secondsArg || 1800);
if (!(seconds >= 30)) {
  console.error('hmi_bench: SECONDS must be at least 30');
  process.exit(2);
}
// HMI_BENCH_TABS=1 gives the baseline of one tab alone.
const TABS = Number(process.env.HMI_BENCH_TABS || 3), SAMPLE_S = 10;
if (!(TABS >= 1 && TABS <= 8)) {
  console.error('hmi_bench: HMI_BENCH_TABS must be 1 to 8');
  process.exit(2);
}

const tmp = scratch('hmi-bench-');
const server = serve(stewartctl, { global: ['--key', tmp.keyFile, '--twin'], serveArgs: ['--recordings', tmp.dir] });
// tabs: three tabs of one window, as a browser has them: the last opened is in front, and the
// browser throttles the two behind it. windows: three windows side by side, all drawing.
const windows = layout === 'windows';
const browser = await launchBrowser(['--enable-precise-memory-info', ...(windows ? ['--disable-renderer-backgrounding',
  '--disable-backgrounding-occluded-windows', '--disable-background-timer-throttling'] : [])]);
let status = 0;
try {
  const url = await server.url;
  const tabs = [];
  let ctx = null;
  for (let i = 0; i < TABS; ++i) {
    if (windows || !ctx) ctx = await browser.newContext({ viewport: { width: 1600, height: 1000 } });
    const page = await ctx.newPage();
    await page.goto(url);
    if (!await until(async () => (await page.locator('#b-state').innerText()).endsWith('live'), 15000)) {
      throw new Error(`tab ${i + 1} did not go live`);
    }
    const cdp = await ctx.newCDPSession(page);
    await cdp.send('Performance.enable');
    tabs.push({ page, cdp, latencies: [], fps: [], heapMb: [], drawn: 0 });
  }
  const control = tabs[0].page;
  if (!await takeControlAndArm(control)) throw new Error('could not arm the twin');

  const heap = async (t) => {
    const { metrics } = await t.cdp.send('Performance.getMetrics');
    return metrics.find((m) => m.name === 'JSHeapUsedSize').value / 2 ** 20;
  };
  const t0 = Date.now();
  let heapAtMinute = null;
  while (Date.now() - t0 < seconds * 1000) {
    const scenario = await control.evaluate(() => window.__hmi.telemetry.scenario);
    if (scenario !== 'sine') await control.click('[data-scenario=sine]');
    await sleep(SAMPLE_S * 1000);
    for (const t of tabs) {
      const s = await t.page.evaluate(() => {
        const st = window.__hmi.stats;
        const out = { lat: st.latencies.slice(), fps: st.fps, drawn: st.telemetry };
        st.latencies.length = 0;
        return out;
      });
      for (const x of s.lat) t.latencies.push(x);  // not push(...): hundreds of thousands
      t.fps.push(s.fps);
      t.drawn = s.drawn;
      t.heapMb.push(await heap(t));
    }
    if (heapAtMinute === null && Date.now() - t0 >= 60000) heapAtMinute = tabs.map((t) => t.heapMb.at(-1));
    const elapsed = Math.round((Date.now() - t0) / 1000);
    process.stderr.write(`hmi_bench: ${elapsed} s, fps ${tabs.map((t) => t.fps.at(-1).toFixed(0)).join('/')}, heap ` +
      `${tabs.map((t) => t.heapMb.at(-1).toFixed(1)).join('/')} MB\r`);
  }
  process.stderr.write('\n');
  const st = await control.evaluate(() => window.__hmi.status);
  const mode = await control.evaluate(() => window.__hmi.telemetry.mode);
  const summary = (xs) => {
    const s = xs.slice().sort((a, b) => a - b);
    return { p50: percentile(s, 0.5), p99: percentile(s, 0.99), max: s.at(-1), n: s.length };
  };
  const all = [];
  const perTab = tabs.map((t, i) => {
    for (const x of t.latencies) all.push(x);
    const fps = t.fps.slice().sort((a, b) => a - b);
    return {
      tab: i + 1, role: `${i === 0 ? 'in control' : 'watching'}${!windows && i === TABS - 1 ? ', in front' : ''}`,
      latency_ms: summary(t.latencies),
      fps_median: percentile(fps, 0.5), fps_lowest: fps[0],
      heap_mb_at_1min: heapAtMinute ? heapAtMinute[i] : null, heap_mb_end: t.heapMb.at(-1), heap_mb_max: Math.max(...t.heapMb),
      telemetry_drawn: t.drawn,
    };
  });
  const result = {
    bench: 'hmi', seconds, tabs: TABS, layout, still_armed: mode === 'run',
    latency_ms: summary(all), per_tab: perTab,
    frames_dropped_for_slow_tabs: st ? st.frames_dropped_for_slow_tabs : null,
  };
  const f = (x) => (x === null || x === undefined ? '-' : x.toFixed(1));
  console.log(`hmi bench, ${TABS} ${layout}, ${seconds} s, sine scenario, software GL (SwiftShader)`);
  console.log(`  telemetry to pixels: p50 ${f(result.latency_ms.p50)} ms, p99 ${f(result.latency_ms.p99)} ms, max ${f(result.latency_ms.max)} ms over ${all.length} frames`);
  for (const t of perTab) {
    console.log(`  tab ${t.tab} (${t.role}): p50 ${f(t.latency_ms.p50)} / p99 ${f(t.latency_ms.p99)} ms, ${f(t.fps_median)} fps ` +
      `(lowest ${f(t.fps_lowest)}), JS heap ${f(t.heap_mb_at_1min)} MB at 1 min, ${f(t.heap_mb_end)} MB at the end ` +
      `(max ${f(t.heap_mb_max)})`);
  }
  console.log(`  frames dropped for slow tabs: ${result.frames_dropped_for_slow_tabs}; still armed at the end: ${result.still_armed}`);
  console.log(JSON.stringify(result));
  if (!result.still_armed) status = 1;
} catch (e) {
  console.error(`hmi_bench: ${e.stack || e}`);
  status = 1;
}
await browser.close();
await server.stop();
tmp.remove();
process.exit(status);
