// Unit tests of the viewer's data layer (viewer/src/data.ts, compiled by the build into
// <build>/viewer/lib/data.js; CS_VIEWER_LIB names it): replay decoding, version checks,
// lengths, CSV parsing, downsampling and smoothing. Run by ctest (viewer_data).
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { deflateSync } from "node:zlib";

const lib = process.env.CS_VIEWER_LIB;
assert.ok(lib, "CS_VIEWER_LIB must name the compiled data.js");
const src = readFileSync(lib, "utf8");
const d = await import("data:text/javascript;base64," + Buffer.from(src).toString("base64"));

function packed(over = {}) {
  // 2 agents, 3 frames, position dim 2, alive dim 1.
  const pos = [0, 0, 1, 1, /* f1 */ 0.5, 0, 1, 2, /* f2 */ 1, 0, 1, 3];
  const alive = [1, 1, 1, 1, 1, 0];
  return {
    file: "r.json", format: "counterswarm-replay", version: "1.1", env: "perimeter", dt: 0.1, seed: 1,
    agents: [{ id: 0, team: 0, kind: "defender", radius: 0.25 }, { id: 1, team: 1, kind: "attacker", radius: 0.25 }],
    channels: { position: 2, alive: 1 }, count: 3, t: [0, 0.1, 0.2], encoding: "f32-base64",
    frames: { position: d.encodeBase64F32(pos), alive: d.encodeBase64F32(alive) },
    events: [[], [{ type: "interdiction", defender: 0, attacker: 0 }], []], scene: {}, outcome: {},
    ...over,
  };
}

test("decodes a packed replay: values at (frame, agent)", () => {
  const r = d.decodeReplay(packed());
  assert.equal(r.count, 3);
  assert.deepEqual([...d.valueAt(r, "position", 1, 0)], [0.5, 0]);
  assert.deepEqual([...d.valueAt(r, "position", 2, 1)], [1, 3]);
  assert.equal(d.valueAt(r, "alive", 2, 1)[0], 0);
  assert.deepEqual(d.extentXY(r), [0, 1, 0, 3]);
});

/**
 * The packing report.cc's DeflateFrames writes, built here independently of the viewer's
 * code: XOR with the value `stride` back, 4 byte planes, zlib (node:zlib), base64.
 */
function cppPack(values, stride) {
  const f = Float32Array.from(values), u = new Uint32Array(f.buffer), n = u.length;
  const x = new Uint32Array(n);
  for (let i = 0; i < n; i++) x[i] = stride > 0 && i >= stride ? (u[i] ^ u[i - stride]) >>> 0 : u[i];
  const planes = Buffer.alloc(4 * n);
  for (let i = 0; i < n; i++) for (let k = 0; k < 4; k++) planes[k * n + i] = (x[i] >>> (8 * k)) & 255;
  return deflateSync(planes).toString("base64");
}

function compressed(over = {}) {
  const p = packed();
  const pos = [0, 0, 1, 1, 0.5, 0, 1, 2, 1, 0, 1, 3];
  return { ...p, encoding: d.DEFLATE_ENCODING, frames: { position: cppPack(pos, 2 * 2), alive: cppPack([1, 1, 1, 1, 1, 0], 2) }, ...over };
}

test("compressed frames (XOR, byte planes, deflate) decode to the same values as plain ones", async () => {
  assert.equal(d.DEFLATE_ENCODING, "f32-xor-shuffle-deflate-base64");
  const r = await d.decodeReplayAsync(compressed());
  const plain = d.decodeReplay(packed());
  for (const name of ["position", "alive"]) assert.deepEqual([...r.channels.get(name).data], [...plain.channels.get(name).data], name);
  assert.deepEqual([...d.valueAt(r, "position", 2, 1)], [1, 3]);
  assert.equal(d.valueAt(r, "alive", 2, 1)[0], 0);
  // decodeReplayAsync reads the plain encoding too; the synchronous decoder says what to use.
  assert.equal((await d.decodeReplayAsync(packed())).count, 3);
  assert.throws(() => d.decodeReplay(compressed()), /r\.json: frames\.(position|alive): compressed .*decodeReplayAsync/);
});

