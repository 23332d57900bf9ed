// The page: one link to stewartctl serve, the state it reports, and the panels that show it
// and command the platform. What the page knows of the protocol (modes, faults, parameters,
// scenarios, the geometry) comes in the server's hello, from the firmware's own tables.
import { Link } from './link.js';
import { $, confirmDialog } from './ui.js';
import { Banner } from './banner.js';
import { PlatformView, hasWebGL } from './scene.js';
import { Charts } from './charts.js';
import { Operate } from './operate.js';
import { Calibrate } from './calibrate.js';
import { Params } from './params.js';
import { Recordings } from './recordings.js';
import { Log } from './log.js';

// Telemetry older than this is stale (ten frames); the controls are disabled.
const STALE_MS = 200;
const ALIVE_PERIOD_MS = 250;

const app = {
  hello: null, status: null, telemetry: null, lastTelemetryMs: 0, you: 0, inControl: false, live: false,
  replaying: false, seq: null, seqGaps: 0, pending: [],
  stats: { latencies: [], frames: 0, telemetry: 0, fps: 0, framesAt: performance.now(), framesCount: 0 },
};
window.__hmi = app;  // for the tests and the benchmark: the page's own view of itself

const log = new Log($('log'));
const link = new Link(onMessage, onLinkState);
app.link = link;
app.log = log;
const banner = new Banner(app);
const charts = new Charts($('charts'), $('chart-picks'));
let view = null;
let panels = [];

function onLinkState(open) {
  if (!open) {
    app.live = false;
    app.inControl = false;
    log.add('error', 'the connection to stewartctl closed; reconnecting');
    refresh();
  }
}

function onMessage(m) {
  switch (m.type) {
    case 'hello': onHello(m); break;
    case 'status':
      app.status = m;
      app.inControl = m.controller === app.you;
      // Answered from the message handler, not only a timer: a tab in the background has
      // its timers slowed to once a second or less, but still gets its messages.
      if (app.inControl) link.notify('alive');
      refresh();
      break;
    case 'telemetry':
      // The page's state first: the panels that draw this frame read it.
      app.lastTelemetryMs = performance.now();
      app.telemetry = m.t;
      noteSeq(m.t.seq);
      if (!app.replaying) onFrame(m);
      break;
    case 'replay': if (app.replaying) onFrame(m); break;
    case 'replay_end': endReplay(m.why); break;
    case 'event': log.add(m.level, m.text); break;
    case 'params': panels.forEach((p) => p.onParams && p.onParams(m)); break;
    case 'bye': log.add('warn', `stewartctl serve stopped (${m.why})`); break;
    default: break;
  }
}

function noteSeq(seq) {
  if (app.seq !== null) {
    const gap = (seq - app.seq - 1 + 65536) % 65536;
    if (gap > 0 && gap < 1000) app.seqGaps += gap;
  }
  app.seq = seq;
}

function onHello(m) {
  app.hello = m;
  app.you = m.you;
  log.add('info', `connected to ${m.server} (${m.link_name}, profile ${m.profile}); this is tab ${m.you}`);
  charts.home = m.geometry.home;
  if (!view) {
    if (hasWebGL()) {
      view = new PlatformView($('view-canvas'), m.geometry);
      $('btn-view-reset').onclick = () => view.resetView();
    } else {
      $('view-fallback').hidden = false;
      $('view-canvas').hidden = true;
    }
  }
  if (panels.length === 0) {
    panels = [new Operate(app), new Calibrate(app), new Params(app), new Recordings(app)];
  }
  panels.forEach((p) => p.onHello && p.onHello(m));
  refresh();
}

// One frame of telemetry (live or replayed) into the view and the charts.
function onFrame(m) {
  const t = m.t;
  charts.push(t);
  if (view) {
    view.update(t.pose, t.reference, t.legs_m);
    view.setFrames(t.frames);
  }
  app.lastFrame = t;
  if (app.pending.length < 1000) app.pending.push(m.host_ns);
  app.stats.telemetry++;
  panels.forEach((p) => p.onTelemetry && p.onTelemetry(t));
}

function startReplay(file) {
  app.replaying = true;
  charts.clear();
  $('replay-note').hidden = false;
  $('replay-file').textContent = file;
}
function endReplay(why) {
  if (!app.replaying) return;
  app.replaying = false;
  $('replay-note').hidden = true;
  charts.clear();
  log.add('info', `replay ${why}; back to live`);
}
app.startReplay = startReplay;
$('btn-replay-stop').onclick = async () => { await link.request('replay_stop'); endReplay('stopped'); };

