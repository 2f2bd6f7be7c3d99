// What the MCAP checks share: @mcap/core and the chunk decompressors (zstd: fzstd, lz4:
// lz4js), or exit 3 with the command to run when the npm packages are missing.
"use strict";
function need(name) {
  try {
    return require(name);
  } catch (e) {
    console.log("FAIL: the npm packages are not installed (run tools/install-deps): " + e.message.split("\n")[0]);
    process.exit(3);
  }
}
const fzstd = need("fzstd");
const lz4 = need("lz4js");
const decompressHandlers = {
  zstd: (data, size) => fzstd.decompress(data, new Uint8Array(Number(size))),
  lz4: (data, size) => {
    const out = lz4.decompress(data, Number(size));
    return out instanceof Uint8Array ? out : Uint8Array.from(out);
  },
};
module.exports = { need, mcap: need("@mcap/core"), decompressHandlers };
