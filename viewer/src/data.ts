// The viewer's data layer: no DOM, tested with node's test runner (test/unit/).
// It decodes what `counterswarm report` inlines (apps/counterswarm/report.cc documents the
// report JSON) and checks every length and version before a renderer sees it, so bad
// input becomes a message in the page, never a blank page.

export const REPORT_FORMAT = "counterswarm-report";
export const REPORT_VERSION = 1;
export const REPLAY_FORMAT = "counterswarm-replay";
/** Newest replay major version this viewer reads (docs/formats.md). */
export const REPLAY_MAJOR = 1;

export class DataError extends Error {}

// ---------------------------------------------------------------- report

export interface MetricsFile { name: string; file: string; csv: string }
export interface PackedReplay {
  file: string;
  error?: string;
  format?: string;
  version?: string;
  env?: string;
  dt?: number;
  seed?: number;
  scene?: Record<string, unknown>;
  outcome?: Record<string, unknown>;
  agents?: Agent[];
  channels?: Record<string, number>;
  count?: number;
  t?: number[];
  encoding?: string;
  frames?: Record<string, string>;
  events?: unknown[][];
  /** Replay 1.2's who-heard-whom, packed as the frames are (report.cc's PackReplay). */
  links?: { counts: string; senders: string };
}
export interface RunData {
  name: string;
  path: string;
  kind: "run" | "league";
  meta: Record<string, unknown> | null;
  config: [string, string][] | null;
  metrics: MetricsFile[];
  eval: { file: string; rows: Record<string, unknown>[] } | null;
  league: Record<string, unknown> | null;
  tournament: Tournament | null;
  replays: PackedReplay[];
  replay_note?: string;
  warnings: string[];
  /** `formation bench`'s formation.csv (report.cc checked its header), or why it is unusable. */
  formation?: { file: string; csv?: string; error?: string } | null;
}
export interface ReportData {
  format: string;
  version: number;
  compare: boolean;
  generated?: string;
  command_line?: string;
  runs: RunData[];
}
export interface Tournament {
  players: TournamentPlayer[];
  wins: number[][];
  losses: number[][];
  draws: number[][];
  /** Each generation against its predecessor in its own arena (docs/league.md); absent before `dogfight eval` wrote it. */
  succession?: SuccessionRow[];
}
/** A player's rating and behaviour over the tournament (docs/league.md, players.csv). */
export interface TournamentPlayer {
  name: string;
  elo: number;
  elo_95?: [number, number];
  /** Mean game score against the field over both seats (win 1, draw ½). */
  score?: number | null;
  vs_past_win_rate?: number | null;
  kills?: number;
  kills_from_behind?: number;
  kill_separation_m?: number;
  evasive_range_m?: number;
  episode_length_ticks?: number;
}
export interface SuccessionRow {
  player: string;
  predecessor: string;
  generation: number;
  episodes_per_seat: number;
  wins: number;
  losses: number;
  draws: number;
  interdictions: number;
  score: number;
  vs_predecessor_win_rate: number;
  vs_past_win_rate: number;
}

/** Checks the report object's format and version; throws DataError naming what is wrong. */
export function checkReport(obj: unknown): ReportData {
  if (typeof obj !== "object" || obj === null) throw new DataError("report data: expected a JSON object");
  const r = obj as Partial<ReportData>;
  if (r.format !== REPORT_FORMAT) {
    throw new DataError(`report data: format is ${JSON.stringify(r.format)}, expected "${REPORT_FORMAT}"`);
  }
  if (typeof r.version !== "number" || r.version > REPORT_VERSION) {
    throw new DataError(`report data: version ${r.version} is newer than this viewer (${REPORT_VERSION}); rebuild the report with this counterswarm`);
  }
  if (!Array.isArray(r.runs) || r.runs.length === 0) throw new DataError("report data: no runs");
  return r as ReportData;
}

// ---------------------------------------------------------------- replays

