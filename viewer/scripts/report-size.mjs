#!/usr/bin/env node
// Size of a report and of its replay frames (docs/report.md, "How the data is packed"):
//   node viewer/scripts/report-size.mjs REPORT.html
// prints one JSON line: the file's bytes, the viewer and page around the data, the frames'
// compressed base64 bytes, what the same frames take uncompressed ("f32-base64":
// 4 ceil(4n/3) bytes for n float32 values) and the report's size with them uncompressed.
import { readFileSync } from "node:fs";

const file = process.argv[2];
if (!file) { console.error("usage: report-size.mjs REPORT.html"); process.exit(2); }
const html = readFileSync(file, "utf8");
const m = html.match(/<script id="cs-report-data" type="application\/json">(.*?)<\/script>/s);
if (!m) { console.error(`${file}: no report data (#cs-report-data)`); process.exit(1); }
const data = JSON.parse(m[1]);
const bytes = Buffer.byteLength(html);
let compressed = 0, plain = 0, values = 0, encodingDelta = 0;
for (const run of data.runs) {
  for (const r of run.replays) {
    if (!r.frames) continue;
    if (r.encoding !== "f32-base64") encodingDelta += r.encoding.length - "f32-base64".length;
    for (const [name, dim] of Object.entries(r.channels)) {
      const n = r.count * r.agents.length * dim;
      values += n;
      compressed += r.frames[name].length;
      plain += 4 * Math.ceil((4 * n) / 3);
    }
  }
}
console.log(JSON.stringify({
  file, report_bytes: bytes, viewer_and_page_bytes: bytes - Buffer.byteLength(m[1]), values,
  frames_bytes: compressed, frames_uncompressed_bytes: plain,
  bytes_per_value: values ? Number((compressed / values).toFixed(3)) : null,
  report_bytes_uncompressed: bytes - compressed + plain - encodingDelta,
}));
