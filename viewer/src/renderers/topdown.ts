// Generic top-down 2D renderer: env "fly" and "dogfight" (a first step before their 3D
// three.js renderers), and every env without a renderer of its own. Draws the scene's
// boxes and bounds, drones with their heading (from `orientation`), trails, the dogfight's
// cone of effect (scene cone_length_m / cone_radius_m, projected onto the ground plane),
// health bars (`health`) and crash / interdiction markers.
import { Replay, extentXY, valueAt, yawOf } from "../data";
import { drawAgents, drawTrails, isAlive, maxHealth, num, recentEvents } from "./common";
import { Renderer, TEAM_COLORS, registerFallback, registerRenderer, toScreen } from "./index";

function boxes(scene: Record<string, unknown>): [number[], number[]][] {
  const b = scene.boxes;
  if (!Array.isArray(b)) return [];
  return b.filter((x) => Array.isArray(x) && x.length === 2 && Array.isArray(x[0]) && Array.isArray(x[1])) as [number[], number[]][];
}

function topdown(r: Replay): Renderer {
  const scene = r.scene;
  const coneLen = num(scene.cone_length_m, 0), coneRad = num(scene.cone_radius_m, 0);
  const names = Array.isArray(scene.agent_names) ? (scene.agent_names as string[]) : [];
  // Fly replays put every drone in team 0: colour them by index instead.
  const oneTeam = r.agents.every((a) => a.team === r.agents[0]?.team);
  return {
    extent() {
      let [x0, x1, y0, y1] = extentXY(r);
      for (const [lo, hi] of boxes(scene)) {
        x0 = Math.min(x0, lo[0]); x1 = Math.max(x1, hi[0]); y0 = Math.min(y0, lo[1]); y1 = Math.max(y1, hi[1]);
      }
      const pad = Math.max(1, 0.1 * Math.max(x1 - x0, y1 - y0));
      return [x0 - pad, x1 + pad, y0 - pad, y1 + pad];
    },
    draw(ctx, view, frame, opts) {
      ctx.fillStyle = "rgba(120,120,120,0.35)"; ctx.strokeStyle = "#555"; ctx.lineWidth = 1;
      for (const [lo, hi] of boxes(scene)) {
        const [ax, ay] = toScreen(view, lo[0], hi[1]), [bx, by] = toScreen(view, hi[0], lo[1]);
        ctx.fillRect(ax, ay, bx - ax, by - ay); ctx.strokeRect(ax, ay, bx - ax, by - ay);
      }
      drawTrails(ctx, r, view, frame, opts);
      const n = r.agents.length;
      for (let i = 0; i < n; i++) {
        const p = valueAt(r, "position", frame, i);
        if (!p) continue;
        const q = valueAt(r, "orientation", frame, i);
        const yaw = q ? yawOf(q[0], q[1], q[2], q[3]) : NaN;
        const [sx, sy] = toScreen(view, p[0], p[1]);
        const color = oneTeam && n > 1 ? TEAM_COLORS[i % TEAM_COLORS.length] : TEAM_COLORS[r.agents[i].team % TEAM_COLORS.length];
        if (coneLen > 0 && Number.isFinite(yaw) && isAlive(r, frame, i)) {
          const half = Math.atan2(coneRad, coneLen), L = coneLen * view.scale;
          ctx.fillStyle = color; ctx.globalAlpha = 0.15;
          ctx.beginPath(); ctx.moveTo(sx, sy);
          ctx.arc(sx, sy, L, -yaw - half, -yaw + half); ctx.closePath(); ctx.fill();
          ctx.globalAlpha = 1;
        }
        if (Number.isFinite(yaw)) {
          const L = Math.max(12, 3 * r.agents[i].radius * view.scale);
          ctx.strokeStyle = color; ctx.lineWidth = 2;
          ctx.beginPath(); ctx.moveTo(sx, sy); ctx.lineTo(sx + L * Math.cos(yaw), sy - L * Math.sin(yaw)); ctx.stroke();
        }
        const h = valueAt(r, "health", frame, i);
        if (h) {
          ctx.fillStyle = "#ddd"; ctx.fillRect(sx - 15, sy - 16, 30, 4);
          const hp = Math.max(0, Math.min(1, h[0] / maxHealth(r, i)));
          ctx.fillStyle = hp > 0.3 ? "#2ca02c" : "#d62728"; ctx.fillRect(sx - 15, sy - 16, 30 * hp, 4);
        }
      }
      if (oneTeam && n > 1) {
        // Per-drone colours: draw each drone on its own.
        for (let i = 0; i < n; i++) {
          const p = valueAt(r, "position", frame, i);
          if (!p) continue;
          const [sx, sy] = toScreen(view, p[0], p[1]);
          ctx.fillStyle = isAlive(r, frame, i) ? TEAM_COLORS[i % TEAM_COLORS.length] : "#9a9a9a";
          ctx.beginPath(); ctx.arc(sx, sy, Math.max(4, r.agents[i].radius * view.scale), 0, 2 * Math.PI); ctx.fill();
        }
      } else {
        drawAgents(ctx, r, view, frame, 4);
      }
      for (const { e } of recentEvents(r, frame, 25)) {
        const a = typeof e.agent === "number" ? valueAt(r, "position", frame, e.agent) : undefined;
        if (!a) continue;
        const [sx, sy] = toScreen(view, a[0], a[1]);
        ctx.strokeStyle = e.type === "crash" || e.type === "out_of_bounds" ? "#000" : "#ff7f0e"; ctx.lineWidth = 2;
        ctx.beginPath(); ctx.moveTo(sx - 7, sy - 7); ctx.lineTo(sx + 7, sy + 7); ctx.moveTo(sx + 7, sy - 7); ctx.lineTo(sx - 7, sy + 7); ctx.stroke();
      }
    },
    caption(frame) {
      const parts: string[] = [];
      for (let i = 0; i < Math.min(r.agents.length, 4); i++) {
        const p = valueAt(r, "position", frame, i);
        const h = valueAt(r, "health", frame, i);
        if (p) parts.push(`${names[i] ?? r.agents[i].kind + " " + i}: z ${p.length > 2 ? p[2].toFixed(1) : "-"} m${h ? ` hp ${h[0].toFixed(2)}` : ""}`);
      }
      const ev = recentEvents(r, frame, 1).map((x) => String(x.e.type));
      return parts.join(" · ") + (ev.length ? ` · ${ev.join(", ")}` : "");
    },
  };
}

registerRenderer("fly", topdown);
registerRenderer("dogfight", topdown);
registerFallback(topdown);
