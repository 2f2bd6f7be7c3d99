// Wire check by a third party: decodes onestack's CDR samples with Foxglove's ROS 2 CDR
// reader (@foxglove/rosmsg2-serialization). The standard types' definitions come from
// @foxglove/rosmsg-msgs-common (ROS 2 Humble's), not from onestack's files; only our own
// onestack_msgs types are read from interfaces/dds/msg/onestack_msgs (there is no other
// source for them), their standard fields again from the npm package. Every field is
// compared with what onestack meant to send, the whole payload must be consumed, and every
// value in a sample must be distinct, so that two swapped fields cannot pass.
//   node wire_check.js SAMPLES_DIR MSG_ROOT
// Exit 0: all match; 1: a mismatch (printed with its field path); 3: the decoder is not installed.
"use strict";
const fs = require("fs");
const path = require("path");

let parse, MessageReader, CdrReader, ros2;
try {
  ({ parse } = require("@foxglove/rosmsg"));
  ({ MessageReader } = require("@foxglove/rosmsg2-serialization"));
  ({ CdrReader } = require("@foxglove/cdr"));
  ({ ros2humble: ros2 } = require("@foxglove/rosmsg-msgs-common"));
} catch (e) {
  console.log("FAIL: the npm decoder packages are not installed in tests/dds/wire (run tools/install-deps): " +
              e.message.split("\n")[0]);
  process.exit(3);
}

const [samplesDir, msgRoot] = process.argv.slice(2);
const primitives = new Set(["bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
  "int32", "uint32", "int64", "uint64", "string", "wstring"]);
const OWN = "onestack_msgs";

// Our own type "onestack_msgs/Type" -> its definition text, complex types written "pkg/Type".
function loadOwn(type) {
  const file = path.join(msgRoot, OWN, type + ".msg");
  const lines = fs.readFileSync(file, "utf8").split("\n");
  const deps = [];
  const out = lines.map((line) => {
    const code = line.replace(/#.*/, "").trim();
    if (!code) return line;
    const m = code.match(/^([\w/]+)(\[\d*\])?\s+(\w+)(.*)$/);
    if (!m) throw new Error(`${file}: cannot read '${line}'`);
    let [, t, arr = "", name, rest] = m;
    if (primitives.has(t) || rest.includes("=")) return line;
    const full = t.includes("/") ? t.replace("/msg/", "/") : `${OWN}/${t}`;
    deps.push(full);
    return `${full}${arr} ${name}${rest}`;
  });
  return { text: out.join("\n"), deps };
}

// The standard definitions a type needs, from the npm package, closed over their fields.
function standardClosure(names, into) {
  const queue = [...names];
  while (queue.length) {
    const n = queue.shift();
    if (into.has(n)) continue;
    const def = ros2[n];
    if (!def) throw new Error(`${n} is not in @foxglove/rosmsg-msgs-common's ROS 2 definitions`);
    into.set(n, def);
    for (const f of def.definitions) if (f.isComplex) queue.push(f.type);
  }
  return into;
}

// "pkg/msg/Type" -> the MessageDefinition list, root first.
function definitions(rosName) {
  const [pkg, , type] = rosName.split("/");
  const root = `${pkg}/${type}`;
  if (pkg !== OWN) {
    const defs = standardClosure([root], new Map());
    return [defs.get(root), ...[...defs.values()].filter((d) => d.name !== root)];
  }
  // Our own: the onestack_msgs closure from our files, everything else from the package.
  const seen = new Set([root]);
  const main = loadOwn(type);
  let text = main.text;
  const standard = [];
  const queue = [...main.deps];
  while (queue.length) {
    const dep = queue.shift();
    if (seen.has(dep)) continue;
    seen.add(dep);
    if (!dep.startsWith(OWN + "/")) {
      standard.push(dep);
      continue;
    }
    const d = loadOwn(dep.split("/")[1]);
    text += `\n================================================================================\nMSG: ${dep}\n${d.text}`;
    queue.push(...d.deps);
  }
  // The standard types' text is not ours to give: stub them for the parser, then replace
  // each stub with the package's definition.
  for (const dep of standard)
    text += `\n================================================================================\nMSG: ${dep}\nuint8 stub`;
  const parsed = parse(text, { ros2: true });
  const std = standardClosure(standard, new Map());
  return [...parsed.filter((d) => !std.has(d.name)), ...std.values()];
}

// Leaf values of the expected sample with their paths (byte arrays and booleans excluded:
// 256 and 2 values cannot all differ).
function leaves(v, where, out) {
  if (Array.isArray(v)) {
    if (/\.data$/.test(where) && v.every((x) => Number.isInteger(x) && x >= -128 && x <= 255)) return out;
    v.forEach((x, i) => leaves(x, `${where}[${i}]`, out));
  } else if (v !== null && typeof v === "object") {
    for (const k of Object.keys(v)) leaves(v[k], `${where}.${k}`, out);
  } else if (typeof v !== "boolean") {
    out.push([where, typeof v === "string" ? JSON.stringify(v) : String(v)]);
  }
  return out;
}

// Values that two or more fields share, except where all but one of them are fields the
// sample allows to repeat (the conversion fixes them).
function repeatedValues(expected, type, allowed) {
  const byValue = new Map(), errors = [];
  for (const [where, value] of leaves(expected, "", [])) {
    if (!byValue.has(value)) byValue.set(value, []);
    byValue.get(value).push(where);
  }
  for (const [value, paths] of byValue) {
    const strict = paths.filter((p) => !allowed.some((r) => r.test(p)));
    if (strict.length >= 2)
      errors.push(`${type}: ${strict.join(", ")} all carry ${value} (a swap would pass)`);
  }
  return errors;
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
  const { type, expected, repeats_allowed = [] } = JSON.parse(fs.readFileSync(path.join(samplesDir, f), "utf8"));
  const bytes = fs.readFileSync(path.join(samplesDir, f.replace(/\.json$/, ".cdr")));
  const allowed = repeats_allowed.map((r) => new RegExp("^" + r + "$"));
  const errors = repeatedValues(expected, type, allowed);
  try {
    const mr = new MessageReader(definitions(type));
    // MessageReader.readMessage, with the reader kept to see where decoding stopped.
    const reader = new CdrReader(bytes);
    const decoded = mr.readComplexType(mr.rootDefinition, reader);
    compare(expected, decoded, type, errors);
    // What is left must be the padding the encapsulation options announce (XCDR), no more.
    const padding = bytes.length >= 4 ? bytes[3] & 3 : 0;
    if (reader.offset !== bytes.length - padding)
      errors.push(`${type}: decoding stopped at byte ${reader.offset} of ${bytes.length} (${padding} padding)`);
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
console.log(`${files.length - failed}/${files.length} types decode field for field, to the last byte`);
process.exit(failed ? 1 : 0);
