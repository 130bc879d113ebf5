// A Foxglove WebSocket client built on Foxglove's own client library (@foxglove/ws-protocol, the
// protocol code its app uses) and `ws`, for test_mcap's bridge test:
//   node foxglove_client.cjs URL COUNT TOPIC...
// subscribes to each TOPIC once it is advertised, decodes every message with the advertised
// ros2msg schema (@foxglove/rosmsg, @foxglove/rosmsg2-serialization) and prints, once it has
// COUNT messages of every topic, JSON on stdout: the server info, the advertised channels, how
// many messages each topic got, and the first 1000 messages (topic, timestamp, decoded value).
// Gives up after 20 s (exit 1).
"use strict";
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");
const { parse } = require("@foxglove/rosmsg");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");

function plain(v) {
  if (typeof v === "bigint") return v.toString();
  if (typeof v === "number") return Object.is(v, -0) ? "-0" : Number.isFinite(v) ? v : String(v);
  if (ArrayBuffer.isView(v)) return Array.from(v, plain);
  if (Array.isArray(v)) return v.map(plain);
  if (v && typeof v === "object") return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, plain(x)]));
  return v;
}

const [url, countText, ...topics] = process.argv.slice(2);
const count = Number(countText);
if (!url || !(count > 0) || topics.length === 0) {
  process.stderr.write("usage: node foxglove_client.cjs URL COUNT TOPIC...\n");
  process.exit(2);
}
const out = { serverInfo: null, channels: [], messages: [] };
const readers = new Map();  // subscription id -> {topic, reader}
const received = new Map(topics.map((t) => [t, 0]));
const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const timer = setTimeout(() => {
  process.stderr.write(`foxglove_client: gave up; received ${JSON.stringify([...received])}\n`);
  process.exit(1);
}, 20000);
client.on("error", (e) => {
  process.stderr.write(`foxglove_client: ${e && e.stack ? e.stack : e}\n`);
  process.exit(1);
});
client.on("serverInfo", (info) => { out.serverInfo = info; });
client.on("advertise", (channels) => {
  for (const ch of channels) {
    out.channels.push(ch);
    if (!received.has(ch.topic)) continue;
    const reader = new MessageReader(parse(ch.schema, { ros2: true }));
    readers.set(client.subscribe(ch.id), { topic: ch.topic, reader });
  }
});
client.on("message", ({ subscriptionId, timestamp, data }) => {
  const r = readers.get(subscriptionId);
  if (!r || received.get(r.topic) >= count) return;
  received.set(r.topic, received.get(r.topic) + 1);
  const value = r.reader.readMessage(data);
  if (out.messages.length < 1000) out.messages.push({ topic: r.topic, timestamp: timestamp, value: value });
  if ([...received.values()].every((n) => n >= count)) {
    clearTimeout(timer);
    out.received = Object.fromEntries(received);
    client.close();
    // A pipe's writes are asynchronous in Node: exit once the whole text is out.
    process.stdout.write(JSON.stringify(plain(out)) + "\n", () => process.exit(0));
  }
});
