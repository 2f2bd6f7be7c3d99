// A Foxglove WebSocket client against a running stack's foxglove_ws (docs/recording.md):
//   node ws_client.js PORT          the checks below (the stack runs with max_clients: 2)
//   node ws_client.js PORT hold     connect, subscribe, stay; print how the server closed
// With @foxglove/ws-protocol's FoxgloveClient over the npm `ws` package: the server
// advertises the stack's channels with ros2msg schemas; subscribed messages decode with
// @foxglove/rosmsg2-serialization and are the live stack's (poses in the map frame, times
// increasing); a second client is served alongside; malformed requests get an error status
// and the connection stays; after unsubscribe nothing more arrives; plain HTTP gets the
// operator page's files only; a WebSocket without the subprotocol is answered, not served.
// Exit 0: all hold; 1: a check failed; 3: the packages are not installed.
"use strict";
let FoxgloveClient, WebSocket, parse, MessageReader;
try {
  ({ FoxgloveClient } = require("@foxglove/ws-protocol"));
  WebSocket = require("ws");
  ({ parse } = require("@foxglove/rosmsg"));
  ({ MessageReader } = require("@foxglove/rosmsg2-serialization"));
} catch (e) {
  console.log("FAIL: the npm packages are not installed (run tools/install-deps): " + e.message.split("\n")[0]);
  process.exit(3);
}
const port = Number(process.argv[2]);
const url = `ws://127.0.0.1:${port}`;
let failed = 0;
const fail = (what) => {
  failed++;
  console.log("FAIL " + what);
};
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

function connect() {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
    const client = new FoxgloveClient({ ws });
    const state = { client, ws, info: null, channels: null, statuses: [], messages: [] };
    client.on("serverInfo", (m) => (state.info = m));
    client.on("advertise", (c) => (state.channels = c));
    client.on("status", (s) => state.statuses.push(s));
    client.on("message", (m) => state.messages.push({ ...m, at: Date.now() }));
    client.on("open", () => resolve(state));
    client.on("error", (e) => reject(e));
  });
}

async function connectRetrying(ms) {
  const until = Date.now() + ms;
  for (;;) {
    try {
      return await connect();
    } catch (e) {
      if (Date.now() > until) throw e;
      await sleep(200);
    }
  }
}

async function hold() {
  const h = await connectRetrying(15000);
  await sleep(300);
  for (const c of h.channels) h.client.subscribe(c.id);
  h.ws.on("close", (code) => {
    console.log(`closed ${code} after ${h.messages.length} messages`);
    process.exit(0);
  });
  console.log("holding");
}

