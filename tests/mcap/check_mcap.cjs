// Reads an otaform MCAP recording with the official MCAP library, front to back (@mcap/core's
// McapStreamReader, CRCs validated) and through its summary and indexes (McapIndexedReader:
// statistics, a chunk per instant, seeking to an instant's time, forwards and in reverse), and
// compares every message with the run's CSVs.
//   node check_mcap.cjs FILE.mcap RUN_DIR          a complete recording of RUN_DIR's run
//   node check_mcap.cjs --layout LAYOUT.json FILE.mcap RUN_DIR
//                                                  a Foxglove layout's topics and message paths
//                                                  are in that recording
//   node check_mcap.cjs --truncated CUT.mcap FULL.mcap
//                                                  a recording cut short (a crash): every
//                                                  complete record reads, and they are FULL's first
// Prints "ok: ..." and exits 0, or prints the first mismatch and exits 1.
"use strict";
const fs = require("fs");
const path = require("path");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { crc32 } = require("@foxglove/crc");
const { decompress } = require("fzstd");

/// What otaform compresses its chunks with (zstd, where it helps): fzstd, a zstd decoder of its
/// own, not otaform's code.
const decompressHandlers = {
  zstd: (data, size) => {
    const out = decompress(data);
    if (BigInt(out.length) !== size) fail(`a zstd chunk of ${out.length} bytes, expected ${size}`);
    return out;
  },
};

function fail(message) {
  console.error(`mcap check failed: ${message}`);
  process.exit(1);
}

/// Every record of `bytes`, in order; `complete` tells whether the reader saw the end.
function readAll(bytes) {
  const reader = new McapStreamReader({ validateCrcs: true, decompressHandlers });
  reader.append(bytes);
  const records = [];
  for (let record; (record = reader.nextRecord()); ) records.push(record);
  return { records, complete: reader.done() };
}

function csv(file) {
  const lines = fs.readFileSync(file, "utf8").trim().split("\n");
  const header = lines[0].split(",");
  return lines.slice(1).map((line) => {
    const cells = line.split(",");
    return Object.fromEntries(header.map((h, i) => [h, cells[i]]));
  });
}

function same(what, got, want) {
  if (got !== want) fail(`${what}: ${JSON.stringify(got)} in the recording, ${want} in the CSV`);
}

/// The CSV's %.17g text and the JSON double are the same double.
function sameNumber(what, got, text) {
  same(what, got, Number(text));
}

