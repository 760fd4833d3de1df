// Browser tests of `counterswarm report` (docs/report.md), in headless Debian chromium
// driven by playwright-core: the test makes small runs itself (fly, formation run,
// perimeter baselines replays, dogfight play, a tiny perimeter train when libtorch is
// built, synthetic metrics for the compare view), writes their reports and checks each
// page: no console errors, canvas not blank (pixel statistics), the scrub bar moves the
// frame, drawn agents sit at the replay's numbers for that frame, series counts and axis
// ranges of the plots (learning curves, formation bench's comparison plots), one series per run in the compare view, and clear messages for bad
// input. Screenshots land in $CS_ARTIFACTS. Run by ctest (viewer_browser).
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { execFileSync, spawnSync } from "node:child_process";
import { mkdirSync, rmSync, writeFileSync, readFileSync, cpSync, readdirSync } from "node:fs";
import { join } from "node:path";

const BIN = process.env.COUNTERSWARM;
const WORK = process.env.CS_TEST_DIR;
const ART = process.env.CS_ARTIFACTS;
const TORCH = process.env.CS_HAVE_TORCH === "1";
const LEAGUE = process.env.CS_LEAGUE_SAMPLE; // bench/results/dogfight-league-ego/seed1-zen3 (it has a succession table)
for (const [k, v] of Object.entries({ COUNTERSWARM: BIN, CS_TEST_DIR: WORK, CS_ARTIFACTS: ART, CS_PLAYWRIGHT: process.env.CS_PLAYWRIGHT })) {
  assert.ok(v, `${k} must be set (tests/viewer/CMakeLists.txt sets it)`);
}
const { chromium } = await import(process.env.CS_PLAYWRIGHT);

let browser;
const cs = (...args) => execFileSync(BIN, args, { encoding: "utf8", stdio: ["ignore", "pipe", "pipe"] });
const dir = (name) => join(WORK, name);

function report(args) {
  const r = spawnSync(BIN, ["report", ...args], { encoding: "utf8" });
  assert.equal(r.status, 0, `counterswarm report ${args.join(" ")} failed:\n${r.stderr}`);
  return r;
}

/** Metrics CSV with known values: team_reward = base + step/1000 + seed, win_rate in [0, 1]. */
function syntheticRun(name, base, seed, rows = 50) {
  const d = dir(name);
  mkdirSync(d, { recursive: true });
  let csv = "env_steps,team_reward,win_rate,episode_length\n";
  for (let i = 1; i <= rows; i++) csv += `${i * 1000},${base + i + seed},${i / rows},${100 + (i % 7)}\n`;
  writeFileSync(join(d, "metrics.csv"), csv);
  writeFileSync(join(d, "meta.json"), JSON.stringify({ program: "counterswarm", version: "test", command_line: `synthetic ${name}` }));
  return d;
}

/** Opens a report; collects console errors and page errors; waits for the viewer. */
async function open(file, shot) {
  const page = await browser.newPage({ viewport: { width: 1200, height: 900 } });
  const errors = [];
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(e.message));
  await page.goto("file://" + file);
  await page.waitForFunction(() => window.__cs && window.__cs.ready, null, { timeout: 20000 });
  if (shot) await page.screenshot({ path: join(ART, shot), fullPage: true });
  return { page, errors };
}

/** Pixel statistics of player i's canvas: non-white fraction and distinct colours. */
async function canvasStats(page, i = 0) {
  return page.evaluate((i) => {
    const c = window.__cs.players[i].canvas;
    const px = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    let ink = 0; const colors = new Set();
    for (let k = 0; k < px.length; k += 4) {
      if (px[k] < 250 || px[k + 1] < 250 || px[k + 2] < 250) ink++;
      colors.add((px[k] << 16) | (px[k + 1] << 8) | px[k + 2]);
    }
    return { ink: ink / (px.length / 4), colors: colors.size };
  }, i);
}

/** The same statistics for player i's WebGL canvas (drawn with preserveDrawingBuffer). */
async function webglStats(page, i = 0) {
  return page.evaluate(async (i) => {
    const src = window.__cs.players[i].view3d.canvas;
    const c = document.createElement("canvas");
    c.width = src.width; c.height = src.height;
    const ctx = c.getContext("2d");
    ctx.drawImage(src, 0, 0);
    const px = ctx.getImageData(0, 0, c.width, c.height).data;
    let ink = 0; const colors = new Set();
    for (let k = 0; k < px.length; k += 4) {
      if (px[k] < 250 || px[k + 1] < 250 || px[k + 2] < 250) ink++;
      colors.add((px[k] << 16) | (px[k + 1] << 8) | px[k + 2]);
    }
    return { ink: ink / (px.length / 4), colors: colors.size };
  }, i);
}

async function pixel(page, i, x, y) {
  return page.evaluate(([i, x, y]) => [...window.__cs.players[i].canvas.getContext("2d").getImageData(Math.round(x), Math.round(y), 1, 1).data].slice(0, 3), [i, x, y]);
}

