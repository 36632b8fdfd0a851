// `eventfleet run --mcap` read by the MCAP project's own TypeScript library, npm @mcap/core
// (https://mcap.dev/spec): the file is opened with McapIndexedReader (the summary, the chunk indexes,
// every chunk CRC and the summary CRC checked) and streamed with McapStreamReader (every record in
// order, CRCs checked); the data section CRC is recomputed here. zstd chunks are decompressed with npm
// fzstd and lz4 frames with npm lz4js. Then the content: every channel has messages, every message
// follows its channel's JSON Schema, the poses are exactly 50 Hz, the events match the --json document's,
// and --json prints the same bytes with and without --mcap.
//   node mcap_read_test.cjs EVENTFLEET_BINARY SCENARIO
// Exit 0 and "N passed, 0 failed" when every check holds; each failed check is printed by name.
"use strict";
const assert = require("node:assert/strict");
const { spawnSync } = require("node:child_process");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");
const { createRequire } = require("node:module");

const webRequire = createRequire(path.join(__dirname, "..", "..", "web", "package.json"));
const { McapIndexedReader, McapStreamReader } = webRequire("@mcap/core");
const fzstd = webRequire("fzstd");
const lz4 = webRequire("lz4js");

const DURATION = 20;  // s of simulated time
const decompressHandlers = {
  zstd: (data, size) => {
    const out = fzstd.decompress(data, new Uint8Array(Number(size)));
    assert.equal(out.length, Number(size), "zstd: decompressed size");
    return out;
  },
  lz4: (data, size) => {
    const out = new Uint8Array(Number(size));
    assert.equal(lz4.decompressFrame(data, out), Number(size), "lz4: decompressed size");
    return out;
  },
};

// CRC-32 (IEEE), bit by bit: an independent check of Data End's data_section_crc.
function crc32(bytes) {
  let c = 0xffffffff;
  for (const b of bytes) {
    c ^= b;
    for (let k = 0; k < 8; ++k) c = (c >>> 1) ^ (0xedb88320 & -(c & 1));
  }
  return (c ^ 0xffffffff) >>> 0;
}

// The JSON Schema keywords the log's schemas use: type (or a list of types), properties, required,
// items, enum, minimum, maximum. Returns the first violation, or null.
function violation(schema, value, where = "$") {
  const types = schema.type === undefined ? [] : [].concat(schema.type);
  const typeOf = (v) => (v === null ? "null" : Array.isArray(v) ? "array" : Number.isInteger(v) ? "integer" : typeof v);
  if (types.length && !types.some((t) => t === typeOf(value) || (t === "number" && typeOf(value) === "integer")))
    return `${where}: ${JSON.stringify(value)} is not of type ${types.join("|")}`;
  if (schema.enum && !schema.enum.includes(value)) return `${where}: ${JSON.stringify(value)} not in ${schema.enum}`;
  if (schema.minimum !== undefined && typeof value === "number" && value < schema.minimum) return `${where}: below minimum`;
  if (schema.maximum !== undefined && typeof value === "number" && value > schema.maximum) return `${where}: above maximum`;
  if (typeOf(value) === "object") {
    for (const key of schema.required ?? []) if (!(key in value)) return `${where}: no '${key}'`;
    for (const [key, sub] of Object.entries(schema.properties ?? {}))
      if (key in value) {
        const v = violation(sub, value[key], `${where}.${key}`);
        if (v) return v;
      }
  }
  if (Array.isArray(value) && schema.items)
    for (let k = 0; k < value.length; ++k) {
      const v = violation(schema.items, value[k], `${where}[${k}]`);
      if (v) return v;
    }
  return null;
}

function run(binary, args) {
  const r = spawnSync(binary, args, { encoding: "buffer", maxBuffer: 1 << 28 });
  if (r.status !== 0) throw new Error(`${binary} ${args.join(" ")} exited ${r.status}: ${r.stderr}`);
  return r.stdout;
}

async function openIndexed(bytes) {
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
  return McapIndexedReader.Initialize({ readable, decompressHandlers });
}