export interface Agent { id: number; team: number; kind: string; radius: number }
/** Who heard whom: receiver i of frame f heard senders[offsets[f N + i] .. offsets[f N + i + 1]). */
export interface Links { offsets: Int32Array; senders: Int32Array }
export interface Channel { dim: number; data: Float32Array }
export interface Replay {
  file: string;
  env: string;
  version: string;
  dt: number;
  seed: number;
  count: number;
  t: number[];
  agents: Agent[];
  channels: Map<string, Channel>;
  events: unknown[][];
  scene: Record<string, unknown>;
  outcome: Record<string, unknown>;
  links?: Links;
}

/** "MAJOR.MINOR" -> MAJOR; throws on anything else. */
export function parseMajor(version: unknown): number {
  if (typeof version !== "string" || !/^\d+\.\d+$/.test(version)) {
    throw new DataError(`version ${JSON.stringify(version)}: expected "MAJOR.MINOR"`);
  }
  return Number(version.split(".")[0]);
}

/** Base64 of little-endian float32s -> Float32Array. */
export function decodeBase64F32(b64: string): Float32Array {
  const bytes = decodeBase64(b64);
  if (bytes.length % 4 !== 0) throw new DataError(`${bytes.length} bytes is not a whole number of float32 values`);
  return new Float32Array(bytes.buffer);
}

/** Inverse of decodeBase64F32 (tests, benchmarks). */
export function encodeBase64F32(values: ArrayLike<number>): string {
  const f = Float32Array.from(values);
  const bytes = new Uint8Array(f.buffer);
  let bin = "";
  for (let i = 0; i < bytes.length; i += 0x8000) {
    bin += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  }
  return btoa(bin);
}

/** The compressed frame encoding `counterswarm report` writes (report.cc's kEncoding). */
export const DEFLATE_ENCODING = "f32-xor-shuffle-deflate-base64";
export const PLAIN_ENCODING = "f32-base64";

/** Base64 -> bytes. */
export function decodeBase64(b64: string): Uint8Array<ArrayBuffer> {
  const bin = atob(b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  return bytes;
}

/** zlib (RFC 1950) inflate with the platform's DecompressionStream (browsers, node ≥ 18). */
export async function inflate(bytes: Uint8Array<ArrayBuffer>): Promise<Uint8Array> {
  if (typeof DecompressionStream === "undefined") {
    throw new DataError("this browser has no DecompressionStream (Chrome 80+, Firefox 113+, Safari 16.4+ have it) to inflate the replay frames");
  }
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("deflate"));
  return new Uint8Array(await new Response(stream).arrayBuffer());
}

/**
 * Undoes the packing of report.cc's DeflateFrames on inflated bytes: 4 byte planes back to
 * little-endian float32s, then each value's bits XOR the decoded value `stride` values back
 * (the same agent and component one frame earlier).
 */
export function unshuffleXor(planes: Uint8Array, stride: number): Float32Array {
  if (planes.length % 4 !== 0) throw new DataError(`${planes.length} bytes is not a whole number of float32 values`);
  const n = planes.length / 4;
  const bits = new Uint32Array(n);
  const p0 = planes.subarray(0, n), p1 = planes.subarray(n, 2 * n), p2 = planes.subarray(2 * n, 3 * n), p3 = planes.subarray(3 * n);
  for (let i = 0; i < n; i++) bits[i] = (p0[i] | (p1[i] << 8) | (p2[i] << 16) | (p3[i] << 24)) >>> 0;
  if (stride > 0) for (let i = stride; i < n; i++) bits[i] ^= bits[i - stride];
  return new Float32Array(bits.buffer);
}

/** Inverse of inflate + unshuffleXor before deflating (tests): XOR, then byte planes. */
export function shuffleXor(values: ArrayLike<number>, stride: number): Uint8Array {
  const f = Float32Array.from(values);
  const orig = new Uint32Array(f.buffer), n = orig.length;
  const planes = new Uint8Array(4 * n);
  for (let i = 0; i < n; i++) {
    const v = (stride > 0 && i >= stride ? orig[i] ^ orig[i - stride] : orig[i]) >>> 0;
    for (let k = 0; k < 4; k++) planes[k * n + i] = (v >>> (8 * k)) & 255;
  }
  return planes;
}