/** Moves player i's scrub bar to frame f as a user would (input event). */
async function scrubTo(page, i, f) {
  const bar = page.locator(".cs-player .cs-scrub").nth(i);
  await bar.evaluate((el, f) => { el.value = String(f); el.dispatchEvent(new Event("input", { bubbles: true })); }, f);
  return page.evaluate((i) => window.__cs.players[i].frame, i);
}

const hex = (h) => [1, 3, 5].map((k) => parseInt(h.slice(k, k + 2), 16));
const TEAM = ["#1f77b4", "#d62728"].map(hex);

before(async () => {
  rmSync(WORK, { recursive: true, force: true });
  rmSync(ART, { recursive: true, force: true });
  mkdirSync(WORK, { recursive: true });
  mkdirSync(ART, { recursive: true });
  cs("fly", "--drones", "3", "--out", dir("fly"));
  cs("formation", "run", "--out", dir("formation"));
  cs("formation", "run", "--links", "--agents", "12", "--model", "disk:3", "--set", "update_order=synchronous", "--out", dir("formation-links"));
  cs("formation", "bench", "--models", "full,disk:3,pister_hack", "--agents", "5,10,40", "--trials", "4", "--set", "max_rounds=100", "--out", dir("formation-bench"));
  cs("perimeter", "baselines", "--episodes", "1", "--baselines", "greedy,random", "--replay", join(dir("perimeter"), "replays"));
  try { cs("dogfight", "play", "scripted", "random", "--episodes", "1", "--out", dir("dogfight")); } catch { /* needs the rl module */ }
  if (TORCH) cs("perimeter", "train", "--embedding", "mean", "--steps", "16384", "--out", dir("train"));
  browser = await chromium.launch({ executablePath: process.env.CS_CHROMIUM || "/usr/bin/chromium", args: ["--no-sandbox"] });
});
after(async () => { await browser?.close(); });

test("perimeter replays: canvas drawn, scrub moves the frame, agents drawn at the replay's positions", async () => {
  report([dir("perimeter")]);
  const { page, errors } = await open(join(dir("perimeter"), "report.html"), "perimeter.png");
  assert.deepEqual(errors, []);
  assert.equal(await page.evaluate(() => window.__cs.players.length), 1);
  const s0 = await canvasStats(page);
  assert.ok(s0.ink > 0.01 && s0.colors >= 4, `canvas looks blank: ${JSON.stringify(s0)}`);

  const replay = JSON.parse(readFileSync(join(dir("perimeter"), "replays", "perimeter-greedy.json"), "utf8"));
  const n = replay.agents.length, frames = replay.frames.count;
  const f = Math.floor(frames / 2);
  assert.equal(await scrubTo(page, 0, f), f, "the scrub bar sets the frame");
  assert.match(await page.locator(".cs-frame").first().textContent(), new RegExp(`^frame ${f}/${frames - 1}`));
  const view = await page.evaluate(() => window.__cs.players[0].view);
  const pos = replay.frames.position[f], alive = replay.frames.alive[f];
  let checked = 0;
  for (let a = 0; a < n; a++) {
    const [x, y] = [pos[2 * a], pos[2 * a + 1]];
    // Skip agents that overlap another one of a different colour.
    const crowded = [...Array(n).keys()].some((b) => b !== a && Math.hypot(pos[2 * b] - x, pos[2 * b + 1] - y) < 0.6 &&
      (replay.agents[b].team !== replay.agents[a].team || alive[b] !== alive[a]));
    if (crowded || !alive[a]) continue;
    const sx = view.width / 2 + (x - view.cx) * view.scale, sy = view.height / 2 - (y - view.cy) * view.scale;
    const got = await page.evaluate(([a]) => window.__cs.players[0].agentScreen(a), [a]);
    assert.ok(Math.abs(got[0] - sx) < 1e-3 && Math.abs(got[1] - sy) < 1e-3, `agent ${a}: viewer ${got} vs replay ${[sx, sy]}`);
    assert.deepEqual(await pixel(page, 0, sx, sy), TEAM[replay.agents[a].team], `agent ${a} at frame ${f} is not drawn at (${x}, ${y})`);
    checked++;
  }
  assert.ok(checked >= 3, `only ${checked} agents checked`);
  // Another frame draws something else.
  const before = await page.evaluate(() => window.__cs.players[0].canvas.toDataURL());
  await scrubTo(page, 0, frames - 1);
  assert.notEqual(await page.evaluate(() => window.__cs.players[0].canvas.toDataURL()), before);
  // Play advances the frame; step buttons move by one.
  await scrubTo(page, 0, 0);
  await page.locator(".cs-play").first().click();
  await page.waitForFunction(() => window.__cs.players[0].frame > 3, null, { timeout: 5000 });
  await page.locator(".cs-play").first().click();
  const at = await page.evaluate(() => window.__cs.players[0].frame);
  await page.locator(".cs-step").first().click();
  assert.equal(await page.evaluate(() => window.__cs.players[0].frame), at + 1);
  // Second replay opens on demand and plays too.
  await page.locator("details.cs-replay summary").nth(1).click();
  await page.waitForFunction(() => window.__cs.players.length === 2);
  assert.ok((await canvasStats(page, 1)).ink > 0.01);
  await page.close();
});

