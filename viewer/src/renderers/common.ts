// Drawing helpers the renderers share.
import { Replay, valueAt } from "../data";
import { DEAD_COLOR, DrawOptions, TEAM_COLORS, View, toScreen } from "./index";

export function isAlive(r: Replay, frame: number, agent: number): boolean {
  const a = valueAt(r, "alive", frame, agent);
  return !a || a[0] > 0.5;
}

/** Trails: the last opts.trailFrames positions of every agent, one path per team. */
export function drawTrails(ctx: CanvasRenderingContext2D, r: Replay, view: View, frame: number, opts: DrawOptions) {
  const pos = r.channels.get("position");
  if (!opts.trails || !pos) return;
  const n = r.agents.length, d = pos.dim;
  const from = Math.max(0, frame - opts.trailFrames);
  const teams = new Map<number, number[]>();
  r.agents.forEach((a, i) => { if (!teams.has(a.team)) teams.set(a.team, []); teams.get(a.team)!.push(i); });
  ctx.lineWidth = 1;
  for (const [team, agents] of teams) {
    ctx.strokeStyle = TEAM_COLORS[team % TEAM_COLORS.length];
    ctx.globalAlpha = 0.35;
    ctx.beginPath();
    for (const i of agents) {
      for (let f = from; f <= frame; f++) {
        const o = (f * n + i) * d;
        const [sx, sy] = toScreen(view, pos.data[o], pos.data[o + 1]);
        if (f === from) ctx.moveTo(sx, sy); else ctx.lineTo(sx, sy);
      }
    }
    ctx.stroke();
  }
  ctx.globalAlpha = 1;
}

/**
 * Agents as filled discs, team-coloured (grey when dead), batched into one path per colour
 * so 2000 agents draw in a few milliseconds. Radius: the agent's own, at least minPx.
 */
export function drawAgents(ctx: CanvasRenderingContext2D, r: Replay, view: View, frame: number, minPx = 3) {
  const pos = r.channels.get("position");
  if (!pos) return;
  const n = r.agents.length, d = pos.dim;
  const groups = new Map<string, number[]>();
  for (let i = 0; i < n; i++) {
    const c = isAlive(r, frame, i) ? TEAM_COLORS[r.agents[i].team % TEAM_COLORS.length] : DEAD_COLOR;
    if (!groups.has(c)) groups.set(c, []);
    groups.get(c)!.push(i);
  }
  for (const [color, agents] of groups) {
    ctx.fillStyle = color;
    ctx.beginPath();
    for (const i of agents) {
      const o = (frame * n + i) * d;
      const [sx, sy] = toScreen(view, pos.data[o], pos.data[o + 1]);
      const rad = Math.max(minPx, r.agents[i].radius * view.scale);
      ctx.moveTo(sx + rad, sy);
      ctx.arc(sx, sy, rad, 0, 2 * Math.PI);
    }
    ctx.fill();
  }
}

export function circle(ctx: CanvasRenderingContext2D, view: View, x: number, y: number, radius: number) {
  const [sx, sy] = toScreen(view, x, y);
  ctx.beginPath();
  ctx.arc(sx, sy, Math.max(1, radius * view.scale), 0, 2 * Math.PI);
}

/** Events of frames (frame - keep, frame], newest last. */
export function recentEvents(r: Replay, frame: number, keep: number): { frame: number; e: Record<string, unknown> }[] {
  const out: { frame: number; e: Record<string, unknown> }[] = [];
  for (let f = Math.max(0, frame - keep + 1); f <= frame && f < r.events.length; f++) {
    for (const e of r.events[f] ?? []) out.push({ frame: f, e: e as Record<string, unknown> });
  }
  return out;
}

export function num(v: unknown, dflt: number): number {
  return typeof v === "number" && Number.isFinite(v) ? v : dflt;
}
export function pair(v: unknown, dflt: [number, number]): [number, number] {
  return Array.isArray(v) && v.length >= 2 ? [num(v[0], dflt[0]), num(v[1], dflt[1])] : dflt;
}

/** Largest health value agent i ever has (a health bar's full length). */
const maxHealthCache = new WeakMap<Replay, number[]>();
export function maxHealth(r: Replay, i: number): number {
  let m = maxHealthCache.get(r);
  if (!m) {
    const h = r.channels.get("health");
    const n = r.agents.length;
    m = r.agents.map(() => 0);
    if (h) for (let f = 0; f < r.count; f++) for (let a = 0; a < n; a++) m[a] = Math.max(m[a], h.data[f * n + a]);
    maxHealthCache.set(r, m);
  }
  return m[i] || 1;
}