/** Checks a packed replay's header; throws DataError naming the file and field. */
function checkHeader(p: PackedReplay, fail: (what: string) => never) {
  if (p.error) fail(p.error);
  if (p.format !== REPLAY_FORMAT) fail(`format is ${JSON.stringify(p.format)}, expected "${REPLAY_FORMAT}"`);
  let major = 0;
  try { major = parseMajor(p.version); } catch (e) { fail((e as Error).message); }
  if (major > REPLAY_MAJOR) {
    fail(`replay version ${p.version} is newer than this viewer reads (${REPLAY_MAJOR}.x); rebuild the report with a newer counterswarm`);
  }
  if (typeof p.env !== "string") fail("env: expected a string");
  if (!Array.isArray(p.agents)) fail("agents: expected an array");
  const count = p.count;
  if (typeof count !== "number" || !Number.isInteger(count) || count < 0) fail("count: expected a whole number of frames");
  if (!Array.isArray(p.t) || p.t.length !== count) fail(`t has ${Array.isArray(p.t) ? p.t.length : "no"} times, expected count = ${count}`);
  if (p.encoding !== PLAIN_ENCODING && p.encoding !== DEFLATE_ENCODING) {
    fail(`encoding ${JSON.stringify(p.encoding)}: expected "${DEFLATE_ENCODING}" or "${PLAIN_ENCODING}"`);
  }
  if (typeof p.channels !== "object" || p.channels === null) fail("channels: expected an object");
  for (const [name, dim] of Object.entries(p.channels!)) {
    if (!Number.isInteger(dim) || dim < 1) fail(`channel ${name}: dim ${dim} is not a positive whole number`);
    if (typeof p.frames?.[name] !== "string") fail(`frames.${name}: missing`);
  }
}

/**
 * Decodes and validates one packed replay; throws DataError naming the file and field.
 * A compressed replay (DEFLATE_ENCODING) needs the asynchronous decodeReplayAsync, or its
 * channels inflated beforehand in `inflated`.
 */
export function decodeReplay(p: PackedReplay, inflated?: Map<string, Float32Array>): Replay {
  const where = p.file || "replay";
  const fail = (what: string): never => { throw new DataError(`${where}: ${what}`); };
  checkHeader(p, fail);
  const n = p.agents!.length, count = p.count!;
  const channels = new Map<string, Channel>();
  for (const [name, dim] of Object.entries(p.channels!)) {
    let data: Float32Array;
    if (p.encoding === DEFLATE_ENCODING) {
      const got = inflated?.get(name);
      if (!got) return fail(`frames.${name}: compressed (${DEFLATE_ENCODING}); decode it with decodeReplayAsync`);
      data = got;
    } else {
      try { data = decodeBase64F32(p.frames![name]); } catch (e) { return fail(`frames.${name}: ${(e as Error).message}`); }
    }
    const want = count * n * dim;
    if (data.length !== want) {
      fail(`frames.${name} has ${data.length} values, expected count × agents × dim = ${count} × ${n} × ${dim} = ${want}`);
    }
    channels.set(name, { dim, data });
  }
  const events = Array.isArray(p.events) ? p.events : [];
  if (events.length !== 0 && events.length !== count) fail(`events has ${events.length} frames, expected ${count}`);
  return {
    file: where, env: p.env!, version: p.version!, dt: p.dt ?? 0, seed: p.seed ?? 0, count,
    t: p.t!, agents: p.agents!, channels, events, scene: p.scene ?? {}, outcome: p.outcome ?? {},
  };
}