// Live: connected, and telemetry is fresh. Everything but disarm waits for it.
function refresh() {
  const age = performance.now() - app.lastTelemetryMs;
  app.live = link.open && app.lastTelemetryMs > 0 && age < STALE_MS;
  document.body.classList.toggle('stale', !app.live);
  banner.render(age);
  panels.forEach((p) => p.refresh && p.refresh());
  const enabled = app.live && app.inControl;
  for (const e of document.querySelectorAll('.needs-control')) {
    e.disabled = !enabled || e.dataset.blocked === '1';
  }
}
app.refresh = refresh;

$('btn-disarm').onclick = () => disarm('button');
$('btn-clear').onclick = async () => {
  const r = await link.request('clear');
  if (!r.ok) log.add('warn', `clear faults: ${r.text}`);
};
function disarm(how) {
  link.request('disarm').then((r) => log.add(r.ok ? 'info' : 'error', `disarm (${how}): ${r.text}`));
}
// Space and Escape disarm from anywhere on the page, except while typing a number in a
// field, where Escape still does.
document.addEventListener('keydown', (e) => {
  const typing = e.target instanceof HTMLInputElement && ['text', 'number', 'search'].includes(e.target.type);
  if (e.code === 'Escape' || (e.code === 'Space' && !typing)) {
    if ($('confirm').open && e.code === 'Escape') $('confirm').close('cancel');
    e.preventDefault();
    disarm(e.code === 'Space' ? 'Space key' : 'Escape key');
  }
});

document.addEventListener('keyup', (e) => {
  if (e.code === 'Space') e.preventDefault();  // no click on a focused button after a disarm
});

$('btn-control').onclick = async () => {
  if (app.inControl) {
    await link.request('release_control');
    return;
  }
  let r = await link.request('take_control');
  if (!r.ok && r.controller) {
    const yes = await confirmDialog('Take over control?', `${r.text}. The other screen will no longer be able to command the platform.`, 'Take over');
    if (yes) r = await link.request('take_control', { force: true });
  }
  log.add(r.ok ? 'info' : 'warn', `take control: ${r.text}`);
};

// Panel tabs.
for (const b of document.querySelectorAll('.tabs button')) {
  b.onclick = () => {
    for (const o of document.querySelectorAll('.tabs button')) o.classList.toggle('on', o === b);
    for (const p of document.querySelectorAll('.panel')) p.hidden = p.id !== `panel-${b.dataset.panel}`;
  };
}

$('btn-pause').onclick = () => {
  charts.paused = !charts.paused;
  $('btn-pause').textContent = charts.paused ? 'Resume' : 'Pause';
  charts.dirty = true;
};
$('sel-window').onchange = (e) => { charts.windowS = Number(e.target.value); charts.dirty = true; };

// The page's heartbeat to stewartctl: the tab in control must be seen, or a moving
// platform is disarmed (hmi_bridge.hpp).
setInterval(() => { link.notify('alive'); refresh(); }, ALIVE_PERIOD_MS);

// One render per animation frame; the latency of each telemetry frame is measured from
// stewartctl's receipt (host_ns, the same machine's clock) to the frame after the one that
// drew it.
// The charts are redrawn at most CHART_FPS times a second (every frame's samples are in
// each drawing); the 3D view at the display's rate when the pose changed.
const CHART_FPS = 20, VIEW_FPS = 30;
let chartsDrawnMs = 0, viewDrawnMs = 0;
let drawn = [];
function frame() {
  const t0 = performance.now();
  let painted = false;
  if (view && t0 - viewDrawnMs >= 1000 / VIEW_FPS - 2 && view.render()) {
    painted = true;
    viewDrawnMs = performance.now();
    app.stats.viewMs = viewDrawnMs - t0;
  }
  if (app.lastFrame) {
    banner.pose(app.lastFrame);
    app.lastFrame = null;
  }
  const t1 = performance.now();
  if (t1 - chartsDrawnMs >= 1000 / CHART_FPS - 2 && charts.render()) {
    painted = true;
    chartsDrawnMs = performance.now();
    app.stats.chartsMs = chartsDrawnMs - t1;
  }
  // The frames drawn in the previous callback are on the screen by the start of this one:
  // their latency is taken now, an upper bound by at most one display frame.
  if (drawn.length > 0) {
    const nowNs = (performance.timeOrigin + t0) * 1e6;
    for (const hostNs of drawn) {
      const lat = (nowNs - hostNs) / 1e6;
      if (lat >= 0 && lat < 60000) app.stats.latencies.push(lat);
    }
    if (app.stats.latencies.length > 20000) app.stats.latencies.splice(0, 10000);
  }
  drawn = [];
  if (painted) {
    drawn = app.pending;
    app.pending = [];
  }
  app.stats.frames++;
  app.stats.framesCount++;
  const now = performance.now();
  if (now - app.stats.framesAt >= 1000) {
    app.stats.fps = (app.stats.framesCount * 1000) / (now - app.stats.framesAt);
    app.stats.framesAt = now;
    app.stats.framesCount = 0;
  }
  requestAnimationFrame(frame);
}
requestAnimationFrame(frame);