test("byte-plane XOR packing is exact for any float32 (NaN, -0, huge, tiny) and any stride", async () => {
  const v = [0, -0, 1.5, -1e30, 3.4e38, 1e-45, NaN, Infinity, -Infinity, 123.456, 7, 7, 7.0001, -2];
  for (const stride of [0, 1, 3, 7, v.length]) {
    const back = d.unshuffleXor(d.shuffleXor(v, stride), stride);
    assert.deepEqual(new Uint32Array(back.buffer), new Uint32Array(Float32Array.from(v).buffer), `stride ${stride}`);
    const inflated = await d.inflate(d.decodeBase64(cppPack(v, stride)));
    assert.deepEqual(new Uint32Array(d.unshuffleXor(inflated, stride).buffer), new Uint32Array(Float32Array.from(v).buffer), `node:zlib, stride ${stride}`);
  }
  // A long smooth channel compresses well below its 4 bytes per value.
  const smoothVals = Array.from({ length: 20000 }, (_, i) => Math.sin(i / 2000) * 100);
  assert.ok(cppPack(smoothVals, 2).length < 0.75 * 4 * 20000 * 4 / 3, "smooth values compress");
  assert.throws(() => d.unshuffleXor(new Uint8Array(5), 1), /5 bytes is not a whole number of float32/);
});

test("compressed frames: corrupt or short data is a message naming the file and channel", async () => {
  const bad = compressed();
  bad.frames.position = Buffer.from("not zlib data at all").toString("base64");
  await assert.rejects(d.decodeReplayAsync(bad), /r\.json: frames\.position: cannot inflate the compressed frames/);
  const cut = compressed();
  cut.frames.position = Buffer.from(cut.frames.position, "base64").subarray(0, 6).toString("base64");
  await assert.rejects(d.decodeReplayAsync(cut), /r\.json: frames\.position: cannot inflate/);
  const short = compressed();
  short.frames.position = cppPack([1, 2, 3, 4], 4);
  await assert.rejects(d.decodeReplayAsync(short), /frames\.position has 4 values, expected count × agents × dim = 3 × 2 × 2 = 12/);
  await assert.rejects(d.decodeReplayAsync(compressed({ version: "2.0" })), /replay version 2\.0 is newer/);
  await assert.rejects(d.decodeReplayAsync(compressed({ encoding: "gzip" })), /encoding "gzip": expected/);
  const missing = compressed();
  delete missing.frames.alive;
  await assert.rejects(d.decodeReplayAsync(missing), /frames\.alive: missing/);
});

test("log x: offered when every x is positive, on by default over more than three decades", () => {
  assert.ok(d.canLogX([[1, 10], [5, 100]]) && !d.canLogX([[0, 10]]) && !d.canLogX([[]]));
  assert.ok(d.wantsLogX([[1, 10], [100, 5000]]));
  assert.ok(!d.wantsLogX([[1000, 400000]]));
  assert.ok(!d.wantsLogX([[-1, 1e6]]));
  assert.deepEqual(["g10", "g2", "g1"].sort(d.naturalCompare), ["g1", "g2", "g10"]);
});

test("base64 float32 round trip keeps float32 values", () => {
  const v = [0, -1.5, 3.25, 1e-7, 123456.789];
  const back = d.decodeBase64F32(d.encodeBase64F32(v));
  assert.deepEqual([...back], [...Float32Array.from(v)]);
  assert.throws(() => d.decodeBase64F32(btoa("abc")), /whole number of float32/);
});

test("rejects a newer major version, accepts older and newer minor", () => {
  assert.throws(() => d.decodeReplay(packed({ version: "2.0" })), /r\.json: replay version 2\.0 is newer than this viewer reads \(1\.x\)/);
  assert.doesNotThrow(() => d.decodeReplay(packed({ version: "1.0" })));
  assert.doesNotThrow(() => d.decodeReplay(packed({ version: "1.9" })));
  assert.throws(() => d.decodeReplay(packed({ version: "one" })), /expected "MAJOR\.MINOR"/);
  assert.throws(() => d.decodeReplay(packed({ format: "other" })), /format is "other"/);
});

