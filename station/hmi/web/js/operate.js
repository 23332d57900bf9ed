// Operate: arm behind a confirmation, hold, the controller and the estimator (IDLE only), goto a pose with a
// slider and a number per axis (checked by stewartctl against the firmware's workspace
// check as they move, and again by the firmware), the scenarios, a trajectory file, and
// motion from the world (motion.js).
import { $, el, confirmDialog, fmt, RAD } from './ui.js';
import { MotionSection } from './motion.js';

const AXES = [['x', 'mm', 1e3], ['y', 'mm', 1e3], ['z', 'mm', 1e3], ['roll', '°', RAD], ['pitch', '°', RAD], ['yaw', '°', RAD]];

// The slice's colours by limit, and the legend's words for them.
const SLICE_COLOURS = {
  none: [63, 185, 80], leg_short: [88, 166, 255], leg_long: [31, 111, 235], base_joint: [210, 153, 34],
  platform_joint: [248, 81, 73], workspace: [110, 118, 129], not_finite: [110, 118, 129],
};
const SLICE_SWATCH = {
  none: 'green', leg_short: 'light blue', leg_long: 'blue', base_joint: 'amber', platform_joint: 'red', workspace: 'grey',
};

export class Operate {
  constructor(app) {
    this.app = app;
    this.inputs = [];
    this.checkTimer = null;
    this.checkOk = false;
    $('btn-arm').onclick = () => this.arm();
    $('btn-hold').onclick = () => this.send('hold');
    $('btn-goto').onclick = () => this.go();
    // The sliders are a user pose (docs/frames.md): home and here in the user's frames.
    $('btn-goto-home').onclick = () => this.setHome();
    $('btn-goto-here').onclick = () => this.app.telemetry && this.setPose(this.app.telemetry.pose_user);
    $('btn-slice').onclick = () => this.slice();
    $('btn-stream').onclick = () => this.stream();
    $('btn-stream-stop').onclick = () => this.send('stop_stream');
    $('sel-controller').onchange = (e) => this.send('select_controller', { controller: e.target.value });
    $('sel-estimator').onchange = (e) => this.send('select_estimator', { estimator: e.target.value });
    this.motion = new MotionSection(app);
  }

  onHello(m) {
    const g = m.geometry;
    const box = $('goto-axes');
    box.replaceChildren();
    this.inputs = AXES.map(([name, unit, k], i) => {
      const [lo, hi] = g.axis_range[i];
      const step = i < 3 ? 0.5 : 0.1;
      const range = el('input', { type: 'range', min: (lo * k).toFixed(1), max: (hi * k).toFixed(1), step, 'aria-label': name });
      const num = el('input', { type: 'number', step, 'aria-label': `${name} ${unit}` });
      range.oninput = () => { num.value = range.value; this.changed(); };
      num.oninput = () => { range.value = num.value; this.changed(); };
      box.append(el('label', { text: `${name} ${unit}` }), range, num);
      return { range, num, k };
    });
    this.setPose(g.home);
    const sel = $('sel-controller');
    sel.replaceChildren(...m.tables.controllers.map((c) => el('option', { value: c.name, text: c.name, title: c.about })));
    $('sel-estimator').replaceChildren(...m.tables.estimators.map((e) => el('option', { value: e.name, text: e.name, title: e.about })));
    const sc = $('scenarios');
    sc.replaceChildren(...m.tables.scenarios.map((s) => el('button', {
      class: 'needs-control scenario', 'data-scenario': s.name,
      text: s.duration_s === null ? s.name : `${s.name} (${fmt(s.duration_s, 0)} s)`,
      onclick: () => this.send('run', { scenario: s.name }),
    })));
    this.app.refresh();
  }

