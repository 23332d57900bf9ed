// The banner, always in view: the link's state and health, the mode, who is in control,
// and the faults with their meaning from the firmware's table.
import { $, el, fmt, RAD } from './ui.js';

export class Banner {
  constructor(app) { this.app = app; this.faultKey = ''; }

  render(ageMs) {
    const a = this.app, s = a.status, t = a.telemetry;
    const dot = $('b-dot');
    let state, cls;
    if (!a.link.open) { state = 'NO CONNECTION to stewartctl'; cls = 'bad'; }
    else if (!s) { state = 'connected, waiting for the link state'; cls = 'warn'; }
    else if (a.lastTelemetryMs === 0) { state = `${s.link_name}: NO TELEMETRY`; cls = 'bad'; }
    else if (!a.live) { state = `${s.link_name}: STALE (${fmt(ageMs / 1000, 1)} s old)`; cls = 'bad'; }
    else { state = `${s.link_name}: live`; cls = 'ok'; }
    dot.className = `dot ${cls}`;
    $('b-state').textContent = state;
    $('b-age').textContent = a.lastTelemetryMs === 0 ? '–' : `${fmt(ageMs, 0)} ms`;
    if (s) {
      const l = s.link;
      $('b-crc').textContent = `${l.crc_errors}`;
      $('b-lost').textContent = `${l.telemetry_lost} frames${a.seqGaps ? ` · this tab missed ${a.seqGaps}` : ''}`;
      $('b-hb').textContent = s.heartbeat
        ? `on, ${l.heartbeat_acks}/${l.heartbeats_sent} acked${l.heartbeat_nack ? ` · refused: ${l.heartbeat_nack}` : ''}`
        : 'OFF';
      $('b-rtt').textContent = l.rtt_ms.median === null ? '–' : `${fmt(l.rtt_ms.median, 2)} ms`;
      const owner = $('b-owner');
      if (s.controller === 0) owner.textContent = 'nobody';
      else if (s.controller === a.you) owner.textContent = 'YOU';
      else owner.textContent = s.controller_name || `tab ${s.controller} (${s.controller_peer || '?'})`;
      owner.classList.toggle('you', s.controller === a.you);
      $('btn-control').textContent = a.inControl ? 'Release' : 'Take control';
    }
    if (t) {
      const m = $('b-mode');
      m.textContent = t.mode.toUpperCase() + (t.mode === 'run' ? ` · ${t.scenario}` : '');
      m.className = `mode-${t.mode}`;
      $('b-controller').textContent = t.controller;
      $('b-estimator').textContent = t.estimator;
      this.faults(t);
    }
  }

  faults(t) {
    const key = t.faults.join(',');
    const box = $('faults');
    box.hidden = t.faults.length === 0;
    $('faults-mode').textContent = t.faults.length ? `${t.faults.length} latched; the platform is in ${t.mode.toUpperCase()}` : '';
    if (key === this.faultKey) return;
    this.faultKey = key;
    const table = this.app.hello ? this.app.hello.tables.faults : [];
    const list = $('faults-list');
    list.replaceChildren();
    for (const name of t.faults) {
      const f = table.find((x) => x.name === name);
      list.append(el('li', {}, el('span', { class: 'fname', text: name }), ` — ${f ? f.meaning : 'not in this page\'s table'}`,
        f ? el('div', { class: 'fmore', text: `Action: ${f.action}. Clear: ${f.clear}.` }) : ''));
    }
  }

  pose(t) {
    const rows = document.querySelectorAll('#pose-table tbody tr');
    const put = (row, q) => {
      const cells = row.querySelectorAll('td');
      for (let i = 0; i < 6; i++) cells[i].textContent = i < 3 ? fmt(q[i] * 1e3, 1) : fmt(q[i] * RAD, 2);
    };
    put(rows[0], t.pose);
    put(rows[1], t.reference);
    // With frames set, what the operator commands in: the estimate in the user's frames.
    const user = t.frames && !t.frames.default && Array.isArray(t.pose_user);
    rows[2].hidden = !user;
    if (user) put(rows[2], t.pose_user);
  }
}
