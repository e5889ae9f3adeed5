// Reads an MCAP file with the MCAP project's own reader (@mcap/core) and decodes every message
// with Foxglove's ROS 2 parsers (@foxglove/rosmsg, @foxglove/rosmsg2-serialization), as
// Foxglove does. Prints what it found as one JSON object; exits 1 on any error.
//   node tests/node/mcap_read.cjs FILE.mcap
"use strict";
const fs = require("fs");
const { McapStreamReader } = require("@mcap/core");
const { parse } = require("@foxglove/rosmsg");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");

const reader = new McapStreamReader();
reader.append(fs.readFileSync(process.argv[2]));
const out = { header: null, schemas: [], channels: [], messages: [], dataEnd: false, done: false };
const schemas = new Map();
const decoders = new Map();
for (let r; (r = reader.nextRecord()); ) {
  if (r.type === "Header") {
    out.header = { profile: r.profile, library: r.library };
  } else if (r.type === "Schema") {
    schemas.set(r.id, r);
    out.schemas.push({ id: r.id, name: r.name, encoding: r.encoding, text: new TextDecoder().decode(r.data) });
  } else if (r.type === "Channel") {
    const schema = schemas.get(r.schemaId);
    const definitions = parse(new TextDecoder().decode(schema.data), { ros2: true });
    decoders.set(r.id, new MessageReader(definitions));
    out.channels.push({
      id: r.id,
      topic: r.topic,
      messageEncoding: r.messageEncoding,
      schema: schema.name,
      metadata: Object.fromEntries(r.metadata),
    });
  } else if (r.type === "Message") {
    out.messages.push({
      channel: r.channelId,
      sequence: r.sequence,
      logTime: r.logTime,
      publishTime: r.publishTime,
      hex: Buffer.from(r.data).toString("hex"),
      decoded: decoders.get(r.channelId).readMessage(r.data),
    });
  } else if (r.type === "DataEnd") {
    out.dataEnd = true;
  }
}
out.done = reader.done();
const plain = (key, value) =>
  typeof value === "bigint" ? value.toString() : ArrayBuffer.isView(value) ? Array.from(value) : value;
process.stdout.write(JSON.stringify(out, plain) + "\n");
