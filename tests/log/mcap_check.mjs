// Independent check of a stride log.mcap with third-party readers: @mcap/core (McapIndexedReader
// for a finished run, McapStreamReader for a file cut short by kill -9) and, for the CDR payloads,
// @foxglove/rosmsg (parses the ros2msg schema text in the file) + @foxglove/rosmsg2-serialization
// (decodes CDR from that parsed schema); zstd chunks are decompressed with fzstd. No stride code is
// involved: a schema that does not match the bytes, a wrong alignment, a bad zstd frame or a broken
// index fails here.
//
//   node mcap_check.mjs full <run_dir> [zstd|none]       log.mcap of a finished run against its
//                                                        cycles.csv
//   node mcap_check.mjs truncated <run_dir> [zstd|none]  log.mcap of a killed run (no footer)
//                                                        against the rows cycles.csv has for the
//                                                        same cycles
// The optional third argument is the chunk compression every chunk must have; a fourth, "push",
// requires the run to have a non-zero propeller request (a scenario with a disturbance).
// Exit code 0 = pass, 1 = a check failed (each failure printed), 2 = bad usage.
import { open, readFile } from "node:fs/promises";
import { createRequire } from "node:module";
import path from "node:path";
import { fileURLToPath } from "node:url";

// The npm packages live in tools/web/node_modules (STRIDE_WEB_DIR overrides the folder).
const webDir =
  process.env.STRIDE_WEB_DIR ??
  path.resolve(path.dirname(fileURLToPath(import.meta.url)), "../../tools/web");
const require = createRequire(path.join(webDir, "package.json"));
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { parse: parseRosMsg } = require("@foxglove/rosmsg");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");
const fzstd = require("fzstd");

// @mcap/core hands each compressed chunk and its uncompressed size to these.
const decompressHandlers = {
  zstd: (data, size) => {
    const out = fzstd.decompress(data, new Uint8Array(Number(size)));
    if (out.length !== Number(size)) throw new Error(`zstd chunk: ${out.length} bytes, header says ${size}`);
    return out;
  },
};
let expectCompression;  // "zstd", "none" or undefined (any)
function checkCompression(what, compression) {
  const c = compression === "" ? "none" : compression;
  if (expectCompression !== undefined && c !== expectCompression) fail(`${what}: compression '${c}', expected '${expectCompression}'`);
}

const JOINTS = ["right_hip", "right_knee", "left_hip", "left_knee"];
const TOPICS = {
  "/stride/observation": "stride_msgs/msg/Observation",
  "/stride/joint_command": "stride_msgs/msg/JointCommand",
  "/joint_states": "sensor_msgs/msg/JointState",
  "/stride/joint_targets": "sensor_msgs/msg/JointState",
  "/imu/pelvis": "sensor_msgs/msg/Imu",
  "/stride/contacts": "stride_msgs/msg/ContactState",
  "/stride/walking_state": "stride_msgs/msg/WalkingState",
  "/stride/sim_truth": "stride_msgs/msg/SimTruth",
  "/stride/push_force": "geometry_msgs/msg/WrenchStamped",
  "/stride/propeller_command": "geometry_msgs/msg/WrenchStamped",
  "/stride/controller_telemetry": "stride_msgs/msg/ControllerTelemetry",
  "/stride/backend_telemetry": "stride_msgs/msg/BackendTelemetry",
};
// Cycles whose /stride/propeller_command carries a non-zero request (checked against cycles.csv).
let pushedMessages = 0;

const failures = [];
function fail(msg) {
  if (failures.length < 30) console.error("FAIL: " + msg);
  failures.push(msg);
}
function near(what, got, want, tol) {
  if (!(Math.abs(got - want) <= tol)) fail(`${what}: got ${got}, cycles.csv has ${want}`);
}

// cycles.csv as rows of numbers keyed by column name; a last line cut mid-write is dropped.
async function readCsv(file) {
  const text = await readFile(file, "utf8");
  const lines = text.split("\n");
  const header = lines[0].split(",");
  const rows = [];
  for (const line of lines.slice(1)) {
    const cells = line.split(",");
    if (cells.length !== header.length) continue;
    const row = {};
    header.forEach((h, i) => (row[h] = Number(cells[i])));
    rows.push(row);
  }
  return rows;
}

