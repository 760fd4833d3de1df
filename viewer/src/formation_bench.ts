// The formation benchmark (`counterswarm formation bench`, docs/formation.md): from its
// formation.csv, one curve per radio model of rounds to converge and of the global OLS
// residual against the number of agents, each the mean over trials with a band of mean ±
// one standard deviation (the CSV has no per-trial min/max). The residuals span decades:
// log y is on by default for them, and both charts have a log x box.
import { Chart } from "./charts";
import { DataError, RunData, canLogX, parseFormationCsv, stdBand, wantsLog, wantsLogX } from "./data";

function el<K extends keyof HTMLElementTagNameMap>(tag: K, cls = "", text = ""): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text) e.textContent = text;
  return e;
}

/** Draws the section into `parent` (nothing without formation.csv); returns its charts. */
export function formationSection(run: RunData, parent: HTMLElement): Chart[] {
  const f = run.formation;
  if (!f) return [];
  const sec = el("section", "cs-formation");
  sec.append(el("h3", "", "Formation benchmark"));
  parent.append(sec);
  if (f.error !== undefined || f.csv === undefined) throw new DataError(f.error ?? `${f.file}: no data`);
  const curves = parseFormationCsv(f.csv, f.file);
  const nc = curves.filter((c) => c.notConverged.some((v) => v > 0))
    .map((c) => `${c.model} ${c.notConverged.reduce((a, b) => a + (Number.isFinite(b) ? b : 0), 0)}`);
  sec.append(el("p", "cs-note",
    "One curve per radio model: the mean over trials, shaded mean ± 1 std (formation.csv records no per-trial min/max). " +
    "Rounds count converged trials only" + (nc.length ? ` (not converged: ${nc.join(", ")} trials)` : "") +
    "; the residual is the global OLS sum of squared vertical residuals over all trials."));

  const controls = el("div", "cs-curve-controls");
  const logX = el("input", "cs-formation-logx");
  logX.type = "checkbox";
  const xs = curves.map((c) => c.agents);
  if (canLogX(xs)) {
    logX.checked = wantsLogX(xs);
    const l = el("label"); l.append(logX, " log x (agents)");
    controls.append(l);
  }
  const logY = el("input", "cs-formation-logy");
  logY.type = "checkbox";
  logY.checked = wantsLog(curves.flatMap((c) => c.residualMean));
  const ly = el("label"); ly.append(logY, " log y (residual)");
  controls.append(ly);
  sec.append(controls);
  const grid = el("div", "cs-chart-grid");
  sec.append(grid);

  const series = (mean: (c: typeof curves[0]) => number[], std: (c: typeof curves[0]) => number[]) =>
    curves.map((c) => ({ label: `${c.model} mean ± std`, x: c.agents, y: mean(c), ...stdBand(mean(c), std(c)) }));
  const rounds = new Chart(grid, {
    title: "rounds_mean", xLabel: "agents", yLabel: "rounds (converged trials)", logY: false,
    series: series((c) => c.roundsMean, (c) => c.roundsStd),
  }, 0, false, logX.checked);
  const residual = new Chart(grid, {
    title: "ols_residual_mean", xLabel: "agents", yLabel: "OLS residual", logY: logY.checked,
    series: series((c) => c.residualMean, (c) => c.residualStd),
  }, 0, false, logX.checked);
  const refresh = () => {
    rounds.update(0, false, logX.checked, false);
    residual.update(0, false, logX.checked, logY.checked);
  };
  logX.onchange = refresh;
  logY.onchange = refresh;
  return [rounds, residual];
}