function checkComplete(file, runDir) {
  const bytes = fs.readFileSync(file);
  const { records, complete } = readAll(bytes);
  if (!complete) fail(`${file}: the reader did not reach the end (no footer)`);
  const header = records[0];
  if (header.type !== "Header" || !header.library.startsWith("otaform")) {
    fail(`${file}: first record ${header.type} (library ${header.library}), expected otaform's Header`);
  }
  // The data section's CRC (the magic, the Header and every record up to Data End), recomputed.
  const dataEnd = records.find((r) => r.type === "DataEnd");
  if (!dataEnd) fail(`${file}: no Data End record`);
  const footer = records.find((r) => r.type === "Footer");
  if (!footer || footer.summaryStart === 0n) fail(`${file}: no summary section`);
  // The data section ends where the Data End record (13 bytes) before the summary begins.
  const computed = crc32(bytes.subarray(0, Number(footer.summaryStart) - 13));
  if (dataEnd.dataSectionCrc === 0 || dataEnd.dataSectionCrc !== computed) {
    fail(`${file}: data section CRC ${dataEnd.dataSectionCrc}, computed ${computed}`);
  }

  const schemas = new Map();
  const channels = new Map();
  const byTopic = new Map();
  for (const r of records) {
    if (r.type === "Schema") {
      if (r.encoding !== "jsonschema") fail(`schema ${r.name}: encoding ${r.encoding}`);
      JSON.parse(new TextDecoder().decode(r.data)); // a JSON Schema
      schemas.set(r.id, r.name);
    } else if (r.type === "Channel") {
      if (!schemas.has(r.schemaId)) fail(`channel ${r.topic}: unknown schema ${r.schemaId}`);
      if (r.messageEncoding !== "json") fail(`channel ${r.topic}: encoding ${r.messageEncoding}`);
      // The summary repeats every Channel record: the same channel, not a new one.
      const seen = channels.get(r.id);
      if (seen && (seen.topic !== r.topic || seen.schemaId !== r.schemaId)) {
        fail(`channel ${r.id}: ${r.topic} in the summary, ${seen.topic} before`);
      }
      channels.set(r.id, r);
      if (!byTopic.has(r.topic)) byTopic.set(r.topic, []);
    } else if (r.type === "Message") {
      const channel = channels.get(r.channelId);
      if (!channel) fail(`message on unknown channel ${r.channelId}`);
      const list = byTopic.get(channel.topic);
      if (r.sequence !== list.length) fail(`${channel.topic}: sequence ${r.sequence}, expected ${list.length}`);
      if (r.logTime !== r.publishTime) fail(`${channel.topic}: log and publish time differ`);
      list.push({ time: r.logTime, data: JSON.parse(new TextDecoder().decode(r.data)) });
    }
  }
  const schemaOf = (topic) => {
    for (const c of channels.values()) if (c.topic === topic) return schemas.get(c.schemaId);
    return undefined;
  };
  same("schema of /agent_0/pose", schemaOf("/agent_0/pose"), "foxglove.PoseInFrame");
  same("schema of /formation", schemaOf("/formation"), "foxglove.PosesInFrame");

  const time = (t) => BigInt(Math.round(Number(t) * 1e9));
  // agents.csv: one row per instant and agent.
  const agents = csv(path.join(runDir, "agents.csv"));
  const instantOf = new Map(); // k -> index of the instant
  for (const row of agents) {
    if (!instantOf.has(row.k)) instantOf.set(row.k, instantOf.size);
    const n = instantOf.get(row.k);
    const at = `agent ${row.agent} at k = ${row.k}`;
    const pose = byTopic.get(`/agent_${row.agent}/pose`)?.[n];
    const reference = byTopic.get(`/agent_${row.agent}/reference`)?.[n];
    const shifted = byTopic.get(`/agent_${row.agent}/shifted`)?.[n];
    if (!pose || !reference || !shifted) fail(`${at}: no message`);
    const approx = Math.abs(Number(time(row.t)) - Number(pose.time)) <= 1;
    if (!approx) fail(`${at}: logged at ${pose.time} ns, t = ${row.t}`);
    same(`${at}: frame`, pose.data.frame_id, "world");
    sameNumber(`${at}: x`, pose.data.pose.position.x, row.x);
    sameNumber(`${at}: y`, pose.data.pose.position.y, row.y);
    const h = Number(row.heading);
    const q = pose.data.pose.orientation;
    if (Math.abs(q.z - Math.sin(h / 2)) > 1e-15 || Math.abs(q.w - Math.cos(h / 2)) > 1e-15) {
      fail(`${at}: orientation ${JSON.stringify(q)}, heading ${row.heading}`);
    }
    sameNumber(`${at}: ref_x`, reference.data.pose.position.x, row.ref_x);
    sameNumber(`${at}: ref_y`, reference.data.pose.position.y, row.ref_y);
    sameNumber(`${at}: shifted_x`, shifted.data.pose.position.x, row.shifted_x);
    sameNumber(`${at}: shifted_y`, shifted.data.pose.position.y, row.shifted_y);
    const formation = byTopic.get("/formation")[n];
    sameNumber(`${at}: /formation x`, formation.data.poses[Number(row.agent)].position.x, row.x);
  }
  // rounds.csv: one row per instant.
  const rounds = csv(path.join(runDir, "rounds.csv"));
  same("instants on /round", byTopic.get("/round").length, rounds.length);
  same("instants on /formation", byTopic.get("/formation").length, rounds.length);
  let weightMessages = 0;
  rounds.forEach((row, n) => {
    const m = byTopic.get("/round")[n].data;
    const at = `/round at k = ${row.k}`;
    same(`${at}: k`, m.k, Number(row.k));
    for (const f of ["t", "mse", "disagreement"]) sameNumber(`${at}: ${f}`, m[f], row[f]);
    for (const f of ["active_links", "ota_transmissions", "node_to_node_transmissions",
                     "ota_cumulative", "node_to_node_cumulative", "channel_events"]) {
      sameNumber(`${at}: ${f}`, m[f], row[f]);
    }
    if (row.hull_excess !== "nan") {
      sameNumber(`${at}: hull_excess`, m.hull_excess, row.hull_excess);
      for (const f of ["transmitters", "late", "held", "clipped", "unnormalized"]) {
        sameNumber(`${at}: ${f}`, m[f], row[f]);
      }
      ++weightMessages;
    } else if ("hull_excess" in m) {
      fail(`${at}: the final instant has no round, yet hull_excess ${m.hull_excess}`);
    }
  });
  // weights.csv: the nonzero h_ij of each round; every other entry of /channel/weights is 0.
  const weights = byTopic.get("/channel/weights");
  same("rounds on /channel/weights", weights.length, weightMessages);
  const nonzero = new Map();
  for (const row of csv(path.join(runDir, "weights.csv"))) nonzero.set(`${row.k},${row.i},${row.j}`, row.h);
  let entries = 0;
  for (const { data } of weights) {
    data.h.forEach((line, i) =>
      line.forEach((h, j) => {
        const text = nonzero.get(`${data.k},${i},${j}`);
        if (text === undefined) {
          if (h !== 0) fail(`H at k = ${data.k}: h_${i}${j} = ${h}, not in weights.csv`);
        } else {
          sameNumber(`H at k = ${data.k}: h_${i}${j}`, h, text);
          ++entries;
        }
      }));
  }
  same("nonzero entries of H", entries, nonzero.size);
  let messages = 0;
  for (const list of byTopic.values()) messages += list.length;
  console.log(`ok: ${messages} messages on ${channels.size} channels, ${rounds.length} instants ` +
              `of ${instantOf.size > 0 ? agents.length / instantOf.size : 0} agents`);
  return { bytes, byTopic, rounds, messages, time };
}

