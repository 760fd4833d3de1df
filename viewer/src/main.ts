// The report page: reads the JSON that `counterswarm report` inlined (#cs-report-data) and
// builds the sections: run info, learning curves, formation benchmark, evaluation, league,
// replays. Any part that cannot be shown becomes a message naming what is wrong; the rest
// still renders.
import uplotCss from "uplot/dist/uPlot.min.css?inline";
import pageCss from "./style.css?inline";
import { Chart, ChartSpec, SeriesSpec } from "./charts";
import { DataError, MetricsFile, ReportData, RunData, Table, canLogX, checkReport, column, decodeReplayAsync, naturalCompare, parseCsv, seedGroup, wantsLogX } from "./data";
import { formationSection } from "./formation_bench";
import { leagueSection } from "./league";
import { Player } from "./player";

/** Test and benchmark hooks (tests/viewer). */
interface Hooks { ready: boolean; errors: string[]; charts: Chart[]; players: Player[]; smoothing: (w: number) => void; logX: (on: boolean) => void; generations: (on: boolean) => void }
const hooks: Hooks = { ready: false, errors: [], charts: [], players: [], smoothing: () => {}, logX: () => {}, generations: () => {} };
(window as unknown as { __cs: Hooks }).__cs = hooks;

/** Curves shown when present, in this order; any other column can be picked. */
const PREFERRED = [
  "team_reward", "win_rate", "episode_length", "confrontation_win_rate", "policy_loss", "value_loss",
  "critic_loss", "actor_loss", "entropy", "alpha", "learning_rate", "env_steps_per_s",
];
const X_COLUMNS = ["env_steps", "iteration", "episodes"];

function el<K extends keyof HTMLElementTagNameMap>(tag: K, cls = "", text = ""): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text) e.textContent = text;
  return e;
}

/** Work the page waits for before it is ready (replay decoding). */
const pending: Promise<unknown>[] = [];

function errorBox(parent: HTMLElement, message: string): HTMLElement {
  const box = el("div", "cs-error", message);
  box.setAttribute("role", "alert");
  parent.append(box);
  hooks.errors.push(message);
  return box;
}

function fmtValue(v: unknown): string {
  if (v === null || v === undefined) return "—";
  if (typeof v === "number") return Number.isInteger(v) ? String(v) : Math.abs(v) >= 1e4 || Math.abs(v) < 1e-3 ? v.toPrecision(4) : v.toFixed(4).replace(/0+$/, "").replace(/\.$/, "");
  if (typeof v === "object") return JSON.stringify(v);
  return String(v);
}

function keyValueTable(rows: [string, unknown][], cls: string): HTMLTableElement {
  const t = el("table", `cs-kv ${cls}`);
  for (const [k, v] of rows) {
    const tr = el("tr");
    const td = el("td");
    const text = fmtValue(v);
    if (typeof v === "object" && v !== null && text.length > 120) {
      // Long nested values (e.g. fly's per-drone summaries) fold away.
      const det = el("details");
      det.append(el("summary", "", Array.isArray(v) ? `${v.length} items` : `${Object.keys(v).length} keys`), el("pre", "cs-json", JSON.stringify(v, null, 1)));
      td.append(det);
    } else {
      td.textContent = text;
    }
    tr.append(el("th", "", k), td);
    t.append(tr);
  }
  return t;
}

function durationOf(meta: Record<string, unknown>): string | null {
  const a = Date.parse(String(meta.start_time ?? "")), b = Date.parse(String(meta.end_time ?? ""));
  if (!Number.isFinite(a) || !Number.isFinite(b)) return null;
  const s = (b - a) / 1000;
  return s >= 120 ? `${(s / 60).toFixed(1)} min` : `${s.toFixed(0)} s`;
}

function infoSection(run: RunData, parent: HTMLElement) {
  const sec = el("section", "cs-info");
  sec.append(el("h3", "", "Run"));
  if (run.meta) {
    const m = run.meta;
    const first: [string, unknown][] = [];
    for (const k of ["command_line", "program", "version", "git_commit", "host", "start_time", "end_time"]) {
      if (k in m) first.push([k, m[k]]);
    }
    const d = durationOf(m);
    if (d) first.push(["duration", d]);
    for (const [k, v] of Object.entries(m)) {
      if (!first.some(([f]) => f === k) && k !== "summary") first.push([k, v]);
    }
    if (m.summary && typeof m.summary === "object") {
      for (const [k, v] of Object.entries(m.summary as Record<string, unknown>)) first.push([`summary.${k}`, v]);
    }
    sec.append(keyValueTable(first, "cs-meta"));
  } else {
    sec.append(el("p", "cs-note", `no meta.json in ${run.path}`));
  }
  if (run.config) {
    const det = el("details", "cs-config");
    det.append(el("summary", "", `config.toml (${run.config.length} keys)`));
    det.append(keyValueTable(run.config, "cs-config-table"));
    sec.append(det);
  }
  parent.append(sec);
}

