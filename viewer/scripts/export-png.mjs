#!/usr/bin/env node
// PNG export of a report's main plots with the headless chromium the tests use:
//   node viewer/scripts/export-png.mjs REPORT.html OUT_DIR [--width 1200] [--frame F] [--summary]
// writes OUT_DIR/report.png (the whole page), OUT_DIR/curve-<name>.png per learning curve,
// OUT_DIR/replay.png (the first replay at frame F, default its last) and, for a league,
// heatmap.png. --summary adds OUT_DIR/summary.png: the first four curves and the first
// replay on one page (the README's screenshot, docs/images/report.png).
import { chromium } from "playwright-core";
import { mkdirSync } from "node:fs";
import { resolve, join } from "node:path";

const args = process.argv.slice(2);
if (args.length < 2) {
  console.error("usage: export-png.mjs REPORT.html OUT_DIR [--width PX] [--frame F]");
  process.exit(2);
}
const [file, out] = args;
const opt = (name, dflt) => { const i = args.indexOf(name); return i >= 0 ? Number(args[i + 1]) : dflt; };
mkdirSync(out, { recursive: true });
const browser = await chromium.launch({ executablePath: process.env.CS_CHROMIUM || "/usr/bin/chromium", args: ["--no-sandbox"] });
try {
  const page = await browser.newPage({ viewport: { width: opt("--width", 1200), height: 900 }, deviceScaleFactor: 1 });
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await page.goto("file://" + resolve(file));
  await page.waitForFunction(() => window.__cs && window.__cs.ready, null, { timeout: 30000 });
  const written = [];
  // Open the <details> an element sits in (a compare report folds each run, with its
  // replays and league tables, into one): a hidden element cannot be captured.
  const reveal = (loc) => loc.evaluate((e) => { for (let p = e; p; p = p.parentElement) if (p.tagName === "DETAILS") p.open = true; });
  const charts = page.locator(".cs-chart");
  for (let i = 0; i < await charts.count(); i++) {
    const name = (await charts.nth(i).getAttribute("data-title")) || `chart-${i}`;
    const p = join(out, `curve-${name.replace(/[^A-Za-z0-9_.-]/g, "_")}.png`);
    await reveal(charts.nth(i));
    await charts.nth(i).screenshot({ path: p });
    written.push(p);
  }
  if (await page.evaluate(() => window.__cs.players.length)) {
    const frame = opt("--frame", -1);
    await page.evaluate((f) => { const p = window.__cs.players[0]; p.setFrame(f < 0 ? p.replay.count - 1 : f); }, frame);
    const p = join(out, "replay.png");
    await reveal(page.locator(".cs-player").first());
    await page.locator(".cs-player").first().screenshot({ path: p });
    written.push(p);
  }
  if (await page.locator(".cs-heatmap").count()) {
    const p = join(out, "heatmap.png");
    await reveal(page.locator(".cs-heatmap").first());
    await page.locator(".cs-heatmap").first().screenshot({ path: p });
    written.push(p);
  }
  const p = join(out, "report.png");
  await page.screenshot({ path: p, fullPage: true });
  written.push(p);
  if (args.includes("--summary")) {
    await page.addStyleTag({ content: ".cs-info, .cs-eval, .cs-chart-any, .cs-curve-controls, .cs-path, .cs-header .cs-note, .cs-warning, .cs-replay:not([open]) { display: none !important; } .cs-chart:nth-child(n+5) { display: none; }" });
    const s = join(out, "summary.png");
    await page.screenshot({ path: s, fullPage: true });
    written.push(s);
  }
  for (const w of written) console.log(w);
  if (errors.length) { console.error("page errors:\n" + errors.join("\n")); process.exitCode = 1; }
} finally {
  await browser.close();
}