/// Through the summary and the indexes, as a viewer seeks: statistics equal to what the stream
/// read, one chunk per instant, and the messages from an instant's time on (and in reverse).
async function checkIndexed(file, stream) {
  const { bytes, byTopic, rounds, messages, time } = stream;
  const reader = await McapIndexedReader.Initialize({
    decompressHandlers,
    readable: {
      size: async () => BigInt(bytes.length),
      read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
    },
  });
  const stats = reader.statistics;
  if (!stats) fail(`${file}: no Statistics record`);
  same("statistics: messages", stats.messageCount, BigInt(messages));
  same("statistics: chunks", stats.chunkCount, rounds.length);
  same("chunk indexes", reader.chunkIndexes.length, rounds.length);
  // Compressed where it helps: a chunk's index says how, and a zstd chunk is smaller.
  let zstd = 0;
  for (const c of reader.chunkIndexes) {
    if (c.compression === "zstd") {
      ++zstd;
      if (c.compressedSize >= c.uncompressedSize) fail(`a zstd chunk of ${c.compressedSize} bytes`);
    } else if (c.compression !== "" || c.compressedSize !== c.uncompressedSize) {
      fail(`a chunk stored as '${c.compression}', ${c.compressedSize} of ${c.uncompressedSize} B`);
    }
  }
  for (const [id, channel] of reader.channelsById) {
    same(`statistics: messages on ${channel.topic}`, stats.channelMessageCounts.get(id),
         BigInt(byTopic.get(channel.topic).length));
  }
  same("statistics: first time", stats.messageStartTime, time(rounds[0].t));
  same("statistics: last time", stats.messageEndTime, time(rounds[rounds.length - 1].t));
  // Seek to the middle instant.
  const k = Math.floor(rounds.length / 2);
  const at = time(rounds[k].t);
  const from = [];
  for await (const m of reader.readMessages({ startTime: at, topics: ["/round"] })) from.push(m);
  same("/round messages from the middle instant on", from.length, rounds.length - k);
  same("the first /round message sought", JSON.parse(new TextDecoder().decode(from[0].data)).k,
       Number(rounds[k].k));
  let instant = 0;
  for await (const m of reader.readMessages({ startTime: at, endTime: at })) {
    if (m.logTime !== at) fail(`a message at ${m.logTime} ns read for the instant at ${at} ns`);
    ++instant;
  }
  const expected = [...byTopic.values()].filter((list) => list.some((m) => m.time === at)).length;
  same("messages of the middle instant", instant, expected);
  const reversed = reader.readMessages({ topics: ["/round"], reverse: true });
  const last = (await reversed.next()).value;
  same("the last /round message, read in reverse", JSON.parse(new TextDecoder().decode(last.data)).k,
       Number(rounds[rounds.length - 1].k));
  console.log(`ok: indexed: ${reader.chunkIndexes.length} chunks (${zstd} zstd), ${stats.messageCount} messages; ` +
              `sought instant ${rounds[k].k}: ${from.length} /round messages on, ${instant} at it`);
}