/** decodeReplay for either encoding: inflates compressed channels first (DecompressionStream). */
export async function decodeReplayAsync(p: PackedReplay): Promise<Replay> {
  if (p.encoding !== DEFLATE_ENCODING) return decodeReplay(p);
  const where = p.file || "replay";
  const fail = (what: string): never => { throw new DataError(`${where}: ${what}`); };
  checkHeader(p, fail);
  const n = p.agents!.length;
  const inflated = new Map<string, Float32Array>();
  for (const [name, dim] of Object.entries(p.channels!)) {
    let bytes: Uint8Array;
    try {
      bytes = await inflate(decodeBase64(p.frames![name]));
    } catch (e) {
      return fail(`frames.${name}: cannot inflate the compressed frames (${(e as Error).message || String(e)}); the report may be corrupt: write it again`);
    }
    try { inflated.set(name, unshuffleXor(bytes, n * dim)); } catch (e) { return fail(`frames.${name}: ${(e as Error).message}`); }
  }
  const replay = decodeReplay(p, inflated);
  if (p.links) {
    const part = async (what: "counts" | "senders", stride: number) => {
      if (typeof p.links![what] !== "string") return fail(`links.${what}: missing`);
      try {
        return unshuffleXor(await inflate(decodeBase64(p.links![what])), stride);
      } catch (e) {
        return fail(`links.${what}: cannot inflate (${(e as Error).message || String(e)}); the report may be corrupt: write it again`);
      }
    };
    replay.links = linksFrom(await part("counts", n), await part("senders", 0), replay.count, n, fail);
  }
  return replay;
}

/** Checks decoded links (per frame and agent a count, then every sender) and indexes them. */
export function linksFrom(counts: Float32Array, senders: Float32Array, count: number, n: number, fail: (what: string) => never): Links {
  if (counts.length !== count * n) fail(`links.counts has ${counts.length} values, expected count × agents = ${count} × ${n}`);
  const offsets = new Int32Array(counts.length + 1);
  for (let k = 0; k < counts.length; k++) {
    const c = counts[k];
    if (!Number.isInteger(c) || c < 0) fail(`links.counts: ${c} at frame ${Math.floor(k / n)}, agent ${k % n} is not a count`);
    offsets[k + 1] = offsets[k] + c;
  }
  if (offsets[counts.length] !== senders.length) fail(`links.senders has ${senders.length} values, expected the counts' sum ${offsets[counts.length]}`);
  const out = new Int32Array(senders.length);
  for (let k = 0; k < senders.length; k++) {
    const j = senders[k];
    if (!Number.isInteger(j) || j < 0 || j >= n) fail(`links.senders: ${j} is no agent index (0..${n - 1})`);
    out[k] = j;
  }
  return { offsets, senders: out };
}

/** The agents whose messages `agent` heard in `frame` (empty without links). */
export function heardBy(r: Replay, frame: number, agent: number): Int32Array {
  const l = r.links, n = r.agents.length;
  if (!l || frame < 0 || frame >= r.count || agent < 0 || agent >= n) return new Int32Array(0);
  return l.senders.subarray(l.offsets[frame * n + agent], l.offsets[frame * n + agent + 1]);
}

/** Values of `channel` for `agent` at `frame` (a view, no copy); undefined if absent. */
export function valueAt(r: Replay, channel: string, frame: number, agent: number): Float32Array | undefined {
  const c = r.channels.get(channel);
  if (!c) return undefined;
  const n = r.agents.length;
  const at = (frame * n + agent) * c.dim;
  return c.data.subarray(at, at + c.dim);
}

/** Min and max of the first two (x, y) values of `channel` over every frame and agent. */
export function extentXY(r: Replay, channel = "position"): [number, number, number, number] {
  const c = r.channels.get(channel);
  let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
  if (c && c.dim >= 2) {
    for (let i = 0; i < c.data.length; i += c.dim) {
      const x = c.data[i], y = c.data[i + 1];
      if (!Number.isFinite(x) || !Number.isFinite(y)) continue;
      if (x < x0) x0 = x; if (x > x1) x1 = x; if (y < y0) y0 = y; if (y > y1) y1 = y;
    }
  }
  if (!(x0 <= x1)) return [-1, 1, -1, 1];
  return [x0, x1, y0, y1];
}

// ---------------------------------------------------------------- metrics

export interface Table { columns: string[]; rows: number[][] }

/** A metrics CSV (header row of names, rows of numbers; "nan" and blanks read as NaN). */
export function parseCsv(text: string, file = "metrics.csv"): Table {
  const lines = text.split(/\r?\n/).filter((l) => l.trim() !== "");
  if (lines.length === 0) throw new DataError(`${file} is empty: expected a header row of column names`);
  const columns = lines[0].split(",").map((c) => c.trim());
  const rows: number[][] = [];
  for (let i = 1; i < lines.length; i++) {
    const cells = lines[i].split(",");
    if (cells.length !== columns.length) {
      throw new DataError(`${file} line ${i + 1}: ${cells.length} values, expected ${columns.length} (one per column)`);
    }
    rows.push(cells.map((c) => { const v = c.trim(); return v === "" ? NaN : Number(v); }));
  }
  return { columns, rows };
}

