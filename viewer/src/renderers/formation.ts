// env "formation" (docs/formation.md): agents in the plane (z = 0), the least-squares line
// through them at this round, and the round's radio summary (links events).
import { Replay, extentXY } from "../data";
import { drawAgents, drawTrails, num, recentEvents } from "./common";
import { registerRenderer, toScreen } from "./index";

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
    drawAgents(ctx, r, view, frame, 3);
  },
  caption(frame) {
    const links = recentEvents(r, frame, 1).find((x) => x.e.type === "links");
    return links ? `round ${num(links.e.round, frame)} · ${num(links.e.count, 0)} messages · mean in-degree ${num(links.e.mean_in_degree, 0).toFixed(2)}` : `round ${frame}`;
  },
}));
