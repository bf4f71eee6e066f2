// A Foxglove WebSocket client of xhmap-foxglove, with @foxglove/ws-protocol's
// FoxgloveClient (on the `ws` package: Node 20 has no WebSocket): prints the
// server info and the advertised channels, subscribes to the grid, decodes
// each with the advertised ros2msg schema (@foxglove/rosmsg,
// @foxglove/rosmsg2-serialization) and prints it as read_mcap.mjs does:
//
//   SERVER name=N capabilities=A,B encodings=E
//   CHANNEL id=I topic=T encoding=E schemaName=S schemaEncoding=X schemaBytes=N
//   GRID stamp=S.N size=WxH resolution=R unknown=A free=B occupied=C delay_ms=D
//   OK grids=N            (or FAIL <what>; exit 1)
//
// usage: node ws_client.mjs URL GRIDS TIMEOUT_S   (NODE_PATH: tests/record/node_modules)
import { createRequire } from "node:module";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const require = createRequire(join(here, "..", "record", "package.json"));
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");
const { parse } = require("@foxglove/rosmsg");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");
const { gridLine } = await import(join(here, "..", "record", "ros_summary.mjs"));

const [url, wantedText, timeoutText] = process.argv.slice(2);
const wanted = Number(wantedText ?? 3);
const failures = [];
let grids = 0;
const start = Date.now();
let subscribedAt = 0;

const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const finish = (code) => {
  for (const f of failures) console.log(`FAIL ${f}`);
  if (code === 0 && failures.length === 0) console.log(`OK grids=${grids}`);
  client.close();
  process.exit(failures.length > 0 ? 1 : code);
};
setTimeout(() => { failures.push(`timeout: ${grids} of ${wanted} grids`); finish(1); },
  Number(timeoutText ?? 20) * 1000);

client.on("error", (e) => { failures.push(`socket: ${e?.message ?? e}`); finish(1); });
client.on("close", () => { if (grids < wanted) { failures.push("closed by the server"); finish(1); } });
client.on("serverInfo", (info) => {
  console.log(`SERVER name=${info.name} capabilities=${info.capabilities.join(",")} ` +
    `encodings=${(info.supportedEncodings ?? []).join(",")}`);
});
client.on("status", (s) => console.log(`STATUS level=${s.level} message=${JSON.stringify(s.message)}`));

const readers = new Map();  // subscription id -> reader
client.on("advertise", (channels) => {
  for (const c of channels) {
    console.log(`CHANNEL id=${c.id} topic=${c.topic} encoding=${c.encoding} ` +
      `schemaName=${c.schemaName} schemaEncoding=${c.schemaEncoding} schemaBytes=${c.schema.length}`);
  }
  const grid = channels.find((c) => c.topic.endsWith("/obstacles/grid"));
  if (!grid) { failures.push("no grid channel advertised"); return finish(1); }
  const reader = new MessageReader(parse(grid.schema, { ros2: true }));
  const id = client.subscribe(grid.id);
  subscribedAt = Date.now();
  readers.set(id, reader);
});

client.on("message", ({ subscriptionId, timestamp, data }) => {
  const reader = readers.get(subscriptionId);
  if (!reader) { failures.push(`message of unknown subscription ${subscriptionId}`); return; }
  const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  let grid;
  try {
    grid = reader.readMessage(bytes);
  } catch (e) {
    failures.push(`grid does not decode: ${e.message}`);
    return finish(1);
  }
  const left = bytes.length - reader.lastReadByteLength();
  if (left > 3) failures.push(`${left} bytes left after decoding a grid`);
  const nowNs = BigInt(Date.now()) * 1000000n;
  const age = Number(nowNs - timestamp) / 1e9;
  if (age < -5 || age > 3600) failures.push(`receive time ${timestamp} is ${age} s from now`);
  console.log(`${gridLine(grid)} delay_ms=${Date.now() - subscribedAt}`);
  if (++grids >= wanted) finish(0);
});
