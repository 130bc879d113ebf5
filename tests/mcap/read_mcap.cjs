// Reads an MCAP file with Foxglove's own libraries (the ones its app uses) and prints what it
// found as JSON on stdout, for test_mcap to compare with what the C++ writer wrote:
//   node read_mcap.cjs indexed FILE   summary, metadata, attachments, every message (indexed reader),
//                                     the data section's CRC computed here
//   node read_mcap.cjs stream FILE    every message a streaming reader gets (a file cut short)
// Messages are decoded with @foxglove/rosmsg (the schema's ros2msg text) and
// @foxglove/rosmsg2-serialization (CDR), and re-encoded to check the bytes round-trip.
// Module path: NODE_PATH (the build tree's node_modules). Integers of 64 bits print as strings,
// non-finite numbers and negative zero as "NaN", "Infinity", "-Infinity", "-0".
"use strict";
const fs = require("fs");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { parse } = require("@foxglove/rosmsg");
const { MessageReader, MessageWriter } = require("@foxglove/rosmsg2-serialization");
const { crc32 } = require("@foxglove/crc");
const fzstd = require("fzstd");

const decompressHandlers = {
  zstd: (data, size) => fzstd.decompress(data, new Uint8Array(Number(size))),
};

function plain(v) {
  if (typeof v === "bigint") return v.toString();
  if (typeof v === "number") return Object.is(v, -0) ? "-0" : Number.isFinite(v) ? v : String(v);
  if (ArrayBuffer.isView(v)) return Array.from(v, plain);
  if (Array.isArray(v)) return v.map(plain);
  if (v instanceof Map) return Object.fromEntries([...v].map(([k, x]) => [String(k), plain(x)]));
  if (v && typeof v === "object") return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, plain(x)]));
  return v;
}

const codecs = new Map();  // schema id -> {reader, writer}
function codec(schema) {
  if (!codecs.has(schema.id)) {
    const text = new TextDecoder().decode(schema.data);
    const defs = parse(text, { ros2: true });
    codecs.set(schema.id, { reader: new MessageReader(defs), writer: new MessageWriter(defs) });
  }
  return codecs.get(schema.id);
}

function message(m, channels, schemas) {
  const ch = channels.get(m.channelId);
  const out = { topic: ch.topic, sequence: m.sequence, logTime: m.logTime, publishTime: m.publishTime };
  const schema = schemas.get(ch.schemaId);
  if (ch.messageEncoding === "cdr" && schema && schema.encoding === "ros2msg") {
    const c = codec(schema);
    const value = c.reader.readMessage(m.data);
    out.value = value;
    out.trailingBytes = c.reader.lastReadHadTrailingBytes();
    if (!out.trailingBytes) {
      const again = c.writer.writeMessage(value);
      out.reencodedEqual = again.length === m.data.length && again.every((b, i) => b === m.data[i]);
    }
  }
  return out;
}

function fileReadable(path) {
  const fd = fs.openSync(path, "r");
  const size = fs.fstatSync(fd).size;
  return {
    size: async () => BigInt(size),
    read: async (offset, length) => {
      const buf = new Uint8Array(Number(length));
      fs.readSync(fd, buf, 0, buf.length, Number(offset));
      return buf;
    },
  };
}

async function indexed(path) {
  const r = await McapIndexedReader.Initialize({ readable: fileReadable(path), decompressHandlers });
  const out = {
    header: r.header,
    statistics: r.statistics,
    schemas: [...r.schemasById.values()].map((s) => ({ id: s.id, name: s.name, encoding: s.encoding,
                                                       data: new TextDecoder().decode(s.data) })),
    channels: [...r.channelsById.values()],
    chunkIndexes: r.chunkIndexes.length,
    chunkCompression: [...new Set(r.chunkIndexes.map((c) => c.compression))],
    dataSectionCrc: r.dataSectionCrc,
    // The indexed reader does not check it: the CRC of every byte before the Data End record.
    dataSectionCrcComputed: crc32(fs.readFileSync(path).subarray(0, Number(r.dataEndOffset))),
    metadata: [],
    attachments: [],
    messages: [],
  };
  for await (const m of r.readMetadata()) out.metadata.push({ name: m.name, entries: m.metadata });
  for await (const a of r.readAttachments({ validateCrcs: true }))
    out.attachments.push({ name: a.name, mediaType: a.mediaType, logTime: a.logTime, createTime: a.createTime,
                           data: new TextDecoder().decode(a.data) });
  for await (const m of r.readMessages({ validateCrcs: true })) out.messages.push(message(m, r.channelsById, r.schemasById));
  return out;
}

function stream(path) {
  const r = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  r.append(new Uint8Array(fs.readFileSync(path)));
  const channels = new Map(), schemas = new Map();
  const out = { messages: [], metadata: [] };
  for (let rec; (rec = r.nextRecord()) !== undefined;) {
    if (rec.type === "Schema") schemas.set(rec.id, rec);
    else if (rec.type === "Channel") channels.set(rec.id, rec);
    else if (rec.type === "Message") out.messages.push(message(rec, channels, schemas));
    else if (rec.type === "Metadata") out.metadata.push({ name: rec.name, entries: rec.metadata });
  }
  out.done = r.done();
  out.bytesRemaining = r.bytesRemaining();
  return out;
}

async function main() {
  const [mode, path] = process.argv.slice(2);
  if (!path || (mode !== "indexed" && mode !== "stream")) {
    process.stderr.write("usage: node read_mcap.cjs indexed|stream FILE\n");
    process.exit(2);
  }
  const out = mode === "indexed" ? await indexed(path) : stream(path);
  process.stdout.write(JSON.stringify(plain(out)) + "\n");
}

main().catch((e) => {
  process.stderr.write(`read_mcap: ${e && e.stack ? e.stack : e}\n`);
  process.exit(1);
});
