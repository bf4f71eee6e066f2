// Reads an MCAP file written by xhmap-record with the MCAP and ROS 2
// libraries Foxglove uses, independently of the recorder's own code:
// checks the header, summary, statistics and indexes, decodes every
// message of every channel with the ros2msg schema stored in the file,
// and prints what it found, one record a line:
//
//   FILE profile=P library=L messages=N chunks=N compression=C
//   CHANNEL topic=T type=X encoding=E messages=N
//   GRID stamp=S.N size=WxH resolution=R unknown=A free=B occupied=C
//   DISPARITY stamp=S.N bytes=N size=WxH f=F t=T
//   IMU stamp=S.N w=W
//   OK decoded=N            (or FAIL <what>; exit 1)
//
// usage: node read_mcap.mjs FILE            the whole file, through its index
//        node read_mcap.mjs --prefix FILE   a file cut short (a killed
//            recorder): reads records from the start up to the last
//            complete one; prints PREFIX chunks=N complete=false first
import { open } from "node:fs/promises";

import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { loadDecompressHandlers } from "@mcap/support";
import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";

import { gridLine, stamp } from "./ros_summary.mjs";

const failures = [];
function check(ok, what) {
  if (!ok) failures.push(what);
  return ok;
}

// One line for the messages the tests compare with what a probe received.
function describe(topic, message, bytes) {
  if (topic.endsWith("/obstacles/grid")) return gridLine(message);
  if (topic.endsWith("/stereo/disparity")) {
    const { width, height } = message.image;
    check(message.image.data.length === message.image.step * height,
      `disparity ${stamp(message.header)}: data size ${message.image.data.length}`);
    return `DISPARITY stamp=${stamp(message.header)} bytes=${bytes} size=${width}x${height} ` +
      `f=${message.f.toFixed(3)} t=${message.t.toFixed(4)}`;
  }
  if (topic.endsWith("/tilt/imu")) {
    return `IMU stamp=${stamp(message.header)} w=${message.orientation.w.toFixed(4)}`;
  }
  return null;
}

// Decoders by channel id, from the schemas in the file.
function decoders(channels, schemas) {
  const out = new Map();
  for (const channel of channels.values()) {
    const schema = schemas.get(channel.schemaId);
    if (!check(schema !== undefined, `channel ${channel.topic}: no schema ${channel.schemaId}`)) continue;
    check(schema.encoding === "ros2msg", `schema ${schema.name}: encoding ${schema.encoding}`);
    check(channel.messageEncoding === "cdr", `${channel.topic}: encoding ${channel.messageEncoding}`);
    check(!channel.topic.startsWith("rt/") && channel.topic.startsWith("/"),
      `${channel.topic}: not a ROS topic name`);
    const text = new TextDecoder().decode(schema.data);
    out.set(channel.id, { channel, schema, reader: new MessageReader(parse(text, { ros2: true })) });
  }
  return out;
}

function decodeOne(decoder, message, counts) {
  const topic = decoder.channel.topic;
  let decoded;
  try {
    decoded = decoder.reader.readMessage(message.data);
  } catch (e) {
    check(false, `${topic}: message does not decode: ${e.message}`);
    return;
  }
  // Writers pad the payload to a multiple of 4 bytes; more left over would
  // mean the schema does not describe the bytes.
  const left = message.data.length - decoder.reader.lastReadByteLength();
  check(left <= 3, `${topic}: ${left} bytes left after decoding`);
  check(message.logTime > 0n && message.publishTime > 0n, `${topic}: zero log or publish time`);
  counts.set(decoder.channel.id, (counts.get(decoder.channel.id) ?? 0) + 1);
  const line = describe(topic, decoded, message.data.length);
  if (line) console.log(line);
}

