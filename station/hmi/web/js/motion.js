// Motion from the world on the Operate panel: an earthquake record, a sea state or a vehicle's
// cues fitted to the workspace by stewartctl's own code (the motion_plan request: nothing is
// sent), drawn as asked against done, then streamed as a trajectory file is.
import { $, fmt } from './ui.js';

// Per source: the series' asked and done columns drawn, their scale to the axis' unit, and
// the axis' words.
const PLOTS = {
  earthquake: ['asked_m_s2', 'done_m_s2', 1, 'accel. (m/s²)', 'the record', 'fitted to the stroke'],
  sea: ['heave_m', 'heave_done_m', 1e3, 'heave (mm)', 'the ship', 'the platform from home (rise, scaled sea, descent)'],
  vehicle: ['fx_m_s2', 'felt_fx_m_s2', 1, 'surge (m/s²)', 'the vehicle', 'felt on the platform'],
};

export class MotionSection {
  constructor(app) {
    this.app = app;
    this.plan = null;
    $('sel-motion').onchange = () => this.showFields();
    $('btn-motion-make').onclick = () => this.make();
    $('btn-motion-stream').onclick = () => this.stream();
    this.showFields();
  }

  showFields() {
    const src = $('sel-motion').value;
    for (const s of ['earthquake', 'sea', 'vehicle']) $(`motion-${s}`).hidden = s !== src;
    if (src === 'vehicle') this.washoutRows();
  }

  // A row per parameter of the station's washout table (the hello's washout_parameters, the
  // table stewartctl's options and Python's washout() come from), at its default.
  washoutRows() {
    const body = $('motion-washout-rows').tBodies[0];
    const table = this.app.hello && this.app.hello.washout_parameters;
    if (body.rows.length || !Array.isArray(table)) return;
    for (const p of table) {
      const tr = body.insertRow();
      const name = tr.insertCell();
      name.textContent = p.name;
      name.title = `${p.meaning} (stewartctl motion washout ${p.option})`;
      const input = document.createElement('input');
      input.type = 'number';
      input.step = 'any';
      input.value = String(p.default);
      input.dataset.name = p.name;
      input.dataset.default = String(p.default);
      input.setAttribute('aria-label', p.name);
      tr.insertCell().appendChild(input);
      tr.insertCell().textContent = p.meaning;
    }
  }

  // Those changed from their defaults; an empty or non-numeric field goes as null, which the
  // station refuses by name.
  washoutValues() {
    const out = {};
    for (const input of $('motion-washout-rows').querySelectorAll('input')) {
      if (input.value === input.dataset.default) continue;
      const v = input.value.trim() === '' ? NaN : Number(input.value);
      out[input.dataset.name] = Number.isFinite(v) ? v : null;
    }
    return out;
  }

  async make() {
    const source = $('sel-motion').value;
    const fields = { source };
    if (source === 'sea') {
      fields.hs_m = Number($('motion-hs').value);
      fields.tp_s = Number($('motion-tp').value);
      fields.duration_s = Number($('motion-duration').value);
      fields.spectrum = $('motion-spectrum').value;
    } else {
      const f = $(source === 'earthquake' ? 'motion-quake-file' : 'motion-vehicle-file').files[0];
      if (!f) { $('motion-state').textContent = 'choose a record first'; return; }
      fields.csv = await f.text();
      if (source === 'earthquake') { fields.axis = $('motion-axis').value; fields.units = $('motion-units').value; }
      if (source === 'vehicle') { this.washoutRows(); fields.washout = this.washoutValues(); }
    }
    const r = await this.app.link.request('motion_plan', fields);
    $('motion-state').textContent = r.text;
    this.plan = r.ok && r.plan ? r.plan : null;
    $('btn-motion-stream').disabled = !this.plan;
    if (this.plan) this.draw(this.plan);
    else $('motion-canvas').hidden = true;
  }

  // The asked column grey, the done one blue, each to its own scale (a sea's heave is metres,
  // the platform's millimetres), both scales written above.
  draw(plan) {
    const [asked, done, k, label, askedWords, doneWords] = PLOTS[plan.source];
    const s = plan.series, cv = $('motion-canvas');
    cv.hidden = false;
    const w = cv.width, h = cv.height, pad = 28;
    const ctx = cv.getContext('2d');
    ctx.fillStyle = '#0d1117';
    ctx.fillRect(0, 0, w, h);
    const t = s.t, a = s[asked].map((v) => v * k), d = s[done].map((v) => v * k);
    const peak = (vals) => Math.max(1e-9, ...vals.map(Math.abs));
    const limA = peak(a), limD = peak(d);
    const x = (v) => pad + ((w - pad - 6) * v) / t[t.length - 1];
    const y = (v, lim) => h / 2 - ((h / 2 - 16) * v) / lim;
    ctx.strokeStyle = '#30363d';
    ctx.beginPath(); ctx.moveTo(pad, h / 2); ctx.lineTo(w - 6, h / 2); ctx.stroke();
    const line = (vals, lim, colour) => {
      ctx.strokeStyle = colour;
      ctx.lineWidth = 1.2;
      ctx.beginPath();
      vals.forEach((v, i) => (i ? ctx.lineTo(x(t[i]), y(v, lim)) : ctx.moveTo(x(t[i]), y(v, lim))));
      ctx.stroke();
    };
    line(a, limA, '#8b949e');
    line(d, limD, '#58a6ff');
    ctx.font = '11px sans-serif';
    ctx.fillStyle = '#c9d1d9';
    ctx.fillText(`${label}:`, 4, 12);
    ctx.fillStyle = '#8b949e';
    ctx.fillText(`±${fmt(limA, 2)}`, 150, 12);
    ctx.fillStyle = '#58a6ff';
    ctx.fillText(`±${fmt(limD, 2)}`, 220, 12);
    ctx.fillStyle = '#c9d1d9';
    ctx.fillText(`0 to ${fmt(t[t.length - 1], 0)} s`, w - 70, h - 4);
    $('motion-legend').textContent = `grey: ${askedWords}; blue: ${doneWords}`;
  }

  async stream() {
    if (!this.plan) return;
    const r = await this.app.link.request('stream', { name: `${this.plan.source} motion`, csv: this.plan.trajectory });
    if (!r.ok) this.app.log.add('warn', `stream: ${r.text}`);
    $('stream-state').textContent = r.text;
  }
}
