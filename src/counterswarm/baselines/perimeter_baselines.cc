#include "counterswarm/baselines/perimeter_baselines.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

#include "counterswarm/baselines/assignment.h"
#include "counterswarm/baselines/intercept.h"

namespace counterswarm::baselines {

namespace {

// Unit action towards (tx, ty) from defender i; shorter than 1 when the target is closer
// than one step, so the defender lands on it instead of overshooting.
void Toward(const PerimeterArena& arena, int i, double tx, double ty, float* actions) {
  const double dx = tx - arena.defender_x()[i], dy = ty - arena.defender_y()[i];
  const double d = std::sqrt(dx * dx + dy * dy);
  const double step = arena.config().StepLength();
  if (d <= 0.0) {
    actions[2 * i] = actions[2 * i + 1] = 0.f;
    return;
  }
  const double s = 1.0 / std::max(d, step);
  actions[2 * i] = static_cast<float>(dx * s);
  actions[2 * i + 1] = static_cast<float>(dy * s);
}

}  // namespace

void RandomDefenders(const PerimeterArena& arena, Rng& rng, float* actions) {
  for (int i = 0; i < 2 * arena.num_defenders(); ++i) {
    actions[i] = static_cast<float>(rng.Uniform(-1.0, 1.0));
  }
}

void GreedyDefenders(const PerimeterArena& arena, float* actions) {
  // Closest-first matching: repeatedly take the globally closest (defender, attacker) pair
  // with both still free (ties by defender, then attacker index). Computed lazily with a
  // heap holding each free defender's best free attacker — the same matching as sorting
  // all D·A pairs, in O(D·A) for the first scan plus O(A) per conflict.
  const int D = arena.num_defenders(), A = arena.num_attackers();
  const auto ax = arena.attacker_x(), ay = arena.attacker_y();
  const auto alive = arena.attacker_alive();
  std::vector<uint8_t> taken(A, 0);
  std::vector<int> target(D, -1), nearest(D, -1);
  struct Entry {
    float d2;
    int i, j;
    bool operator>(const Entry& o) const {
      if (d2 != o.d2) return d2 > o.d2;
      if (i != o.i) return i > o.i;
      return j > o.j;
    }
  };
  // Best free attacker of defender i by (d2, j); -1 if none.
  auto best_free = [&](int i, float* out_d2) {
    const float x = arena.defender_x()[i], y = arena.defender_y()[i];
    int best = -1;
    float bd = INFINITY;
    for (int j = 0; j < A; ++j) {
      if (!alive[j] || taken[j]) continue;
      const float dx = ax[j] - x, dy = ay[j] - y;
      const float d2 = dx * dx + dy * dy;
      if (d2 < bd) {
        bd = d2;
        best = j;
      }
    }
    *out_d2 = bd;
    return best;
  };
  std::vector<Entry> heap;
  heap.reserve(D);
  for (int i = 0; i < D; ++i) {
    float d2;
    const int j = best_free(i, &d2);
    nearest[i] = j;  // nothing is taken yet: this is i's nearest live attacker
    if (j >= 0) heap.push_back({d2, i, j});
  }
  std::make_heap(heap.begin(), heap.end(), std::greater<>());
  int free_attackers = arena.num_alive_attackers();
  while (!heap.empty() && free_attackers > 0) {
    std::pop_heap(heap.begin(), heap.end(), std::greater<>());
    const Entry e = heap.back();
    heap.pop_back();
    if (taken[e.j]) {  // stale: find this defender's next best free attacker
      float d2;
      const int j = best_free(e.i, &d2);
      if (j >= 0) {
        heap.push_back({d2, e.i, j});
        std::push_heap(heap.begin(), heap.end(), std::greater<>());
      }
      continue;
    }
    target[e.i] = e.j;
    taken[e.j] = 1;
    --free_attackers;
  }
  for (int i = 0; i < D; ++i) {
    const int j = target[i] >= 0 ? target[i] : nearest[i];  // spares back up on their nearest
    if (j < 0) {
      actions[2 * i] = actions[2 * i + 1] = 0.f;
    } else {
      Toward(arena, i, ax[j], ay[j], actions);
    }
  }
}

void HungarianDefenders(const PerimeterArena& arena, float* actions) {
  const int D = arena.num_defenders(), A = arena.num_attackers();
  const auto ax = arena.attacker_x(), ay = arena.attacker_y();
  const auto avx = arena.attacker_vx(), avy = arena.attacker_vy();
  const auto alive = arena.attacker_alive();
  const double speed = arena.config().max_speed_mps;
  std::vector<int> live;
  for (int j = 0; j < A; ++j)
    if (alive[j]) live.push_back(j);
  const int L = static_cast<int>(live.size());
  if (L == 0) {
    std::fill(actions, actions + 2 * D, 0.f);
    return;
  }
  // Cost = interception time. Pairs that cannot meet before the attacker is in the region
  // (target escaping, or the interception point inside the region) cost a large constant
  // plus the time / distance, so they are used only when nothing else is left.
  constexpr double kInfeasible = 1e6;
  const double R = arena.config().RegionRadius();
  std::vector<double> cost(static_cast<size_t>(D) * L);
  std::vector<Intercept> plan(static_cast<size_t>(D) * L);
  for (int i = 0; i < D; ++i) {
    const double px = arena.defender_x()[i], py = arena.defender_y()[i];
    for (int k = 0; k < L; ++k) {
      const int j = live[k];
      const Intercept c = SolveIntercept(px, py, speed, ax[j], ay[j], avx[j], avy[j]);
      plan[static_cast<size_t>(i) * L + k] = c;
      const bool in_time = c.feasible && c.x * c.x + c.y * c.y > R * R;
      cost[static_cast<size_t>(i) * L + k] =
          in_time ? c.t_s
                  : kInfeasible + (c.feasible ? c.t_s : std::hypot(ax[j] - px, ay[j] - py));
    }
  }
  AssignmentSolver solver;
  std::vector<int> row_to_col(D, -1);
  solver.Solve(cost.data(), D, L, row_to_col.data());
  for (int i = 0; i < D; ++i) {
    int k = row_to_col[i];
    if (k < 0) {  // spare defender: back up on the attacker it can intercept soonest
      double best = INFINITY;
      for (int kk = 0; kk < L; ++kk) {
        const double c = cost[static_cast<size_t>(i) * L + kk];
        if (c < best) {
          best = c;
          k = kk;
        }
      }
    }
    const Intercept& c = plan[static_cast<size_t>(i) * L + k];
    const int j = live[k];
    if (c.feasible) {
      Toward(arena, i, c.x, c.y, actions);
    } else {
      Toward(arena, i, ax[j], ay[j], actions);
    }
  }
}

const std::vector<std::string>& BaselineNames() {
  static const std::vector<std::string> names = {"random", "greedy", "hungarian"};
  return names;
}

PerimeterPolicy MakeBaselinePolicy(const std::string& name, uint64_t seed) {
  if (name == "random") {
    auto rng = std::make_shared<Rng>(seed, 0x5eed);
    return [rng](const PerimeterArena& a, float* actions) { RandomDefenders(a, *rng, actions); };
  }
  if (name == "greedy") return GreedyDefenders;
  if (name == "hungarian") return HungarianDefenders;
  throw Error(fmt::format("unknown baseline '{}'; expected one of random, greedy, hungarian",
                          name));
}

EvalResult EvaluatePolicy(const PerimeterConfig& config, int episodes, uint64_t seed,
                          const PerimeterPolicy& policy) {
  ThrowUnless(episodes >= 1, "EvaluatePolicy: episodes must be >= 1, got {}", episodes);
  ThrowUnless(static_cast<bool>(policy), "EvaluatePolicy: policy must be callable");
  PerimeterArena arena(config);
  std::vector<float> actions(2 * static_cast<size_t>(arena.num_defenders()));
  EvalResult r;
  r.episodes = episodes;
  double sum = 0, sum2 = 0, wins = 0, losses = 0, inter = 0, len = 0;
  for (int k = 0; k < episodes; ++k) {
    Rng rng(seed, static_cast<uint64_t>(k));
    arena.Reset(rng);
    env::perimeter::StepResult s;
    while (!arena.done()) {
      std::fill(actions.begin(), actions.end(), 0.f);
      policy(arena, actions.data());
      s = arena.Step(actions);
    }
    const double tr = arena.episode_team_reward();
    sum += tr;
    sum2 += tr * tr;
    wins += s.win;
    losses += s.loss;
    inter += arena.episode_interdictions();
    len += arena.tick();
  }
  const double n = episodes;
  r.win_rate = wins / n;
  r.loss_rate = losses / n;
  r.mean_team_reward = sum / n;
  r.std_team_reward = std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n)));
  r.mean_interdictions = inter / n;
  r.mean_length = len / n;
  return r;
}

}  // namespace counterswarm::baselines