// ---------------------------------------------------------------- formation bench

/** One radio model's rows of formation.csv (docs/formation.md), in increasing agents. */
export interface FormationCurve {
  model: string;
  agents: number[];
  trials: number[];
  notConverged: number[];
  roundsMean: number[]; // converged trials only (NaN when none converged)
  roundsStd: number[];
  residualMean: number[]; // global OLS residual, all trials
  residualStd: number[];
}

/** The columns of formation.csv the comparison plots need. */
export const FORMATION_COLUMNS = ["model", "agents", "trials", "not_converged", "rounds_mean", "rounds_std", "ols_residual_mean", "ols_residual_std"];

/**
 * `formation bench`'s formation.csv -> one curve per model (first-appearance order); throws
 * DataError naming the file and line. Its `model` column is text, so parseCsv cannot read it.
 */
export function parseFormationCsv(text: string, file = "formation.csv"): FormationCurve[] {
  const lines = text.split(/\r?\n/).filter((l) => l.trim() !== "");
  if (lines.length === 0) throw new DataError(`${file} is empty: expected a header row (${FORMATION_COLUMNS.join(",")},...)`);
  const header = lines[0].split(",").map((c) => c.trim());
  const at = FORMATION_COLUMNS.map((c) => header.indexOf(c));
  const missing = FORMATION_COLUMNS.filter((_, k) => at[k] < 0);
  if (missing.length) throw new DataError(`${file}: no column ${missing.join(", ")} (is it formation bench's formation.csv?)`);
  if (lines.length < 2) throw new DataError(`${file}: no data rows (expected one row per model and agent count)`);
  const curves = new Map<string, FormationCurve>();
  for (let i = 1; i < lines.length; i++) {
    const cells = lines[i].split(",").map((c) => c.trim());
    if (cells.length !== header.length) throw new DataError(`${file} line ${i + 1}: ${cells.length} values, expected ${header.length} (one per column)`);
    const [model, ...nums] = at.map((k) => cells[k]);
    const v = nums.map((c) => (c === "" ? NaN : Number(c)));
    if (!(v[0] > 0)) throw new DataError(`${file} line ${i + 1}: agents is ${JSON.stringify(nums[0])}, expected a positive number`);
    if (!curves.has(model)) curves.set(model, { model, agents: [], trials: [], notConverged: [], roundsMean: [], roundsStd: [], residualMean: [], residualStd: [] });
    const c = curves.get(model)!;
    c.agents.push(v[0]); c.trials.push(v[1]); c.notConverged.push(v[2]);
    c.roundsMean.push(v[3]); c.roundsStd.push(v[4]); c.residualMean.push(v[5]); c.residualStd.push(v[6]);
  }
  for (const c of curves.values()) {
    const order = c.agents.map((_, i) => i).sort((a, b) => c.agents[a] - c.agents[b]);
    for (const k of ["agents", "trials", "notConverged", "roundsMean", "roundsStd", "residualMean", "residualStd"] as const) {
      const col = c[k];
      c[k] = order.map((i) => col[i]);
    }
  }
  return [...curves.values()];
}

/** mean - std and mean + std, element-wise (a band of one standard deviation). */
export function stdBand(mean: number[], std: number[]): { lo: number[]; hi: number[] } {
  return { lo: mean.map((m, i) => m - std[i]), hi: mean.map((m, i) => m + std[i]) };
}

/** Column `name` of a table as numbers (undefined when absent). */
export function column(t: Table, name: string): number[] | undefined {
  const i = t.columns.indexOf(name);
  return i < 0 ? undefined : t.rows.map((r) => r[i]);
}

/**
 * Min–max decimation to at most `maxPoints` points: each bucket of the x order keeps its
 * first point and its minimum and maximum, so spikes survive (a mean would hide them).
 */
