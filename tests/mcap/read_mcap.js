// Reads onestack's MCAP files with the npm @mcap/core reader (zstd: fzstd, lz4: lz4js) and
// compares every message with what the writer says it wrote:
//   node read_mcap.js SAMPLES_DIR
// - <name>.mcap (zstd, lz4, none): opened indexed (summary, chunk and message indexes,
//   CRCs checked), every message in log-time order equal to <name>.json, the statistics'
//   counts right; and read again as a stream, record by record.
// - cut.mcap (no summary, last chunk cut): the stream reader yields every message of the
//   complete chunks (cut.json), then stops at the cut.
// Exit 0: all match; 1: a mismatch; 3: the packages are not installed.
"use strict";
const fs = require("fs");
const path = require("path");
const { mcap, decompressHandlers } = require("./mcap_common.js");
const { McapIndexedReader, McapStreamReader } = mcap;
const dir = process.argv[2];
const crcTable = Array.from({ length: 256 }, (_, i) => {
  let c = i;
  for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
  return c >>> 0;
});
function crc32(u8) {
  let c = 0xffffffff;
  for (const b of u8) c = crcTable[(c ^ b) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}
const hex = (u8) => Buffer.from(u8.buffer, u8.byteOffset, u8.byteLength).toString("hex");
let failed = 0;
function fail(what) {
  failed++;
  console.log("FAIL " + what);
}

function compare(name, got, expected) {
  if (got.length !== expected.length) return fail(`${name}: ${got.length} messages read, ${expected.length} written`);
  for (let i = 0; i < expected.length; i++) {
    const g = got[i], e = expected[i];
    for (const k of ["topic", "schema", "sequence", "log_time", "publish_time", "data"])
      if (String(g[k]) !== String(e[k])) return fail(`${name}: message ${i}: ${k} read ${g[k]}, written ${e[k]}`);
  }
  console.log(`ok   ${name}: ${got.length} messages`);
}

function streamMessages(bytes) {
  const reader = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  reader.append(bytes);
  const schemas = new Map(), channels = new Map(), out = [];
  let error = null;
  for (;;) {
    let rec;
    try {
      rec = reader.nextRecord();
    } catch (e) {
      error = e;
      break;
    }
    if (!rec) break;
    if (rec.type === "Schema") schemas.set(rec.id, rec);
    else if (rec.type === "Channel") channels.set(rec.id, rec);
    else if (rec.type === "Message") {
      const ch = channels.get(rec.channelId);
      out.push({ topic: ch.topic, schema: schemas.get(ch.schemaId).name, sequence: rec.sequence, log_time: rec.logTime,
                 publish_time: rec.publishTime, data: hex(rec.data) });
    }
  }
  return { messages: out, done: reader.done(), error };
}

(async () => {
  for (const name of ["zstd", "lz4", "none"]) {
    const bytes = fs.readFileSync(path.join(dir, name + ".mcap"));
    const expected = JSON.parse(fs.readFileSync(path.join(dir, name + ".json"), "utf8")).messages;
    try {
      const readable = { size: async () => BigInt(bytes.length),
                         read: async (off, len) => bytes.subarray(Number(off), Number(off + len)) };
      const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
      if (reader.chunkIndexes.length < 3) fail(`${name}: ${reader.chunkIndexes.length} chunks, expected several`);
      const stats = reader.statistics;
      const want = JSON.parse(fs.readFileSync(path.join(dir, name + ".json"), "utf8")).stats;
      if (!stats || Number(stats.messageCount) !== expected.length)
        fail(`${name}: statistics count ${stats && stats.messageCount}, written ${expected.length}`);
      else {
        const perTopic = {};
        for (const [id, n] of stats.channelMessageCounts) perTopic[reader.channelsById.get(id).topic] = Number(n);
        const got = { schemas: stats.schemaCount, channels: stats.channelCount, chunks: stats.chunkCount,
                      first: Number(stats.messageStartTime), last: Number(stats.messageEndTime), per_channel: perTopic };
        const canon = (o) => o && typeof o === "object"
          ? "{" + Object.keys(o).sort().map((k) => JSON.stringify(k) + ":" + canon(o[k])).join(",") + "}"
          : JSON.stringify(o);
        if (canon(got) !== canon(want))
          fail(`${name}: statistics ${JSON.stringify(got)}, expected ${JSON.stringify(want)}`);
        if (reader.chunkIndexes.length !== want.chunks) fail(`${name}: ${reader.chunkIndexes.length} chunk indexes`);
      }
      // The data section's CRC (DataEnd, 13 bytes before the summary), which @mcap/core skips.
      const summaryStart = Number(reader.footer.summaryStart);
      const dataEnd = summaryStart - 13;
      const stored = bytes.readUInt32LE(dataEnd + 9);
      if (bytes[dataEnd] !== 0x0f || stored !== crc32(bytes.subarray(0, dataEnd)))
        fail(`${name}: DataEnd CRC ${stored} does not match the data section`);
      // Every summary offset points at a run of records of its opcode, exactly.
      if (reader.summaryOffsetsByOpcode.size < 3) fail(`${name}: ${reader.summaryOffsetsByOpcode.size} summary offsets`);
      for (const [op, so] of reader.summaryOffsetsByOpcode) {
        let at = Number(so.groupStart);
        const end = at + Number(so.groupLength);
        while (at < end && bytes[at] === op) at += 9 + Number(bytes.readBigUInt64LE(at + 1));
        if (at !== end) fail(`${name}: summary offset of opcode ${op} does not cover its records`);
      }
      const got = [];
      for await (const m of reader.readMessages({ validateCrcs: true })) {
        const ch = reader.channelsById.get(m.channelId);
        got.push({ topic: ch.topic, schema: reader.schemasById.get(ch.schemaId).name, sequence: m.sequence, log_time: m.logTime,
                   publish_time: m.publishTime, data: hex(m.data) });
      }
      compare(`${name} (indexed)`, got, expected);
    } catch (e) {
      fail(`${name} (indexed): ${e.message}`);
    }
    const s = streamMessages(bytes);
    if (s.error) fail(`${name} (stream): ${s.error.message}`);
    else if (!s.done) fail(`${name} (stream): the reader did not reach the end magic`);
    else compare(`${name} (stream)`, s.messages, expected);
  }
  const cut = streamMessages(fs.readFileSync(path.join(dir, "cut.mcap")));
  const kept = JSON.parse(fs.readFileSync(path.join(dir, "cut.json"), "utf8")).messages;
  if (cut.done) fail("cut: the reader claims a complete file");
  if (cut.error) fail(`cut: ${cut.error.message} (expected to stop at the cut, not to fail)`);
  compare("cut (stream, complete chunks)", cut.messages, kept);
  process.exit(failed ? 1 : 0);
})();