interface MetricSet { label: string; group: string; table: Table }

function loadMetrics(files: MetricsFile[], parent: HTMLElement, labelOf: (f: MetricsFile) => string): MetricSet[] {
  const out: MetricSet[] = [];
  for (const f of files) {
    try {
      const table = parseCsv(f.csv, f.file);
      if (table.rows.length === 0) {
        errorBox(parent, `${f.file}: no data rows (expected a header row and at least one row of numbers); no curves to draw`);
        continue;
      }
      const label = labelOf(f);
      // A league's "run (generation)" label groups by its run's name.
      out.push({ label, group: seedGroup(label.replace(/ \([^)]*\)$/, "")), table });
    } catch (e) {
      errorBox(parent, (e as Error).message);
    }
  }
  return out;
}

function curvesSection(sets: MetricSet[], parent: HTMLElement, heading: string) {
  const sec = el("section", "cs-curves");
  sec.append(el("h3", "", heading));
  parent.append(sec);
  if (sets.length === 0) {
    sec.append(el("p", "cs-note", "no learning curves (no metrics.csv with data rows)"));
    return;
  }
  const controls = el("div", "cs-curve-controls");
  const slider = el("input", "cs-smoothing");
  slider.type = "range"; slider.min = "0"; slider.max = "0.99"; slider.step = "0.01"; slider.value = "0";
  const sliderLabel = el("span", "", "smoothing 0.00");
  const lab = el("label"); lab.append("smoothing ", slider, " ", sliderLabel);
  controls.append(lab);
  const columns = new Set<string>();
  for (const s of sets) s.table.columns.forEach((c) => columns.add(c));
  const xName = X_COLUMNS.find((c) => sets.every((s) => s.table.columns.includes(c)));
  const xOf = (s: MetricSet) => (xName ? column(s.table, xName)! : s.table.rows.map((_, i) => i));
  // "log x": offered when every x is positive, on by default when x spans > 3 decades.
  const logXBox = el("input", "cs-logx");
  logXBox.type = "checkbox";
  const allX = sets.map(xOf);
  if (canLogX(allX)) {
    logXBox.checked = wantsLogX(allX);
    const xl = el("label"); xl.append(logXBox, ` log x (${xName ?? "row"})`);
    controls.append(xl);
  }
  const groupSizes = new Map<string, number>();
  for (const s of sets) groupSizes.set(s.group, (groupSizes.get(s.group) ?? 0) + 1);
  const canBand = [...groupSizes.values()].some((n) => n > 1);
  const bandBox = el("input", "cs-bands");
  bandBox.type = "checkbox";
  if (canBand) {
    const bl = el("label"); bl.append(bandBox, " mean and min–max over seeds");
    controls.append(bl);
  }
  sec.append(controls);
  const grid = el("div", "cs-chart-grid");
  sec.append(grid);

  const spec = (name: string): ChartSpec => ({
    title: name, xLabel: xName ?? "row", yLabel: name,
    series: sets.filter((s) => s.table.columns.includes(name)).map((s): SeriesSpec => ({
      label: s.label, group: s.group,
      x: xOf(s),
      y: column(s.table, name)!,
    })),
  });
  const charts: Chart[] = [];
  for (const name of PREFERRED) {
    if (columns.has(name)) charts.push(new Chart(grid, spec(name), 0, false, logXBox.checked));
  }
  const others = [...columns].filter((c) => !PREFERRED.includes(c) && c !== xName);
  if (others.length) {
    const pick = el("select", "cs-column-pick");
    for (const c of others) { const o = el("option", "", c); o.value = c; pick.append(o); }
    const box = el("div", "cs-chart-any");
    const pl = el("label"); pl.append("other column: ", pick);
    box.append(pl);
    grid.append(box);
    let any = new Chart(box, spec(others[0]), 0, false, logXBox.checked);
    charts.push(any);
    pick.onchange = () => {
      const prev = any;
      prev.root.remove();
      any = new Chart(box, spec(pick.value), Number(slider.value), bandBox.checked, logXBox.checked);
      charts[charts.indexOf(prev)] = any;
      const h = hooks.charts.indexOf(prev);
      if (h >= 0) hooks.charts[h] = any;
    };
  }
  hooks.charts.push(...charts);
  const refresh = () => {
    sliderLabel.textContent = `smoothing ${Number(slider.value).toFixed(2)}`;
    for (const c of charts) c.update(Number(slider.value), bandBox.checked, logXBox.checked);
  };
  slider.oninput = refresh;
  bandBox.onchange = refresh;
  logXBox.onchange = refresh;
  hooks.logX = (on: boolean) => { logXBox.checked = on; refresh(); };
  hooks.smoothing = (w: number) => { slider.value = String(w); refresh(); };
}