test("rejects inconsistent lengths, naming the field", () => {
  assert.throws(() => d.decodeReplay(packed({ t: [0, 0.1] })), /t has 2 times, expected count = 3/);
  assert.throws(() => d.decodeReplay(packed({ count: 4, t: [0, 1, 2, 3] })), /frames\.(alive|position) has \d+ values, expected count × agents × dim/);
  const p = packed();
  p.frames.position = d.encodeBase64F32([1, 2, 3]);
  assert.throws(() => d.decodeReplay(p), /frames\.position has 3 values, expected .* = 12/);
  assert.throws(() => d.decodeReplay(packed({ events: [[]] })), /events has 1 frames, expected 3/);
  assert.throws(() => d.decodeReplay({ file: "bad.json", error: "bad.json: truncated" }), /truncated/);
});

test("report data: format and version checked", () => {
  assert.throws(() => d.checkReport({ format: "x", version: 1, runs: [{}] }), /format is "x"/);
  assert.throws(() => d.checkReport({ format: "counterswarm-report", version: 9, runs: [{}] }), /version 9 is newer/);
  assert.throws(() => d.checkReport({ format: "counterswarm-report", version: 1, runs: [] }), /no runs/);
});

test("CSV: header and rows, nan, ragged rows, empty file", () => {
  const t = d.parseCsv("a,b\n1,2\n3,nan\n");
  assert.deepEqual(t.columns, ["a", "b"]);
  assert.deepEqual(d.column(t, "a"), [1, 3]);
  assert.ok(Number.isNaN(d.column(t, "b")[1]));
  assert.throws(() => d.parseCsv("", "x/metrics.csv"), /x\/metrics\.csv is empty: expected a header row/);
  assert.throws(() => d.parseCsv("a,b\n1\n", "m.csv"), /m\.csv line 2: 1 values, expected 2/);
  assert.equal(d.parseCsv("a,b\n").rows.length, 0);
});

test("downsampling keeps the bounds, the extremes and the point budget", () => {
  const n = 100000;
  const x = Array.from({ length: n }, (_, i) => i);
  const y = x.map((i) => Math.sin(i / 500));
  y[54321] = 50; // a spike must survive
  y[7777] = -40;
  const s = d.downsample(x, y, 2000);
  assert.ok(s.x.length <= 2001, `kept ${s.x.length} points`);
  assert.equal(s.x[0], 0);
  assert.equal(s.x[s.x.length - 1], n - 1);
  assert.equal(Math.max(...s.y), 50);
  assert.equal(Math.min(...s.y), -40);
  for (let i = 1; i < s.x.length; i++) assert.ok(s.x[i] > s.x[i - 1], "x stays increasing");
  const short = d.downsample([1, 2, 3], [4, 5, 6], 2000);
  assert.deepEqual(short, { x: [1, 2, 3], y: [4, 5, 6] });
});

test("smoothing is a debiased EMA; weight 0 is the identity", () => {
  assert.deepEqual(d.smooth([1, 2, 3], 0), [1, 2, 3]);
  const s = d.smooth([10, 10, 10], 0.9);
  s.forEach((v) => assert.ok(Math.abs(v - 10) < 1e-9)); // debiased: no ramp from 0
  const step = d.smooth([0, 0, 0, 10, 10, 10], 0.5);
  assert.ok(step[3] > 0 && step[3] < 10 && step[5] > step[3]);
});

test("seed groups, mean and min-max band", () => {
  assert.equal(d.seedGroup("attention-s2"), "attention");
  assert.equal(d.seedGroup("mean_seed10"), "mean");
  assert.equal(d.seedGroup("main"), "main");
  const b = d.meanBand([{ x: [0, 10], y: [0, 10] }, { x: [0, 5, 10], y: [2, 2, 2] }]);
  assert.deepEqual(b.mean, [1, 6]);
  assert.deepEqual(b.min, [0, 2]);
  assert.deepEqual(b.max, [2, 10]);
  assert.ok(d.wantsLog([1, 10, 1e4]) && !d.wantsLog([1, 10]) && !d.wantsLog([-1, 1e5]));
});

