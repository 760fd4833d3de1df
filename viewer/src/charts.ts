// Learning curves with uPlot: drag to zoom (double-click resets), values under the cursor
// in the legend, the page's smoothing slider (debiased EMA), min–max downsampling of long
// curves, log axes when a positive series spans more than three decades, and a mean with a
// min–max band over seeds when the page groups runs by seed, or a band a series brings
// along (lo/hi: the formation benchmark's mean ± std). Both draw through addBand.
import uPlot from "uplot";
import { downsample, meanBand, smooth, wantsLog } from "./data";

export const PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"];
const MAX_POINTS = 2000;

/** A series; `lo`/`hi` (same length as y) give it a band of its own (drawn as the seed bands are). */
export interface SeriesSpec { label: string; x: number[]; y: number[]; group?: string; lo?: number[]; hi?: number[] }
/** `logY`: force the y axis log (true) or linear (false); absent: log when a positive series spans > 3 decades. */
export interface ChartSpec { title: string; xLabel: string; yLabel: string; series: SeriesSpec[]; logY?: boolean }
export interface ChartInfo { title: string; series: number; labels: string[]; x: [number, number]; y: [number, number]; logY: boolean; logX: boolean }

/** Axis tick text: short, and small values in exponent form (uPlot's default rounds them to 0). */
export function tick(v: number): string {
  if (v === 0 || !Number.isFinite(v)) return String(v);
  const a = Math.abs(v);
  if (a < 1e-2 || a >= 1e7) return v.toExponential(1);
  if (a >= 1e3) return v.toLocaleString("en-US", { maximumFractionDigits: 0 });
  return String(Number(v.toPrecision(3)));
}

/** A log axis' labels, ticks and grid lines at the powers of ten decades() keeps. */
const thin = { filter: decades, ticks: { filter: decades }, grid: { filter: decades } };

/** tick() for an axis' filtered splits (null: no label). */
const label = (v: number | null) => (v === null ? "" : tick(v));

function hexA(hex: string, a: number): string {
  const v = parseInt(hex.slice(1), 16);
  return `rgba(${(v >> 16) & 255},${(v >> 8) & 255},${v & 255},${a})`;
}

/**
 * A log axis' ticks and grid lines: uPlot puts one at every 1..9 × 10^k and labels every
 * decade, unreadable over many decades in 240 px; keep at most six powers of ten.
 */
function decades(_u: uPlot, splits: number[]): (number | null)[] {
  const exp = splits.map((v) => Math.log10(v));
  const whole = exp.map((e) => Math.abs(e - Math.round(e)) < 1e-9);
  const n = whole.filter(Boolean).length;
  if (n < 2) return splits;
  const step = Math.ceil(n / 6);
  return splits.map((v, i) => (whole[i] && Math.round(exp[i]) % step === 0 ? v : null));
}

export class Chart {
  readonly spec: ChartSpec;
  readonly root: HTMLElement;
  private plot: uPlot | null = null;
  info: ChartInfo;

  constructor(container: HTMLElement, spec: ChartSpec, private smoothing: number, private bands: boolean, private logX = false) {
    this.spec = spec;
    this.root = document.createElement("div");
    this.root.className = "cs-chart";
    this.root.dataset.title = spec.title;
    container.append(this.root);
    this.info = { title: spec.title, series: 0, labels: [], x: [0, 0], y: [0, 0], logY: false, logX: false };
    this.render();
  }

  update(smoothing: number, bands: boolean, logX = this.logX, logY = this.spec.logY) {
    this.smoothing = smoothing;
    this.bands = bands;
    this.logX = logX;
    this.spec.logY = logY;
    this.render();
  }

