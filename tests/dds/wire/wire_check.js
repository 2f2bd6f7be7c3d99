// Wire check by a third party: decodes onestack's CDR samples with Foxglove's ROS 2 CDR
// reader (@foxglove/rosmsg2-serialization), driven by the ROS 2 message definitions in
// interfaces/dds/msg, and compares every field with what onestack meant to send.
//   node wire_check.js SAMPLES_DIR MSG_ROOT
// Exit 0: all match; 1: a mismatch (printed with its field path); 77: decoder not installed.
"use strict";
const fs = require("fs");
const path = require("path");

let parse, MessageReader;
try {
  ({ parse } = require("@foxglove/rosmsg"));
  ({ MessageReader } = require("@foxglove/rosmsg2-serialization"));
} catch (e) {
  console.log("SKIP: @foxglove/rosmsg and @foxglove/rosmsg2-serialization are not installed (tools/install-deps)");
  process.exit(77);
}

const [samplesDir, msgRoot] = process.argv.slice(2);
const primitives = new Set(["bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
  "int32", "uint32", "int64", "uint64", "string", "wstring"]);

// "pkg/Type" -> definition text with every complex type written as "pkg/Type".
function load(pkg, type) {
  const file = path.join(msgRoot, pkg, type + ".msg");
  const lines = fs.readFileSync(file, "utf8").split("\n");
  const deps = [];
  const out = lines.map((line) => {
    const code = line.replace(/#.*/, "").trim();
    if (!code) return line;
    const m = code.match(/^([\w/]+)(\[\d*\])?\s+(\w+)(.*)$/);
    if (!m) throw new Error(`${file}: cannot read '${line}'`);
    let [, t, arr = "", name, rest] = m;
    if (primitives.has(t) || rest.includes("=")) return line;
    const full = t.includes("/") ? t.replace("/msg/", "/") : `${pkg}/${t}`;
    deps.push(full);
    return `${full}${arr} ${name}${rest}`;
  });
  return { text: out.join("\n"), deps };
}

function fullDefinition(rosName) {
  const [pkg, , type] = rosName.split("/");
  const root = `${pkg}/${type}`;
  const seen = new Set([root]);
  const main = load(pkg, type);
  let text = main.text;
  const queue = [...main.deps];
  while (queue.length) {
    const dep = queue.shift();
    if (seen.has(dep)) continue;
    seen.add(dep);
    const [p, t] = dep.split("/");
    const d = load(p, t);
    text += `\n================================================================================\nMSG: ${dep}\n${d.text}`;
    queue.push(...d.deps);
  }
  return text;
}

function close(a, b) {
  if (a === b) return true;
  return Math.abs(a - b) <= 1e-6 * Math.max(1, Math.abs(a), Math.abs(b));  // float32 fields
}

// Every key of `expected` must be in `actual` with the same value, and vice versa.
function compare(expected, actual, where, errors) {
  if (typeof actual === "bigint") {
    if (BigInt(expected) !== actual) errors.push(`${where}: expected ${expected}, decoded ${actual}`);
    return;
  }
  if (ArrayBuffer.isView(actual)) actual = Array.from(actual);
  if (Array.isArray(expected)) {
    if (!Array.isArray(actual) || actual.length !== expected.length) {
      errors.push(`${where}: expected ${expected.length} elements, decoded ${JSON.stringify(actual)?.slice(0, 80)}`);
      return;
    }
    expected.forEach((e, i) => compare(e, actual[i], `${where}[${i}]`, errors));
    return;
  }
  if (expected !== null && typeof expected === "object") {
    // The decoder reads builtin_interfaces/Time as its `time` primitive: {sec, nsec}.
    if (actual && typeof actual === "object" && "nsec" in actual && "sec" in actual && Object.keys(actual).length === 2)
      actual = { sec: actual.sec, nanosec: actual.nsec };
    if (actual === null || typeof actual !== "object") {
      errors.push(`${where}: expected an object, decoded ${actual}`);
      return;
    }
    const ek = Object.keys(expected).sort(), ak = Object.keys(actual).sort();
    if (ek.join() !== ak.join()) errors.push(`${where}: fields differ: expected [${ek}], decoded [${ak}]`);
    for (const k of ek) if (k in actual) compare(expected[k], actual[k], `${where}.${k}`, errors);
    return;
  }
  if (typeof expected === "number" && typeof actual === "number") {
    if (!close(expected, actual)) errors.push(`${where}: expected ${expected}, decoded ${actual}`);
    return;
  }
  if (expected !== actual) errors.push(`${where}: expected ${JSON.stringify(expected)}, decoded ${JSON.stringify(actual)}`);
}

const files = fs.readdirSync(samplesDir).filter((f) => f.endsWith(".json")).sort();
if (files.length === 0) {
  console.error(`no samples in ${samplesDir}`);
  process.exit(1);
}
let failed = 0;
for (const f of files) {
  const { type, expected } = JSON.parse(fs.readFileSync(path.join(samplesDir, f), "utf8"));
  const bytes = fs.readFileSync(path.join(samplesDir, f.replace(/\.json$/, ".cdr")));
  const errors = [];
  try {
    const reader = new MessageReader(parse(fullDefinition(type), { ros2: true }));
    compare(expected, reader.readMessage(bytes), type, errors);
  } catch (e) {
    errors.push(`${type}: ${e.message}`);
  }
  if (errors.length) {
    failed++;
    console.log(`FAIL ${type} (${bytes.length} bytes)`);
    errors.slice(0, 20).forEach((e) => console.log("  " + e));
  } else {
    console.log(`ok   ${type} (${bytes.length} bytes)`);
  }
}
console.log(`${files.length - failed}/${files.length} types decode field for field`);
process.exit(failed ? 1 : 0);
