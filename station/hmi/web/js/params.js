// The parameter editor, from the platform's own table (param_list): units, limits, where a
// change is accepted, modified marks; a change is sent on Enter, and judged by the firmware
// like any command. Backup to a JSON file, and restore from one (checked whole by
// stewartctl against the table before anything is sent).
import { $, el, confirmDialog, download } from './ui.js';

function num(v) { return Number.isInteger(v) ? `${v}` : `${Number(v.toPrecision(6))}`; }

export class Params {
  constructor(app) {
    this.app = app;
    this.rows = [];
    $('btn-params-load').onclick = () => this.load();
    $('btn-params-save').onclick = () => this.save();
    $('btn-params-backup').onclick = () => this.backup();
    $('params-restore').onchange = (e) => this.restore(e.target);
    $('params-modified').onchange = () => this.render();
    $('params-filter').oninput = () => this.render();
    document.querySelector('[data-panel=params]').addEventListener('click', () => { if (this.rows.length === 0) this.load(); });
  }

  async load() {
    const r = await this.app.link.request('param_list');
    $('params-state').textContent = r.text;
  }

  onParams(m) {
    this.rows = m.rows;
    this.unsaved = m.unsaved;
    this.render();
  }

  render() {
    const onlyModified = $('params-modified').checked;
    const filter = $('params-filter').value.trim().toLowerCase();
    const body = $('params-rows');
    body.replaceChildren();
    for (const r of this.rows) {
      if (onlyModified && !r.modified) continue;
      if (filter && !r.name.includes(filter)) continue;
      const settable = r.modes_text !== 'read-only';
      let cell;
      if (settable) {
        const input = el('input', { type: 'number', value: num(r.value), step: r.integer ? 1 : 'any', class: 'needs-control',
          'data-name': r.name, 'aria-label': r.name });
        // 'change' comes on Enter and on leaving the field: one send per edit.
        input.addEventListener('change', () => this.set(r, input));
        cell = el('td', {}, input);
      } else {
        cell = el('td', { text: num(r.value) });
      }
      // The default is in the row's tooltip and on its reset button: the panel is narrow.
      const reset = settable && r.modified
        ? el('button', { class: 'small needs-control', text: '↺', title: `back to the default, ${num(r.default)}`,
          'aria-label': `reset ${r.name} to ${num(r.default)}`, onclick: () => this.reset(r) }) : '';
      const tr = el('tr', { class: `${r.modified ? 'modified' : ''} ${settable ? '' : 'readonly'}`,
        title: `${r.meaning || ''} (default ${num(r.default)}; set in: ${r.modes_text})` },
        el('td', { class: 'name', text: r.name }), cell, el('td', { text: r.unit }),
        el('td', { class: 'range', text: `${num(r.min)} … ${num(r.max)}` }), el('td', {}, reset));
      body.append(tr);
    }
    const modified = this.rows.filter((r) => r.modified).length;
    // The last action's answer stays next to the table's state, which the answer re-reads.
    $('params-state').textContent = `${this.rows.length} parameters, ${modified} modified` +
      `${this.unsaved ? '; changes NOT saved on the platform' : ''}${this.lastAction ? ` · ${this.lastAction}` : ''}`;
    this.app.refresh();
  }

  async set(row, input) {
    const v = Number(input.value);
    if (input.value === '' || !Number.isFinite(v)) { input.value = num(row.value); return; }
    if (v === row.value) return;
    const r = await this.app.link.request('param_set', { name: row.name, value: v });  // the event log has it
    this.lastAction = `${row.name}: ${r.text}`;
    if (!r.ok) input.value = num(row.value);
    this.render();
  }

  async reset(row) {
    const r = await this.app.link.request('param_reset', { name: row.name });
    this.app.log.add(r.ok ? 'info' : 'warn', `param reset ${row.name}: ${r.text}`);
  }

  async save() {
    const r = await this.app.link.request('param_save');
    this.app.log.add(r.ok ? 'info' : 'warn', `param save: ${r.text}`);
  }

  async backup() {
    const r = await this.app.link.request('param_backup');
    if (!r.ok) { this.app.log.add('warn', `backup: ${r.text}`); return; }
    const stamp = new Date().toISOString().slice(0, 19).replace(/[:T]/g, '-');
    download(`stewart-params-${stamp}.json`, JSON.stringify(r.backup, null, 2));
    this.app.log.add('info', `backup: ${r.text} downloaded`);
  }

  async restore(input) {
    const f = input.files[0];
    input.value = '';
    if (!f) return;
    let backup;
    try { backup = JSON.parse(await f.text()); } catch (e) {
      this.app.log.add('error', `restore: ${f.name} is not JSON (${e.message})`);
      return;
    }
    const n = backup && backup.params ? Object.keys(backup.params).length : 0;
    if (!(await confirmDialog('Restore parameters?', `${f.name}: ${n} values. Those that differ are set on the platform (not saved until you save).`, 'Restore'))) return;
    const r = await this.app.link.request('param_restore', { backup, save: false });
    this.app.log.add(r.ok ? 'info' : 'error', `restore ${f.name}: ${r.text}`);
    for (const p of r.problems || []) this.app.log.add('error', `  ${p}`);
    this.lastAction = `restore ${f.name}: ${r.text}`;
    this.render();
  }
}
