// Decodes a recorded scenario run the way Foxglove does (docs/recording.md):
//   node decode_trip.js DIR TOPIC...
// DIR holds <scenario>/<vehicle>/trip.mcap (onestack scenario run --record). The file is
// opened with the npm @mcap/core indexed reader (summary, chunk indexes, CRCs); every
// channel's ros2msg schema is parsed by @foxglove/rosmsg; every message is decoded by
// @foxglove/rosmsg2-serialization's MessageReader and written again by its MessageWriter,
// which must give the recorded bytes exactly (the schema describes the payload, no byte
// left over). The standard types' definitions in the file must equal those of
// @foxglove/rosmsg-msgs-common (ROS 2 Humble). Every TOPIC named must have messages.
// Exit 0: all hold; 1: a mismatch; 3: the packages are not installed.
"use strict";
const fs = require("fs");
const path = require("path");
const { need, mcap, decompressHandlers } = require("./mcap_common.js");
const { McapIndexedReader } = mcap;
const { parse } = need("@foxglove/rosmsg");
const { MessageReader, MessageWriter } = need("@foxglove/rosmsg2-serialization");
const { ros2humble: ros2 } = need("@foxglove/rosmsg-msgs-common");
let failed = 0;
function fail(what) {
  failed++;
  console.log("FAIL " + what);
}
function find(dir, name) {
  for (const e of fs.readdirSync(dir, { withFileTypes: true })) {
    const p = path.join(dir, e.name);
    if (e.isDirectory()) {
      const f = find(p, name);
      if (f) return f;
    } else if (e.name === name) return p;
  }
  return null;
}
// A field as both sides describe it (names, types, arrays; constants by name and value).
const field = (f) => JSON.stringify([f.name, f.type, !!f.isArray, f.arrayLength ?? null, !!f.isComplex,
                                     !!f.isConstant, f.isConstant ? String(f.value) : null]);

(async () => {
  const [dir, ...topics] = process.argv.slice(2);
  const file = find(dir, "trip.mcap");
  if (!file) {
    fail(`no trip.mcap under ${dir}`);
    process.exit(1);
  }
  const bytes = fs.readFileSync(file);
  const readable = { size: async () => BigInt(bytes.length), read: async (o, n) => bytes.subarray(Number(o), Number(o + n)) };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  const codecs = new Map();
  for (const [id, ch] of reader.channelsById) {
    const schema = reader.schemasById.get(ch.schemaId);
    if (ch.messageEncoding !== "cdr" || schema.encoding !== "ros2msg") {
      fail(`${ch.topic}: encodings ${ch.messageEncoding} / ${schema.encoding}, not cdr / ros2msg`);
      continue;
    }
    const defs = parse(new TextDecoder().decode(schema.data), { ros2: true });
    for (const d of defs) {
      const name = d.name ?? schema.name.replace("/msg/", "/");
      const std = ros2[name];
      if (!std) {
        if (!name.startsWith("onestack_msgs/")) fail(`${ch.topic}: ${name} is neither standard nor onestack_msgs`);
        continue;
      }
      const a = d.definitions.map(field).join("\n"), b = std.definitions.map(field).join("\n");
      if (a !== b) fail(`${ch.topic}: the schema's ${name} differs from ROS 2 Humble's:\n${a}\n--- vs ---\n${b}`);
    }
    codecs.set(id, { reader: new MessageReader(defs), writer: new MessageWriter(defs), n: 0 });
  }
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    const c = codecs.get(m.channelId);
    if (!c) continue;
    const ch = reader.channelsById.get(m.channelId);
    let msg;
    try {
      msg = c.reader.readMessage(m.data);
    } catch (e) {
      fail(`${ch.topic} #${c.n}: does not decode: ${e.message}`);
      continue;
    }
    const again = c.writer.writeMessage(msg);
    if (Buffer.compare(Buffer.from(again), Buffer.from(m.data)) !== 0) {
      if (c.bad === undefined) fail(`${ch.topic} #${c.n}: written again ${again.length} bytes differ from the recorded ${m.data.length}`);
      c.bad = true;
    }
    const st = msg.header && msg.header.stamp;  // Foxglove's time: {sec, nsec}
    if (st && !(st.sec >= 0 && st.nsec >= 0 && st.nsec < 1e9))
      fail(`${ch.topic} #${c.n}: stamp ${JSON.stringify(msg.header.stamp)}`);
    c.n++;
  }
  const stats = reader.statistics;
  for (const [id, n] of stats.channelMessageCounts) {
    const ch = reader.channelsById.get(id);
    if (codecs.has(id) && Number(n) !== codecs.get(id).n) fail(`${ch.topic}: ${codecs.get(id).n} decoded, statistics say ${n}`);
  }
  const byTopic = new Map([...reader.channelsById].map(([id, ch]) => [ch.topic, codecs.get(id)]));
  for (const t of topics) {
    const c = byTopic.get(t);
    if (!c || c.n === 0) fail(`${t}: no messages recorded`);
  }
  let total = 0;
  for (const c of codecs.values()) total += c.n;
  console.log(`${failed ? "FAIL" : "ok  "} ${file}: ${codecs.size} channels, ${total} messages decoded and written again`);
  process.exit(failed ? 1 : 0);
})().catch((e) => {
  console.log("FAIL " + e.stack);
  process.exit(1);
});