  private render() {
    this.plot?.destroy();
    this.root.textContent = "";
    const tables: [number[], number[]][] = [];
    const series: uPlot.Series[] = [{ label: this.spec.xLabel }];
    const bandsOpt: uPlot.Band[] = [];
    const labels: string[] = [];
    const prepared = this.spec.series.map((s) => {
      const order = s.x.map((_, i) => i).filter((i) => Number.isFinite(s.x[i])).sort((a, b) => s.x[a] - s.x[b]);
      const x = order.map((i) => s.x[i]), y = smooth(order.map((i) => s.y[i]), this.smoothing);
      // A series with its own band (a small results table) is not decimated: lo/hi stay aligned.
      if (s.lo && s.hi) return { ...s, x, y, lo: order.map((i) => s.lo![i]), hi: order.map((i) => s.hi![i]) };
      return { ...s, ...downsample(x, y, MAX_POINTS) };
    });
    const groups = new Map<string, typeof prepared>();
    for (const s of prepared) {
      const g = this.bands && s.group ? s.group : s.label;
      if (!groups.has(g)) groups.set(g, []);
      groups.get(g)!.push(s);
    }
    // A line with a shaded band between lo and hi; the edges' legend rows are hidden below.
    const addBand = (label: string, x: number[], lo: number[], mid: number[], hi: number[], c: string) => {
      tables.push([x, hi], [x, lo], [x, mid]);
      const i = series.length;
      series.push({ label: `${label} upper`, stroke: hexA(c, 0.3), width: 1, spanGaps: true },
                  { label: `${label} lower`, stroke: hexA(c, 0.3), width: 1, spanGaps: true },
                  { label, stroke: c, width: 2, spanGaps: true });
      bandsOpt.push({ series: [i, i + 1], fill: hexA(c, 0.15) });
      labels.push(label);
    };
    let color = 0;
    for (const [name, members] of groups) {
      const c = PALETTE[color++ % PALETTE.length];
      const m = members[0];
      if (members.length > 1) {
        const b = meanBand(members);
        addBand(`${name} mean (${members.length})`, b.x, b.min, b.mean, b.max, c);
      } else if (m.lo && m.hi) {
        addBand(m.label, m.x, m.lo, m.y, m.hi, c);
      } else {
        tables.push([m.x, m.y]);
        series.push({ label: m.label, stroke: c, width: 1.5, spanGaps: true });
        labels.push(m.label);
      }
    }
    let all = tables.flatMap(([, y]) => y).filter(Number.isFinite);
    const xs = tables.flatMap(([x]) => x).filter(Number.isFinite);
    const logY = this.spec.logY ?? wantsLog(all);
    if (logY) {
      // A log axis cannot show values <= 0 (a mean - std band edge): they sit at the
      // smallest positive value instead, the bottom of the axis.
      const floor = Math.min(...all.filter((v) => v > 0));
      for (const t of tables) t[1] = t[1].map((v) => (v <= 0 && Number.isFinite(floor) ? floor : v));
      all = tables.flatMap(([, y]) => y).filter(Number.isFinite);
    }
    // A log x axis (the page's "log x" box) only when every x is positive.
    const logX = this.logX && xs.length > 0 && xs.every((v) => v > 0);
    this.info = {
      title: this.spec.title, series: labels.length, labels,
      x: [Math.min(...xs), Math.max(...xs)], y: [Math.min(...all), Math.max(...all)], logY, logX,
    };
    this.root.dataset.series = String(labels.length);
    const title = document.createElement("div");
    title.className = "cs-chart-title";
    title.textContent = this.spec.title;
    this.root.append(title);
    if (tables.length === 0 || xs.length === 0) {
      const p = document.createElement("p");
      p.className = "cs-note";
      p.textContent = "no data points";
      this.root.append(p);
      return;
    }
    const data = uPlot.join(tables);
    const opts: uPlot.Options = {
      width: 520, height: 240,
      series, bands: bandsOpt,
      scales: { x: logX ? { time: false, distr: 3 } : { time: false }, y: logY ? { distr: 3 } : {} },
      axes: [{ label: this.spec.xLabel, size: 40, values: (_u, splits) => splits.map(label), ...(logX ? thin : {}) },
             { label: this.spec.yLabel, size: 60, values: (_u, splits) => splits.map(label), ...(logY ? thin : {}) }],
      cursor: { drag: { x: true, y: false } },
      legend: { live: true },
    };
    this.plot = new uPlot(opts, data, this.root);
    // The band edges stay out of the legend (their mean's row reads for the group).
    const rows = this.root.querySelectorAll<HTMLElement>(".u-legend .u-series");
    for (const b of bandsOpt) for (const i of b.series) if (rows[i]) rows[i].style.display = "none";
  }
}