  // A slice of the workspace through the sliders' pose (in the user's frames), each cell
  // coloured by the limit the firmware's check meets there, the pose marked with a cross.
  async slice() {
    const q = this.pose();
    if (!q.every(Number.isFinite)) return;
    const axes = $('sel-slice').value.split(',');
    const angle = axes[0] !== 'x' && axes[0] !== 'y' && axes[0] !== 'z';
    const half = angle ? [0.35, 1.6] : [0.25, 0.25];
    if (axes[0] === 'roll' && axes[1] === 'pitch') half[1] = 0.35;
    const r = await this.app.link.request('workspace_slice', { pose: q, axes, half });
    const legend = $('slice-legend');
    if (!r.ok || !r.slice || !r.slice.cells) { legend.textContent = `no slice: ${r.text}`; return; }
    const s = r.slice, n = s.n, cv = $('slice-canvas');
    cv.hidden = false;
    cv.width = n; cv.height = n;
    const ctx = cv.getContext('2d');
    const img = ctx.createImageData(n, n);
    const seen = new Set();
    for (let row = 0; row < n; row++) {
      for (let col = 0; col < n; col++) {
        const code = s.cells[row][col];
        seen.add(code);
        const [cr, cg, cb] = SLICE_COLOURS[s.limits[code]] || [90, 90, 90];
        const k = ((n - 1 - row) * n + col) * 4;  // b grows upwards
        img.data[k] = cr; img.data[k + 1] = cg; img.data[k + 2] = cb; img.data[k + 3] = 255;
      }
    }
    ctx.putImageData(img, 0, 0);
    const ia = AXES.findIndex((a) => a[0] === axes[0]), ib = AXES.findIndex((a) => a[0] === axes[1]);
    const px = Math.round(((q[ia] - s.a[0]) / (s.a[n - 1] - s.a[0])) * (n - 1));
    const py = n - 1 - Math.round(((q[ib] - s.b[0]) / (s.b[n - 1] - s.b[0])) * (n - 1));
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(px - 3, py, 7, 1);
    ctx.fillRect(px, py - 3, 1, 7);
    const unit = (i) => (i < 3 ? [1e3, 'mm'] : [RAD, '°']);
    const [ka, ua] = unit(ia), [kb, ub] = unit(ib);
    const names = [...seen].sort().map((c) => s.limits[c]).map((l) => `${SLICE_SWATCH[l] || 'grey'}: ${l === 'none' ? 'inside' : l}`);
    legend.textContent = `${axes[0]} ${fmt(s.a[0] * ka, 0)} to ${fmt(s.a[n - 1] * ka, 0)} ${ua} across, ` +
      `${axes[1]} ${fmt(s.b[0] * kb, 0)} to ${fmt(s.b[n - 1] * kb, 0)} ${ub} up; ${fmt(100 * s.inside_fraction, 0)} % inside. ` +
      names.join(', ');
  }

  // Home in the user's frames, and the sliders' ends about it there (with the defaults, the
  // base frame's, from the hello).
  async setHome() {
    const g = this.app.hello.geometry;
    const t = this.app.telemetry;
    if (!t || !t.frames || t.frames.default) { this.setRanges(g.axis_range); this.setPose(g.home); return; }
    const r = await this.app.link.request('user_pose', { pose: g.home });
    if (r && r.ok && Array.isArray(r.pose)) {
      if (Array.isArray(r.axis_range)) this.setRanges(r.axis_range);
      this.setPose(r.pose);
    }
  }

  setRanges(ranges) {
    this.inputs.forEach((inp, i) => {
      const [lo, hi] = ranges[i];
      inp.range.min = (lo * inp.k).toFixed(1);
      inp.range.max = (hi * inp.k).toFixed(1);
    });
  }

  setPose(q) {
    this.inputs.forEach((inp, i) => {
      const v = (q[i] * inp.k).toFixed(i < 3 ? 1 : 2);
      inp.num.value = v;
      inp.range.value = v;
    });
    this.changed();
  }

  pose() { return this.inputs.map((inp) => Number(inp.num.value) / inp.k); }

  changed() {
    clearTimeout(this.checkTimer);
    this.checkTimer = setTimeout(() => this.check(), 80);
  }

