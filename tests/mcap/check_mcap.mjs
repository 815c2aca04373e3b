// Reads an MCAP file with @mcap/core (MCAP's own TypeScript reader, not vigil's code) and prints
// what tests/mcap/mcap_export_test.cc checks, as one JSON object on stdout:
//   node check_mcap.mjs FILE.mcap SAMPLE_TOPIC
// - the indexed reader (footer, summary and its CRC, chunk indexes, message indexes): schemas,
//   channels, statistics, every message, and a seek (messages from the middle log time on);
// - the stream reader (every record in file order, chunk CRCs checked): its message count;
// - the data-section CRC in Data End, recomputed here (Node's zlib.crc32 from Node 20.15 on,
//   else the CRC-32 package @mcap/core itself uses);
// - every message decoded (Protobuf from its schema, JSON against its schema's property names);
// - the first message on SAMPLE_TOPIC decoded with protobufjs from the FileDescriptorSet its
//   schema carries, and the entity count of the first foxglove.SceneUpdate.
// Any failure is an exception: a message on stderr and a non-zero exit.
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import protobuf from "protobufjs";
import "protobufjs/ext/descriptor.js";
import { open, readFile } from "node:fs/promises";
import zlib from "node:zlib";

const [file, sampleTopic] = process.argv.slice(2);
if (!file || !sampleTopic) throw new Error("usage: node check_mcap.mjs FILE.mcap SAMPLE_TOPIC");

const handle = await open(file, "r");
const readable = {
  size: async () => BigInt((await handle.stat()).size),
  read: async (offset, length) => {
    const buf = Buffer.alloc(Number(length));
    const { bytesRead } = await handle.read(buf, 0, Number(length), Number(offset));
    if (bytesRead !== Number(length)) throw new Error(`short read at ${offset}`);
    return new Uint8Array(buf.buffer, buf.byteOffset, bytesRead);
  },
};
const reader = await McapIndexedReader.Initialize({ readable });
const out = {
  schemas: [...reader.schemasById.values()].map((s) => s.name).sort(),
  schema_encodings: [...new Set([...reader.schemasById.values()].map((s) => s.encoding))].sort(),
  channels: reader.channelsById.size,
  topics: [...reader.channelsById.values()].map((c) => c.topic).sort(),
  chunks: reader.chunkIndexes.length,
  statistics: {
    message_count: Number(reader.statistics.messageCount),
    channel_count: reader.statistics.channelCount,
    schema_count: reader.statistics.schemaCount,
    chunk_count: reader.statistics.chunkCount,
  },
};

// Every message decodes: Protobuf ones with the type from their schema's FileDescriptorSet, JSON
// ones as JSON whose keys (top level and entities) are all properties of their JSON Schema.
const types = new Map(), jsonSchemas = new Map();
for (const [id, s] of reader.schemasById) {
  if (s.encoding === "protobuf") types.set(id, protobuf.Root.fromDescriptor(s.data).lookupType(s.name));
  if (s.encoding === "jsonschema") jsonSchemas.set(id, JSON.parse(Buffer.from(s.data).toString("utf8")));
}
const unknownKeys = (obj, schema) => Object.keys(obj).filter((k) => !(k in schema.properties));
let decoded = 0;
const badKeys = new Set();

const perTopic = {};
const logTimes = [];
let sample, scene;
for await (const m of reader.readMessages()) {
  const channel = reader.channelsById.get(m.channelId);
  perTopic[channel.topic] = (perTopic[channel.topic] ?? 0) + 1;
  logTimes.push(m.logTime);
  if (types.has(channel.schemaId)) {
    types.get(channel.schemaId).decode(m.data);
    ++decoded;
  } else {
    const schema = jsonSchemas.get(channel.schemaId);
    const obj = JSON.parse(Buffer.from(m.data).toString("utf8"));
    for (const k of unknownKeys(obj, schema)) badKeys.add(`${channel.topic}: ${k}`);
    for (const e of obj.entities ?? [])
      for (const k of unknownKeys(e, schema.properties.entities.items)) badKeys.add(`${channel.topic}: entity.${k}`);
    ++decoded;
  }
  if (!sample && channel.topic === sampleTopic) {
    const schema = reader.schemasById.get(channel.schemaId);
    const root = protobuf.Root.fromDescriptor(schema.data);
    const type = root.lookupType(schema.name);
    sample = {
      schema: schema.name,
      log_time: m.logTime.toString(),
      publish_time: m.publishTime.toString(),
      sequence: m.sequence,
      message: type.toObject(type.decode(m.data), { longs: String, defaults: false }),
    };
  }
  if (!scene && channel.topic === "/foxglove/scene")
    scene = JSON.parse(Buffer.from(m.data).toString("utf8")).entities.length;
}
out.messages = logTimes.length;
out.decoded = decoded;
out.keys_not_in_schema = [...badKeys];
out.per_topic = perTopic;
out.sample = sample ?? null;
out.scene_entities = scene ?? 0;
for (let i = 1; i < logTimes.length; ++i)
  if (logTimes[i] < logTimes[i - 1]) throw new Error(`messages out of log-time order at #${i}`);

// Seek: the indexed reader starts from the middle log time through the chunk and message indexes.
const middle = logTimes[Math.floor(logTimes.length / 2)] ?? 0n;
let fromMiddle = 0;
for await (const m of reader.readMessages({ startTime: middle })) if (m.logTime >= middle) ++fromMiddle;
out.seek = { start_time: middle.toString(), messages: fromMiddle,
             expected: logTimes.filter((t) => t >= middle).length };
await handle.close();

// The stream reader walks every record in order and checks each chunk's CRC.
const bytes = await readFile(file);
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength));
let streamed = 0, dataEndCrc, dataEndAt;
for (let r; (r = stream.nextRecord()); ) {
  if (r.type === "Message") ++streamed;
  if (r.type === "DataEnd") dataEndCrc = r.dataSectionCrc;
}
if (!stream.done()) throw new Error("the stream reader did not reach the end of the file");
out.stream_messages = streamed;
// Data End is the record before the summary (or before the footer without one): 1 + 8 + 4 bytes.
const summaryStart = Number(reader.footer.summaryStart);
dataEndAt = (summaryStart || Number(reader.footer.summaryOffsetStart) || bytes.length - 8 - 29) - 13;
if (bytes[dataEndAt] !== 0x0f) throw new Error(`no Data End record at byte ${dataEndAt}`);
const crc32 = zlib.crc32 ?? (await import("@foxglove/crc")).crc32;
out.data_crc_ok = dataEndCrc === crc32(bytes.subarray(0, dataEndAt));
console.log(JSON.stringify(out));