test("fly and dogfight replays in 3D (three.js) and 2D top-down, formation in 2D", async () => {
  for (const name of ["fly", "formation", "dogfight"]) {
    if (name === "dogfight" && !readdirSync(WORK).includes("dogfight")) continue;
    report([dir(name)]);
    const { page, errors } = await open(join(dir(name), "report.html"), `${name}.png`);
    assert.deepEqual(errors, [], name);
    assert.equal(await page.evaluate(() => window.__cs.errors.length), 0, name);
    const webgl = await page.evaluate(() => !!document.createElement("canvas").getContext("webgl"));
    if (!webgl) console.log(`# ${name}: this chromium has no WebGL; the 3D checks are skipped`);
    if (name !== "formation" && webgl) {
      // 3D by default (three.js): the WebGL canvas shows something and changes with the frame.
      assert.equal(await page.evaluate(() => window.__cs.players[0].mode), "3d", `${name}: not in 3D`);
      const s3 = await webglStats(page);
      assert.ok(s3.ink > 0.01 && s3.colors >= 8, `${name}: 3D canvas looks blank ${JSON.stringify(s3)}`);
      const before = await page.evaluate(() => window.__cs.players[0].view3d.canvas.toDataURL());
      const last = await page.evaluate(() => window.__cs.players[0].replay.count - 1);
      await scrubTo(page, 0, last);
      assert.notEqual(await page.evaluate(() => window.__cs.players[0].view3d.canvas.toDataURL()), before, `${name}: 3D view did not change with the frame`);
      await page.locator(".cs-player").first().screenshot({ path: join(ART, `${name}-3d.png`) });
      await page.locator(".cs-view").first().selectOption("2d");
      await scrubTo(page, 0, 0);
    } else if (name !== "formation") {
      await page.evaluate(() => window.__cs.players[0].setMode("2d"));
    }
    const s = await canvasStats(page);
    assert.ok(s.ink > 0.002 && s.colors >= 3, `${name}: canvas looks blank ${JSON.stringify(s)}`);
    const count = await page.evaluate(() => window.__cs.players[0].replay.count);
    assert.equal(await scrubTo(page, 0, count - 1), count - 1);
    const p = await page.evaluate(() => window.__cs.players[0].agentScreen(0));
    const px = await pixel(page, 0, p[0], p[1]);
    assert.ok(px.some((v) => v < 240), `${name}: nothing drawn at agent 0 (${p}) on the last frame: ${px}`);
    // Follow an agent: the view centres on it.
    await page.locator(".cs-follow").first().selectOption("0");
    const c = await page.evaluate(() => window.__cs.players[0].agentScreen(0));
    assert.ok(Math.abs(c[0] - 360) < 1 && Math.abs(c[1] - 240) < 1, `${name}: follow did not centre agent 0: ${c}`);
    await page.close();
  }
});

test("learning curves: one series per chart, axis ranges of the data; compare: one series per run", async () => {
  const a1 = syntheticRun("attention-s1", 100, 1), a2 = syntheticRun("attention-s2", 100, 2), m1 = syntheticRun("mean-s1", 0, 1);
  report([a1]);
  let { page, errors } = await open(join(a1, "report.html"), "curves-single.png");
  assert.deepEqual(errors, []);
  let charts = await page.evaluate(() => window.__cs.charts.map((c) => c.info));
  assert.deepEqual(charts.map((c) => c.title), ["team_reward", "win_rate", "episode_length"]);
  for (const c of charts) assert.equal(c.series, 1, c.title);
  assert.deepEqual(charts[0].x, [1000, 50000]);
  assert.deepEqual(charts[0].y, [102, 151]);
  assert.deepEqual(charts[1].y, [0.02, 1]);
  // uPlot drew each chart: a canvas and a legend row per series (+ x).
  assert.equal(await page.locator(".cs-chart canvas").count(), 3);
  assert.equal(await page.locator(".cs-chart").first().locator(".u-series").count(), 2);
  // x from 1000 to 50000 (< 3 decades): "log x" offered, off.
  assert.equal(await page.locator(".cs-logx").count(), 1);
  assert.equal(await page.locator(".cs-logx").isChecked(), false);
  assert.ok(charts.every((c) => !c.logX));
  // Smoothing changes the curve, not the series count.
  await page.evaluate(() => window.__cs.smoothing(0.9));
  charts = await page.evaluate(() => window.__cs.charts.map((c) => c.info));
  assert.equal(charts[0].series, 1);
  assert.ok(charts[0].y[1] < 151, "smoothing lowers the last peak");
  await page.close();

  const out = join(WORK, "compare.html");
  report([a1, a2, m1, "--out", out]);
  ({ page, errors } = await open(out, "compare.png"));
  assert.deepEqual(errors, []);
  charts = await page.evaluate(() => window.__cs.charts.map((c) => c.info));
  for (const c of charts) assert.equal(c.series, 3, `${c.title}: one series per run`);
  assert.deepEqual(charts[0].labels, ["attention-s1", "attention-s2", "mean-s1"]);
  assert.deepEqual(charts[0].y, [2, 152]);
  // Mean and min-max band over seeds: attention (2 seeds) and mean (1).
  await page.locator(".cs-bands").check();
  charts = await page.evaluate(() => window.__cs.charts.map((c) => c.info));
  assert.deepEqual(charts[0].labels, ["attention mean (2)", "mean-s1"]);
  await page.screenshot({ path: join(ART, "compare-bands.png"), fullPage: true });
  await page.close();
});

