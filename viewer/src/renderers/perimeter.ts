// env "perimeter" (docs/perimeter.md#replays): the protected region, both spawn discs,
// defenders (team 0) and attackers (team 1) coloured by alive state, interdictions
// (a line defender -> attacker and a ring, shown for a second).
import { Replay, extentXY, valueAt } from "../data";
import { circle, drawAgents, drawTrails, num, pair, recentEvents } from "./common";
import { registerRenderer, toScreen } from "./index";

registerRenderer("perimeter", (r: Replay) => {
  const s = r.scene;
  const region = num(s.region_radius_m, 0);
  const dc = pair(s.defender_spawn_center, [0, 0]), dr = num(s.defender_spawn_radius_m, 0);
  const ac = pair(s.attacker_spawn_center, [0, 0]), ar = num(s.attacker_spawn_radius_m, 0);
  const defenders = r.agents.filter((a) => a.kind === "defender").length;
  const keep = Math.max(1, Math.round(1 / Math.max(r.dt, 1e-3)));
  return {
    extent() {
      const [x0, x1, y0, y1] = extentXY(r);
      return [Math.min(x0, -region, dc[0] - dr, ac[0] - ar), Math.max(x1, region, dc[0] + dr, ac[0] + ar),
              Math.min(y0, -region, dc[1] - dr, ac[1] - ar), Math.max(y1, region, dc[1] + dr, ac[1] + ar)];
    },
    draw(ctx, view, frame, opts) {
      ctx.fillStyle = "rgba(44,160,44,0.12)";
      ctx.strokeStyle = "#2ca02c";
      ctx.lineWidth = 2;
      circle(ctx, view, 0, 0, region); ctx.fill(); ctx.stroke();
      ctx.setLineDash([5, 4]);
      ctx.lineWidth = 1;
      ctx.strokeStyle = "#1f77b4"; circle(ctx, view, dc[0], dc[1], dr); ctx.stroke();
      ctx.strokeStyle = "#d62728"; circle(ctx, view, ac[0], ac[1], ar); ctx.stroke();
      ctx.setLineDash([]);
      drawTrails(ctx, r, view, frame, opts);
      for (const { e } of recentEvents(r, frame, keep)) {
        if (e.type !== "interdiction") continue;
        const d = valueAt(r, "position", frame, num(e.defender, 0));
        const a = valueAt(r, "position", frame, defenders + num(e.attacker, 0));
        if (!d || !a) continue;
        const [x0, y0] = toScreen(view, d[0], d[1]), [x1, y1] = toScreen(view, a[0], a[1]);
        ctx.strokeStyle = "#ff7f0e"; ctx.lineWidth = 2;
        ctx.beginPath(); ctx.moveTo(x0, y0); ctx.lineTo(x1, y1); ctx.stroke();
        ctx.beginPath(); ctx.arc(x1, y1, 9, 0, 2 * Math.PI); ctx.stroke();
      }
      drawAgents(ctx, r, view, frame);
    },
    caption(frame) {
      let alive = 0;
      for (let i = defenders; i < r.agents.length; i++) { const v = valueAt(r, "alive", frame, i); if (!v || v[0] > 0.5) alive++; }
      const hits = recentEvents(r, frame, 1).filter((x) => x.e.type === "interdiction").length;
      return `attackers alive ${alive}/${r.agents.length - defenders}` + (hits ? ` · ${hits} interdiction(s)` : "");
    },
  };
});
