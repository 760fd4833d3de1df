#include "counterswarm/env/perimeter/perimeter_arena.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <numbers>

#include "counterswarm/common/nearest_k.h"

namespace counterswarm::env::perimeter {

namespace {

// Below this many (defender × attacker) pairs, brute force beats building a grid.
constexpr int64_t kBrutePairs = 4096;

inline uint32_t FloatBits(float f) { return std::bit_cast<uint32_t>(f); }


}  // namespace

PerimeterSpec MakeSpec(const PerimeterConfig& config) {
  config.Validate();
  PerimeterSpec s;
  s.num_defenders = config.num_defenders;
  s.num_attackers = config.num_attackers;
  s.self_dim = 2;
  s.mate_dim = config.observation.mate_memory ? 3 : 2;
  s.foe_dim = 3;
  s.action_dim = 2;
  s.max_mates = config.num_defenders - 1;
  if (config.observation.max_mates > 0) s.max_mates = std::min(s.max_mates, config.observation.max_mates);
  s.max_foes = config.num_attackers;
  if (config.observation.max_foes > 0) s.max_foes = std::min(s.max_foes, config.observation.max_foes);
  return s;
}

PerimeterArena::PerimeterArena(const PerimeterConfig& config)
    : config_(config), spec_(MakeSpec(config)) {
  strategy_ = ParseAttackerStrategy(config_.attackers.strategy);
  const auto& obs = config_.observation;
  limited_sensing_ = obs.sensing_radius_m > 0 || obs.max_mates > 0 || obs.max_foes > 0;
  const int D = spec_.num_defenders, A = spec_.num_attackers;
  def_x_.assign(D, 0.f);
  def_y_.assign(D, 0.f);
  att_x_.assign(A, 0.f);
  att_y_.assign(A, 0.f);
  att_vx_.assign(A, 0.f);
  att_vy_.assign(A, 0.f);
  att_wp_x_.assign(A, 0.f);
  att_wp_y_.assign(A, 0.f);
  att_wp_reached_.assign(A, 0);
  att_alive_.assign(A, 0);
  reward_.assign(D, 0.f);
  def_used_.assign(D, 0);
  interdictions_.assign(std::min(D, A), Interdiction{});
  candidates_.reserve(4 * static_cast<size_t>(D + A));
  float interaction = static_cast<float>(config_.interdiction_radius_m);
  if (strategy_ == AttackerStrategy::kSwerve)
    interaction = std::max(interaction, static_cast<float>(config_.attackers.swerve_radius_m));
  def_grid_.Reserve(D, interaction);
  if (obs.sensing_radius_m > 0) {
    sense_def_.Reserve(D, static_cast<float>(obs.sensing_radius_m));
    sense_att_.Reserve(A, static_cast<float>(obs.sensing_radius_m));
  } else if (limited_sensing_) {
    // k-nearest without a radius: grids with a per-step cell size (expanding search).
    sense_def_.Reserve(D, 1.f);
    sense_att_.Reserve(A, 1.f);
  }
  near_key_.assign(std::max(D, A), 0);
  if (obs.radio_mates) {
    radio_ = std::make_unique<comms::RadioChannel>(config_.radio);
    const size_t L1 = static_cast<size_t>(config_.radio.latency_rounds) + 1;
    radio_pos_.assign(D, comms::Vec2::Zero());
    hist_x_.assign(L1 * D, 0.f);
    hist_y_.assign(L1 * D, 0.f);
    heard_.assign(static_cast<size_t>(D) * D, 0);
    known_x_.assign(static_cast<size_t>(D) * D, 0.f);
    known_y_.assign(static_cast<size_t>(D) * D, 0.f);
    known_tick_.assign(static_cast<size_t>(D) * D, -1);
  }
}

void PerimeterArena::RadioRound() {
  // One radio round per tick: every defender broadcasts its position; the channel decides
  // who hears whom (delivering, with latency L, what was sent L ticks ago).
  const int D = spec_.num_defenders;
  const int L = config_.radio.latency_rounds;
  const size_t slot = static_cast<size_t>(tick_ % (L + 1)) * D;
  for (int i = 0; i < D; ++i) {
    hist_x_[slot + i] = def_x_[i];
    hist_y_[slot + i] = def_y_[i];
    radio_pos_[i] = comms::Vec2(def_x_[i], def_y_[i]);
  }
  const comms::LinkSet& links = radio_->Step(radio_pos_, radio_rng_);
  std::fill(heard_.begin(), heard_.end(), 0);
  const int sent = tick_ - L;
  if (sent < 0) return;  // nothing delivered during the first L rounds
  const size_t sent_slot = static_cast<size_t>(sent % (L + 1)) * D;
  for (int j = 0; j < D; ++j) {
    for (const int32_t i : links.senders(j)) {
      if (i == j) continue;
      const size_t k = static_cast<size_t>(j) * D + i;
      heard_[k] = 1;
      known_x_[k] = hist_x_[sent_slot + i];
      known_y_[k] = hist_y_[sent_slot + i];
      known_tick_[k] = sent;
      ++episode_messages_;
    }
  }
}

void PerimeterArena::WriteRadioMates(int i, const PerimeterObsView& out, const uint8_t* row) const {
  // Teammates as known over the radio: heard this round (or, with memory, ever), at the
  // position their message carried. Brute force over D (the radio itself is O(D²) state).
  const int D = spec_.num_defenders, M = spec_.max_mates, md = spec_.mate_dim;
  const auto& oc = config_.observation;
  const float inv = static_cast<float>(1.0 / oc.scale_m);
  const float inv_age = static_cast<float>(1.0 / oc.age_scale_s);
  const float dt = static_cast<float>(config_.dt_s);
  const bool memory = oc.mate_memory;
  const float sx = def_x_[i], sy = def_y_[i];
  const float ox = oc.absolute ? 0.f : sx, oy = oc.absolute ? 0.f : sy;
  const float rs = static_cast<float>(oc.sensing_radius_m);
  const float rs2 = rs > 0.f ? rs * rs : INFINITY;
  const size_t base = static_cast<size_t>(i) * D;
  float* mates = out.mates.data() + static_cast<int64_t>(i) * M * md;
  float* mmask = out.mate_mask.data() + static_cast<int64_t>(i) * M;
  auto known = [&](int j) {
    return j != i && (memory ? known_tick_[base + j] >= 0 : heard_[base + j] != 0) &&
           (!row || row[j]);
  };
  auto write = [&](int s, int j) {
    mates[md * s] = (known_x_[base + j] - ox) * inv;
    mates[md * s + 1] = (known_y_[base + j] - oy) * inv;
    if (memory) mates[md * s + 2] = static_cast<float>(tick_ - known_tick_[base + j]) * dt * inv_age;
    mmask[s] = 1.f;
  };
  auto pad = [&](int s) {
    for (int d = 0; d < md; ++d) mates[md * s + d] = 0.f;
    mmask[s] = 0.f;
  };
  if (!limited_sensing_) {
    int s = 0;
    for (int j = 0; j < D; ++j) {
      if (j == i) continue;
      if (known(j)) {
        write(s, j);
      } else {
        pad(s);
      }
      ++s;
    }
    return;
  }
  uint64_t* keys = near_key_.data();
  int count = 0;
  for (int j = 0; j < D; ++j) {
    if (!known(j)) continue;
    const float dx = known_x_[base + j] - sx, dy = known_y_[base + j] - sy;
    const float d2 = dx * dx + dy * dy;
    if (d2 <= rs2) keys[count++] = NearKey(d2, j);
  }
  count = SelectNearest(keys, count, M);
  for (int s = 0; s < count; ++s) write(s, NearIndex(keys[s]));
  for (int s = count; s < M; ++s) pad(s);
}

void PerimeterArena::Reset(Rng& rng) {
  const int D = spec_.num_defenders, A = spec_.num_attackers;
  const double two_pi = 2.0 * std::numbers::pi;
  const double bearing = config_.attackers.random_bearing
                             ? rng.Uniform(0.0, two_pi)
                             : config_.attackers.bearing_deg * std::numbers::pi / 180.0;
  const double dist = config_.EffectiveSpawnDistance();
  const double cx = dist * std::cos(bearing), cy = dist * std::sin(bearing);
  att_spawn_x_ = static_cast<float>(cx);
  att_spawn_y_ = static_cast<float>(cy);
  // Uniform in a disc: r = R sqrt(u), angle uniform.
  const double rd = config_.SpawnRadius(D), ra = config_.SpawnRadius(A);
  for (int i = 0; i < D; ++i) {
    const double r = rd * std::sqrt(rng.Uniform()), a = rng.Uniform(0.0, two_pi);
    def_x_[i] = static_cast<float>(r * std::cos(a));
    def_y_[i] = static_cast<float>(r * std::sin(a));
  }
  for (int j = 0; j < A; ++j) {
    const double r = ra * std::sqrt(rng.Uniform()), a = rng.Uniform(0.0, two_pi);
    att_x_[j] = static_cast<float>(cx + r * std::cos(a));
    att_y_[j] = static_cast<float>(cy + r * std::sin(a));
    att_alive_[j] = 1;
    att_wp_reached_[j] = 0;
  }
  if (strategy_ == AttackerStrategy::kSpread) {
    const double half = 0.5 * config_.attackers.spread_angle_deg * std::numbers::pi / 180.0;
    const double wr = config_.attackers.spread_waypoint_factor * config_.RegionRadius();
    for (int j = 0; j < A; ++j) {
      const double phi = bearing + rng.Uniform(-half, half);
      att_wp_x_[j] = static_cast<float>(wr * std::cos(phi));
      att_wp_y_[j] = static_cast<float>(wr * std::sin(phi));
    }
  }
  num_alive_ = A;
  tick_ = 0;
  done_ = false;
  last_ = StepResult{};
  std::fill(reward_.begin(), reward_.end(), 0.f);
  episode_team_reward_ = 0.0;
  episode_interdictions_ = 0;
  UpdateAttackerVelocities();
  if (radio_) {
    // The radio's randomness comes from the reset stream only when a radio is used, so the
    // thesis set-up draws exactly the same spawns with or without this feature compiled in.
    radio_rng_.Seed(rng.NextU64());
    radio_->Reset();
    std::fill(known_tick_.begin(), known_tick_.end(), -1);
    episode_messages_ = 0;
    RadioRound();
  }
}

void PerimeterArena::SetDefender(int i, float x, float y) {
  CS_DEMAND(i >= 0 && i < spec_.num_defenders, "SetDefender: index out of range");
  def_x_[i] = x;
  def_y_[i] = y;
}

void PerimeterArena::SetAttacker(int j, float x, float y, bool alive) {
  CS_DEMAND(j >= 0 && j < spec_.num_attackers, "SetAttacker: index out of range");
  att_x_[j] = x;
  att_y_[j] = y;
  att_wp_reached_[j] = 1;  // scripted attackers head straight in, even under "spread"
  if (att_alive_[j] != static_cast<uint8_t>(alive)) num_alive_ += alive ? 1 : -1;
  att_alive_[j] = alive ? 1 : 0;
  UpdateAttackerVelocities();
}

void PerimeterArena::UpdateAttackerVelocities() {
  // The velocity each live attacker is about to fly (straight / spread), m/s; swerve keeps
  // last tick's velocity except at reset / scripted set-up, where straight-in is used.
  const float speed = static_cast<float>(config_.max_speed_mps);
  const int A = spec_.num_attackers;
  for (int j = 0; j < A; ++j) {
    float tx = 0.f, ty = 0.f;
    if (strategy_ == AttackerStrategy::kSpread && !att_wp_reached_[j]) {
      tx = att_wp_x_[j];
      ty = att_wp_y_[j];
    }
    const float dx = tx - att_x_[j], dy = ty - att_y_[j];
    const float d = std::sqrt(dx * dx + dy * dy);
    const float s = (att_alive_[j] && d > 0.f) ? speed / d : 0.f;
    att_vx_[j] = dx * s;
    att_vy_[j] = dy * s;
  }
}

void PerimeterArena::MoveAttackers() {
  const int A = spec_.num_attackers, D = spec_.num_defenders;
  const float step = static_cast<float>(config_.StepLength());
  const float inv_dt = static_cast<float>(1.0 / config_.dt_s);
  if (strategy_ == AttackerStrategy::kSwerve) {
    const float rs = static_cast<float>(config_.attackers.swerve_radius_m);
    const float rs2 = rs * rs, gain = static_cast<float>(config_.attackers.swerve_gain);
    const bool use_grid = static_cast<int64_t>(D) * num_alive_ > kBrutePairs;
    if (use_grid) def_grid_.Build(def_x_.data(), def_y_.data(), nullptr, D);
    for (int j = 0; j < A; ++j) {
      if (!att_alive_[j]) continue;
      const float ax = att_x_[j], ay = att_y_[j];
      // Nearest defender within the swerve radius.
      float best = rs2;
      int nearest = -1;
      auto consider = [&](int i) {
        const float dx = ax - def_x_[i], dy = ay - def_y_[i];
        const float d2 = dx * dx + dy * dy;
        if (d2 < best || (d2 == best && nearest >= 0 && i < nearest)) {  // ties: lower index
          best = d2;
          nearest = i;
        }
      };
      if (use_grid) {
        def_grid_.ForEachCandidate(ax, ay, rs, [&](int i, float, float) { consider(i); });
      } else {
        for (int i = 0; i < D; ++i) consider(i);
      }
      const float dist = std::sqrt(ax * ax + ay * ay);
      if (dist <= step) {  // reaches the centre this tick
        att_vx_[j] = -ax * inv_dt;
        att_vy_[j] = -ay * inv_dt;
        att_x_[j] = 0.f;
        att_y_[j] = 0.f;
        continue;
      }
      float ux = -ax / dist, uy = -ay / dist;
      if (nearest >= 0) {
        const float dx = ax - def_x_[nearest], dy = ay - def_y_[nearest];
        const float d = std::sqrt(best);
        if (d > 0.f) {
          const float w = gain * (1.f - d / rs) / d;
          ux += w * dx;
          uy += w * dy;
        }
      }
      const float n = std::sqrt(ux * ux + uy * uy);
      if (n > 1e-6f) {
        ux /= n;
        uy /= n;
      } else {
        ux = -ax / dist;
        uy = -ay / dist;
      }
      att_x_[j] = ax + step * ux;
      att_y_[j] = ay + step * uy;
      att_vx_[j] = ux * static_cast<float>(config_.max_speed_mps);
      att_vy_[j] = uy * static_cast<float>(config_.max_speed_mps);
    }
    return;
  }
  // straight / spread: fly at the current target (waypoint or centre), never overshooting.
  for (int j = 0; j < A; ++j) {
    if (!att_alive_[j]) continue;
    float tx = 0.f, ty = 0.f;
    const bool to_wp = strategy_ == AttackerStrategy::kSpread && !att_wp_reached_[j];
    if (to_wp) {
      tx = att_wp_x_[j];
      ty = att_wp_y_[j];
    }
    const float dx = tx - att_x_[j], dy = ty - att_y_[j];
    const float d = std::sqrt(dx * dx + dy * dy);
    if (d <= step) {
      att_x_[j] = tx;
      att_y_[j] = ty;
      if (to_wp) att_wp_reached_[j] = 1;
    } else {
      att_x_[j] += dx * (step / d);
      att_y_[j] += dy * (step / d);
    }
  }
  UpdateAttackerVelocities();
}

void PerimeterArena::ResolveInterdictions(StepResult* result) {
  const int A = spec_.num_attackers, D = spec_.num_defenders;
  const float r = static_cast<float>(config_.interdiction_radius_m);
  const float r2 = r * r;
  candidates_.clear();
  if (static_cast<int64_t>(D) * num_alive_ <= kBrutePairs) {
    for (int j = 0; j < A; ++j) {
      if (!att_alive_[j]) continue;
      const float ax = att_x_[j], ay = att_y_[j];
      for (int i = 0; i < D; ++i) {
        const float dx = def_x_[i] - ax, dy = def_y_[i] - ay;
        const float d2 = dx * dx + dy * dy;
        if (d2 <= r2) candidates_.push_back({d2, i, j});
      }
    }
  } else {
    def_grid_.Build(def_x_.data(), def_y_.data(), nullptr, D);
    for (int j = 0; j < A; ++j) {
      if (!att_alive_[j]) continue;
      const float ax = att_x_[j], ay = att_y_[j];
      def_grid_.ForEachCandidate(ax, ay, r, [&](int i, float px, float py) {
        const float dx = px - ax, dy = py - ay;
        const float d2 = dx * dx + dy * dy;
        if (d2 <= r2) candidates_.push_back({d2, i, j});
      });
    }
  }
  int n = 0;
  if (!candidates_.empty()) {
    // Closest pairs first; ties by defender, then attacker index.
    if (candidates_.size() > 1) {
      std::sort(candidates_.begin(), candidates_.end(), [](const Candidate& a, const Candidate& b) {
        if (a.d2 != b.d2) return a.d2 < b.d2;
        if (a.defender != b.defender) return a.defender < b.defender;
        return a.attacker < b.attacker;
      });
    }
    const float reward = static_cast<float>(config_.rewards.interdiction);
    for (const Candidate& c : candidates_) {
      if (!att_alive_[c.attacker] || def_used_[c.defender]) continue;
      att_alive_[c.attacker] = 0;
      def_used_[c.defender] = 1;
      att_vx_[c.attacker] = att_vy_[c.attacker] = 0.f;
      reward_[c.defender] += reward;
      interdictions_[n++] = {c.defender, c.attacker};
    }
    for (int k = 0; k < n; ++k) def_used_[interdictions_[k].defender] = 0;
  }
  num_alive_ -= n;
  result->interdictions = n;
}

StepResult PerimeterArena::Step(std::span<const float> actions) {
  CS_DEMAND(!done_, "PerimeterArena::Step after the episode ended; call Reset first");
  ThrowUnless(actions.size() == 2 * static_cast<size_t>(spec_.num_defenders),
              "PerimeterArena::Step: {} action floats given, expected {} (2 per defender)",
              actions.size(), 2 * spec_.num_defenders);
  const int D = spec_.num_defenders, A = spec_.num_attackers;
  StepResult result;
  // 1. defenders: displacement = step · a / max(1, |a|); non-finite actions count as zero.
  const float step = static_cast<float>(config_.StepLength());
  for (int i = 0; i < D; ++i) {
    float ax = actions[2 * i], ay = actions[2 * i + 1];
    if (!std::isfinite(ax) || !std::isfinite(ay)) {
      ++sanitized_actions_;
      ax = ay = 0.f;
    }
    float n2 = ax * ax + ay * ay;
    if (n2 == INFINITY) {  // huge but finite: normalise first so the square cannot overflow
      const float m = std::max(std::abs(ax), std::abs(ay));
      ax /= m;
      ay /= m;
      n2 = ax * ax + ay * ay;
    }
    const float s = n2 > 1.f ? step / std::sqrt(n2) : step;
    def_x_[i] += s * ax;
    def_y_[i] += s * ay;
  }
  // 2. attackers.
  MoveAttackers();
  // 3-4. interdictions and the per-tick reward.
  const float tick_reward = static_cast<float>(config_.rewards.tick);
  for (int i = 0; i < D; ++i) reward_[i] = tick_reward;
  ResolveInterdictions(&result);
  ++tick_;
  // 5. terminations.
  const float R = static_cast<float>(config_.RegionRadius());
  const float R2 = R * R;
  bool breach = false;
  for (int j = 0; j < A; ++j) {
    const float d2 = att_x_[j] * att_x_[j] + att_y_[j] * att_y_[j];
    breach |= (att_alive_[j] != 0) & (d2 <= R2);
  }
  if (breach) {
    result.loss = result.terminated = true;
    const float r = static_cast<float>(config_.rewards.loss);
    for (int i = 0; i < D; ++i) reward_[i] += r;
  } else if (num_alive_ == 0) {
    result.win = result.terminated = true;
    const float r = static_cast<float>(config_.rewards.win);
    for (int i = 0; i < D; ++i) reward_[i] += r;
  } else if (tick_ >= config_.max_ticks) {
    result.truncated = true;
  }
  double team = 0.0;
  for (int i = 0; i < D; ++i) team += reward_[i];
  episode_team_reward_ += team;
  episode_interdictions_ += result.interdictions;
  done_ = result.terminated || result.truncated;
  last_ = result;
  if (radio_) RadioRound();
  return result;
}

void CheckObsView(const PerimeterSpec& s, const PerimeterObsView& v) {
  const size_t D = s.num_defenders;
  auto check = [](const char* name, size_t got, size_t want) {
    ThrowUnless(got == want,
                "perimeter observation view: '{}' holds {} floats, the arena writes {}", name,
                got, want);
  };
  check("self", v.self.size(), D * s.self_dim);
  check("mates", v.mates.size(), D * s.max_mates * s.mate_dim);
  check("mate_mask", v.mate_mask.size(), D * s.max_mates);
  check("foes", v.foes.size(), D * s.max_foes * s.foe_dim);
  check("foe_mask", v.foe_mask.size(), D * s.max_foes);
}

void PerimeterArena::WriteObservation(const PerimeterObsView& out,
                                      const TeammateLinks* links) const {
  CheckObsView(spec_, out);
  const int D = spec_.num_defenders, A = spec_.num_attackers;
  const float inv = static_cast<float>(1.0 / config_.observation.scale_m);
  const bool absolute = config_.observation.absolute;
  const int M = spec_.max_mates, F = spec_.max_foes;
  const uint8_t* heard = links ? links->heard : nullptr;
  if (radio_) {
    // Teammates as known over the radio; the branches below then write only the attackers.
    for (int i = 0; i < D; ++i)
      WriteRadioMates(i, out, heard ? heard + static_cast<int64_t>(i) * D : nullptr);
  }
  const bool write_mates = !radio_;
  if (!limited_sensing_) {
    // Index-order layout, branch-light: dead/unheard entries are multiplied by zero.
    for (int i = 0; i < D; ++i) {
      const float sx = def_x_[i], sy = def_y_[i];
      const float ox = absolute ? 0.f : sx, oy = absolute ? 0.f : sy;
      float* self = out.self.data() + 2 * static_cast<int64_t>(i);
      self[0] = sx * inv;
      self[1] = sy * inv;
      float* mates = out.mates.data() + static_cast<int64_t>(i) * M * 2;
      float* mmask = out.mate_mask.data() + static_cast<int64_t>(i) * M;
      const uint8_t* row = heard ? heard + static_cast<int64_t>(i) * D : nullptr;
      int s = 0;
      for (int j = 0; j < D && write_mates; ++j) {
        if (j == i) continue;
        const float m = row ? (row[j] ? 1.f : 0.f) : 1.f;
        mates[2 * s] = m * (def_x_[j] - ox) * inv;
        mates[2 * s + 1] = m * (def_y_[j] - oy) * inv;
        mmask[s] = m;
        ++s;
      }
      float* foes = out.foes.data() + static_cast<int64_t>(i) * F * 3;
      float* fmask = out.foe_mask.data() + static_cast<int64_t>(i) * F;
      for (int j = 0; j < A; ++j) {
        const float a = att_alive_[j] ? 1.f : 0.f;
        foes[3 * j] = a * (att_x_[j] - ox) * inv;
        foes[3 * j + 1] = a * (att_y_[j] - oy) * inv;
        foes[3 * j + 2] = a;
        fmask[j] = a;
      }
    }
    return;
  }
  // Limited sensing: nearest first within the radius, at most max_mates / max_foes.
  const float rs = static_cast<float>(config_.observation.sensing_radius_m);
  const bool radius = rs > 0.f;
  const float rs2 = radius ? rs * rs : INFINITY;
  // k nearest without a radius: above kKnnGridMin agents, an expanding search on a grid
  // whose cells hold ~k points on average (a square query of half-width r contains the disc
  // of radius r, so once k eligible points lie within r the k nearest are among the
  // candidates); below, brute force.
  constexpr int kKnnGridMin = 64;
  const bool knn_mates = !radius && write_mates && D > kKnnGridMin;
  const bool knn_foes = !radius && num_alive_ > kKnnGridMin;
  auto knn_cell = [](const float* x, const float* y, const uint8_t* inc, int n, int live, int k) {
    float lx = INFINITY, ly = INFINITY, hx = -INFINITY, hy = -INFINITY;
    for (int j = 0; j < n; ++j) {
      if (inc && !inc[j]) continue;
      lx = std::min(lx, x[j]);
      hx = std::max(hx, x[j]);
      ly = std::min(ly, y[j]);
      hy = std::max(hy, y[j]);
    }
    const float area = std::max((hx - lx) * (hy - ly), 1e-6f);
    return std::max(std::sqrt(area * static_cast<float>(k) / static_cast<float>(std::max(live, 1))), 1e-3f);
  };
  if (radius) {
    if (write_mates) sense_def_.Build(def_x_.data(), def_y_.data(), nullptr, D);
    sense_att_.Build(att_x_.data(), att_y_.data(), att_alive_.data(), A);
  } else {
    if (knn_mates) {
      sense_def_.SetCell(knn_cell(def_x_.data(), def_y_.data(), nullptr, D, D, M));
      sense_def_.Build(def_x_.data(), def_y_.data(), nullptr, D);
    }
    if (knn_foes) {
      sense_att_.SetCell(knn_cell(att_x_.data(), att_y_.data(), att_alive_.data(), A, num_alive_, F));
      sense_att_.Build(att_x_.data(), att_y_.data(), att_alive_.data(), A);
    }
  }
  uint64_t* keys = near_key_.data();
  // Expanding k-nearest search: gathers candidates into keys (via `add`, which counts in
  // `count`) until at least k of them lie within the query radius or the whole grid is
  // covered. Returns nothing; `count` holds the candidates gathered.
  auto knn_gather = [&](const UniformGrid2<float>& g, float qx, float qy, int k, int* count,
                        auto&& add) {
    float r = g.built_cell();
    for (;;) {
      *count = 0;
      int visited = 0;
      g.ForEachCandidate(qx, qy, r, [&](int j, float px, float py) {
        ++visited;
        add(j, px, py);
      });
      const uint32_t r2_bits = FloatBits(r * r);
      int within = 0;
      for (int c = 0; c < *count; ++c) within += NearDistanceBits(keys[c]) <= r2_bits;
      if (within >= k || visited == g.size()) return;  // enough, or every point seen
      r *= 2.f;
    }
  };
  for (int i = 0; i < D; ++i) {
    const float sx = def_x_[i], sy = def_y_[i];
    const float ox = absolute ? 0.f : sx, oy = absolute ? 0.f : sy;
    float* self = out.self.data() + 2 * static_cast<int64_t>(i);
    self[0] = sx * inv;
    self[1] = sy * inv;
    const uint8_t* row = heard ? heard + static_cast<int64_t>(i) * D : nullptr;
    // Teammates.
    int count = 0;
    auto add_mate = [&](int j, float px, float py) {
      if (j == i || (row && !row[j])) return;
      const float dx = px - sx, dy = py - sy;
      const float d2 = dx * dx + dy * dy;
      if (d2 <= rs2) keys[count++] = NearKey(d2, j);
    };
    if (write_mates) {
      if (radius) {
        sense_def_.ForEachCandidate(sx, sy, rs, add_mate);
      } else if (knn_mates) {
        knn_gather(sense_def_, sx, sy, M, &count, add_mate);
      } else {
        for (int j = 0; j < D; ++j) add_mate(j, def_x_[j], def_y_[j]);
      }
      count = SelectNearest(keys, count, M);
      float* mates = out.mates.data() + static_cast<int64_t>(i) * M * 2;
      float* mmask = out.mate_mask.data() + static_cast<int64_t>(i) * M;
      for (int s = 0; s < count; ++s) {
        const int j = NearIndex(keys[s]);
        mates[2 * s] = (def_x_[j] - ox) * inv;
        mates[2 * s + 1] = (def_y_[j] - oy) * inv;
        mmask[s] = 1.f;
      }
      for (int s = count; s < M; ++s) {
        mates[2 * s] = mates[2 * s + 1] = 0.f;
        mmask[s] = 0.f;
      }
    }
    // Attackers (live only).
    count = 0;
    auto add_foe = [&](int j, float px, float py) {
      const float dx = px - sx, dy = py - sy;
      const float d2 = dx * dx + dy * dy;
      if (d2 <= rs2) keys[count++] = NearKey(d2, j);
    };
    if (radius) {
      sense_att_.ForEachCandidate(sx, sy, rs, add_foe);  // only live attackers are binned
    } else if (knn_foes) {
      knn_gather(sense_att_, sx, sy, F, &count, add_foe);
    } else {
      for (int j = 0; j < A; ++j)
        if (att_alive_[j]) add_foe(j, att_x_[j], att_y_[j]);
    }
    count = SelectNearest(keys, count, F);
    float* foes = out.foes.data() + static_cast<int64_t>(i) * F * 3;
    float* fmask = out.foe_mask.data() + static_cast<int64_t>(i) * F;
    for (int s = 0; s < count; ++s) {
      const int j = NearIndex(keys[s]);
      foes[3 * s] = (att_x_[j] - ox) * inv;
      foes[3 * s + 1] = (att_y_[j] - oy) * inv;
      foes[3 * s + 2] = 1.f;
      fmask[s] = 1.f;
    }
    for (int s = count; s < F; ++s) {
      foes[3 * s] = foes[3 * s + 1] = foes[3 * s + 2] = 0.f;
      fmask[s] = 0.f;
    }
  }
}

uint64_t PerimeterArena::StateHash() const {
  uint64_t h = HashCombine(0, static_cast<uint64_t>(tick_));
  for (size_t i = 0; i < def_x_.size(); ++i) {
    h = HashCombine(h, (static_cast<uint64_t>(FloatBits(def_x_[i])) << 32) | FloatBits(def_y_[i]));
  }
  for (size_t j = 0; j < att_x_.size(); ++j) {
    h = HashCombine(h, (static_cast<uint64_t>(FloatBits(att_x_[j])) << 32) | FloatBits(att_y_[j]));
    h = HashCombine(h, att_alive_[j]);
  }
  return h;
}

}  // namespace counterswarm::env::perimeter