function checkTruncated(cutFile, fullFile) {
  const cut = readAll(fs.readFileSync(cutFile));
  const full = readAll(fs.readFileSync(fullFile));
  if (cut.complete) fail(`${cutFile}: a cut recording read as complete`);
  const messages = cut.records.filter((r) => r.type === "Message");
  if (messages.length === 0) fail(`${cutFile}: no message read`);
  cut.records.forEach((r, i) => {
    const want = full.records[i];
    if (r.type !== want.type || (r.type === "Message" &&
        Buffer.compare(Buffer.from(r.data), Buffer.from(want.data)) !== 0)) {
      fail(`${cutFile}: record ${i} (${r.type}) differs from the complete recording's`);
    }
  });
  console.log(`ok: ${cut.records.length} complete records (${messages.length} messages) read ` +
              `before the cut, the same as the complete recording's first`);
}

/// A Foxglove layout (docs/foxglove/formation.json) against a recording: every topic its panels
/// show is a channel of the recording, and every message path's field is in that topic's
/// messages.
function checkLayout(layoutFile, stream) {
  const layout = JSON.parse(fs.readFileSync(layoutFile, "utf8"));
  const panels = Object.keys(layout.configById);
  const named = JSON.stringify(layout.layout);
  for (const id of panels) if (!named.includes(`"${id}"`)) fail(`${layoutFile}: ${id} is not laid out`);
  const shown = [];
  for (const [id, config] of Object.entries(layout.configById)) {
    if (id.startsWith("3D!")) shown.push(...Object.keys(config.topics).map((t) => [t, null]));
    if (id.startsWith("Plot!")) {
      for (const p of config.paths) shown.push([p.value.slice(0, p.value.indexOf(".")),
                                                p.value.slice(p.value.indexOf(".") + 1)]);
    }
    if (id.startsWith("RawMessages!")) shown.push([config.topicPath, null]);
  }
  for (const [topic, field] of shown) {
    const messages = stream.byTopic.get(topic);
    if (!messages || messages.length === 0) fail(`${layoutFile}: no message on ${topic} in the recording`);
    if (field !== null && !(field in messages[0].data)) {
      fail(`${layoutFile}: ${topic} messages have no field '${field}'`);
    }
  }
  console.log(`ok: layout: ${panels.length} panels, ${shown.length} topics and paths, all recorded`);
}

(async () => {
  if (process.argv[2] === "--truncated") checkTruncated(process.argv[3], process.argv[4]);
  else if (process.argv[2] === "--layout") {
    checkLayout(process.argv[3], checkComplete(process.argv[4], process.argv[5]));
  } else await checkIndexed(process.argv[2], checkComplete(process.argv[2], process.argv[3]));
})().catch((e) => fail(e.message));
