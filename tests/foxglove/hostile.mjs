// Hostile and slow clients of xhmap-foxglove (run by run_foxglove.py, which
// watches the bridge's memory meanwhile). Prints one line per check,
// then OK (exit 0) or FAIL <what> (exit 1).
//
// usage: node hostile.mjs HOST PORT   (the bridge bridging the grid, the
//        tracks, the diagnostics and the disparity, in that order)
import { createRequire } from "node:module";
import { randomBytes } from "node:crypto";
import net from "node:net";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const require = createRequire(join(here, "..", "record", "package.json"));
const WebSocket = require("ws");

const [host, port] = process.argv.slice(2);
const url = `ws://${host}:${port}/`;
const PROTOCOL = "foxglove.websocket.v1";
const failures = [];
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

function check(ok, what) {
  console.log(`${ok ? "PASS" : "FAIL"} ${what}`);
  if (!ok) failures.push(what);
  return ok;
}

async function waitFor(predicate, timeoutMs) {
  const deadline = Date.now() + timeoutMs;
  while (Date.now() < deadline) {
    if (predicate()) return true;
    await sleep(20);
  }
  return predicate();
}

// A client with the ws package: its JSON messages, data counts by
// subscription, and how it ended.
function connect(protocols = [PROTOCOL]) {
  return new Promise((resolve) => {
    const c = { texts: [], data: new Map(), closed: null, refused: null, ws: null };
    c.ws = new WebSocket(url, protocols, { maxPayload: 64 << 20 });
    c.ws.on("message", (data, binary) => {
      if (!binary) return c.texts.push(JSON.parse(data.toString()));
      const id = data.readUInt32LE(1);
      c.data.set(id, (c.data.get(id) ?? 0) + 1);
    });
    c.ws.on("unexpected-response", (_req, res) => { c.refused = res.statusCode; resolve(c); });
    c.ws.on("error", () => {});
    c.ws.on("close", (code) => { c.closed = code; resolve(c); });
    c.ws.on("open", () => resolve(c));
  });
}

const statuses = (c) => c.texts.filter((m) => m.op === "status");
async function expectStatus(c, send, level, pattern, what) {
  const before = statuses(c).length;
  c.ws.send(send);
  await waitFor(() => statuses(c).length > before, 3000);
  const s = statuses(c)[before];
  check(s !== undefined && s.level === level && pattern.test(s.message),
    `${what}: status ${s ? `level ${s.level} "${s.message}"` : "none"}`);
}

const data = (c, id) => c.data.get(id) ?? 0;

// 1. Bad requests on one connection, which goes on.
const a = await connect();
await waitFor(() => a.texts.some((m) => m.op === "advertise"), 5000);
const advertised = a.texts.find((m) => m.op === "advertise")?.channels ?? [];
const grid = advertised.find((ch) => ch.topic === "/obstacles/grid");
const tracks = advertised.find((ch) => ch.topic === "/obstacles/tracks");
check(grid && tracks && a.texts[0].op === "serverInfo", "serverInfo, then the channels advertised");
await expectStatus(a, "this is not JSON", 2, /bad JSON/, "bad JSON");
await expectStatus(a, '{"op":"subscribe","subscriptions":[{"id":1,"channelId":1},]}', 2, /bad JSON/,
  "a trailing comma");
await expectStatus(a, JSON.stringify({ op: "getParameters", parameterNames: [] }), 2,
  /unsupported op/, "an op the server has no capability for");
await expectStatus(a, JSON.stringify({ nop: 1 }), 2, /op/, "no op");
await expectStatus(a, JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: 9999 }] }),
  2, /no channel 9999/, "an unknown channel");
await expectStatus(a, JSON.stringify({ op: "subscribe", subscriptions: [{ id: -3, channelId: grid.id }] }),
  2, /integer/, "a negative id");
a.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: grid.id }] }));
check(await waitFor(() => data(a, 1) > 0, 5000), "a good subscription gets grids");
await expectStatus(a, JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: tracks.id }] }),
  2, /in use/, "a duplicate subscription id");
await expectStatus(a, JSON.stringify({ op: "subscribe", subscriptions: [{ id: 2, channelId: grid.id }] }),
  1, /already has subscription/, "a second subscription of one channel");