function evalSection(run: RunData, parent: HTMLElement) {
  if (!run.eval) return;
  const sec = el("section", "cs-eval");
  sec.append(el("h3", "", "Evaluation"));
  const rows = run.eval.rows;
  if (!rows.length) { sec.append(el("p", "cs-note", `${run.eval.file}: no rows`)); parent.append(sec); return; }
  const order = ["scenario", "strategy", "defenders", "attackers", "policy", "mode", "episodes", "win_rate", "win_low", "win_high", "loss_rate", "mean_team_reward", "std_team_reward", "mean_interdictions", "mean_length", "note"];
  const cols = order.filter((c) => rows.some((r) => c in r));
  for (const r of rows) for (const k of Object.keys(r)) if (!cols.includes(k) && k !== "seconds") cols.push(k);
  const t = el("table", "cs-table cs-eval-table");
  const head = el("tr");
  for (const c of cols) head.append(el("th", "", c));
  t.append(head);
  for (const r of rows) {
    const tr = el("tr", r.mode === "baseline" ? "cs-baseline" : "cs-learned");
    for (const c of cols) {
      const v = r[c];
      const td = el("td", typeof v === "number" ? "cs-num" : "", c.includes("rate") && typeof v === "number" ? `${(100 * v).toFixed(1)} %` : fmtValue(v));
      tr.append(td);
    }
    t.append(tr);
  }
  const wrap = el("div", "cs-scroll");
  wrap.append(t);
  sec.append(el("p", "cs-note", "learned policy rows are white, baseline rows grey; rates with their 95 % Wilson interval (win_low … win_high)"), wrap);
  parent.append(sec);
}

function replaySection(run: RunData, parent: HTMLElement) {
  const sec = el("section", "cs-replays");
  sec.append(el("h3", "", `Replays (${run.replays.length})`));
  parent.append(sec);
  if (run.replays.length === 0) {
    sec.append(el("p", "cs-note cs-no-replays", run.replay_note ?? "no replays in this run"));
    return;
  }
  run.replays.forEach((packed, index) => {
    const det = el("details", "cs-replay");
    det.dataset.index = String(index);
    const summary = el("summary", "", packed.file);
    det.append(summary);
    sec.append(det);
    // Decoding is asynchronous (compressed frames inflate through DecompressionStream);
    // the page is ready once every replay is decoded or has its message.
    pending.push(decodeReplayAsync(packed).then((replay) => {
      const outcome = Object.entries(replay.outcome).filter(([, v]) => typeof v !== "object").slice(0, 5).map(([k, v]) => `${k} ${fmtValue(v)}`).join(", ");
      summary.textContent = `${packed.file} — ${replay.env}, ${replay.agents.length} agents, ${replay.count} frames` + (outcome ? ` — ${outcome}` : "");
      let player: Player | null = null;
      const open = () => {
        if (player) return;
        try {
          player = new Player(det, replay);
          hooks.players.push(player);
        } catch (e) {
          errorBox(det, `cannot play ${packed.file}: ${(e as Error).message}`);
        }
      };
      det.addEventListener("toggle", () => { if (det.open) open(); });
      if (index === 0) { det.open = true; open(); }
    }, (e) => {
      errorBox(det, `cannot show replay ${(e as Error).message}`);
      det.open = true;
    }));
  });
}