function readerFor(schema) {
  if (schema.encoding !== "ros2msg") fail(`schema ${schema.name}: encoding ${schema.encoding}`);
  const text = new TextDecoder().decode(schema.data);
  const defs = parseRosMsg(text, { ros2: true });
  return new MessageReader(defs);
}

const stampS = (h) => h.stamp.sec + h.stamp.nanosec * 1e-9;

// Compares one decoded message of cycle `i` with row i of cycles.csv.
function checkValues(topic, m, row, logTimeNs) {
  const t = row.time_s;
  if (m.header) near(`${topic} header.stamp`, stampS(m.header), t, 1.5e-6);
  near(`${topic} log_time`, Number(logTimeNs) * 1e-9, t, 1.5e-6);
  switch (topic) {
    case "/stride/observation":
      near("observation.time", m.time, t, 1e-6);
      JOINTS.forEach((j, k) => near(`observation.joint_position[${k}]`, m.joint_position[k], row[`q_${j}_rad`], 1e-8));
      JOINTS.forEach((j, k) => near(`observation.joint_velocity[${k}]`, m.joint_velocity[k], row[`qd_${j}_radps`], 1e-7 * Math.max(1, Math.abs(row[`qd_${j}_radps`]))));
      near("observation.pelvis_pitch", m.pelvis_pitch, row.pitch_rad, 1e-8);
      if (m.contact_right !== (row.contact_right === 1)) fail(`observation.contact_right at ${t}`);
      break;
    case "/stride/joint_command":
      JOINTS.forEach((j, k) => near(`joint_command.position[${k}]`, m.position[k], row[`q_des_${j}_rad`], 1e-8));
      JOINTS.forEach((j, k) => near(`joint_command.effort[${k}]`, m.effort[k], row[`tau_ff_${j}_Nm`], 1e-7));
      break;
    case "/joint_states":
      if (m.name.join() !== JOINTS.join()) fail(`/joint_states names ${m.name}`);
      JOINTS.forEach((j, k) => near(`joint_states.position[${k}]`, m.position[k], row[`q_${j}_rad`], 1e-8));
      JOINTS.forEach((j, k) => near(`joint_states.effort[${k}]`, m.effort[k], row[`torque_${j}_Nm`], 1e-6));
      break;
    case "/stride/joint_targets":
      JOINTS.forEach((j, k) => near(`joint_targets.velocity[${k}]`, m.velocity[k], row[`qd_des_${j}_radps`], 1e-6));
      break;
    case "/imu/pelvis": {
      const q = m.orientation;
      near("imu pitch", 2 * Math.atan2(q.y, q.w), row.pitch_rad, 1e-8);
      near("imu angular_velocity.y", m.angular_velocity.y, row.pitch_rate_radps, 1e-6);
      if (m.header.frame_id !== "pelvis") fail(`imu frame_id '${m.header.frame_id}'`);
      break;
    }
    case "/stride/contacts":
      if (m.left !== (row.contact_left === 1)) fail(`contacts.left at ${t}`);
      break;
    case "/stride/walking_state":
      if (m.walk_state !== row.state) fail(`walking_state ${m.walk_state} != ${row.state} at ${t}`);
      if (m.stance !== row.stance) fail(`stance ${m.stance} != ${row.stance} at ${t}`);
      if (m.steps !== row.steps) fail(`steps ${m.steps} != ${row.steps} at ${t}`);
      near("walking_state.last_step_length", m.last_step_length, row.last_step_length_m, 1e-8);
      break;
    case "/stride/controller_telemetry":
    case "/stride/backend_telemetry":
      // One float64 per telemetry name, named by the schema this run wrote: each one is a
      // column of cycles.csv under the same name.
      for (const [name, value] of Object.entries(m)) {
        if (name === "header") continue;
        if (!(name in row)) { fail(`${topic}.${name}: no such column in cycles.csv`); continue; }
        near(`${topic}.${name}`, value, row[name], 1e-8 * Math.max(1, Math.abs(row[name])));
      }
      break;
    case "/stride/sim_truth":
      near("sim_truth.base_x", m.base_x, row.base_x_m, 1e-8);
      JOINTS.forEach((j, k) => near(`sim_truth.q[${k}]`, m.q[k], row[`q_true_${j}_rad`], 1e-8));
      JOINTS.forEach((j, k) => near(`sim_truth.voltage[${k}]`, m.voltage[k], row[`voltage_${j}_V`], 1e-6));
      break;
    case "/stride/push_force":
      near("push_force.force.x", m.wrench.force.x, row.push_force_x_N, 1e-6);
      near("push_force.force.z", m.wrench.force.z, row.push_force_z_N, 1e-6);
      break;
    case "/stride/propeller_command":
      near("propeller_command.force.x", m.wrench.force.x, row.push_request_x_N, 1e-9);
      near("propeller_command.force.y", m.wrench.force.y, 0, 0);
      near("propeller_command.force.z", m.wrench.force.z, row.push_request_z_N, 1e-9);
      if (m.wrench.force.x !== 0 || m.wrench.force.z !== 0) pushedMessages++;
      break;
  }
}

