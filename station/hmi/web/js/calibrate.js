// The calibration wizard over the calibrate command: what to check before, each phase as
// the firmware reports it, the result per leg, then save or discard (stewartctl put the
// previous values aside when it started, and puts them back on discard).
import { $, el } from './ui.js';

const RUNNING = ['retracting', 'reversing', 'extending', 'homing'];
const ENDS = ['passed', 'failed', 'aborted'];

export class Calibrate {
  constructor(app) {
    this.app = app;
    this.started = false;  // this page started one, or saw one run
    this.decided = false;
    for (const c of document.querySelectorAll('.cal-check')) c.onchange = () => app.refresh();
    $('btn-cal-start').onclick = () => this.start();
    $('btn-cal-save').onclick = () => this.finish('calibrate_save');
    $('btn-cal-discard').onclick = () => this.finish('calibrate_discard');
    $('btn-cal-again').onclick = () => { this.started = false; this.decided = false; this.render(); };
  }

  onHello(m) {
    this.phases = RUNNING.concat(['result']);
    this.results = m.tables.cal_results;
    this.render();
  }

  async start() {
    const r = await this.app.link.request('calibrate', { confirmed: true });
    if (r.ok) { this.started = true; this.decided = false; }
    else this.app.log.add('warn', `calibrate: ${r.text}`);
    this.render();
  }

  async finish(op) {
    const r = await this.app.link.request(op);
    this.app.log.add(r.ok ? 'info' : 'warn', `${op === 'calibrate_save' ? 'save' : 'discard'}: ${r.text}`);
    $('cal-summary').textContent = r.text;
    if (r.ok) this.decided = true;
    this.app.refresh();
  }

  onTelemetry(t) {
    if (this.app.replaying) return;  // the wizard follows the live platform only
    if (RUNNING.includes(t.calibration.phase) || t.mode === 'calibrate') this.started = true;
    if (t.calibration.phase !== this.lastPhase) {
      this.lastPhase = t.calibration.phase;
      this.render();
    }
  }

  render() {
    const t = this.app.telemetry;
    const phase = t ? t.calibration.phase : 'none';
    const steps = $('cal-steps');
    const at = RUNNING.indexOf(phase);
    const ended = ENDS.includes(phase);
    steps.replaceChildren(...RUNNING.concat(['result']).map((p, i) => {
      let cls = '';
      if (this.started && (ended || i < at)) cls = 'done';
      if (this.started && i === at) cls = 'now';
      if (p === 'result' && this.started && ended) cls = phase === 'passed' ? 'done' : 'failed';
      return el('li', { class: cls, text: p === 'result' && ended && this.started ? phase : p });
    }));
    const showResult = this.started && ended;
    $('cal-before').hidden = this.started;
    $('cal-result').hidden = !showResult;
    if (showResult && t) {
      const c = t.calibration;
      const rows = $('cal-rows');
      rows.replaceChildren(...c.result.map((res, i) => el('tr', {},
        el('td', { text: `${i + 1}` }), el('td', { text: `${c.retracted[i]}` }), el('td', { text: `${c.extended[i]}` }),
        el('td', { text: `${c.extended[i] - c.retracted[i]}` }),
        el('td', { class: res === 'ok' ? 'ok' : 'bad', text: res }))));
      if (!this.decided) {
        $('cal-summary').textContent = phase === 'passed'
          ? 'Every leg passed. The new codes are applied, not saved: save them, or discard them to go back to the previous ones.'
          : `Calibration ${phase}${c.reason !== 'none' ? ` (${c.reason})` : ''}: nothing was applied.`;
      }
    }
  }

  refresh() {
    const t = this.app.telemetry, s = this.app.status;
    const ticked = [...document.querySelectorAll('.cal-check')].every((c) => c.checked);
    $('btn-cal-start').dataset.blocked = !ticked || !t || t.mode !== 'idle' ? '1' : '';
    const pending = !!(s && s.calibration_pending) && !this.decided;
    $('btn-cal-save').dataset.blocked = pending && t && t.calibration.phase === 'passed' ? '' : '1';
    $('btn-cal-discard').dataset.blocked = pending ? '' : '1';
  }
}