async function readIndexed(path, decompressHandlers) {
  const handle = await open(path, "r");
  try {
    const readable = {
      size: async () => BigInt((await handle.stat()).size),
      read: async (offset, size) => {
        const buffer = new Uint8Array(Number(size));
        await handle.read(buffer, 0, buffer.length, Number(offset));
        return buffer;
      },
    };
    const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
    const stats = reader.statistics;
    if (!check(stats !== undefined, "no statistics record")) return;
    const compressions = new Set(reader.chunkIndexes.map((c) => c.compression || "none"));
    console.log(`FILE profile=${reader.header.profile} library=${reader.header.library} ` +
      `messages=${stats.messageCount} chunks=${stats.chunkCount} ` +
      `compression=${[...compressions].join(",") || "none"}`);
    check(reader.header.profile === "ros2", `profile ${reader.header.profile}`);
    check(reader.chunkIndexes.length === stats.chunkCount,
      `${reader.chunkIndexes.length} chunk indexes, statistics say ${stats.chunkCount}`);
    check(reader.summaryOffsetsByOpcode.size >= 4, "summary offsets missing");
    check(reader.dataSectionCrc !== undefined && reader.dataSectionCrc !== 0, "no data section CRC");
    const decs = decoders(reader.channelsById, reader.schemasById);
    const counts = new Map();
    let total = 0;
    for await (const message of reader.readMessages({ validateCrcs: true })) {
      const decoder = decs.get(message.channelId);
      if (check(decoder !== undefined, `message on unknown channel ${message.channelId}`)) {
        decodeOne(decoder, message, counts);
      }
      total++;
    }
    check(BigInt(total) === stats.messageCount, `${total} messages read, statistics say ${stats.messageCount}`);
    for (const { channel, schema } of decs.values()) {
      const n = counts.get(channel.id) ?? 0;
      const stated = stats.channelMessageCounts.get(channel.id) ?? 0n;
      check(BigInt(n) === stated, `${channel.topic}: ${n} messages, statistics say ${stated}`);
      console.log(`CHANNEL topic=${channel.topic} type=${schema.name} ` +
        `encoding=${channel.messageEncoding} messages=${n}`);
    }
    return total;
  } finally {
    await handle.close();
  }
}

async function readPrefix(path, decompressHandlers) {
  const handle = await open(path, "r");
  const bytes = await handle.readFile();
  await handle.close();
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true, includeChunks: true });
  stream.append(bytes);
  const schemas = new Map(), channels = new Map(), counts = new Map();
  let chunks = 0, total = 0, decs = new Map();
  for (let record; (record = stream.nextRecord()) !== undefined;) {
    if (record.type === "Schema") schemas.set(record.id, record);
    else if (record.type === "Channel") {
      channels.set(record.id, record);
      decs = decoders(channels, schemas);
    } else if (record.type === "Chunk") chunks++;
    else if (record.type === "Message") {
      const decoder = decs.get(record.channelId);
      if (check(decoder !== undefined, `message on unknown channel ${record.channelId}`)) {
        decodeOne(decoder, record, counts);
      }
      total++;
    }
  }
  console.log(`PREFIX chunks=${chunks} complete=${stream.done()} left=${stream.bytesRemaining()}`);
  for (const { channel, schema } of decs.values()) {
    console.log(`CHANNEL topic=${channel.topic} type=${schema.name} ` +
      `encoding=${channel.messageEncoding} messages=${counts.get(channel.id) ?? 0}`);
  }
  check(chunks > 0, "no complete chunk");
  return total;
}

async function main(argv) {
  const prefix = argv[0] === "--prefix";
  const path = prefix ? argv[1] : argv[0];
  if (!path) {
    console.error("usage: node read_mcap.mjs [--prefix] FILE");
    return 2;
  }
  const decompressHandlers = await loadDecompressHandlers();
  let total = 0;
  try {
    total = await (prefix ? readPrefix : readIndexed)(path, decompressHandlers);
  } catch (e) {
    check(false, `reader: ${e.message}`);
  }
  if (failures.length > 0) {
    for (const f of failures.slice(0, 20)) console.log(`FAIL ${f}`);
    return 1;
  }
  console.log(`OK decoded=${total}`);
  return 0;
}

process.exitCode = await main(process.argv.slice(2));
