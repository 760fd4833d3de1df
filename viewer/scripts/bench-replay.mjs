#!/usr/bin/env node
// Replay playback speed in headless chromium (a benchmark, not a test):
//   node viewer/scripts/bench-replay.mjs REPORT.html [SECONDS] [on|off (trails)]
// Measures, on the first replay of the report, (1) frames/s of real playback (the player's
// requestAnimationFrame loop at 16x, redrawing every animation frame, for SECONDS) and
// (2) the draw time of every replay frame drawn back to back (scrubbing speed), and prints
// one JSON line. viewer/scripts/bench-1000v1000.sh makes the 1000-vs-1000 replay and runs it.
import { chromium } from "playwright-core";
import { resolve } from "node:path";
import { cpus } from "node:os";

const [file, secs = "5", trails = "on"] = process.argv.slice(2);
if (!file) { console.error("usage: bench-replay.mjs REPORT.html [SECONDS]"); process.exit(2); }
const browser = await chromium.launch({ executablePath: process.env.CS_CHROMIUM || "/usr/bin/chromium", args: ["--no-sandbox", "--disable-background-timer-throttling", "--disable-renderer-backgrounding", "--disable-backgrounding-occluded-windows"] });
try {
  const page = await browser.newPage({ viewport: { width: 1200, height: 900 } });
  const t0 = Date.now();
  await page.goto("file://" + resolve(file));
  await page.waitForFunction(() => window.__cs && window.__cs.ready, null, { timeout: 120000 });
  const loadS = (Date.now() - t0) / 1000;
  const result = await page.evaluate(async ([secs, trails]) => {
    const p = window.__cs.players[0];
    if (!p) throw new Error("no replay player in the report");
    p.opts.trails = trails === "on";
    // (1) real playback at 1x speed; the player redraws on every animation frame and the bench restarts it at
    // the end, so this is the sustained redraw rate of real playback.
    p.setFrame(0);
    p.speed = 1;
    const start = p.drawCount, ts = performance.now();
    p.play();
    while (performance.now() - ts < secs * 1000) {
      await new Promise((r) => setTimeout(r, 100));
      if (!p.playing) p.play();
    }
    const played = p.drawCount - start, el = (performance.now() - ts) / 1000;
    p.pause();
    // (2) back-to-back draws of every frame (after (1): a burst of synchronous draws
    // leaves a raster backlog that would slow the playback measured after it).
    const t = performance.now();
    for (let f = 0; f < p.replay.count; f++) p.setFrame(f);
    const drawMs = (performance.now() - t) / p.replay.count;
    return { agents: p.replay.agents.length, frames: p.replay.count, playback_fps: played / el, draw_ms_per_frame: drawMs, max_fps_from_draw_time: 1000 / drawMs };
  }, [Number(secs), trails]);
  console.log(JSON.stringify({ file, load_s: loadS, trails, ...result, cores: cpus().length, chromium: browser.version() }));
} finally {
  await browser.close();
}