test("log x axis: on by default when x spans more than three decades, toggled by its box", async () => {
  const d = dir("logx");
  mkdirSync(d, { recursive: true });
  let csv = "env_steps,team_reward,win_rate\n";
  for (let i = 0; i <= 50; i++) csv += `${Math.round(10 ** (i / 10))},${i},${i / 50}\n`; // 1 .. 100000
  writeFileSync(join(d, "metrics.csv"), csv);
  report([d]);
  const { page, errors } = await open(join(d, "report.html"), "curves-logx.png");
  assert.deepEqual(errors, []);
  const state = () => page.evaluate(() => window.__cs.charts.map((c) => ({ ...c.info, distr: c.plot.scales.x.distr, mid: [1, 100, 10000].map((v) => c.plot.valToPos(v, "x")) })));
  let charts = await state();
  assert.equal(await page.locator(".cs-logx").isChecked(), true);
  for (const c of charts) {
    assert.equal(c.logX, true, c.title);
    assert.equal(c.distr, 3, `${c.title}: uPlot x scale is not logarithmic`);
    assert.deepEqual(c.x, [1, 100000]);
    // Equal ratios are equal distances on a log axis.
    assert.ok(Math.abs((c.mid[1] - c.mid[0]) - (c.mid[2] - c.mid[1])) < 1, `${c.title}: ${c.mid}`);
  }
  await page.locator(".cs-logx").uncheck();
  charts = await state();
  for (const c of charts) {
    assert.equal(c.logX, false);
    assert.equal(c.distr, 1);
    assert.deepEqual(c.x, [1, 100000]);
    assert.ok((c.mid[2] - c.mid[1]) > 50 * (c.mid[1] - c.mid[0]), `${c.title}: linear x expected`);
  }
  assert.equal(charts[0].series, 1);
  await page.close();
  // x starting at 0: no log x offered.
  const z = dir("logx-zero");
  mkdirSync(z, { recursive: true });
  writeFileSync(join(z, "metrics.csv"), "env_steps,team_reward\n0,1\n10,2\n100000,3\n");
  report([z]);
  const o = await open(join(z, "report.html"));
  assert.equal(await o.page.locator(".cs-logx").count(), 0);
  assert.equal(await o.page.evaluate(() => window.__cs.charts[0].info.logX), false);
  await o.page.close();
});

