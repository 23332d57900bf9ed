// Reads an MCAP file with @mcap/core, an independent reader: indexed, then streamed with
// CRC validation; prints the counts as one JSON line. With TOPIC and OUT, also writes every
// message of that topic, decoded as text, to OUT (one per line).
//   node tools/node/mcap_check.mjs FILE.mcap [TOPIC OUT]
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { open, readFile, writeFile } from "node:fs/promises";

const [path, dumpTopic, dumpPath] = process.argv.slice(2);
const dumped = [];
const decoder = new TextDecoder();
const fh = await open(path, "r");
const readable = {
  size: async () => BigInt((await fh.stat()).size),
  read: async (offset, length) => {
    const buf = new Uint8Array(Number(length));
    await fh.read(buf, 0, Number(length), Number(offset));
    return buf;
  },
};
const reader = await McapIndexedReader.Initialize({ readable });
let n = 0;
const perTopic = {};
for await (const m of reader.readMessages()) {
  const ch = reader.channelsById.get(m.channelId);
  perTopic[ch.topic] = (perTopic[ch.topic] ?? 0) + 1;
  if (dumpTopic !== undefined && ch.topic === dumpTopic) dumped.push(decoder.decode(m.data));
  n++;
}
// The whole file through the streaming reader too, with CRC validation.
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(await readFile(path));
let streamed = 0, rec;
while ((rec = stream.nextRecord())) if (rec.type === "Message") streamed++;
console.log(JSON.stringify({ indexed: n, streamed, perTopic, chunks: reader.chunkIndexes.length,
  stats: reader.statistics ? Number(reader.statistics.messageCount) : -1,
  schemas: [...reader.schemasById.values()].map((s) => s.name) }));
await fh.close();
if (dumpPath !== undefined) await writeFile(dumpPath, dumped.join("\n") + "\n");
