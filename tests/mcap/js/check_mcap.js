// Cross-check of our MCAP files with Foxglove's own libraries (the readers Foxglove Studio uses).
//   node check_mcap.js check FILE.mcap EXPECTED.json   read + decode, compare with the expectations
//   node check_mcap.js write OUT.mcap                   write a file with @mcap/core's writer (our
//                                                       reader must accept it)
// Exit 0 = agreement, 1 = a mismatch (printed), 2 = usage.
"use strict";
const fs = require("fs");
const { McapIndexedReader, McapStreamReader, McapWriter } = require("@mcap/core");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");
const { crc32 } = require("@foxglove/crc");

function fail(msg) {
  console.error("MISMATCH: " + msg);
  process.exit(1);
}

function get(obj, path) {
  let v = obj;
  for (const part of path.split(".")) {
    if (v === undefined || v === null) return undefined;
    v = v[/^\d+$/.test(part) ? Number(part) : part];
  }
  return v;
}

async function check(file, expectedFile) {
  const buf = new Uint8Array(fs.readFileSync(file));
  const expected = JSON.parse(fs.readFileSync(expectedFile, "utf8"));

  // 1. Linear read with CRC validation (chunk CRCs), as a streaming consumer does.
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(buf);
  let streamed = 0;
  for (let rec; (rec = stream.nextRecord()); ) if (rec.type === "Message") streamed++;
  if (!stream.done()) fail("stream reader did not reach the end of the file");
  if (streamed !== expected.length) fail(`stream reader: ${streamed} messages, expected ${expected.length}`);

  // 2. Indexed read from the footer/summary (how Foxglove opens a file), summary CRC checked.
  const readable = {
    size: async () => BigInt(buf.length),
    read: async (offset, size) => buf.subarray(Number(offset), Number(offset + size)),
  };
  const reader = await McapIndexedReader.Initialize({ readable });
  if (reader.header.profile !== "") fail(`profile '${reader.header.profile}'`);
  if (Number(reader.statistics.messageCount) !== expected.length) fail("statistics messageCount");
  // Data section CRC: @mcap/core does not check it; the range is file start .. DataEnd record.
  if (reader.dataSectionCrc !== undefined) {
    const crc = crc32(buf.subarray(0, Number(reader.dataEndOffset)));
    if (crc !== reader.dataSectionCrc) fail(`data section CRC ${crc} != stored ${reader.dataSectionCrc}`);
  } else {
    fail("no data section CRC stored");
  }

  // 3. Decode every message from its channel's omgidl schema.
  const decoders = new Map();
  for (const [id, ch] of reader.channelsById) {
    if (ch.messageEncoding !== "cdr") fail(`channel ${ch.topic} encoding ${ch.messageEncoding}`);
    const schema = reader.schemasById.get(ch.schemaId);
    if (!schema || schema.encoding !== "omgidl") fail(`channel ${ch.topic}: no omgidl schema`);
    const text = new TextDecoder().decode(schema.data);
    decoders.set(id, new MessageReader(schema.name, parseIDL(text)));
  }
  let k = 0;
  let fields = 0;
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    const exp = expected[k];
    const ch = reader.channelsById.get(m.channelId);
    if (!exp) fail("more messages than expected");
    if (ch.topic !== exp.topic) fail(`message ${k}: topic ${ch.topic}, expected ${exp.topic}`);
    if (String(m.logTime) !== exp.log_time) fail(`message ${k}: logTime ${m.logTime} != ${exp.log_time}`);
    if (String(m.publishTime) !== exp.publish_time) fail(`message ${k}: publishTime ${m.publishTime}`);
    if (m.sequence !== exp.sequence) fail(`message ${k}: sequence ${m.sequence}`);
    const msg = decoders.get(m.channelId).readMessage(m.data);
    for (const [path, kind, value] of exp.fields) {
      const v = get(msg, path);
      let ok;
      if (kind === "int") ok = v !== undefined && BigInt(v) === BigInt(value);
      else if (kind === "float") ok = typeof v === "number" && Math.abs(v - Number(value)) <= 1e-12 * Math.max(1, Math.abs(Number(value)));
      else if (kind === "bool") ok = v === (value === "true");
      else ok = v === value;
      if (!ok) fail(`${exp.topic} message ${k}: ${path} decoded as ${v}, expected ${value}`);
      fields++;
    }
    k++;
  }
  if (k !== expected.length) fail(`indexed reader: ${k} messages, expected ${expected.length}`);
  console.log(`@mcap/core + omgidl: ${k} messages on ${reader.channelsById.size} channels, ` +
              `${reader.chunkIndexes.length} chunks, ${fields} fields decoded and equal`);
}

async function write(out) {
  const chunks = [];
  let position = 0n;
  const writable = {
    position: () => position,
    write: async (data) => {
      chunks.push(Buffer.from(data));
      position += BigInt(data.byteLength);
    },
  };
  const w = new McapWriter({ writable, chunkSize: 300 });
  await w.start({ profile: "", library: "mcap-js" });
  const schemaId = await w.registerSchema({ name: "S", encoding: "omgidl", data: new TextEncoder().encode("struct S { long x; };") });
  const a = await w.registerChannel({ schemaId, topic: "a", messageEncoding: "cdr", metadata: new Map() });
  const b = await w.registerChannel({ schemaId, topic: "b", messageEncoding: "cdr", metadata: new Map([["k", "v"]]) });
  for (let i = 0; i < 50; i++) {
    const data = new Uint8Array([0, 1, 0, 0, i, 0, 0, 0]);
    await w.addMessage({ channelId: i % 3 ? a : b, sequence: i, logTime: BigInt(1000 + i), publishTime: BigInt(900 + i), data });
  }
  await w.end();
  fs.writeFileSync(out, Buffer.concat(chunks));
  console.log(`wrote ${out}: 50 messages (topics a: 33, b: 17)`);
}

const [, , cmd, ...args] = process.argv;
(async () => {
  if (cmd === "check" && args.length === 2) await check(args[0], args[1]);
  else if (cmd === "write" && args.length === 1) await write(args[0]);
  else {
    console.error("usage: node check_mcap.js check FILE.mcap EXPECTED.json | write OUT.mcap");
    process.exit(2);
  }
})().catch((e) => fail(e.stack || String(e)));