async function full(runDir) {
  const rows = await readCsv(path.join(runDir, "cycles.csv"));
  const fh = await open(path.join(runDir, "log.mcap"), "r");
  const size = BigInt((await fh.stat()).size);
  const readable = {
    size: async () => size,
    read: async (offset, length) => {
      const buf = new Uint8Array(Number(length));
      await fh.read(buf, 0, Number(length), Number(offset));
      return buf;
    },
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  if (reader.header.profile !== "ros2") fail(`profile '${reader.header.profile}'`);
  const readers = new Map();
  const byTopic = new Map();
  for (const [id, ch] of reader.channelsById) {
    const schema = reader.schemasById.get(ch.schemaId);
    if (!schema) { fail(`channel ${ch.topic}: schema ${ch.schemaId} missing from the summary`); continue; }
    if (TOPICS[ch.topic] !== schema.name) fail(`${ch.topic}: type ${schema.name}, want ${TOPICS[ch.topic]}`);
    if (ch.messageEncoding !== "cdr") fail(`${ch.topic}: message encoding ${ch.messageEncoding}`);
    if (!ch.metadata.get("offered_qos_profiles")) fail(`${ch.topic}: no offered_qos_profiles`);
    readers.set(id, readerFor(schema));
    byTopic.set(ch.topic, id);
  }
  for (const topic of Object.keys(TOPICS)) if (!byTopic.has(topic)) fail(`topic ${topic} missing`);
  if (reader.chunkIndexes.length === 0) fail("no chunk indexes");
  let stored = 0n, records = 0n;
  for (const ci of reader.chunkIndexes) {
    checkCompression(`chunk at ${ci.chunkStartOffset}`, ci.compression);
    stored += ci.compressedSize;
    records += ci.uncompressedSize;
  }
  const stats = reader.statistics;
  if (!stats) fail("no statistics record");

  const counts = new Map();
  let total = 0;
  for await (const msg of reader.readMessages({ validateCrcs: true })) {
    const ch = reader.channelsById.get(msg.channelId);
    const n = counts.get(ch.topic) ?? 0;
    counts.set(ch.topic, n + 1);
    total++;
    if (msg.sequence !== n) fail(`${ch.topic}: sequence ${msg.sequence} at message ${n}`);
    const m = readers.get(msg.channelId).readMessage(msg.data);
    // Every 7th cycle in full detail keeps the check fast; counts and order are checked for all.
    // The propeller request in every cycle: a push is a short window.
    const every = ch.topic === "/stride/propeller_command" || n % 7 === 0 || n === rows.length - 1;
    if (n < rows.length && every) checkValues(ch.topic, m, rows[n], msg.logTime);
  }
  for (const topic of Object.keys(TOPICS)) {
    if ((counts.get(topic) ?? 0) !== rows.length) fail(`${topic}: ${counts.get(topic) ?? 0} messages, cycles.csv has ${rows.length} rows`);
  }
  if (stats && Number(stats.messageCount) !== total) fail(`statistics: ${stats.messageCount} messages, read ${total}`);
  if (stats && stats.chunkCount !== reader.chunkIndexes.length) fail("statistics chunk count != chunk indexes");
  // Time-bounded read through the index: the second half only.
  const mid = BigInt(Math.round(rows[Math.floor(rows.length / 2)].time_s * 1e9));
  let later = 0;
  for await (const msg of reader.readMessages({ topics: ["/stride/observation"], startTime: mid })) {
    if (msg.logTime < mid) fail("indexed read returned a message before startTime");
    later++;
  }
  const expected = rows.filter((r) => BigInt(Math.round(r.time_s * 1e9)) >= mid).length;
  if (Math.abs(later - expected) > 1) fail(`indexed time-range read: ${later} messages, expected ${expected}`);
  await fh.close();
  // The request column of cycles.csv and the channel agree cycle by cycle (checked above); a
  // scenario with a push must show it in both.
  const pushedRows = rows.filter((r) => r.push_request_x_N !== 0 || r.push_request_z_N !== 0).length;
  if (pushedRows !== pushedMessages) fail(`propeller_command: ${pushedMessages} non-zero requests, cycles.csv has ${pushedRows}`);
  if (expectPush && pushedRows === 0) fail("push expected: cycles.csv has no non-zero push_request");
  console.log(`full: ${total} messages on ${counts.size} topics, ${reader.chunkIndexes.length} chunks (${reader.chunkIndexes[0]?.compression || "uncompressed"}, ${records} bytes of records stored in ${stored}), ${rows.length} cycles, ${pushedMessages} with a propeller request`);
}

async function truncated(runDir) {
  const rows = await readCsv(path.join(runDir, "cycles.csv"));
  const data = await readFile(path.join(runDir, "log.mcap"));
  const stream = new McapStreamReader({ validateCrcs: true, includeChunks: true, decompressHandlers });
  stream.append(data);
  const readers = new Map();
  const channels = new Map();
  const counts = new Map();
  let sawFooter = false;
  let chunks = 0;
  for (let rec; (rec = stream.nextRecord()); ) {
    if (rec.type === "Schema") {
      readers.set(rec.id, readerFor(rec));
    } else if (rec.type === "Channel") {
      channels.set(rec.id, rec);
    } else if (rec.type === "Chunk") {
      chunks++;
      checkCompression(`chunk ${chunks}`, rec.compression);
    } else if (rec.type === "Footer") {
      sawFooter = true;
    } else if (rec.type === "Message") {
      const ch = channels.get(rec.channelId);
      const n = counts.get(ch.topic) ?? 0;
      counts.set(ch.topic, n + 1);
      if (rec.sequence !== n) fail(`${ch.topic}: sequence ${rec.sequence} at message ${n}`);
      const m = readers.get(ch.schemaId).readMessage(rec.data);
      if (n < rows.length) checkValues(ch.topic, m, rows[n], rec.logTime);
    }
  }
  if (sawFooter) fail("file has a footer: the run was not cut short (kill came too late?)");
  const obs = counts.get("/stride/observation") ?? 0;
  if (obs === 0 || chunks === 0) fail("no complete chunk was read");
  for (const topic of Object.keys(TOPICS)) {
    const c = counts.get(topic) ?? 0;
    // A chunk closes after any message, so topics differ by at most one cycle.
    if (Math.abs(c - obs) > 1) fail(`${topic}: ${c} messages vs ${obs} observations`);
  }
  console.log(`truncated: ${obs} cycles in ${chunks} chunks readable from ${data.length} bytes (${stream.bytesRemaining()} bytes of an incomplete chunk left), cycles.csv has ${rows.length} rows`);
}

const [mode, dir, compression, pushArg] = process.argv.slice(2);
expectCompression = compression;
const expectPush = pushArg === "push";
if (!dir || (mode !== "full" && mode !== "truncated") || ![undefined, "zstd", "none"].includes(compression) || ![undefined, "push"].includes(pushArg)) {
  console.error("usage: node mcap_check.mjs full|truncated <run_dir> [zstd|none [push]]");
  process.exit(2);
}
try {
  await (mode === "full" ? full(dir) : truncated(dir));
} catch (e) {
  fail(`reader error: ${e.stack ?? e}`);
}
if (failures.length > 0) {
  console.error(`${failures.length} check(s) failed`);
  process.exit(1);
}
console.log("mcap_check: OK");