test("formation links: the replay records who heard whom; clicking an agent draws its links", async () => {
  // The replay file: frame t holds what each agent heard in round t. Synchronous disk:3
  // without latency: exactly the agents within 3 of it at the start of the round.
  const d = dir("formation-links");
  const replay = JSON.parse(readFileSync(join(d, "replays", "formation.json"), "utf8"));
  const n = replay.agents.length, count = replay.frames.count, P = replay.frames.position;
  assert.equal(replay.version, "1.2");
  assert.equal(replay.links.length, count);
  assert.ok(replay.links[0].every((h) => h.length === 0), "the spawn frame hears nothing");
  let total = 0, pairs = 0;
  for (let f = 1; f < count; f++) {
    const ev = replay.events[f].find((e) => e.type === "links");
    assert.equal(replay.links[f].reduce((a, h) => a + h.length, 0), ev.count, `frame ${f}: links vs the links event`);
    for (let i = 0; i < n; i++) {
      const dist = (j) => Math.hypot(P[f - 1][3 * j] - P[f - 1][3 * i], P[f - 1][3 * j + 1] - P[f - 1][3 * i + 1]);
      const want = [...Array(n).keys()].filter((j) => j !== i && dist(j) <= 3);
      const got = replay.links[f][i];
      const edge = [...Array(n).keys()].some((j) => Math.abs(dist(j) - 3) < 1e-4); // float32 rounding
      if (!edge) { assert.deepEqual(got, want, `frame ${f} agent ${i}`); pairs++; }
      total += got.length;
    }
  }
  assert.ok(pairs > n && total > 0 && total < (count - 1) * n * (n - 1), `checked ${pairs} agents, ${total} links`);

  report([d]);
  const { page, errors } = await open(join(d, "report.html"));
  assert.deepEqual(errors, []);
  const f = 1;
  await scrubTo(page, 0, f);
  // The agent that heard the most in round 1, and pixels along each of its links.
  const a = [...Array(n).keys()].sort((x, y) => replay.links[f][y].length - replay.links[f][x].length)[0];
  const heard = replay.links[f][a];
  assert.ok(heard.length >= 2, `agent ${a} heard ${heard.length}`);
  const orange = [255, 127, 14];
  const screens = await page.evaluate((n) => [...Array(n).keys()].map((i) => window.__cs.players[0].agentScreen(i)), n);
  const nearest = async (j) => {  // the most orange pixel on the segment a -> j, away from agents
    let best = Infinity;
    for (let t = 0.15; t <= 0.85; t += 0.05) {
      const x = screens[a][0] + t * (screens[j][0] - screens[a][0]), y = screens[a][1] + t * (screens[j][1] - screens[a][1]);
      if (screens.some((s, k) => Math.hypot(s[0] - x, s[1] - y) < (k === a ? 13 : 6))) continue;
      const px = await pixel(page, 0, x, y);
      best = Math.min(best, Math.hypot(...px.map((v, k) => v - orange[k])));
    }
    return best;
  };
  for (const j of heard) assert.ok(await nearest(j) > 80, `a link ${a} -> ${j} is drawn before any agent is selected`);
  const canvas = page.locator(".cs-player canvas.cs-canvas").first();
  await canvas.click({ position: { x: screens[a][0], y: screens[a][1] } }); // canvas px = CSS px (dpr 1)
  assert.equal(await page.evaluate(() => window.__cs.players[0].opts.selected), a, "the click selects the agent");
  let drawn = 0;
  for (const j of heard) {
    const dist = await nearest(j);
    if (dist === Infinity) continue; // the whole segment sits under other agents
    assert.ok(dist < 40, `link ${a} -> ${j} not drawn (nearest colour ${dist.toFixed(0)} from orange)`);
    drawn++;
  }
  assert.ok(drawn >= 2, `only ${drawn} links checked`);
  assert.match(await page.locator(".cs-caption").first().textContent(), new RegExp(`agent ${a} heard ${heard.length}$`));
  await page.locator(".cs-player").first().screenshot({ path: join(ART, "formation-links.png") });
  // A click away from every agent clears the selection and its links.
  await canvas.click({ position: { x: 2, y: 2 } });
  assert.equal(await page.evaluate(() => window.__cs.players[0].opts.selected), -1);
  for (const j of heard) assert.ok(await nearest(j) > 80, `link ${a} -> ${j} still drawn`);
  await page.close();
  // A replay without links says so for a selected agent.
  report([dir("formation")]);
  const o = await open(join(dir("formation"), "report.html"));
  await o.page.evaluate(() => window.__cs.players[0].select(0));
  assert.match(await o.page.locator(".cs-caption").first().textContent(), /agent 0: no links recorded \(formation run --links/);
  await o.page.close();
});

test("formation bench: rounds and OLS residual vs agents, one series per model, mean ± std bands", async () => {
  const d = dir("formation-bench");
  report([d]);
  const { page, errors } = await open(join(d, "report.html"), "formation-bench.png");
  assert.deepEqual(errors, []);
  assert.equal(await page.evaluate(() => window.__cs.errors.length), 0);
  // The CSV, read here independently of the viewer.
  const [head, ...lines] = readFileSync(join(d, "formation.csv"), "utf8").trim().split("\n");
  const cols = head.split(",");
  const rows = lines.map((l) => Object.fromEntries(l.split(",").map((v, i) => [cols[i], i === 0 ? v : Number(v)])));
  const models = [...new Set(rows.map((r) => r.model))];
  assert.deepEqual(models, ["full", "disk:3", "pister_hack"]);
  const range = (f) => { const v = rows.flatMap(f).filter(Number.isFinite); return [Math.min(...v), Math.max(...v)]; };
  const state = () => page.evaluate(() => window.__cs.charts.map((c) => ({ ...c.info, distrX: c.plot.scales.x.distr, distrY: c.plot.scales.y.distr, y0: c.plot.scales.y.min, y1: c.plot.scales.y.max, bands: c.plot.bands.length })));
  let charts = await state();
  assert.deepEqual(charts.map((c) => c.title), ["rounds_mean", "ols_residual_mean"]);
  for (const c of charts) {
    assert.equal(c.series, models.length, `${c.title}: one series per model`);
    assert.deepEqual(c.labels, models.map((m) => `${m} mean ± std`));
    assert.equal(c.bands, models.length, `${c.title}: one band per model`);
    assert.deepEqual(c.x, [5, 40]);
    assert.ok(c.y0 <= c.y[0] && c.y1 >= c.y[1], `${c.title}: axis ${c.y0}..${c.y1} does not hold the data ${c.y}`);
  }
  // Rounds: linear, the band is mean ± std of the CSV.
  assert.equal(charts[0].logY, false);
  assert.deepEqual(charts[0].y, range((r) => [r.rounds_mean - r.rounds_std, r.rounds_mean + r.rounds_std]));
  // The residual spans decades: log y by default; its top is the largest mean + std.
  assert.equal(await page.locator(".cs-formation-logy").isChecked(), true);
  assert.equal(charts[1].logY, true);
  assert.equal(charts[1].distrY, 3);
  const res = range((r) => [r.ols_residual_mean - r.ols_residual_std, r.ols_residual_mean + r.ols_residual_std]);
  assert.equal(charts[1].y[1], res[1]);
  assert.ok(charts[1].y[0] > 0, "log y: no value at or below 0");
  assert.ok(charts[1].y1 / charts[1].y0 >= 1e4, `residual axis spans ${charts[1].y0}..${charts[1].y1}`);
  // Log x (5 .. 40 agents: offered, off) and linear y on request.
  assert.equal(await page.locator(".cs-formation-logx").isChecked(), false);
  assert.ok(charts.every((c) => c.distrX === 1));
  await page.locator(".cs-formation-logx").check();
  await page.locator(".cs-formation-logy").uncheck();
  charts = await state();
  assert.ok(charts.every((c) => c.logX && c.distrX === 3), "log x on both charts");
  assert.equal(charts[1].logY, false);
  assert.deepEqual(charts[1].y, res);
  assert.equal(await page.locator(".cs-formation .cs-chart canvas").count(), 2);
  await page.locator(".cs-formation").screenshot({ path: join(ART, "formation-bench-plots.png") });
  await page.close();

  // A formation.csv that is not formation bench's: a CLI warning and the message in the page.
  const bad = dir("formation-bench-bad");
  cpSync(d, bad, { recursive: true });
  writeFileSync(join(bad, "formation.csv"), "model,agents\nfull,25\n");
  const r = report([bad]);
  assert.match(r.stderr, /warning: .*formation\.csv: no column 'trials'/);
  const o = await open(join(bad, "report.html"));
  assert.deepEqual(o.errors, []);
  assert.match(await o.page.locator(".cs-run").first().textContent(), /formation\.csv: no column 'trials'/);
  assert.equal(await o.page.evaluate(() => window.__cs.charts.length), 0);
  await o.page.close();
});

test("a real training run: metrics curves, run info, then its evaluation table and replays", { skip: !TORCH && "needs libtorch (perimeter train)" }, async () => {
  report([dir("train")]);
  const { page, errors } = await open(join(dir("train"), "report.html"), "train.png");
  assert.deepEqual(errors, []);
  const titles = await page.evaluate(() => window.__cs.charts.map((c) => c.info.title));
  for (const t of ["team_reward", "win_rate", "episode_length", "policy_loss", "value_loss", "entropy", "learning_rate", "env_steps_per_s"]) {
    assert.ok(titles.includes(t), `no ${t} chart`);
  }
  assert.match(await page.locator(".cs-meta").textContent(), /command_line.*perimeter train/);
  assert.match(await page.locator(".cs-no-replays").textContent(), /no replays in .*expected replays\/\*\.json/);
  await page.close();

  // Evaluated: the eval table (learned rows and baseline rows) and the eval replays.
  const ev = dir("train-eval");
  cpSync(dir("train"), ev, { recursive: true });
  cs("perimeter", "eval", ev, "--episodes", "4", "--sizes", "3", "--quiet");
  report([ev]);
  const o = await open(join(ev, "report.html"), "train-eval.png");
  assert.deepEqual(o.errors, []);
  const rows = JSON.parse(readFileSync(join(ev, "eval.json"), "utf8")).rows;
  assert.equal(await o.page.locator(".cs-eval-table tr.cs-baseline").count(), rows.filter((r) => r.mode === "baseline").length);
  assert.equal(await o.page.locator(".cs-eval-table tr.cs-learned").count(), rows.filter((r) => r.mode !== "baseline").length);
  assert.equal(await o.page.locator("details.cs-replay").count(), 3);
  assert.ok((await canvasStats(o.page)).ink > 0.01);
  await o.page.close();
});

test("league: Elo table and tournament heat map", { skip: !LEAGUE && "no league sample" }, async () => {
  const d = dir("league");
  cpSync(LEAGUE, d, { recursive: true });
  report([d]);
  const { page, errors } = await open(join(d, "report.html"), "league.png");
  assert.deepEqual(errors, []);
  const t = JSON.parse(readFileSync(join(d, "eval", "tournament.json"), "utf8"));
  const n = t.players.length;
  assert.equal(await page.locator(".cs-heatmap td.cs-heat").count(), n * n);
  assert.equal(await page.locator(".cs-elo tr").count(), n + 1);
  assert.equal(await page.locator(".cs-elo tr").nth(1).locator("td").first().textContent(), "scripted");
  // The best player's score against the field and kills equal players.csv's.
  const players = readFileSync(join(d, "eval", "players.csv"), "utf8").trim().split("\n").map((l) => l.split(","));
  const col = (name) => players[0].indexOf(name);
  const best = players.find((r) => r[0] === "scripted");
  const bestRow = page.locator(".cs-elo tr").nth(1);
  assert.ok(Math.abs(Number(await bestRow.getAttribute("data-score")) - Number(best[col("score")])) < 1e-4);
  assert.equal(await bestRow.locator("td").nth(5).textContent(), best[col("kills")]);
  const w = t.wins[1][0], l = t.losses[1][0], dr = t.draws[1][0];
  const score = Number(await page.locator(".cs-heatmap tr").nth(2).locator("td").nth(0).getAttribute("data-score"));
  assert.ok(Math.abs(score - (w + dr / 2) / (w + l + dr)) < 1e-12);
  // Succession: one row per generation from 2 on, with the file's score and counts.
  assert.ok(t.succession.length > 0, "the sample has a succession table");
  const succ = page.locator(".cs-succession tr");
  assert.equal(await succ.count(), t.succession.length + 1);
  for (let i = 0; i < t.succession.length; i++) {
    const r = t.succession[i], cells = succ.nth(i + 1).locator("td");
    assert.equal(await cells.nth(0).textContent(), r.player);
    assert.equal(await cells.nth(1).textContent(), r.predecessor);
    assert.equal(Number(await succ.nth(i + 1).getAttribute("data-score")), r.score);
    assert.equal(await cells.nth(4).textContent(), `${r.wins} / ${r.losses} / ${r.draws}`);
  }
  // One series per generation.
  const charts = await page.evaluate(() => window.__cs.charts.map((c) => c.info));
  assert.equal(charts[0].series, readdirSync(d).filter((x) => /^g\d+$/.test(x)).length);
  await page.close();
  // A succession row with a non-number: a message naming the field; the Elo table stays.
  t.succession[0].score = "0.59";
  writeFileSync(join(d, "eval", "tournament.json"), JSON.stringify(t));
  report([d]);
  const bad = await open(join(d, "report.html"));
  assert.deepEqual(bad.errors, []);
  assert.match(await bad.page.locator(".cs-error").first().textContent(), /succession\[0\]\.score must be a number, got "0\.59"/);
  assert.equal(await bad.page.locator(".cs-elo tr").count(), n + 1);
  assert.equal(await bad.page.locator(".cs-succession").count(), 0);
  await bad.page.close();
});

test("compare leagues: one series per league (its last generation), or one per generation", { skip: !LEAGUE && "no league sample" }, async () => {
  const la = dir("league-a"), lb = dir("league-b");
  cpSync(LEAGUE, la, { recursive: true });
  cpSync(LEAGUE, lb, { recursive: true });
  const gens = readdirSync(la).filter((x) => /^g\d+$/.test(x)).sort((x, y) => Number(x.slice(1)) - Number(y.slice(1)));
  const last = gens[gens.length - 1];
  // league-b gets a generation g10: natural order makes it the last (not g2 < g10 < g5 ...).
  mkdirSync(join(lb, "g10"));
  const rows = readFileSync(join(lb, last, "metrics.csv"), "utf8").trim().split("\n");
  const cols = rows[0].split(","), ti = cols.indexOf("team_reward"), xi = cols.indexOf("env_steps");
  const g10 = [rows[0], ...rows.slice(1).map((r) => { const c = r.split(","); c[ti] = "123.5"; return c.join(","); })];
  writeFileSync(join(lb, "g10", "metrics.csv"), g10.join("\n") + "\n");
  const out = join(WORK, "compare-leagues.html");
  report([la, lb, "--out", out]);
  const { page, errors } = await open(out, "compare-leagues.png");
  assert.deepEqual(errors, []);
  let charts = await page.evaluate(() => window.__cs.charts.map((c) => c.info));
  const reward = charts.find((c) => c.title === "team_reward");
  assert.deepEqual(reward.labels, [`league-a (${last})`, "league-b (g10)"]);
  for (const c of charts) assert.equal(c.series, 2, `${c.title}: one series per league`);
  const lastRows = readFileSync(join(la, last, "metrics.csv"), "utf8").trim().split("\n").slice(1).map((r) => r.split(",").map(Number));
  const want = lastRows.map((r) => r[ti]).concat([123.5]);
  assert.deepEqual(reward.y, [Math.min(...want), Math.max(...want)]);
  assert.deepEqual(reward.x, [Math.min(...lastRows.map((r) => r[xi])), Math.max(...lastRows.map((r) => r[xi]))]);
  // Every generation: one series per league and generation.
  await page.locator(".cs-generations").check();
  charts = await page.evaluate(() => window.__cs.charts.map((c) => c.info));
  const r2 = charts.find((c) => c.title === "team_reward");
  assert.equal(r2.series, 2 * gens.length + 1);
  assert.deepEqual(r2.labels.slice(0, 2), [`league-a/${gens[0]}`, `league-a/${gens[1]}`]);
  assert.equal(await page.locator(".cs-compare-curves .cs-chart[data-title=team_reward]").count(), 1);
  await page.locator(".cs-generations").uncheck();
  charts = await page.evaluate(() => window.__cs.charts.map((c) => c.info));
  assert.equal(charts.find((c) => c.title === "team_reward").series, 2);
  await page.close();
});

test("bad input: clear messages in the page and on the CLI, never a blank page", async () => {
  const d = dir("bad");
  mkdirSync(join(d, "replays"), { recursive: true });
  const good = readFileSync(join(dir("perimeter"), "replays", "perimeter-greedy.json"), "utf8");
  const j = JSON.parse(good);
  writeFileSync(join(d, "replays", "a-newer.json"), JSON.stringify({ ...j, version: "2.0" }));
  writeFileSync(join(d, "replays", "b-truncated.json"), good.slice(0, good.length / 2));
  const bad = structuredClone(j);
  bad.frames.position[3] = bad.frames.position[3].slice(1);
  writeFileSync(join(d, "replays", "c-lengths.json"), JSON.stringify(bad));
  writeFileSync(join(d, "replays", "d-good.json"), good);
  writeFileSync(join(d, "metrics.csv"), "");
  writeFileSync(join(d, "meta.json"), good.slice(0, 20));
  const r = report([d]);
  assert.match(r.stderr, /warning: .*a-newer\.json.*version/);
  assert.match(r.stderr, /warning: .*b-truncated\.json/);
  assert.match(r.stderr, /warning: .*c-lengths\.json/);
  assert.match(r.stderr, /warning: .*metrics\.csv: no data rows/);
  assert.match(r.stderr, /warning: .*meta\.json: not valid JSON/);
  const strict = spawnSync(BIN, ["report", d, "--strict", "--out", join(WORK, "strict.html")], { encoding: "utf8" });
  assert.equal(strict.status, 2);
  const { page, errors } = await open(join(d, "report.html"), "bad-input.png");
  assert.deepEqual(errors, []);
  const text = await page.locator("body").textContent();
  assert.match(text, /a-newer\.json.*(newer|version)/);
  assert.match(text, /b-truncated\.json/);
  assert.match(text, /c-lengths\.json/);
  assert.match(text, /metrics\.csv: no data rows/);
  // The good replay still plays.
  await page.locator("details.cs-replay summary").nth(3).click();
  await page.waitForFunction(() => window.__cs.players.length === 1);
  assert.ok((await canvasStats(page)).ink > 0.01);
  await page.close();

  // The page itself: data of a newer report version, and a truncated page.
  const html = readFileSync(join(d, "report.html"), "utf8");
  const v = html.lastIndexOf('"version":1}');
  assert.ok(v > 0, "the report data ends with its version");
  writeFileSync(join(WORK, "newer.html"), html.slice(0, v) + '"version":99}' + html.slice(v + 12));
  let p = await open(join(WORK, "newer.html"));
  assert.match(await p.page.locator(".cs-error").first().textContent(), /version 99 is newer than this viewer/);
  await p.page.close();
  const cut = html.indexOf("</script>");
  writeFileSync(join(WORK, "truncated-data.html"), html.slice(0, cut - 200) + html.slice(cut));
  p = await open(join(WORK, "truncated-data.html"));
  assert.match(await p.page.locator(".cs-error").first().textContent(), /not valid JSON.*truncated/);
  await p.page.close();
  // Corrupt compressed frames (the zlib header overwritten): a message naming the replay
  // and the channel, no page error.
  const per = readFileSync(join(dir("perimeter"), "report.html"), "utf8");
  const m = /"frames":\{"([a-z_]+)":"/.exec(per);
  assert.ok(m && per.includes('"encoding":"f32-xor-shuffle-deflate-base64"'), "the report's frames are compressed");
  const at = m.index + m[0].length;
  writeFileSync(join(WORK, "corrupt-frames.html"), per.slice(0, at) + "QUJDREVG" + per.slice(at + 8));
  p = await open(join(WORK, "corrupt-frames.html"));
  assert.deepEqual(p.errors, []);
  assert.match(await p.page.locator(".cs-replay .cs-error").first().textContent(), new RegExp(`perimeter-greedy\\.json: frames\\.${m[1]}: cannot inflate the compressed frames`));
  assert.equal(await p.page.evaluate(() => window.__cs.players.length), 0);
  await p.page.close();
});
