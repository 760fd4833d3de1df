// Self-play league (docs/league.md): the tournament's win-rate matrix as a heat map (row
// player's score against the column player: (wins + draws / 2) / games), the Elo table and
// the succession table (each generation against its predecessor in its own arena).
import { RunData, SuccessionRow, Tournament } from "./data";

function el<K extends keyof HTMLElementTagNameMap>(tag: K, cls = "", text = ""): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text) e.textContent = text;
  return e;
}

/** Red (0) - white (0.5) - blue (1). */
export function heatColor(v: number): string {
  if (!Number.isFinite(v)) return "#eee";
  const t = Math.max(0, Math.min(1, v));
  const lerp = (a: number, b: number, f: number) => Math.round(a + (b - a) * f);
  return t < 0.5
    ? `rgb(${lerp(214, 255, t * 2)},${lerp(39, 255, t * 2)},${lerp(40, 255, t * 2)})`
    : `rgb(${lerp(255, 31, (t - 0.5) * 2)},${lerp(255, 119, (t - 0.5) * 2)},${lerp(255, 180, (t - 0.5) * 2)})`;
}

export function leagueSection(run: RunData, parent: HTMLElement) {
  const sec = el("section", "cs-league");
  sec.append(el("h3", "", "League"));
  parent.append(sec);
  const league = run.league ?? {};
  const pool = Array.isArray(league.pool) ? league.pool : [];
  sec.append(el("p", "cs-note", `${pool.length} generation(s) in the pool`));
  const t = run.tournament as Tournament | null;
  if (!t || !Array.isArray(t.players)) {
    sec.append(el("p", "cs-note", "no tournament yet (eval/tournament.json): run `counterswarm dogfight eval RUN_DIR`"));
    return;
  }
  const names = t.players.map((p) => p.name);
  const n = names.length;
  const ok = (m: unknown) => Array.isArray(m) && m.length === n && m.every((r) => Array.isArray(r) && r.length === n);
  if (!ok(t.wins) || !ok(t.losses) || !ok(t.draws)) {
    throw new Error(`eval/tournament.json: wins, losses and draws must be ${n} × ${n} matrices (one row and column per player)`);
  }
  // Elo table, best first, with each player's score against the field (both seats) and its
  // behaviour (the tactics metrics of docs/league.md).
  const fixed = (v: unknown, digits: number, unit = "") => (typeof v === "number" && Number.isFinite(v) ? v.toFixed(digits) + unit : "—");
  const elo = el("table", "cs-table cs-elo");
  elo.append(Object.assign(el("tr"), {
    innerHTML: "<th>player</th><th>Elo</th><th>95 %</th><th>score vs field</th><th>vs past</th><th>kills</th>" +
      "<th>from behind</th><th>kill range</th><th>evasive range</th><th>episode length</th>",
  }));
  const order = t.players.map((_, i) => i).sort((a, b) => t.players[b].elo - t.players[a].elo);
  for (const i of order) {
    const p = t.players[i];
    const tr = el("tr");
    tr.append(el("td", "", p.name), el("td", "cs-num", p.elo.toFixed(0)),
      el("td", "cs-num", p.elo_95 ? `${p.elo_95[0].toFixed(0)} … ${p.elo_95[1].toFixed(0)}` : "—"),
      el("td", "cs-num", fixed(p.score, 3)),
      el("td", "cs-num", typeof p.vs_past_win_rate === "number" ? `${(100 * p.vs_past_win_rate).toFixed(1)} %` : "—"),
      el("td", "cs-num", fixed(p.kills, 0)),
      el("td", "cs-num", typeof p.kills_from_behind === "number" ? `${(100 * p.kills_from_behind).toFixed(0)} %` : "—"),
      el("td", "cs-num", fixed(p.kill_separation_m, 1, " m")),
      el("td", "cs-num", fixed(p.evasive_range_m, 1, " m")),
      el("td", "cs-num", fixed(p.episode_length_ticks, 0)));
    tr.dataset.score = String(p.score);
    elo.append(tr);
  }
  sec.append(el("h4", "", "Elo (random = 0), score against the field over both seats, and behaviour"), elo);
  sec.append(el("p", "cs-note", "kills: its interdictions; from behind: the share made while the victim's heading " +
    "pointed away from it; kill range: the mean separation at them; evasive range: the mean separation at which it " +
    "starts to evade (— when it never retreats); episode length in ticks (docs/league.md)."));
  // Heat map.
  const heat = el("table", "cs-heatmap");
  const head = el("tr");
  head.append(el("th", "", "row vs column"));
  for (const c of names) head.append(el("th", "", c));
  heat.append(head);
  for (let i = 0; i < n; i++) {
    const tr = el("tr");
    tr.append(el("th", "", names[i]));
    for (let j = 0; j < n; j++) {
      const games = t.wins[i][j] + t.losses[i][j] + t.draws[i][j];
      const score = games ? (t.wins[i][j] + 0.5 * t.draws[i][j]) / games : NaN;
      const td = el("td", "cs-heat", i === j || !games ? "" : score.toFixed(2));
      td.style.background = i === j ? "#fff" : heatColor(score);
      td.title = `${names[i]} vs ${names[j]}: ${t.wins[i][j]} wins, ${t.losses[i][j]} losses, ${t.draws[i][j]} draws`;
      td.dataset.score = String(score);
      tr.append(td);
    }
    heat.append(tr);
  }
  sec.append(el("h4", "", "Tournament: score of the row player against the column player"), heat);
  if (t.succession !== undefined) successionTable(t.succession, sec);
}

