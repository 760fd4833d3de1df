#!/usr/bin/env node
// Checks PNG files written by `counterswarm report --png` (tests/apps/report_cli_test.sh):
//   node tests/viewer/png_check.mjs FILE [MIN_WIDTH] [MIN_HEIGHT] [--colour RRGGBB]
// The file must be a valid PNG (signature, IHDR first, every chunk's CRC, IEND, 8-bit RGB or
// RGBA, the zlib data inflates to exactly height rows of width pixels with a known filter),
// at least MIN_WIDTH x MIN_HEIGHT (default 100 x 100), and not blank: at least 1 % of its
// pixels differ from the most common colour and it has at least 8 distinct colours; with
// --colour, at least 50 pixels are within 24 per channel of that colour (a chart's first
// series, #1f77b4: the curve itself was drawn, not only the axes). Prints
// one JSON line of what it measured; exit 1 (with the reason) when a check fails.
import { readFileSync } from "node:fs";
import { inflateSync, crc32 } from "node:zlib";

const argv = process.argv.slice(2);
const ci = argv.indexOf("--colour");
const colour = ci >= 0 ? argv.splice(ci, 2)[1] : null;
const [file, minW = "100", minH = "100"] = argv;
const fail = (why) => { console.error(`png_check: ${file}: ${why}`); process.exit(1); };
if (!file) fail("usage: png_check.mjs FILE [MIN_WIDTH] [MIN_HEIGHT]");
const buf = readFileSync(file);
const SIG = Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
if (buf.length < 8 || !buf.subarray(0, 8).equals(SIG)) fail("not a PNG (bad signature)");

// node:zlib's crc32 is node >= 20.15 / 22.2; fall back to a table.
const crc = crc32 ?? ((data) => {
  let c = ~0;
  for (const b of data) { c ^= b; for (let k = 0; k < 8; k++) c = (c >>> 1) ^ (0xedb88320 & -(c & 1)); }
  return ~c >>> 0;
});

let at = 8, width = 0, height = 0, colorType = -1, sawEnd = false;
const idat = [];
while (at + 12 <= buf.length) {
  const len = buf.readUInt32BE(at), type = buf.toString("latin1", at + 4, at + 8);
  if (at + 12 + len > buf.length) fail(`chunk ${type} runs past the end of the file (truncated)`);
  const body = buf.subarray(at + 8, at + 8 + len);
  if ((crc(buf.subarray(at + 4, at + 8 + len)) >>> 0) !== buf.readUInt32BE(at + 8 + len)) fail(`chunk ${type}: bad CRC`);
  if (at === 8 && type !== "IHDR") fail("first chunk is not IHDR");
  if (type === "IHDR") {
    width = body.readUInt32BE(0); height = body.readUInt32BE(4);
    const depth = body[8]; colorType = body[9];
    if (depth !== 8 || (colorType !== 2 && colorType !== 6) || body[12] !== 0) fail(`unsupported PNG (bit depth ${depth}, colour type ${colorType}, interlace ${body[12]})`);
  } else if (type === "IDAT") idat.push(body);
  else if (type === "IEND") { sawEnd = true; break; }
  at += 12 + len;
}
if (!sawEnd) fail("no IEND chunk (truncated)");
if (width < Number(minW) || height < Number(minH)) fail(`${width} x ${height} is smaller than ${minW} x ${minH}`);
const bpp = colorType === 6 ? 4 : 3, stride = width * bpp;
const raw = inflateSync(Buffer.concat(idat));
if (raw.length !== height * (stride + 1)) fail(`image data is ${raw.length} bytes, expected ${height} x (${stride} + 1)`);

// Unfilter (PNG filter types 0-4) and count colours.
const px = new Uint8Array(height * stride);
for (let y = 0; y < height; y++) {
  const f = raw[y * (stride + 1)], src = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
  const row = px.subarray(y * stride, (y + 1) * stride), up = y ? px.subarray((y - 1) * stride, y * stride) : new Uint8Array(stride);
  for (let i = 0; i < stride; i++) {
    const a = i >= bpp ? row[i - bpp] : 0, b = up[i], c = i >= bpp ? up[i - bpp] : 0;
    let p;
    switch (f) {
      case 0: p = 0; break;
      case 1: p = a; break;
      case 2: p = b; break;
      case 3: p = (a + b) >> 1; break;
      case 4: { const q = a + b - c, pa = Math.abs(q - a), pb = Math.abs(q - b), pc = Math.abs(q - c); p = pa <= pb && pa <= pc ? a : pb <= pc ? b : c; break; }
      default: fail(`row ${y}: unknown filter type ${f}`);
    }
    row[i] = (src[i] + p) & 255;
  }
}
const counts = new Map();
for (let i = 0; i < px.length; i += bpp) {
  const key = (px[i] << 16) | (px[i + 1] << 8) | px[i + 2];
  counts.set(key, (counts.get(key) ?? 0) + 1);
}
const total = width * height, top = Math.max(...counts.values());
const ink = 1 - top / total;
let near = null;
if (colour) {
  const c = parseInt(colour.replace(/^#/, ""), 16), cr = (c >> 16) & 255, cg = (c >> 8) & 255, cb = c & 255;
  near = 0;
  for (const [key, n] of counts) {
    if (Math.abs(((key >> 16) & 255) - cr) <= 24 && Math.abs(((key >> 8) & 255) - cg) <= 24 && Math.abs((key & 255) - cb) <= 24) near += n;
  }
}
console.log(JSON.stringify({ file, bytes: buf.length, width, height, colours: counts.size, ink: Number(ink.toFixed(4)), ...(colour ? { colour, near } : {}) }));
if (colour && near < 50) fail(`${near} pixels of colour #${colour.replace(/^#/, "")} (want >= 50): the series was not drawn`);
if (ink < 0.01) fail(`blank: ${(100 * ink).toFixed(2)} % of the pixels differ from the most common colour (want >= 1 %)`);
if (counts.size < 8) fail(`blank: ${counts.size} distinct colours (want >= 8)`);
