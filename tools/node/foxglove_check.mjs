// A Foxglove WebSocket client from Foxglove's own package (@foxglove/ws-protocol over `ws`),
// to check stewartctl's live server as Foxglove would see it.
//
//   node foxglove_check.mjs URL SECONDS normal [DUMP]   subscribe to every channel for SECONDS;
//       print per-topic counts, the latency from the server's log time to here (p50, p99, ms),
//       and write each /telemetry message to DUMP (one per line)
//   node foxglove_check.mjs URL SECONDS stall           subscribe, then never read for SECONDS
//   node foxglove_check.mjs URL 0 hostile               malformed, unknown, binary, oversized
//       messages and a broken frame; print what the server answered to each
import foxglove from "@foxglove/ws-protocol";
const { FoxgloveClient } = foxglove;
import { WebSocket } from "ws";
import { writeFileSync } from "node:fs";
import net from "node:net";

const [url, secondsText, mode, dump] = process.argv.slice(2);
const seconds = Number(secondsText);
const nowNs = () => BigInt(Math.round((performance.timeOrigin + performance.now()) * 1e6));
const percentile = (xs, q) => {
  if (xs.length === 0) return null;
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.floor(q * (s.length - 1)))];
};

function connect() {
  const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  return { ws, client: new FoxgloveClient({ ws }) };
}

async function normal() {
  const { client } = connect();
  const topics = new Map();
  const counts = {};
  const stamps = {};  // per topic, the log times received (ns, BigInt)
  const latencies = [];
  const telemetry = [];
  let serverName = null;
  let protocolErrors = 0;
  const decoder = new TextDecoder();
  client.on("serverInfo", (info) => { serverName = info.name; });
  client.on("advertise", (channels) => {
    for (const c of channels) {
      topics.set(client.subscribe(c.id), c.topic);
      counts[c.topic] = 0;
      stamps[c.topic] = [];
    }
  });
  client.on("status", () => { protocolErrors += 1; });
  client.on("message", ({ subscriptionId, timestamp, data }) => {
    const topic = topics.get(subscriptionId);
    counts[topic] += 1;
    stamps[topic].push(timestamp);
    latencies.push(Number(nowNs() - timestamp) / 1e6);
    const text = decoder.decode(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
    JSON.parse(text);  // every payload is JSON
    if (topic === "/telemetry") telemetry.push(text);
  });
  await new Promise((r) => setTimeout(r, seconds * 1000));
  client.close();
  if (dump) writeFileSync(dump, telemetry.join("\n") + "\n");
  // The counts over the stretch every topic covers: the client subscribes to one channel at a
  // time, so frames can reach the first subscription before the last one takes effect, and
  // the end cuts a frame in two. Inside that stretch a frame's channels must all be there.
  const seen = Object.values(stamps).filter((t) => t.length > 0);
  const aligned = {};
  if (seen.length === Object.keys(stamps).length && seen.length > 0) {
    const lo = seen.map((t) => t[0]).reduce((a, b) => (b > a ? b : a));
    const hi = seen.map((t) => t[t.length - 1]).reduce((a, b) => (b < a ? b : a));
    for (const [topic, t] of Object.entries(stamps)) aligned[topic] = t.filter((x) => x >= lo && x <= hi).length;
  }
  console.log(JSON.stringify({ server: serverName, counts, aligned, statusMessages: protocolErrors,
    latency_ms: { p50: percentile(latencies, 0.5), p99: percentile(latencies, 0.99), n: latencies.length } }));
}

async function stall() {
  const { ws, client } = connect();
  client.on("advertise", (channels) => {
    for (const c of channels) client.subscribe(c.id);
    setTimeout(() => ws._socket.pause(), 100);  // and never read again
  });
  await new Promise((r) => setTimeout(r, seconds * 1000));
  console.log(JSON.stringify({ stalled: true }));
  ws.terminate();
}

async function hostile() {
  const results = {};
  // Text the server must answer with an error Status, and stay connected.
  await new Promise((resolve) => {
    const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
    const statuses = [];
    ws.on("message", (data, isBinary) => {
      if (isBinary) return;
      const m = JSON.parse(data.toString());
      if (m.op === "status") statuses.push(m.message);
      if (m.op === "advertise") {
        ws.send("not json {");
        ws.send(JSON.stringify({ op: "publish", topic: "/commands" }));
        ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: -1, channelId: 99 }] }));
        ws.send(JSON.stringify({ op: "unsubscribe", subscriptionIds: ["x"] }));
        ws.send(Buffer.from([0x01, 1, 0, 0, 0, 0xde, 0xad]));  // client message data
      }
      if (statuses.length === 5) {
        results.statuses = statuses;
        results.still_open = ws.readyState === WebSocket.OPEN;
        ws.close();
        resolve();
      }
    });
    setTimeout(() => { if (!results.statuses) { results.statuses = statuses; ws.terminate(); } resolve(); }, 3000);
  });
  // A message above the server's limit: the connection is closed (1009, message too big).
  await new Promise((resolve) => {
    const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
    ws.on("open", () => ws.send("x".repeat(200 * 1024)));
    ws.on("close", (code) => { results.oversized_close = code; resolve(); });
    ws.on("error", () => {});
    setTimeout(() => { if (results.oversized_close === undefined) { results.oversized_close = "still open"; ws.terminate(); } resolve(); }, 3000);
  });
  // No subprotocol of ours: refused at the handshake.
  await new Promise((resolve) => {
    const ws = new WebSocket(url, ["something.else"]);
    ws.on("unexpected-response", (req, res) => { results.wrong_subprotocol = res.statusCode; resolve(); });
    ws.on("open", () => { results.wrong_subprotocol = "accepted"; ws.close(); resolve(); });
    ws.on("error", () => { resolve(); });
  });
  // A broken frame straight on the socket after a good handshake: the server hangs up.
  await new Promise((resolve) => {
    const u = new URL(url);
    const s = net.connect(Number(u.port), u.hostname, () => {
      s.write("GET / HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n" +
              "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n" +
              "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n");
      // A whole frame header with the reserved bits and a reserved opcode set, masked, empty.
      setTimeout(() => s.write(Buffer.from([0xff, 0x80, 0x11, 0x22, 0x33, 0x44])), 200);
    });
    s.on("error", () => {});
    let answer = Buffer.alloc(0);
    s.on("data", (d) => { answer = Buffer.concat([answer, d]); });
    s.on("close", () => {
      // After the 101 the server's last words: a close frame (0x88) with its code, then EOF.
      const text = answer.toString("latin1");
      const at = text.indexOf("\r\n\r\n") + 4;
      const frames = answer.subarray(at);
      let code = null;
      for (let i = 0; i + 3 < frames.length; i++) {
        if (frames[i] === 0x88 && frames[i + 1] === 0x02) code = frames[i + 2] * 256 + frames[i + 3];
      }
      results.broken_frame = { upgraded: text.startsWith("HTTP/1.1 101"), closed: true, close_code: code };
      resolve();
    });
    setTimeout(() => { if (results.broken_frame === undefined) { results.broken_frame = "still open"; s.destroy(); } resolve(); }, 3000);
  });
  console.log(JSON.stringify(results));
}

await { normal, stall, hostile }[mode]();
process.exit(0);