const SUCCESSION_NUMBERS = ["generation", "episodes_per_seat", "wins", "losses", "draws", "interdictions",
  "score", "vs_predecessor_win_rate", "vs_past_win_rate"] as const;

/** One row per generation n ≥ 2: its score against generation n − 1 over both seats, with
 *  the score's standard error, and its training-rule win rates, all in table row n's arena. */
function successionTable(rows: unknown, sec: HTMLElement) {
  if (!Array.isArray(rows)) throw new Error("eval/tournament.json: succession must be an array of rows (one per generation from 2 on)");
  const table = el("table", "cs-table cs-succession");
  table.append(Object.assign(el("tr"), {
    innerHTML: "<th>generation</th><th>vs</th><th>score</th><th>± s.e.</th><th>wins / losses / draws</th>" +
      "<th>vs predecessor, trainee seat</th><th>vs past, own arena</th>",
  }));
  rows.forEach((r: SuccessionRow, i) => {
    for (const k of SUCCESSION_NUMBERS) {
      if (typeof r?.[k] !== "number" || !Number.isFinite(r[k])) {
        throw new Error(`eval/tournament.json: succession[${i}].${k} must be a number, got ${JSON.stringify(r?.[k])}`);
      }
    }
    const games = r.wins + r.losses + r.draws;
    // A score's standard error over `games` episodes, each worth 1, ½ or 0.
    const mean2 = games ? (r.wins + 0.25 * r.draws) / games : NaN;
    const se = games > 1 ? Math.sqrt(Math.max(0, mean2 - r.score * r.score) / (games - 1)) : NaN;
    const tr = el("tr");
    tr.dataset.score = String(r.score);
    tr.append(el("td", "", String(r.player)), el("td", "", String(r.predecessor)),
      el("td", "cs-num", r.score.toFixed(3)), el("td", "cs-num", Number.isFinite(se) ? se.toFixed(3) : "—"),
      el("td", "cs-num", `${r.wins} / ${r.losses} / ${r.draws}`),
      el("td", "cs-num", `${(100 * r.vs_predecessor_win_rate).toFixed(1)} %`),
      el("td", "cs-num", `${(100 * r.vs_past_win_rate).toFixed(1)} %`));
    table.append(tr);
  });
  sec.append(el("h4", "", "Succession: each generation against its predecessor, in its own arena"), table);
}
