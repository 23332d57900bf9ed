// The page's one WebSocket to stewartctl serve: requests with an id and a promise for the
// answer, every other message to the subscribers, and a reconnect when it drops.
export class Link {
  constructor(onMessage, onState) {
    this.onMessage = onMessage;
    this.onState = onState;
    this.pending = new Map();
    this.nextId = 1;
    this.ws = null;
    this.open = false;
    this.lastMessageMs = 0;
    this.connect();
  }

  connect() {
    const ws = new WebSocket(`ws://${location.host}/ws`);
    this.ws = ws;
    ws.onopen = () => { this.open = true; this.onState(true); };
    ws.onclose = () => {
      this.open = false;
      for (const [, p] of this.pending) p.resolve({ ok: false, text: 'the connection to stewartctl closed' });
      this.pending.clear();
      this.onState(false);
      setTimeout(() => this.connect(), 1000);
    };
    ws.onmessage = (ev) => {
      this.lastMessageMs = performance.now();
      let m;
      try { m = JSON.parse(ev.data); } catch { return; }
      if (m.type === 'result' && this.pending.has(m.id)) {
        const p = this.pending.get(m.id);
        this.pending.delete(m.id);
        p.resolve(m);
      }
      this.onMessage(m);
    };
  }

  // Resolves with the server's answer ({ok, text, ...}); never rejects.
  request(op, fields = {}) {
    if (!this.open) return Promise.resolve({ ok: false, text: 'not connected to stewartctl' });
    const id = this.nextId++;
    return new Promise((resolve) => {
      this.pending.set(id, { resolve });
      this.ws.send(JSON.stringify({ op, id, ...fields }));
    });
  }

  // Fire and forget (the page's own heartbeat).
  notify(op) {
    if (!this.open) return;
    this.ws.send(JSON.stringify({ op }));
  }
}
