// Recordings: start and stop an MCAP recording of the link (in stewartctl's recordings
// folder), and replay one into this page (the view and the charts; the banner and the
// controls stay live).
import { $, el, fmt } from './ui.js';

export class Recordings {
  constructor(app) {
    this.app = app;
    $('btn-rec-start').onclick = () => this.send('record_start');
    $('btn-rec-stop').onclick = () => this.send('record_stop');
    $('btn-rec-list').onclick = () => this.list();
    document.querySelector('[data-panel=recordings]').addEventListener('click', () => this.list());
  }

  async send(op) {
    const r = await this.app.link.request(op);
    this.app.log.add(r.ok ? 'info' : 'warn', `${op === 'record_start' ? 'record' : 'stop recording'}: ${r.text}`);
    this.list();
  }

  async list() {
    const r = await this.app.link.request('recordings');
    const ul = $('rec-list');
    ul.replaceChildren();
    for (const f of r.files || []) {
      ul.append(el('li', {}, el('span', { text: `${f.file}  ${fmt(f.bytes / 1e6, 1)} MB` }),
        el('button', { class: 'small', text: 'Replay', 'data-file': f.file, onclick: () => this.replay(f.file) })));
    }
    if (!r.files || r.files.length === 0) ul.append(el('li', { text: r.ok ? `none yet in ${r.dir}` : r.text }));
  }

  async replay(file) {
    const r = await this.app.link.request('replay', { file, speed: 1 });
    this.app.log.add(r.ok ? 'info' : 'warn', `replay ${file}: ${r.text}${r.ok ? ` (${fmt(r.duration_s, 1)} s)` : ''}`);
    if (r.ok) this.app.startReplay(file);
  }

  refresh() {
    const s = this.app.status;
    const rec = s && s.recording;
    $('btn-rec-start').disabled = !!rec || !this.app.link.open;
    $('btn-rec-stop').disabled = !rec;
    $('rec-state').textContent = rec ? `● recording ${rec.file}: ${rec.messages} messages` : 'not recording';
  }
}
