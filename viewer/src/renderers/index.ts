// Renderer registry: one small file per env, each calling registerRenderer() at load.
// Adding the next env's renderer: copy perimeter.ts (2D canvas), change the env name and
// the drawing, and add one import line below. An env without its own renderer is drawn
// by the generic top-down renderer (topdown.ts).
import type { Replay } from "../data";

/** World (x, y) in metres -> canvas pixels; the player owns it (fit, zoom, follow). */
export interface View {
  scale: number; // px per metre
  cx: number; // world x at the canvas centre
  cy: number; // world y at the canvas centre
  width: number; // canvas px
  height: number;
}
export function toScreen(v: View, x: number, y: number): [number, number] {
  return [v.width / 2 + (x - v.cx) * v.scale, v.height / 2 - (y - v.cy) * v.scale];
}

export interface DrawOptions {
  trails: boolean;
  trailFrames: number;
  follow: number; // agent index, -1 = none
  selected: number; // agent index whose details/links are drawn, -1 = none
}

export interface Renderer {
  /** World extent to fit at start: [x0, x1, y0, y1] in metres. */
  extent(): [number, number, number, number];
  /** Draws frame `frame` onto the 2D context. */
  draw(ctx: CanvasRenderingContext2D, view: View, frame: number, opts: DrawOptions): void;
  /** One line of text describing the frame (events, health, the selected agent, ...). */
  caption(frame: number, opts?: DrawOptions): string;
}
export type RendererFactory = (replay: Replay) => Renderer;

const registry = new Map<string, RendererFactory>();
let fallback: RendererFactory | undefined;

export function registerRenderer(env: string, factory: RendererFactory): void {
  registry.set(env, factory);
}
export function registerFallback(factory: RendererFactory): void {
  fallback = factory;
}
export function rendererFor(replay: Replay): Renderer {
  const f = registry.get(replay.env) ?? fallback;
  if (!f) throw new Error(`no renderer for env ${replay.env}`);
  return f(replay);
}
export function registeredEnvs(): string[] {
  return [...registry.keys()];
}

export const TEAM_COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"];
export const DEAD_COLOR = "#9a9a9a";
