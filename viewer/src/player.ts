// The replay player: one canvas, the env's renderer (renderers/), and the controls
// play/pause, speed, scrub bar, step, follow an agent, trails, click an agent to select it
// (its radio links where the replay has them). Time advances with the
// replay's `t`, so playback at 1× is real time whatever the frame spacing.
import { Replay, valueAt } from "./data";
import { DrawOptions, Renderer, View, rendererFor, toScreen } from "./renderers/index";
import "./renderers/perimeter";
import "./renderers/formation";
import "./renderers/topdown";
import { ENVS_3D, View3D, makeView3D, webglAvailable } from "./renderers/three3d";

function el<K extends keyof HTMLElementTagNameMap>(tag: K, attrs: Record<string, string> = {}, text = ""): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}

export class Player {
  readonly replay: Replay;
  readonly renderer: Renderer;
  readonly canvas: HTMLCanvasElement;
  readonly root: HTMLElement;
  frame = 0;
  playing = false;
  speed = 1;
  view: View;
  opts: DrawOptions = { trails: true, trailFrames: 40, follow: -1, selected: -1 };
  /** The 3D view (fly, dogfight) when WebGL works; `mode` says which one is shown. */
  view3d: View3D | null = null;
  mode: "2d" | "3d" = "2d";
  /** Frames drawn since load (the benchmark reads it). */
  drawCount = 0;
  private time = 0; // replay seconds at the current position
  private last = 0; // performance.now() of the previous animation step
  private fit: View;
  private scrub: HTMLInputElement;
  private label: HTMLElement;
  private caption: HTMLElement;
  private playButton: HTMLButtonElement;

  constructor(container: HTMLElement, replay: Replay, width = 720, height = 480) {
    this.replay = replay;
    this.renderer = rendererFor(replay);
    this.root = el("div", { class: "cs-player" });
    this.root.dataset.env = replay.env;
    const bar = el("div", { class: "cs-controls" });
    this.playButton = el("button", { class: "cs-play", type: "button" }, "▶ play");
    const back = el("button", { class: "cs-step-back", type: "button", title: "previous frame" }, "◀|");
    const fwd = el("button", { class: "cs-step", type: "button", title: "next frame" }, "|▶");
    const speed = el("select", { class: "cs-speed", title: "playback speed" });
    for (const s of [0.25, 0.5, 1, 2, 4, 8, 16]) {
      const o = el("option", { value: String(s) }, `${s}×`);
      if (s === 1) o.selected = true;
      speed.append(o);
    }
    this.scrub = el("input", { class: "cs-scrub", type: "range", min: "0", max: String(Math.max(0, replay.count - 1)), value: "0", step: "1" });
    this.label = el("span", { class: "cs-frame" });
    const follow = el("select", { class: "cs-follow", title: "follow an agent" });
    follow.append(el("option", { value: "-1" }, "follow: none"));
    replay.agents.slice(0, 2000).forEach((a, i) => follow.append(el("option", { value: String(i) }, `${a.kind} ${a.id}`)));
    const trails = el("label", { class: "cs-trails-label" });
    const trailsBox = el("input", { class: "cs-trails", type: "checkbox" });
    trailsBox.checked = this.opts.trails;
    trails.append(trailsBox, document.createTextNode(" trails"));
    bar.append(this.playButton, back, fwd, speed, this.scrub, this.label, follow, trails);
    this.canvas = el("canvas", { class: "cs-canvas" });
    const dpr = 1; // pixel tests read canvas pixels 1:1
    this.canvas.width = width * dpr;
    this.canvas.height = height * dpr;
    this.caption = el("div", { class: "cs-caption" });
    this.root.append(bar, this.canvas, this.caption);
    if (ENVS_3D.has(replay.env)) {
      if (webglAvailable()) {
        try {
          this.view3d = makeView3D(replay, width, height);
          this.canvas.after(this.view3d.canvas);
          this.mode = "3d";
          const pick = el("select", { class: "cs-view", title: "3D (drag to orbit, wheel to zoom) or 2D top-down" });
          pick.append(el("option", { value: "3d" }, "3D"), el("option", { value: "2d" }, "2D top-down"));
          pick.onchange = () => this.setMode(pick.value as "2d" | "3d");
          bar.append(pick);
        } catch (e) {
          this.caption.before(el("p", { class: "cs-note" }, `3D view unavailable (${(e as Error).message}); showing the 2D top-down view`));
        }
      } else {
        this.caption.before(el("p", { class: "cs-note" }, "no WebGL in this browser: showing the 2D top-down view"));
      }
    }
    this.canvas.style.display = this.mode === "3d" ? "none" : "";
    container.append(this.root);

    const [x0, x1, y0, y1] = this.renderer.extent();
    const margin = 0.05;
    const scale = Math.min(width / ((x1 - x0) * (1 + 2 * margin) || 1), height / ((y1 - y0) * (1 + 2 * margin) || 1));
    this.fit = { scale, cx: (x0 + x1) / 2, cy: (y0 + y1) / 2, width, height };
    this.view = { ...this.fit };

    this.playButton.onclick = () => this.toggle();
    back.onclick = () => { this.pause(); this.setFrame(this.frame - 1); };
    fwd.onclick = () => { this.pause(); this.setFrame(this.frame + 1); };
    speed.onchange = () => { this.speed = Number(speed.value); };
    this.scrub.oninput = () => { this.pause(); this.setFrame(Number(this.scrub.value)); };
    follow.onchange = () => { this.opts.follow = Number(follow.value); this.opts.selected = this.opts.follow; this.draw(); };
    trailsBox.onchange = () => { this.opts.trails = trailsBox.checked; this.draw(); };
    this.canvas.addEventListener("wheel", (ev) => {
      ev.preventDefault();
      this.view.scale *= ev.deltaY < 0 ? 1.15 : 1 / 1.15;
      this.draw();
    }, { passive: false });
    this.canvas.ondblclick = () => { this.view = { ...this.fit }; this.draw(); };
    this.canvas.addEventListener("click", (ev) => {
      const box = this.canvas.getBoundingClientRect();
      this.select(this.agentAt((ev.clientX - box.left) * this.canvas.width / box.width, (ev.clientY - box.top) * this.canvas.height / box.height));
    });
    this.setFrame(0);
  }