export function downsample(x: number[], y: number[], maxPoints: number): { x: number[]; y: number[] } {
  const n = Math.min(x.length, y.length);
  if (n <= maxPoints || maxPoints < 3) return { x: x.slice(0, n), y: y.slice(0, n) };
  const buckets = Math.floor(maxPoints / 3);
  const size = n / buckets;
  const ox: number[] = [], oy: number[] = [];
  for (let b = 0; b < buckets; b++) {
    const lo = Math.floor(b * size), hi = Math.min(n, Math.floor((b + 1) * size));
    if (hi <= lo) continue;
    let imin = lo, imax = lo;
    for (let i = lo; i < hi; i++) {
      if (y[i] < y[imin]) imin = i;
      if (y[i] > y[imax]) imax = i;
    }
    const keep = Array.from(new Set([lo, imin, imax])).sort((a, c) => a - c);
    for (const i of keep) { ox.push(x[i]); oy.push(y[i]); }
  }
  if (ox[ox.length - 1] !== x[n - 1]) { ox.push(x[n - 1]); oy.push(y[n - 1]); }
  return { x: ox, y: oy };
}

/** Debiased exponential moving average (TensorBoard's smoothing); NaNs pass through. */
export function smooth(y: number[], weight: number): number[] {
  if (!(weight > 0)) return y.slice();
  const w = Math.min(weight, 0.999);
  const out: number[] = [];
  let last = 0, num = 0;
  for (const v of y) {
    if (!Number.isFinite(v)) { out.push(v); continue; }
    last = last * w + (1 - w) * v;
    num++;
    out.push(last / (1 - Math.pow(w, num)));
  }
  return out;
}

/** "attention-s2" -> "attention": the name of a run without its seed suffix. */
export function seedGroup(name: string): string {
  return name.replace(/[-_](s|seed)\d+$/i, "");
}

/** Linear interpolation of (x, y) at `at` (NaN outside). */
export function interp(x: number[], y: number[], at: number): number {
  if (x.length === 0 || at < x[0] || at > x[x.length - 1]) return NaN;
  let lo = 0, hi = x.length - 1;
  while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (x[mid] <= at) lo = mid; else hi = mid; }
  if (x[hi] === x[lo]) return y[lo];
  const f = (at - x[lo]) / (x[hi] - x[lo]);
  return y[lo] + f * (y[hi] - y[lo]);
}

/** Mean and min–max over seeds on the first series' x (others interpolated). */
export function meanBand(series: { x: number[]; y: number[] }[]): { x: number[]; mean: number[]; min: number[]; max: number[] } {
  const x = series[0]?.x ?? [];
  const mean: number[] = [], min: number[] = [], max: number[] = [];
  for (const at of x) {
    const vals = series.map((s) => interp(s.x, s.y, at)).filter(Number.isFinite);
    if (vals.length === 0) { mean.push(NaN); min.push(NaN); max.push(NaN); continue; }
    mean.push(vals.reduce((a, b) => a + b, 0) / vals.length);
    min.push(Math.min(...vals));
    max.push(Math.max(...vals));
  }
  return { x, mean, min, max };
}

/** Whether a positive series spans enough decades that a log axis reads better. */
export function wantsLog(values: number[]): boolean {
  const v = values.filter(Number.isFinite);
  if (v.length < 2 || v.some((a) => a <= 0)) return false;
  return Math.max(...v) / Math.min(...v) > 1000;
}

/**
 * Whether the x values (e.g. agents, steps over several orders of magnitude) call for a log
 * x axis by default: all positive and spanning more than three decades.
 */
export function wantsLogX(xs: number[][]): boolean {
  return wantsLog(xs.flat());
}

/** Whether a log x axis is possible at all: some x values and every one positive. */
export function canLogX(xs: number[][]): boolean {
  const v = xs.flat().filter(Number.isFinite);
  return v.length > 0 && v.every((a) => a > 0);
}

/** Natural order of names ("g2" before "g10"). */
export function naturalCompare(a: string, b: string): number {
  return a.localeCompare(b, "en", { numeric: true });
}

/** Yaw (rad) of a w-first body-to-world quaternion. */
export function yawOf(w: number, x: number, y: number, z: number): number {
  return Math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
}
