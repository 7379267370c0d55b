// ROS 2 messages encoded and decoded by Foxglove's @foxglove/rosmsg2-serialization with the
// official ROS 2 (Humble) definitions of @foxglove/rosmsg-msgs-common: not otaform's own IDL.
// What runtime_ros2_test.cc checks otaform's --ros2 samples against, as captured on the wire.
//   node ros2_wire.cjs odometry OUT AGENT X Y YAW COUNT PERIOD
//       OUT: COUNT lines, the CDR (hex, encapsulation header included) of nav_msgs/Odometry
//       stamped j * PERIOD (j = 0..COUNT-1, llround(t * 1e9) ns) in frame "world", child frame
//       "agent_AGENT", at (X, Y, 0) with yaw YAW about z, covariances and twist zero
//   node ros2_wire.cjs decode CAPTURE OUT
//       CAPTURE: lines "KIND AGENT HEX" (KIND pose | reference: geometry_msgs/PoseStamped,
//       formation: geometry_msgs/PoseArray, cmd: geometry_msgs/Twist); OUT: one JSON object per
//       line, {"kind", "agent", "bytes", "message"}. A sample that does not decode, or leaves
//       bytes over (another layout than ROS 2's), fails.
// Exits 0 after "ok: ...", or 1 after the reason.
"use strict";
const fs = require("fs");
const { ros2humble } = require("@foxglove/rosmsg-msgs-common");
const { MessageReader, MessageWriter } = require("@foxglove/rosmsg2-serialization");

function fail(message) {
  console.error(`ros2 wire: ${message}`);
  process.exit(1);
}

/// The definition of `type` and of every type it uses, root first (what the codecs take).
function definitions(type) {
  const out = [];
  const seen = new Set();
  const visit = (name) => {
    if (seen.has(name)) return;
    seen.add(name);
    const def = ros2humble[name];
    if (!def) fail(`no ROS 2 definition of ${name}`);
    out.push(def);
    for (const field of def.definitions) if (field.isComplex) visit(field.type);
  };
  visit(type);
  return out;
}

const TYPES = {
  pose: "geometry_msgs/PoseStamped",
  reference: "geometry_msgs/PoseStamped",
  formation: "geometry_msgs/PoseArray",
  cmd: "geometry_msgs/Twist",
};

function odometry([out, agent, x, y, yaw, count, period]) {
  const writer = new MessageWriter(definitions("nav_msgs/Odometry"));
  const lines = [];
  for (let j = 0; j < Number(count); ++j) {
    const ns = BigInt(Math.round(j * Number(period) * 1e9));
    const message = {
      header: {
        stamp: { sec: Number(ns / 1000000000n), nanosec: Number(ns % 1000000000n) },
        frame_id: "world",
      },
      child_frame_id: `agent_${agent}`,
      pose: {
        pose: {
          position: { x: Number(x), y: Number(y), z: 0 },
          orientation: { x: 0, y: 0, z: Math.sin(Number(yaw) / 2), w: Math.cos(Number(yaw) / 2) },
        },
        covariance: new Array(36).fill(0),
      },
      twist: {
        twist: { linear: { x: 0, y: 0, z: 0 }, angular: { x: 0, y: 0, z: 0 } },
        covariance: new Array(36).fill(0),
      },
    };
    lines.push(Buffer.from(writer.writeMessage(message)).toString("hex"));
  }
  fs.writeFileSync(out, lines.join("\n") + "\n");
  console.log(`ok: ${lines.length} odometry messages of ${lines[0].length / 2} bytes`);
}

function decode([capture, out]) {
  const readers = {};
  const decoded = [];
  const lines = fs.readFileSync(capture, "utf8").split("\n").filter((l) => l.length > 0);
  for (const [n, line] of lines.entries()) {
    const [kind, agent, hex] = line.split(" ");
    const type = TYPES[kind];
    if (!type || hex === undefined) fail(`${capture}:${n + 1}: not "KIND AGENT HEX": ${line}`);
    readers[type] ??= new MessageReader(definitions(type));
    const reader = readers[type];
    const bytes = Buffer.from(hex, "hex");
    let message;
    try {
      message = reader.readMessage(bytes);
    } catch (e) {
      fail(`${capture}:${n + 1}: ${kind} does not decode as ${type}: ${e.message}`);
    }
    if (reader.lastReadHadTrailingBytes()) {
      fail(`${capture}:${n + 1}: ${kind} leaves bytes over as ${type} (${bytes.length} bytes)`);
    }
    decoded.push(JSON.stringify({ kind, agent: Number(agent), bytes: bytes.length, message }));
  }
  fs.writeFileSync(out, decoded.join("\n") + "\n");
  console.log(`ok: ${decoded.length} samples decoded`);
}

const [command, ...args] = process.argv.slice(2);
if (command === "odometry" && args.length === 7) odometry(args);
else if (command === "decode" && args.length === 2) decode(args);
else fail("usage: ros2_wire.cjs odometry OUT AGENT X Y YAW COUNT PERIOD | decode CAPTURE OUT");
