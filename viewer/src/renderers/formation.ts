// env "formation" (docs/formation.md): agents in the plane (z = 0), the least-squares line
// through them at this round, the round's radio summary (links events) and, when the
// replay records who heard whom (`formation run --links`), the selected agent's links:
// a line to every agent it heard this round.
import { Replay, extentXY, heardBy, valueAt } from "../data";
import { drawAgents, drawTrails, num, recentEvents } from "./common";
import { registerRenderer, toScreen } from "./index";

export const LINK_COLOR = "#ff7f0e";

registerRenderer("formation", (r: Replay) => ({
  extent: () => extentXY(r),
  draw(ctx, view, frame, opts) {
    drawTrails(ctx, r, view, frame, opts);
    const pos = r.channels.get("position");
    if (pos && r.agents.length >= 2) {
      const n = r.agents.length, d = pos.dim;
      let mx = 0, my = 0;
      for (let i = 0; i < n; i++) { mx += pos.data[(frame * n + i) * d]; my += pos.data[(frame * n + i) * d + 1]; }
      mx /= n; my /= n;
      let sxx = 0, sxy = 0, syy = 0;
      for (let i = 0; i < n; i++) {
        const dx = pos.data[(frame * n + i) * d] - mx, dy = pos.data[(frame * n + i) * d + 1] - my;
        sxx += dx * dx; sxy += dx * dy; syy += dy * dy;
      }
      const ang = 0.5 * Math.atan2(2 * sxy, sxx - syy); // principal axis (orthogonal fit)
      const L = 2 * Math.max(view.width, view.height) / view.scale;
      const [x0, y0] = toScreen(view, mx - L * Math.cos(ang), my - L * Math.sin(ang));
      const [x1, y1] = toScreen(view, mx + L * Math.cos(ang), my + L * Math.sin(ang));
      ctx.strokeStyle = "rgba(0,0,0,0.35)"; ctx.setLineDash([6, 4]); ctx.lineWidth = 1;
      ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1, y1); ctx.stroke(); ctx.setLineDash([]);
    }
    const me = opts.selected >= 0 ? valueAt(r, "position", frame, opts.selected) : undefined;
    if (me && r.links) {
      const [sx, sy] = toScreen(view, me[0], me[1]);
      ctx.strokeStyle = LINK_COLOR; ctx.lineWidth = 1.5;
      ctx.beginPath();
      for (const j of heardBy(r, frame, opts.selected)) {
        const p = valueAt(r, "position", frame, j)!;
        const [x, y] = toScreen(view, p[0], p[1]);
        ctx.moveTo(sx, sy); ctx.lineTo(x, y);
      }
      ctx.stroke();
    }
    drawAgents(ctx, r, view, frame, 3);
  },
  caption(frame, opts) {
    const links = recentEvents(r, frame, 1).find((x) => x.e.type === "links");
    const text = links ? `round ${num(links.e.round, frame)} · ${num(links.e.count, 0)} messages · mean in-degree ${num(links.e.mean_in_degree, 0).toFixed(2)}` : `round ${frame}`;
    if (!opts || opts.selected < 0) return text;
    const who = `agent ${r.agents[opts.selected]?.id ?? opts.selected}`;
    return r.links ? `${text} · ${who} heard ${heardBy(r, frame, opts.selected).length}` : `${text} · ${who}: no links recorded (formation run --links records them)`;
  },
}));
