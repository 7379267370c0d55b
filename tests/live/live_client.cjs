// Watches an otaform live view with Foxglove's own client (@foxglove/ws-protocol's
// FoxgloveClient over the ws package) and writes down everything it received.
//   node live_client.cjs URL OUT.json [--seconds S] [--unsubscribe TOPIC:N]
//       subscribes to every channel as it is advertised; when the server closes the connection
//       (or after S seconds) writes OUT.json: {serverInfo, subprotocol, advertised: [channel],
//       unadvertised: [id], statuses: [status], messages: [{topic, channel, subscription, time,
//       data}], unsubscribed: {topic, after} | null, close: {code, reason}} (time: the log time
//       in ns, as a decimal string). --unsubscribe TOPIC:N: unsubscribes from TOPIC after its Nth
//       message (afterUnsubscribe counts what was on its way and came after).
//   node live_client.cjs --refused URL
//       connects without the subprotocol foxglove.websocket.v1: exits 0 when the server refuses
//       with HTTP 400, 1 otherwise.
// Exits 0 after a clean close, 1 on an error (printed).
"use strict";
const fs = require("fs");
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");

function fail(message) {
  console.error(`live client failed: ${message}`);
  process.exit(1);
}

function refused(url) {
  const ws = new WebSocket(url); // no subprotocol offered
  ws.on("open", () => fail(`${url} accepted a client without ${FoxgloveClient.SUPPORTED_SUBPROTOCOL}`));
  ws.on("unexpected-response", (_request, response) => {
    let body = "";
    response.on("data", (chunk) => (body += chunk));
    response.on("end", () => {
      if (response.statusCode !== 400) fail(`HTTP ${response.statusCode}, expected 400: ${body}`);
      console.log(`ok: refused with HTTP 400: ${body.trim()}`);
      process.exit(0);
    });
  });
  ws.on("error", (e) => fail(`${url}: ${e.message}`));
}

function watch(url, out, seconds, unsubscribeAt) {
  const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  const record = {
    serverInfo: null,
    subprotocol: null,
    advertised: [],
    unadvertised: [],
    statuses: [],
    messages: [],
    unsubscribed: null,
    afterUnsubscribe: 0,
    close: null,
  };
  const channels = new Map(); // channel id -> channel
  const subscriptions = new Map(); // subscription id -> channel
  const ended = new Set(); // subscription ids unsubscribed: what was on its way may still come
  const counts = new Map(); // topic -> messages so far
  const decoder = new TextDecoder();
  let written = false;
  const finish = (code) => {
    if (written) return;
    written = true;
    fs.writeFileSync(out, JSON.stringify(record));
    console.log(`${code === 0 ? "ok" : "failed"}: ${record.messages.length} messages on ` +
                `${record.advertised.length} channels`);
    process.exit(code);
  };

  ws.on("open", () => (record.subprotocol = ws.protocol));
  client.on("error", (e) => {
    console.error(`live client: ${e.message}`);
    finish(1);
  });
  client.on("serverInfo", (info) => (record.serverInfo = info));
  client.on("status", (status) => record.statuses.push(status));
  client.on("advertise", (list) => {
    for (const channel of list) {
      record.advertised.push(channel);
      channels.set(channel.id, channel);
      subscriptions.set(client.subscribe(channel.id), channel);
    }
  });
  client.on("unadvertise", (ids) => {
    for (const id of ids) {
      record.unadvertised.push(id);
      channels.delete(id);
      for (const [sub, channel] of subscriptions) if (channel.id === id) subscriptions.delete(sub);
    }
  });
  client.on("message", ({ subscriptionId, timestamp, data }) => {
    const channel = subscriptions.get(subscriptionId);
    if (!channel && ended.has(subscriptionId)) {
      ++record.afterUnsubscribe;
      return;
    }
    if (!channel) {
      console.error(`live client: a message on subscription ${subscriptionId}, which is not one`);
      finish(1);
      return;
    }
    record.messages.push({
      topic: channel.topic,
      channel: channel.id,
      subscription: subscriptionId,
      time: timestamp.toString(),
      data: JSON.parse(decoder.decode(data)),
    });
    const n = (counts.get(channel.topic) ?? 0) + 1;
    counts.set(channel.topic, n);
    if (unsubscribeAt && unsubscribeAt.topic === channel.topic && n === unsubscribeAt.after) {
      client.unsubscribe(subscriptionId);
      subscriptions.delete(subscriptionId);
      ended.add(subscriptionId);
      record.unsubscribed = { topic: channel.topic, after: n };
    }
  });
  client.on("close", (event) => {
    record.close = { code: event.code, reason: event.reason };
    finish(0);
  });
  if (seconds > 0) setTimeout(() => client.close(), seconds * 1000);
}

const args = process.argv.slice(2);
if (args[0] === "--refused") {
  refused(args[1]);
} else {
  const option = (name) => {
    const i = args.indexOf(name);
    return i >= 0 ? args[i + 1] : undefined;
  };
  const unsubscribe = option("--unsubscribe");
  let unsubscribeAt = null;
  if (unsubscribe) {
    const cut = unsubscribe.lastIndexOf(":");
    unsubscribeAt = { topic: unsubscribe.slice(0, cut), after: Number(unsubscribe.slice(cut + 1)) };
  }
  watch(args[0], args[1], Number(option("--seconds") ?? 0), unsubscribeAt);
}