test("yaw of a w-first quaternion", () => {
  const h = Math.PI / 4; // yaw 90 degrees
  assert.ok(Math.abs(d.yawOf(Math.cos(h), 0, 0, Math.sin(h)) - Math.PI / 2) < 1e-12);
});

test("formation bench CSV: one curve per model in increasing agents, nan kept, bad files named", () => {
  const head = "model,agents,trials,converged,not_converged,rounds_mean,rounds_std,rounds_median,ols_residual_mean,ols_residual_std";
  const csv = [head,
    "disk:3,50,4,3,1,114,52,110,450,300",
    "full,25,4,4,0,52.4,4.7,53,2.8e-05,9.7e-06",
    "disk:3,25,4,0,4,nan,nan,nan,94,120",
    "full,50,4,4,0,78,4.8,79,3.6e-05,1.4e-05", ""].join("\r\n");
  const c = d.parseFormationCsv(csv, "fb/formation.csv");
  assert.deepEqual(c.map((m) => m.model), ["disk:3", "full"]);
  assert.deepEqual(c[0].agents, [25, 50]);
  assert.ok(Number.isNaN(c[0].roundsMean[0]) && c[0].roundsMean[1] === 114);
  assert.deepEqual(c[0].notConverged, [4, 1]);
  assert.deepEqual(c[1].residualMean, [2.8e-5, 3.6e-5]);
  assert.deepEqual(c[1].residualStd, [9.7e-6, 1.4e-5]);
  assert.deepEqual(c[1].trials, [4, 4]);
  const b = d.stdBand([10, 94], [2, 120]);
  assert.deepEqual(b, { lo: [8, -26], hi: [12, 214] });
  assert.throws(() => d.parseFormationCsv("", "f.csv"), /f\.csv is empty/);
  assert.throws(() => d.parseFormationCsv("env_steps,team_reward\n1,2\n", "f.csv"), /f\.csv: no column model, agents, trials/);
  assert.throws(() => d.parseFormationCsv(head + "\n", "f.csv"), /f\.csv: no data rows/);
  assert.throws(() => d.parseFormationCsv(head + "\nfull,25,4\n", "f.csv"), /f\.csv line 2: 3 values, expected 10/);
  assert.throws(() => d.parseFormationCsv(head + "\nfull,x,4,4,0,1,1,1,1,1\n", "f.csv"), /line 2: agents is "x"/);
});

test("replay links (1.2): packed counts and senders decode to who heard whom; bad ones are named", async () => {
  // 2 agents, 3 frames: frame 1 agent 0 heard 1; frame 2 both heard each other.
  const links = { counts: cppPack([0, 0, 1, 0, 1, 1], 2), senders: cppPack([1, 1, 0], 0) };
  const r = await d.decodeReplayAsync(compressed({ links }));
  assert.deepEqual([...d.heardBy(r, 1, 0)], [1]);
  assert.deepEqual([...d.heardBy(r, 1, 1)], []);
  assert.deepEqual([...d.heardBy(r, 2, 1)], [0]);
  assert.deepEqual([...d.heardBy(r, 0, 0)], []);
  assert.deepEqual([...d.heardBy(r, 5, 0)], [], "out of range: nothing");
  assert.equal((await d.decodeReplayAsync(compressed())).links, undefined, "no links: none");
  assert.deepEqual([...d.heardBy(await d.decodeReplayAsync(compressed()), 1, 0)], []);
  const bad = (over) => d.decodeReplayAsync(compressed({ links: { ...links, ...over } }));
  await assert.rejects(bad({ counts: cppPack([0, 0, 1, 0], 2) }), /r\.json: links\.counts has 4 values, expected count × agents = 3 × 2/);
  await assert.rejects(bad({ senders: cppPack([1, 1], 0) }), /links\.senders has 2 values, expected the counts' sum 3/);
  await assert.rejects(bad({ senders: cppPack([1, 2, 0], 0) }), /links\.senders: 2 is no agent index \(0\.\.1\)/);
  await assert.rejects(bad({ counts: cppPack([0, 0, 1.5, 0, 1, 0.5], 2) }), /links\.counts: 1\.5 at frame 1, agent 0 is not a count/);
  await assert.rejects(bad({ senders: "QUJDREVG" }), /links\.senders: cannot inflate/);
});