(async () => {
  if (process.argv[3] === "hold") return hold();
  const a = await connectRetrying(15000);
  await sleep(500);
  if (!a.info || a.info.name !== "onestack") fail(`serverInfo: ${JSON.stringify(a.info)}`);
  if (!a.channels) {
    fail("no advertise");
    process.exit(1);
  }
  const byTopic = new Map(a.channels.map((c) => [c.topic, c]));
  const want = { "/localization/pose": "geometry_msgs/msg/PoseStamped", "/localization/odometry": "nav_msgs/msg/Odometry",
                 "/tf": "tf2_msgs/msg/TFMessage", "/planning/trajectory": "onestack_msgs/msg/Curvepoints",
                 "/control/command": "onestack_msgs/msg/ControlCommand" };
  const readers = new Map();
  for (const [topic, type] of Object.entries(want)) {
    const c = byTopic.get(topic);
    if (!c) {
      fail(`${topic}: not advertised`);
      continue;
    }
    if (c.schemaName !== type || c.encoding !== "cdr" || c.schemaEncoding !== "ros2msg")
      fail(`${topic}: ${c.schemaName} ${c.encoding} ${c.schemaEncoding}`);
    readers.set(c.id, { topic, reader: new MessageReader(parse(c.schema, { ros2: true })) });
  }
  const subs = new Map();
  for (const [id, r] of readers) subs.set(a.client.subscribe(id), r);
  const b = await connect();  // a second client, on the pose only
  await sleep(300);
  const bSub = b.client.subscribe(byTopic.get("/localization/pose").id);
  await sleep(2500);

  const count = new Map();
  let lastPose = -1n;
  for (const m of a.messages) {
    const r = subs.get(m.subscriptionId);
    if (!r) {
      fail(`a message for unknown subscription ${m.subscriptionId}`);
      continue;
    }
    count.set(r.topic, (count.get(r.topic) ?? 0) + 1);
    let msg;
    try {
      msg = r.reader.readMessage(new Uint8Array(m.data.buffer, m.data.byteOffset, m.data.byteLength));
    } catch (e) {
      fail(`${r.topic}: does not decode: ${e.message}`);
      continue;
    }
    if (r.topic === "/localization/pose") {
      if (msg.header.frame_id !== "map") fail(`pose frame ${msg.header.frame_id}`);
      if (m.timestamp < lastPose) fail("pose times go back");
      lastPose = m.timestamp;
    }
  }
  for (const topic of Object.keys(want))
    if ((count.get(topic) ?? 0) < 5) fail(`${topic}: ${count.get(topic) ?? 0} messages in 2.5 s`);
  if (b.messages.length < 5 || b.messages.some((m) => m.subscriptionId !== bSub))
    fail(`second client: ${b.messages.length} messages`);

  // A third client while two are connected (max_clients: 2): HTTP 503.
  const statusOf = (protocols) =>
    new Promise((resolve) => {
      const ws = new WebSocket(url, protocols);
      ws.on("open", () => {
        ws.close();
        resolve(101);
      });
      ws.on("unexpected-response", (req, res) => resolve(res.statusCode));
      ws.on("error", () => resolve(-1));
    });
  const third = await statusOf([FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  if (third !== 503) fail(`a third client: HTTP ${third}, expected 503`);

  // Malformed and unknown requests, a cut multi-byte character, a binary message: a status
  // each, the connection stays and messages keep coming.
  a.ws.send("{not json");
  a.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 900, channelId: 99999 }] }));
  a.ws.send(JSON.stringify({ op: "advertise", channels: [] }));
  a.ws.send("x".repeat(63) + "\u00e9\u00e9 not json");  // the status quotes 64 bytes: the cut splits an é
  a.ws.send(Buffer.from([1, 2, 3]));
  const mark = a.messages.length;
  await sleep(800);
  const errors = a.statuses.filter((s) => s.level === 2).map((s) => s.message);
  const warnings = a.statuses.filter((s) => s.level === 1).map((s) => s.message);
  if (errors.length !== 4) fail(`expected 4 error statuses, got ${JSON.stringify(errors)}`);
  if (!errors.some((e) => e.includes("no channel 99999"))) fail(`no error for the unknown channel: ${JSON.stringify(errors)}`);
  if (!warnings.some((w) => w.includes("binary client messages"))) fail(`no warning for the binary message: ${JSON.stringify(warnings)}`);
  if (a.messages.length - mark < 20) fail(`${a.messages.length - mark} messages in 0.8 s after the bad requests`);

  // Unsubscribe everything: after a moment nothing more arrives.
  for (const id of subs.keys()) a.client.unsubscribe(id);
  await sleep(300);
  const before = a.messages.length;
  await sleep(700);
  if (a.messages.length !== before) fail(`${a.messages.length - before} messages after unsubscribing`);
  if (b.messages.length < 20) fail(`second client: ${b.messages.length} messages in all`);

  // Not a Foxglove client: plain HTTP gets the operator page's files and nothing else; a
  // WebSocket without the subprotocol gets 400.
  const res = await fetch(`http://127.0.0.1:${port}/`);
  const csp = res.headers.get("content-security-policy") || "";
  if (res.status !== 200 || !(await res.text()).includes("<title>onestack operator</title>") ||
      !csp.startsWith("default-src 'self'") || !csp.includes("frame-ancestors 'none'") ||
      res.headers.get("x-frame-options") !== "DENY")
    fail(`the page: ${res.status} ${csp} ${res.headers.get("x-frame-options")}`);
  const js = await fetch(`http://127.0.0.1:${port}/operator.js?v=1`);
  if (js.status !== 200 || !(js.headers.get("content-type") || "").startsWith("text/javascript")) fail(`operator.js: ${js.status}`);
  const head = await fetch(`http://127.0.0.1:${port}/`, { method: "HEAD" });
  if (head.status !== 200 || !(Number(head.headers.get("content-length")) > 1000)) fail(`HEAD: ${head.status} ${head.headers.get("content-length")}`);
  const missing = await fetch(`http://127.0.0.1:${port}/etc/passwd`);
  if (missing.status !== 404) fail(`a file not of the page: HTTP ${missing.status}, expected 404`);
  const post = await fetch(`http://127.0.0.1:${port}/`, { method: "POST" });
  if (post.status !== 405) fail(`POST: HTTP ${post.status}, expected 405`);
  if (missing.headers.get("x-frame-options") !== "DENY") fail("a 404 without the security headers");
  // DNS rebinding: another name for this host is not served; browsers' pages of other
  // origins may not open the WebSocket (unless allowed_origins names them).
  const http = require("http");
  const hostStatus = (host) => new Promise((resolve) => {
    http.get({ host: "127.0.0.1", port, path: "/", headers: { Host: host } }, (res) => { res.resume(); resolve(res.statusCode); })
      .on("error", () => resolve(-1));
  });
  if ((await hostStatus(`evil.example:${port}`)) !== 403) fail("a foreign Host name was served");
  if ((await hostStatus(`localhost:${port}`)) !== 200) fail("Host localhost was not served");
  const originStatus = (origin) =>
    new Promise((resolve) => {
      const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL], { origin });
      ws.on("open", () => { ws.close(); resolve(101); });
      ws.on("unexpected-response", (req, res) => resolve(res.statusCode));
      ws.on("error", () => resolve(-1));
    });
  a.client.close();  // room for the probes (max_clients: 2)
  await sleep(300);
  const origins = {};
  for (const o of ["http://evil.example", `http://evil.example:${port}`, `http://127.0.0.1:${port}`, `http://localhost:${port}`,
                   "https://app.foxglove.dev"]) {
    origins[o] = await originStatus(o);
    await sleep(100);
  }
  const wantOrigins = { "http://evil.example": 403, [`http://evil.example:${port}`]: 403, [`http://127.0.0.1:${port}`]: 101,
                        [`http://localhost:${port}`]: 101, "https://app.foxglove.dev": 101 };
  for (const [o, code] of Object.entries(wantOrigins))
    if (origins[o] !== code) fail(`Origin ${o}: HTTP ${origins[o]}, expected ${code}`);
  const without = await statusOf(["other.protocol"]);
  if (without !== 400) fail(`a WebSocket without the subprotocol: HTTP ${without}, expected 400`);
  // A request above the 64 KiB limit ends that client's connection, no other.
  const big = await connect();
  const closed = new Promise((resolve) => big.ws.on("close", (code) => resolve(code)));
  big.ws.send("x".repeat(70 * 1024));
  const code = await Promise.race([closed, sleep(2000).then(() => "open")]);
  if (code === "open") fail("a 70 KiB request did not end its connection");
  const before2 = b.messages.length;
  await sleep(300);
  if (b.messages.length === before2) fail("the second client stopped receiving after another client's oversize request");

  b.client.close();
  const summary = Object.keys(want).map((t) => `${t} ${count.get(t) ?? 0}`).join(", ");
  console.log(`${failed ? "FAIL" : "ok  "} ${summary}; second client ${b.messages.length}`);
  process.exit(failed ? 1 : 0);
})().catch((e) => {
  console.log("FAIL " + (e && e.stack ? e.stack : e));
  process.exit(1);
});
