// The event log: every command from every tab and its answer, as stewartctl reports them.
import { el } from './ui.js';

const KEEP = 300;

export class Log {
  constructor(list) { this.list = list; }

  add(level, text) {
    const t = new Date();
    const stamp = t.toTimeString().slice(0, 8);
    this.list.append(el('li', { class: level }, el('span', { class: 'time', text: `${stamp} ` }), text));
    while (this.list.children.length > KEEP) this.list.firstChild.remove();
    this.list.scrollTop = this.list.scrollHeight;
  }
}
