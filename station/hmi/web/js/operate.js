// Operate: arm behind a confirmation, hold, the controller and the estimator (IDLE only), goto a pose with a
// slider and a number per axis (checked by stewartctl against the firmware's workspace
// check as they move, and again by the firmware), the scenarios, a trajectory file.
import { $, el, confirmDialog, fmt, RAD } from './ui.js';

const AXES = [['x', 'mm', 1e3], ['y', 'mm', 1e3], ['z', 'mm', 1e3], ['roll', '°', RAD], ['pitch', '°', RAD], ['yaw', '°', RAD]];

export class Operate {
  constructor(app) {
    this.app = app;
    this.inputs = [];
    this.checkTimer = null;
    this.checkOk = false;
    $('btn-arm').onclick = () => this.arm();
    $('btn-hold').onclick = () => this.send('hold');
    $('btn-goto').onclick = () => this.go();
    $('btn-goto-home').onclick = () => this.setPose(this.app.hello.geometry.home);
    $('btn-goto-here').onclick = () => this.app.telemetry && this.setPose(this.app.telemetry.pose);
    $('btn-stream').onclick = () => this.stream();
    $('btn-stream-stop').onclick = () => this.send('stop_stream');
    $('sel-controller').onchange = (e) => this.send('select_controller', { controller: e.target.value });
    $('sel-estimator').onchange = (e) => this.send('select_estimator', { estimator: e.target.value });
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
    $('stream-state').textContent = s && s.stream
      ? `streaming ${s.stream.name}: ${fmt(s.stream.progress_s, 1)} of ${fmt(s.stream.length_s, 1)} s, ${s.stream.sent} points`
      : $('stream-state').textContent.startsWith('streaming') ? 'stream ended' : $('stream-state').textContent;
  }
}