  async check() {
    const q = this.pose();
    const out = $('goto-check');
    if (!q.every(Number.isFinite)) {
      out.className = 'check bad';
      out.textContent = 'every axis needs a number';
      this.checkOk = false;
      this.app.refresh();
      return;
    }
    const r = await this.app.link.request('check_pose', { pose: q });
    if (!r.check) return;
    const c = r.check;
    const legs = c.legs_m.map((l, i) => `${i + 1}: ${l === null ? '–' : fmt(l * 1e3, 1)}${c.inside[i] ? '' : '✗'}`).join('  ');
    out.className = `check ${c.ok ? 'ok' : 'bad'}`;
    // The firmware's finding in words: which leg or joint, by how much.
    const why = c.finding ? c.finding.text : c.meaning;
    out.textContent = c.ok ? `inside the workspace; legs (mm) ${legs}` : `outside: ${why}; legs (mm) ${legs}`;
    this.checkOk = c.ok;
    this.app.refresh();
  }

  async send(op, fields = {}) {
    const r = await this.app.link.request(op, fields);
    if (!r.ok) this.app.log.add('warn', `${op}: ${r.text}`);
    return r;
  }

  async arm() {
    const yes = await confirmDialog('Arm the platform?',
      'The legs are driven to hold the platform where it is. Is the area clear, and is the emergency stop in reach? ' +
      'DISARM (or Space, or Escape) stops it.', 'Arm');
    if (yes) this.send('arm', { confirmed: true });
  }

  async go() {
    const duration = Number($('goto-time').value);
    const q = this.pose();
    const text = AXES.map(([n, u, k], i) => `${n} ${fmt(q[i] * k, i < 3 ? 1 : 2)} ${u}`).join(', ');
    this.send('goto', { pose: q, duration_s: duration }).then((r) => {
      $('goto-check').textContent = r.ok ? `going to ${text} in ${duration} s` : r.text;
      $('goto-check').className = `check ${r.ok ? 'ok' : 'bad'}`;
    });
  }

  async stream() {
    const f = $('traj-file').files[0];
    if (!f) { this.app.log.add('warn', 'stream: choose a trajectory file first'); return; }
    const csv = await f.text();
    const r = await this.send('stream', { name: f.name, csv });
    $('stream-state').textContent = r.text;
  }

  onTelemetry() {}

  refresh() {
    const t = this.app.telemetry, s = this.app.status;
    const mode = t ? t.mode : '';
    const block = (id, on) => { const e = $(id); if (e) e.dataset.blocked = on ? '1' : ''; };
    block('btn-arm', mode !== 'idle');
    block('btn-hold', mode !== 'run');
    block('btn-goto', mode !== 'run' || !this.checkOk);
    block('btn-stream', mode !== 'run');
    block('sel-controller', mode !== 'idle' && mode !== 'init');
    block('sel-estimator', mode !== 'idle' && mode !== 'init');
    for (const b of document.querySelectorAll('.scenario')) b.dataset.blocked = mode !== 'run' ? '1' : '';
    if (t && document.activeElement !== $('sel-controller')) $('sel-controller').value = t.controller;
    if (t && document.activeElement !== $('sel-estimator')) $('sel-estimator').value = t.estimator;
    let hint = '';
    if (!this.app.inControl) hint = 'Take control (in the banner, above) to command the platform; watching needs nothing.';
    else if (mode === 'boot' || mode === 'init') hint = 'The estimator is initialising: keep the platform still.';
    else if (mode === 'idle') hint = 'Arm to hold the platform; then go to a pose or run a scenario.';
    else if (mode === 'fault') hint = 'Faults are latched: read them above, fix the cause, clear them.';
    else if (mode === 'run') hint = 'Armed. DISARM, Space or Escape stops it.';
    $('arm-hint').textContent = hint;
    // While a stream runs, its progress; after it, how far the last one went (the words stay
    // true when read later, unlike a bare "ended"). The feeder's clock runs on past the file's
    // end while the platform settles: the file itself is no longer than its length.
    const progress = (x) => `${fmt(Math.min(x.progress_s, x.length_s), 1)} of ${fmt(x.length_s, 1)} s, ${x.sent} points`;
    if (s && s.stream) {
      this.lastStream = s.stream;
      $('stream-state').textContent = `streaming ${s.stream.name}: ${progress(s.stream)}`;
    } else if (this.lastStream) {
      $('stream-state').textContent = `${this.lastStream.name}: streamed ${progress(this.lastStream)}, then ended`;
      this.lastStream = null;
    }
  }
}