function runSection(run: RunData, parent: HTMLElement, compare: boolean) {
  const sec = el(compare ? "details" : "section", "cs-run");
  sec.dataset.run = run.name;
  if (compare) sec.append(el("summary", "", `${run.name} — ${run.path}`));
  else sec.append(el("h2", "", run.name), el("p", "cs-path", run.path));
  parent.append(sec);
  for (const w of run.warnings ?? []) {
    const box = el("div", "cs-warning", w);
    sec.append(box);
  }
  const guard = (what: string, f: () => void) => {
    try { f(); } catch (e) { errorBox(sec, `${what}: ${(e as Error).message}`); }
  };
  guard("run info", () => infoSection(run, sec));
  if (!compare) {
    const label = (f: MetricsFile) => (run.kind === "league" ? f.name : run.name);
    guard("curves", () => curvesSection(loadMetrics(run.metrics, sec, label), sec, run.kind === "league" ? "Learning curves (one series per generation)" : "Learning curves"));
  }
  guard("formation benchmark", () => { hooks.charts.push(...formationSection(run, sec)); });
  guard("evaluation", () => evalSection(run, sec));
  if (run.kind === "league") guard("league", () => leagueSection(run, sec));
  guard("replays", () => replaySection(run, sec));
}

function render(root: HTMLElement) {
  const node = document.getElementById("cs-report-data");
  if (!node) throw new DataError("this page has no report data (#cs-report-data); write it with `counterswarm report RUN_DIR`");
  let raw: unknown;
  try { raw = JSON.parse(node.textContent ?? ""); } catch (e) { throw new DataError(`the report data is not valid JSON (${(e as Error).message}); the file may be truncated: write it again with counterswarm report`); }
  const data: ReportData = checkReport(raw);
  const header = el("header", "cs-header");
  header.append(el("h1", "", data.compare ? `counterswarm: ${data.runs.length} runs compared` : `counterswarm: ${data.runs[0].name}`));
  if (data.generated) header.append(el("p", "cs-note", `report written ${data.generated}${data.command_line ? ` by ${data.command_line}` : ""}`));
  root.append(header);
  if (data.compare) {
    // A league run is one series, its last generation's metrics (generations in natural
    // order: g2 before g10); the "every generation" box draws one series per generation.
    const leagues = data.runs.filter((r) => r.kind === "league");
    const wrap = el("div", "cs-compare-curves");
    const genBox = el("input", "cs-generations");
    genBox.type = "checkbox";
    if (leagues.some((r) => r.metrics.length > 1)) {
      const gl = el("label", "cs-generations-label");
      gl.append(genBox, " leagues: one series per generation (else the last generation)");
      root.append(gl);
    }
    root.append(wrap);
    const build = () => {
      const perGeneration = genBox.checked;
      const first = hooks.charts.length;
      wrap.textContent = "";
      const sets: MetricSet[] = [];
      for (const run of data.runs) {
        let files = run.metrics;
        if (run.kind === "league" && !perGeneration) {
          const last = [...run.metrics].sort((x, y) => naturalCompare(x.name, y.name)).pop();
          files = last ? [last] : [];
        }
        const label = (f: MetricsFile) => (run.kind !== "league" ? run.name : perGeneration ? `${run.name}/${f.name}` : `${run.name} (${f.name})`);
        sets.push(...loadMetrics(files, wrap, label));
      }
      const heading = perGeneration ? "Learning curves (one series per run and league generation)" : leagues.length ? "Learning curves (one series per run; a league's last generation)" : "Learning curves (one series per run)";
      try { curvesSection(sets, wrap, heading); } catch (e) { errorBox(wrap, `curves: ${(e as Error).message}`); }
      return first;
    };
    const firstChart = build();
    genBox.onchange = () => {
      const old = hooks.charts.length - firstChart;
      hooks.charts.splice(firstChart, old);
      const n0 = hooks.charts.length;
      build();
      // The rebuilt charts take the old ones' place (before the runs' own charts).
      const added = hooks.charts.splice(n0);
      hooks.charts.splice(firstChart, 0, ...added);
    };
    hooks.generations = (on: boolean) => { genBox.checked = on; genBox.onchange?.(new Event("change")); };
  }
  for (const run of data.runs) runSection(run, root, data.compare);
}

function main() {
  const style = document.createElement("style");
  style.textContent = uplotCss + "\n" + pageCss;
  document.head.append(style);
  const root = document.getElementById("cs-root") ?? document.body;
  document.getElementById("cs-loading")?.remove();
  window.addEventListener("error", (ev) => errorBox(root, `viewer error: ${ev.message}`));
  try {
    render(root);
  } catch (e) {
    errorBox(root, (e as Error).message);
  }
  const done = () => { hooks.ready = true; document.body.dataset.ready = "1"; };
  Promise.allSettled(pending).then(done, done);
}

if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", main);
else main();