async function indexedMessages(reader) {
  const out = [];
  for await (const m of reader.readMessages({ validateCrcs: true })) out.push(m);
  return out;
}

function streamRecords(bytes) {
  const reader = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  reader.append(bytes);
  const records = [];
  for (let r; (r = reader.nextRecord()) !== undefined;) records.push(r);
  assert.ok(reader.done(), "the stream reader did not reach the end");
  return records;
}

async function main() {
  const [binary, scenario] = process.argv.slice(2);
  if (!binary || !scenario) throw new Error("usage: node mcap_read_test.cjs EVENTFLEET_BINARY SCENARIO");
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "ef-mcap-read-"));
  const results = [];
  const check = async (name, fn) => {
    try {
      await fn();
      results.push(true);
      console.log(`ok   ${name}`);
    } catch (e) {
      results.push(false);
      console.log(`FAIL ${name}: ${e && e.message ? e.message : e}`);
    }
  };

  try {
    const args = ["run", scenario, "--json", "--quiet", "--duration", String(DURATION)];
    const file = path.join(dir, "run.mcap"), fileLz4 = path.join(dir, "run-lz4.mcap");
    const plain = run(binary, args);
    const withMcap = run(binary, [...args, "--mcap", file]);
    run(binary, [...args, "--mcap", fileLz4, "--mcap-compression", "lz4"]);
    const doc = JSON.parse(withMcap.toString("utf8"));
    const bytes = new Uint8Array(fs.readFileSync(file));

    await check("--json prints the same bytes with and without --mcap", () => {
      assert.ok(Buffer.compare(plain, withMcap) === 0, "the --json documents differ");
    });
    await check("no part file is left", () => {
      assert.deepEqual(fs.readdirSync(dir).sort(), ["run-lz4.mcap", "run.mcap"]);
    });

    let reader, messages = [], records = [];
    await check("McapIndexedReader opens it (footer, summary CRC, summary offsets, chunk indexes)", async () => {
      reader = await openIndexed(bytes);
      assert.ok(reader.chunkIndexes.length > 0, "no chunk indexes");
      assert.ok(reader.statistics, "no Statistics");
      assert.ok(reader.footer.summaryCrc !== 0, "no summary CRC");
      for (const c of reader.chunkIndexes) assert.equal(c.compression, "zstd");
    });
    await check("every chunk decompresses and matches its CRC (indexed read)", async () => {
      messages = await indexedMessages(reader);
      assert.equal(BigInt(messages.length), reader.statistics.messageCount, "messages vs Statistics");
    });
    await check("the data section CRC covers the magic up to Data End", () => {
      const dataEnd = Number(reader.footer.summaryStart) - 13;
      assert.equal(bytes[dataEnd], 0x0f, "Data End is not right before the summary");
      assert.equal(reader.dataSectionCrc, crc32(bytes.subarray(0, dataEnd)));
    });
    await check("each Summary Offset spans exactly its group of summary records", () => {
      const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
      const groups = [...reader.summaryOffsetsByOpcode.values()].sort((a, b) => Number(a.groupStart - b.groupStart));
      assert.ok(groups.length >= 3, "fewer than three summary groups");
      let at = Number(reader.footer.summaryStart);
      for (const g of groups) {
        assert.equal(Number(g.groupStart), at, `group 0x${g.groupOpcode.toString(16)} does not start where the last ended`);
        const end = at + Number(g.groupLength);
        while (at < end) {
          assert.equal(bytes[at], g.groupOpcode, `record at ${at} in group 0x${g.groupOpcode.toString(16)}`);
          at += 9 + Number(view.getBigUint64(at + 1, true));
        }
        assert.equal(at, end, `group 0x${g.groupOpcode.toString(16)}: length`);
      }
      assert.equal(at, Number(reader.footer.summaryOffsetStart), "the groups end where the summary offsets start");
    });
    await check("McapStreamReader reads every record in order, CRCs checked", () => {
      records = streamRecords(bytes);
      const types = records.map((r) => r.type);
      assert.equal(types[0], "Header");
      assert.equal(types.at(-1), "Footer");
      const dataEnd = types.indexOf("DataEnd");
      assert.ok(dataEnd > 0, "no DataEnd");
      const data = new Set(types.slice(1, dataEnd)), summary = types.slice(dataEnd + 1, -1);
      for (const t of data) assert.ok(["Schema", "Channel", "Message", "MessageIndex"].includes(t), `${t} in the data section`);
      for (const t of summary) assert.ok(["Schema", "Channel", "Statistics", "ChunkIndex", "SummaryOffset"].includes(t), `${t} in the summary`);
      const streamed = records.filter((r) => r.type === "Message");
      assert.equal(streamed.length, messages.length, "stream vs indexed message count");
      assert.equal(summary.filter((t) => t === "ChunkIndex").length, reader.chunkIndexes.length);
      assert.equal(summary.filter((t) => t === "SummaryOffset").length, reader.summaryOffsetsByOpcode.size);
    });

    const channels = reader ? [...reader.channelsById.values()] : [];
    const topic = (id) => reader.channelsById.get(id).topic;
    const byTopic = new Map(channels.map((c) => [c.topic, []]));
    for (const m of messages) byTopic.get(topic(m.channelId)).push(m);
    const decoder = new TextDecoder();
    const body = (m) => JSON.parse(decoder.decode(m.data));

    await check("the channels: a pose per vehicle, /goals, /events, /assignments, /regions, /scene; each has messages", () => {
      const poses = channels.filter((c) => /^\/[^/]+\/pose$/.test(c.topic));
      assert.equal(poses.length, doc.fleet, "pose channels vs fleet");
      for (const t of ["/goals", "/events", "/assignments", "/regions", "/scene"]) assert.ok(byTopic.has(t), `no ${t}`);
      assert.equal(channels.length, doc.fleet + 5);
      for (const c of channels) {
        assert.ok(byTopic.get(c.topic).length > 0, `${c.topic} has no messages`);
        assert.equal(reader.statistics.channelMessageCounts.get(c.id), BigInt(byTopic.get(c.topic).length), `${c.topic} count`);
        assert.equal(c.messageEncoding, "json");
      }
    });
    await check("every schema is a JSON Schema and every message follows its channel's", () => {
      for (const c of channels) {
        const s = reader.schemasById.get(c.schemaId);
        assert.equal(s.encoding, "jsonschema", c.topic);
        const schema = JSON.parse(decoder.decode(s.data));
        assert.equal(schema.title, s.name, `${c.topic}: title vs schema name`);
        assert.equal(schema.type, "object");
        for (const m of byTopic.get(c.topic)) {
          const v = violation(schema, body(m));
          if (v) throw new Error(`${c.topic} at ${m.logTime}: ${v}`);
        }
      }
    });
    await check(`poses: exactly 50 Hz from 0 to ${DURATION} s, i.e. ${50 * DURATION + 1} per vehicle (fleet ${doc.fleet})`, () => {
      // run records at t = 0 and after every 20 ms of flight; the mission ends at t = duration (a
      // multiple of the Group System's 0.1 s), so each vehicle has 50 * duration + 1 poses.
      assert.equal(doc.summary.duration, DURATION);
      let total = 0;
      for (const c of channels.filter((ch) => ch.topic.endsWith("/pose"))) {
        const list = byTopic.get(c.topic);
        assert.equal(list.length, 50 * DURATION + 1, c.topic);
        list.forEach((m, k) => {
          assert.equal(m.logTime, BigInt(k) * 20000000n, `${c.topic}[${k}] log time`);
          assert.equal(m.publishTime, m.logTime);
          assert.equal(m.sequence, k);
          const p = body(m);
          assert.equal(BigInt(p.timestamp.sec) * 1000000000n + BigInt(p.timestamp.nsec), m.logTime);
          assert.equal(p.frame_id, "world");
        });
        total += list.length;
      }
      assert.equal(total, doc.fleet * (50 * DURATION + 1));
    });
    await check("the events in the file are the --json document's", () => {
      const last = new Map(), first = new Map();
      for (const m of byTopic.get("/events") ?? []) {
        const e = body(m);
        if (!first.has(e.id)) first.set(e.id, { e, t: Number(m.logTime) / 1e9 });
        last.set(e.id, e);
      }
      assert.ok(doc.events.length > 0, "the run has no events: pick a scenario with some");
      assert.deepEqual([...last.keys()].sort((a, b) => a - b), doc.events.map((e) => e.id), "event ids");
      for (const d of doc.events) {
        const e = last.get(d.id);
        const name = `event ${d.id}`;
        assert.equal(e.time, d.time, `${name}: time`);
        assert.equal(e.uavs, d.uavs, `${name}: uavs`);
        assert.equal(e.source, d.source, `${name}: source`);
        assert.equal(e.served, d.served, `${name}: served`);
        assert.equal(e.waiting_time, d.waiting_time, `${name}: waiting_time`);
        assert.deepEqual(e.vehicles, d.vehicles, `${name}: vehicles`);
        if (!d.served) assert.equal(e.reason, d.reason, `${name}: reason`);
        d.position.forEach((x, k) => assert.equal([e.position.x, e.position.y, e.position.z][k], x, `${name}: position`));
        // Logged when it appeared (within one 20 ms record).
        const { t } = first.get(d.id);
        assert.ok(t >= d.time - 1e-9 && t <= d.time + 0.02 + 1e-9, `${name}: first logged at ${t}, appeared at ${d.time}`);
      }
    });
    await check("assignments name the vehicles the events were served by", () => {
      const ever = new Map();
      for (const m of byTopic.get("/assignments") ?? []) {
        const a = body(m);
        for (const v of a.vehicles) assert.ok(a.ever.includes(v), `${v} on event ${a.event} but not in ever`);
        ever.set(a.event, a.ever);
      }
      for (const d of doc.events.filter((e) => e.vehicles.length))
        for (const v of d.vehicles) assert.ok((ever.get(d.id) ?? []).includes(v), `event ${d.id}: ${v} never logged as assigned`);
    });
    await check("the regions carry Z^1 as boxes, with their version", () => {
      const list = byTopic.get("/regions");
      assert.equal(list[0].logTime, 0n, "the regions at t = 0");
      const versions = list.map((m) => {
        const entity = body(m).entities.find((e) => e.id === "regions");
        assert.ok(entity.cubes.length > 0, "no boxes");
        return Number(entity.metadata.find((kv) => kv.key === "version").value);
      });
      assert.equal(new Set(versions).size, versions.length, "a message without a change of version");
    });
    await check("messages come in log-time order and each channel's sequence counts up", () => {
      const streamed = records.filter((r) => r.type === "Message");
      for (let k = 1; k < streamed.length; ++k) assert.ok(streamed[k].logTime >= streamed[k - 1].logTime, `message ${k}`);
      for (const [t, list] of byTopic) list.forEach((m, k) => assert.equal(m.sequence, k, `${t}[${k}] sequence`));
    });
    await check("the lz4 file holds the same messages", async () => {
      const other = await openIndexed(new Uint8Array(fs.readFileSync(fileLz4)));
      for (const c of other.chunkIndexes) assert.equal(c.compression, "lz4");
      const list = await indexedMessages(other);
      assert.equal(list.length, messages.length);
      list.forEach((m, k) => {
        assert.equal(other.channelsById.get(m.channelId).topic, topic(messages[k].channelId));
        assert.equal(m.logTime, messages[k].logTime);
        assert.ok(Buffer.compare(Buffer.from(m.data), Buffer.from(messages[k].data)) === 0, `message ${k} data`);
      });
      streamRecords(new Uint8Array(fs.readFileSync(fileLz4)));
    });
    const size = fs.statSync(file).size;
    console.log(`mcap: ${messages.length} messages on ${channels.length} channels, ${reader ? reader.chunkIndexes.length : 0} chunks, ${size} bytes`);
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
  const failed = results.filter((ok) => !ok).length;
  console.log(`${results.length - failed} passed, ${failed} failed`);
  if (failed) process.exit(1);
}

main().catch((e) => {
  console.error(e);
  console.log("0 passed, 1 failed");
  process.exit(1);
});
