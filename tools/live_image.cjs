// Draws what a client of otaform's live view received (the JSON that tests/live/live_client.cjs
// writes) with gnuplot, as the panels docs/watching.md suggests would show it: the agents' paths
// from /agent_<i>/pose and the last /formation (a 3D panel seen from above), /round.mse over t
// (a Plot panel), and each /events message where it took effect. Only received messages are
// drawn, nothing from the run's files.
//   node tools/live_image.cjs LIVE.json OUT.png
"use strict";
const fs = require("fs");
const { execFileSync } = require("child_process");

const [input, output] = process.argv.slice(2);
if (!input || !output) {
  console.error("usage: node tools/live_image.cjs LIVE.json OUT.png");
  process.exit(64);
}
const received = JSON.parse(fs.readFileSync(input, "utf8"));
const on = (topic) => received.messages.filter((m) => m.topic === topic);
const seconds = (m) => Number(BigInt(m.time)) / 1e9;
/// gnuplot single-quoted text: a quote doubled, line ends as spaces.
const quote = (s) => `'${String(s).replace(/'/g, "''").replace(/[\r\n]/g, " ")}'`;

const agents = [];
for (let i = 0; on(`/agent_${i}/pose`).length > 0; ++i) {
  agents.push(on(`/agent_${i}/pose`).map((m) => m.data.pose.position));
}
const formation = on("/formation");
const rounds = on("/round");
const events = on("/events");
if (agents.length === 0 || rounds.length === 0) {
  console.error(`${input}: no /agent_0/pose or /round messages`);
  process.exit(1);
}

let gp = "set terminal pngcairo size 1400,620 enhanced font 'Sans,11'\n";
gp += `set output ${quote(output)}\n`;
agents.forEach((path, i) => {
  gp += `$path${i} << EOD\n${path.map((p) => `${p.x} ${p.y}`).join("\n")}\nEOD\n`;
});
const last = formation[formation.length - 1].data.poses;
gp += `$formation << EOD\n${last.map((p) => `${p.position.x} ${p.position.y}`).join("\n")}\nEOD\n`;
gp += `$mse << EOD\n${rounds.map((m) => `${m.data.t} ${m.data.mse}`).join("\n")}\nEOD\n`;
const info = received.serverInfo ? received.serverInfo.name : "?";
gp += `set multiplot layout 1,2 title ${quote(
  `Received live from ${info} by @foxglove/ws-protocol's client: ${received.messages.length} ` +
    `messages on ${received.advertised.length} channels (drawn with gnuplot, not a Foxglove ` +
    "screenshot)")} noenhanced\n`;
// Left: the formation from above.
gp += "set size ratio -1\nset grid\nset xlabel 'x'\nset ylabel 'y'\n";
gp += "set key outside bottom center horizontal\n";
gp += "set title '/agent\\_<i>/pose (paths) and the last /formation'\n";
gp += `plot ${agents.map((_, i) => `$path${i} with lines lw 1.5 title 'agent ${i}'`).join(", ")}, `;
gp += "$formation with points pt 7 ps 1.8 lc rgb 'black' title '/formation'\n";
// Right: the MSE and the events.
gp += "set size noratio\nset logscale y\nset format y '10^{%L}'\nset xlabel 't [s]'\n";
gp += "set ylabel 'formation MSE'\nset key inside top right\n";
gp += "set title '/round.mse, and /events where they took effect'\n";
/// An injected event in a few words: its changes, a model by its kind ("coefficients rayleigh").
const summary = (injection) => {
  const event = injection.event ?? {};
  const parts = Object.entries(event)
    .filter(([key]) => key !== "round" && key !== "time")
    .map(([key, v]) => `${key} ${v && v.kind ? v.kind : JSON.stringify(v)}`);
  return parts.length > 0 ? parts.join(", ") : JSON.stringify(injection);
};
events.forEach((m, n) => {
  const t = seconds(m);
  gp += `set arrow from ${t}, graph 0 to ${t}, graph 1 nohead dt 2 lw 1.5 lc rgb 'red'\n`;
  gp += `set label ${quote(`/events k = ${m.data.k}: ${summary(m.data.injection)}`)} at ${t}, ` +
        `graph ${0.06 + 0.07 * n} right offset -0.5,0 font 'Sans,10' tc rgb 'red' noenhanced\n`;
});
gp += "plot $mse with lines lw 2 lc rgb '#1f77b4' title '/round.mse'\n";
gp += "unset multiplot\n";
const script = output.replace(/\.png$/, "") + ".gp";
fs.writeFileSync(script, gp);
execFileSync("gnuplot", [script], { stdio: "inherit" });
fs.unlinkSync(script);
console.log(`wrote ${output}: ${agents.length} agents, ${rounds.length} instants, ` +
            `${events.length} events`);