await expectStatus(a, "[".repeat(5000) + "]".repeat(5000), 2, /nested deeper/, "deep nesting");
await expectStatus(a, JSON.stringify({ op: "subscribe", subscriptions: [], pad: "x".repeat(100000) }),
  2, /over 65536 bytes/, "a 100 kB message");
await expectStatus(a, Buffer.from([1, 2, 3, 4, 5]), 2, /binary/, "a binary message");
await expectStatus(a, JSON.stringify({ op: "unsubscribe", subscriptionIds: [77] }), 1,
  /no subscription 77/, "unsubscribing what is not subscribed");
let seen = data(a, 1);
check(await waitFor(() => data(a, 1) >= seen + 3, 5000) && a.closed === null,
  "after all that the connection is open and still gets grids");

// 2. Over the hard limit: that connection is closed (1009), the others go on.
const b = await connect();
b.ws.send("x".repeat(2 << 20));
await waitFor(() => b.closed !== null, 5000);
check(b.closed === 1009, `a 2 MB message closes its connection with 1009 (${b.closed})`);
seen = data(a, 1);
check(await waitFor(() => data(a, 1) >= seen + 2, 5000), "the other client still gets grids");

// 3. Refused upgrades: no subprotocol.
const plain = await connect([]);
check(plain.refused === 400, `an upgrade without ${PROTOCOL} is refused with 400 (${plain.refused})`);

// 4. A client that never reads, subscribed to everything (the disparity
// too), while another one reads grids.
const slow = net.connect(Number(port), host);
await new Promise((r) => slow.once("connect", r));
slow.write(`GET / HTTP/1.1\r\nHost: ${host}:${port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n` +
  `Sec-WebSocket-Key: ${randomBytes(16).toString("base64")}\r\nSec-WebSocket-Version: 13\r\n` +
  `Sec-WebSocket-Protocol: ${PROTOCOL}\r\n\r\n`);
const answer = await new Promise((r) => slow.once("data", (d) => r(d.toString("latin1"))));
check(/^HTTP\/1\.1 101/.test(answer), "the slow client's handshake");
function maskedText(text) {  // one client frame: FIN, text, masked
  const payload = Buffer.from(text), mask = randomBytes(4);
  const head = payload.length < 126 ? Buffer.from([0x81, 0x80 | payload.length])
    : Buffer.from([0x81, 0x80 | 126, payload.length >> 8, payload.length & 255]);
  return Buffer.concat([head, mask, Buffer.from(payload.map((x, i) => x ^ mask[i % 4]))]);
}
slow.write(maskedText(JSON.stringify({ op: "subscribe",
  subscriptions: advertised.map((ch, i) => ({ id: i + 1, channelId: ch.id })) })));
slow.pause();  // and never read again
slow.on("error", () => {});
seen = data(a, 1);
const c = await connect();
c.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 5, channelId: grid.id }] }));
await sleep(8000);
check(data(c, 5) >= 10 && data(a, 1) >= seen + 10,
  `with a client that never reads, the others get grids at the camera's rate (${data(c, 5)} and ` +
  `${data(a, 1) - seen} in 8 s)`);
slow.destroy();

// 5. At most 16 clients: the 17th is refused with 503; a place freed is
// taken again.
const many = [];
for (let i = 0; i < 18; i++) many.push(await connect());
const open = many.filter((m) => m.refused === null && m.closed === null).length;
const refused = many.filter((m) => m.refused === 503).length;
check(open === 14 && refused === 4,
  `with 2 clients connected, 14 more are accepted and 4 refused with 503 (${open}, ${refused})`);
for (const m of many) m.ws.terminate();
await sleep(500);
const again = await connect();
check(again.refused === null && again.closed === null, "closed places are free again");
again.ws.close();

// 6. Not HTTP at all.
const junk = net.connect(Number(port), host);
junk.on("error", () => {});
await new Promise((r) => junk.once("connect", r));
junk.write("\x00\x01 not a request\r\n\r\n");
const ended = await new Promise((r) => { junk.once("close", () => r(true)); setTimeout(() => r(false), 5000); });
check(ended, "a connection that does not speak HTTP is closed");

seen = data(a, 1);
check(await waitFor(() => data(a, 1) >= seen + 2, 5000), "the first client still gets grids at the end");
a.ws.close();
c.ws.close();
console.log(failures.length ? `FAIL ${failures.length} checks` : "OK");
process.exit(failures.length ? 1 : 0);