  /** Shows the 3D or the 2D view (fly, dogfight). */
  setMode(mode: "2d" | "3d") {
    if (mode === "3d" && !this.view3d) return;
    this.mode = mode;
    this.canvas.style.display = mode === "2d" ? "" : "none";
    if (this.view3d) this.view3d.canvas.style.display = mode === "3d" ? "" : "none";
    this.draw();
  }

  toggle() { if (this.playing) this.pause(); else this.play(); }
  play() {
    if (this.frame >= this.replay.count - 1) this.setFrame(0);
    this.playing = true;
    this.playButton.textContent = "❚❚ pause";
    this.last = performance.now();
    requestAnimationFrame((t) => this.tick(t));
  }
  pause() { this.playing = false; this.playButton.textContent = "▶ play"; }

  private tick(now: number) {
    if (!this.playing) return;
    const dtReal = Math.min(0.25, Math.max(0, (now - this.last) / 1000));
    this.last = now;
    this.time += dtReal * this.speed;
    const t = this.replay.t;
    let f = this.frame;
    while (f + 1 < this.replay.count && t[f + 1] - t[0] <= this.time) f++;
    if (f >= this.replay.count - 1) {
      this.showFrame(this.replay.count - 1);
      this.pause();
      return;
    }
    // Always redraw (speed tests and smooth follow), even when the frame did not change.
    this.showFrame(f);
    requestAnimationFrame((ts) => this.tick(ts));
  }

  /** Jumps to frame f (clamped) and draws it. */
  setFrame(f: number) {
    const frame = Math.max(0, Math.min(this.replay.count - 1, Math.round(f)));
    this.time = this.replay.count ? this.replay.t[frame] - this.replay.t[0] : 0;
    this.showFrame(frame);
  }

  private showFrame(frame: number) {
    this.frame = frame;
    this.scrub.value = String(frame);
    const t = this.replay.count ? this.replay.t[frame] : 0;
    this.label.textContent = `frame ${frame}/${Math.max(0, this.replay.count - 1)} · t ${t.toFixed(2)} s`;
    this.draw();
  }

  /** Selects agent i (-1: none): ringed, and its links drawn by renderers that have them. */
  select(i: number) { this.opts.selected = i; this.draw(); }
  /** The agent drawn nearest canvas px (x, y), within 12 px; -1 if none. */
  agentAt(x: number, y: number): number {
    let best = -1, bestD = 12;
    for (let i = 0; i < this.replay.agents.length; i++) {
      const s = this.agentScreen(i);
      const d = s ? Math.hypot(s[0] - x, s[1] - y) : Infinity;
      if (d <= bestD) { best = i; bestD = d; }
    }
    return best;
  }

  /** World (x, y) -> canvas px under the current view (tests compare pixels with it). */
  worldToScreen(x: number, y: number): [number, number] { return toScreen(this.view, x, y); }
  /** Canvas px of agent i at the current frame. */
  agentScreen(i: number): [number, number] | null {
    const p = valueAt(this.replay, "position", this.frame, i);
    return p ? this.worldToScreen(p[0], p[1]) : null;
  }

  draw() {
    if (this.replay.count === 0) return;
    if (this.mode === "3d" && this.view3d) {
      this.view3d.draw(this.frame, this.opts);
      this.caption.textContent = this.renderer.caption(this.frame, this.opts);
      this.drawCount++;
      return;
    }
    const ctx = this.canvas.getContext("2d");
    if (!ctx) return;
    if (this.opts.follow >= 0) {
      const p = valueAt(this.replay, "position", this.frame, this.opts.follow);
      if (p) { this.view.cx = p[0]; this.view.cy = p[1]; }
    }
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = "#ffffff";
    ctx.fillRect(0, 0, this.canvas.width, this.canvas.height);
    this.renderer.draw(ctx, this.view, this.frame, this.opts);
    if (this.opts.selected >= 0) {
      const s = this.agentScreen(this.opts.selected);
      if (s) { ctx.strokeStyle = "#000"; ctx.lineWidth = 1.5; ctx.beginPath(); ctx.arc(s[0], s[1], 10, 0, 2 * Math.PI); ctx.stroke(); }
    }
    this.caption.textContent = this.renderer.caption(this.frame, this.opts);
    this.drawCount++;
  }
}
