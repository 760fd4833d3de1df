// Learning curves with uPlot: drag to zoom (double-click resets), values under the cursor
// in the legend, the page's smoothing slider (debiased EMA), min–max downsampling of long
// curves, log axes when a positive series spans more than three decades, and a mean with a
// min–max band over seeds when the page groups runs by seed.
import uPlot from "uplot";
import { downsample, meanBand, smooth, wantsLog } from "./data";

export const PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"];
const MAX_POINTS = 2000;

export interface SeriesSpec { label: string; x: number[]; y: number[]; group?: string }
export interface ChartSpec { title: string; xLabel: string; yLabel: string; series: SeriesSpec[] }
export interface ChartInfo { title: string; series: number; labels: string[]; x: [number, number]; y: [number, number]; logY: boolean; logX: boolean }

/** Axis tick text: short, and small values in exponent form (uPlot's default rounds them to 0). */
export function tick(v: number): string {
  if (v === 0 || !Number.isFinite(v)) return String(v);
  const a = Math.abs(v);
  if (a < 1e-2 || a >= 1e7) return v.toExponential(1);
  if (a >= 1e3) return v.toLocaleString("en-US", { maximumFractionDigits: 0 });
  return String(Number(v.toPrecision(3)));
}

function hexA(hex: string, a: number): string {
  const v = parseInt(hex.slice(1), 16);
  return `rgba(${(v >> 16) & 255},${(v >> 8) & 255},${v & 255},${a})`;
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

  update(smoothing: number, bands: boolean, logX = this.logX) {
    this.smoothing = smoothing;
    this.bands = bands;
    this.logX = logX;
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
      return { ...s, ...downsample(x, y, MAX_POINTS) };
    });
    const groups = new Map<string, typeof prepared>();
    for (const s of prepared) {
      const g = this.bands && s.group ? s.group : s.label;
      if (!groups.has(g)) groups.set(g, []);
      groups.get(g)!.push(s);
    }
    let color = 0;
    for (const [name, members] of groups) {
      const c = PALETTE[color++ % PALETTE.length];
      if (members.length > 1) {
        const b = meanBand(members);
        tables.push([b.x, b.max], [b.x, b.min], [b.x, b.mean]);
        const hi = series.length;
        series.push({ label: `${name} max`, stroke: hexA(c, 0.3), width: 1, spanGaps: true },
                    { label: `${name} min`, stroke: hexA(c, 0.3), width: 1, spanGaps: true },
                    { label: `${name} mean (${members.length})`, stroke: c, width: 2, spanGaps: true });
        bandsOpt.push({ series: [hi, hi + 1], fill: hexA(c, 0.15) });
        labels.push(`${name} mean (${members.length})`);
      } else {
        tables.push([members[0].x, members[0].y]);
        series.push({ label: members[0].label, stroke: c, width: 1.5, spanGaps: true });
        labels.push(members[0].label);
      }
    }
    const all = tables.flatMap(([, y]) => y).filter(Number.isFinite);
    const xs = tables.flatMap(([x]) => x).filter(Number.isFinite);
    const logY = wantsLog(all);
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
      axes: [{ label: this.spec.xLabel, size: 40, values: (_u, splits) => splits.map(tick) },
             { label: this.spec.yLabel, size: 60, values: (_u, splits) => splits.map(tick) }],
      cursor: { drag: { x: true, y: false } },
      legend: { live: true },
    };
    this.plot = new uPlot(opts, data, this.root);
    // The band edges stay out of the legend (their mean's row reads for the group).
    const rows = this.root.querySelectorAll<HTMLElement>(".u-legend .u-series");
    for (const b of bandsOpt) for (const i of b.series) if (rows[i]) rows[i].style.display = "none";
  }
}
