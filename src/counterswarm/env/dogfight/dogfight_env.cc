#include "counterswarm/env/dogfight/dogfight_env.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "counterswarm/math/rotations.h"
#include "counterswarm/physics/airframe.h"
#include "counterswarm/world/maps.h"

namespace counterswarm::env::dogfight {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr float kVelocityBound = 2.f;  // velocity / max_speed_mps is clipped to ±this

// The empty world of the arena: flat ground at z = 0, bounds = the arena (the env checks
// the arena itself as well, so a crash is reported on the tick the CG leaves it).
physics::Scene ArenaScene(const DogfightConfig& c) {
  world::MapConfig map;
  map.name = "empty";
  map.ground_z_m = 0.0;
  map.bounds_min_m = {-c.arena_half_extent_m - 1.0, -c.arena_half_extent_m - 1.0, -5.0};
  map.bounds_max_m = {c.arena_half_extent_m + 1.0, c.arena_half_extent_m + 1.0, c.ceiling_m + 1.0};
  return world::BuildMap(map);
}

uint64_t Bits(double x) { return std::bit_cast<uint64_t>(x); }

float Clip(double v, float lo, float hi) {
  const float f = static_cast<float>(v);
  return std::isfinite(f) ? std::clamp(f, lo, hi) : 0.f;
}

// Writes one drone's 8 numbers (see the card) at `dst`.
struct DroneView {
  Eigen::Vector3d p, v;
  double yaw;
  double health;
};

}  // namespace

const char* TerminationName(Termination t) {
  switch (t) {
    case Termination::kNone: return "none";
    case Termination::kTrainerCrash: return "trainer_crash";
    case Termination::kTraineeCrash: return "trainee_crash";
    case Termination::kTimeOut: return "time_out";
    case Termination::kDistance: return "distance";
    case Termination::kTraineeInterdicts: return "trainee_interdicts";
    case Termination::kTrainerInterdicts: return "trainer_interdicts";
    case Termination::kBothInterdict: return "both_interdict";
  }
  return "?";
}

int Victor(Termination t) {
  switch (t) {
    case Termination::kNone: return -1;
    case Termination::kTrainerCrash:
    case Termination::kTraineeInterdicts: return kTrainee;
    default: return kTrainer;
  }
}

bool InsideCone(const Eigen::Vector3d& apex, const Eigen::Vector3d& axis,
                const Eigen::Vector3d& target, double length_m, double radius_m) {
  const Eigen::Vector3d d = target - apex;
  const double along = d.dot(axis);
  if (!(along >= 0.0 && along <= length_m)) return false;  // also rejects NaN
  const double radial2 = std::max(0.0, d.squaredNorm() - along * along);
  const double r = radius_m * along / length_m;
  return radial2 <= r * r;
}

Eigen::Vector3d ConeAxisOf(ConeAxis axis, const Eigen::Quaterniond& q_WB) {
  if (axis == ConeAxis::kHeading) {
    const Eigen::Vector2d h = math::HeadingOf(q_WB);
    return {h.x(), h.y(), 0.0};
  }
  return q_WB.normalized() * Eigen::Vector3d::UnitX();
}

double AimPotential(const Eigen::Vector3d& p_s, const Eigen::Vector3d& axis_s,
                    const Eigen::Vector3d& p_o, const Eigen::Vector3d& axis_o, double scale) {
  const Eigen::Vector3d r = p_o - p_s;
  const double d = r.norm();
  if (!(d > 1e-9) || !std::isfinite(d)) return 0.0;
  const double phi = 0.5 * scale * (axis_s.dot(r) + axis_o.dot(r)) / d;  // cos ATA_s − cos ATA_o
  return std::isfinite(phi) ? phi : 0.0;
}

int DogfightObsDim(const DogfightConfig& config) {
  return static_cast<int>(MakeEnvSpec(config).obs_numbers());  // the spec is the one source
}

EnvSpec MakeEnvSpec(const DogfightConfig& config) {
  config.Validate();
  const ObsFrame frame = ParseObsFrame(config.obs.frame);
  const bool ego = frame == ObsFrame::kEgocentric;
  EnvSpec spec;
  spec.name = "dogfight";
  const DogfightGeneration& row = config.Row(config.generation);
  spec.description = fmt::format(
      "1-vs-1 dogfight (thesis ch. 2): two {} quadrotors (real physics, velocity cascade in "
      "headless mode, {:g} Hz) in the empty world, spawned in two {:g} m cubes {:g} m above "
      "the ground; each interdicts the other by holding it inside a cone at its front "
      "({:g} m long, {:g} m radius, {} axis) for {} contiguous ticks. Agent 0 = trainee "
      "(learner), agent 1 = trainer (frozen opponent). Generation {} of {} table rows "
      "(termination distance {:g} m).",
      config.airframe, 1.0 / config.tick_s(), config.spawn_cube_m, config.spawn_height_m,
      row.cone_length_m, row.cone_radius_m, config.cone_axis, row.health, config.generation,
      config.generations.size(), row.termination_distance_m);
  spec.agents_per_env = kNumAgents;
  spec.teams = {"trainee", "trainer"};
  spec.team_of = {kTrainee, kTrainer};
  const std::vector<float> lo = {-1, -1, -1, -kVelocityBound, -kVelocityBound, -kVelocityBound,
                                 -1, 0};
  const std::vector<float> hi = {1, 1, 1, kVelocityBound, kVelocityBound, kVelocityBound, 1, 1};
  const std::string pos_text = fmt::format(
      "position (x / {0:g}, y / {0:g}, (z - {1:g}) / {1:g}) [-1, 1]", config.arena_half_extent_m,
      0.5 * config.ceiling_m);
  const std::string vel_text = fmt::format("velocity / {:g} m/s [-2, 2]", config.action.max_speed_mps);
  spec.obs.push_back(
      {"self", FieldKind::kVector, {kDroneObsDim}, lo, hi, "1",
       fmt::format("own drone: [0:3] {}; [3:6] {}{}; [6] yaw / pi; [7] health / full health",
                   pos_text, vel_text, ego ? " (own heading frame: forward, left, up)" : " (world ENU)"),
       "", ""});
  spec.obs.push_back(
      {"opponent", FieldKind::kVector, {kDroneObsDim}, lo, hi, "1",
       ego ? fmt::format("opponent relative to self, own heading frame (forward, left, up): "
                         "[0:3] (p_o - p_s) / {:g} m [-1, 1]; [3:6] {}; [6] (yaw_o - yaw_s) / "
                         "pi, wrapped; [7] health / full health",
                         config.obs.relative_scale_m, vel_text)
           : fmt::format("opponent drone, world frame: [0:3] {}; [3:6] {}; [6] yaw / pi; [7] "
                         "health / full health",
                         pos_text, vel_text),
       "", ""});
  if (config.obs.setpoints) {
    spec.obs.push_back(
        {"setpoint", FieldKind::kVector, {kSetpointObsDim}, {-1, -1, -1, -1}, {1, 1, 1, 1}, "1",
         fmt::format("own set-points: [0:3] velocity set-point / {:g} m/s ({}); [3] wrap(yaw_sp "
                     "- yaw) / pi",
                     config.action.max_speed_mps,
                     ego ? "own heading frame: forward, left, up" : "world ENU"),
         "", ""});
  }
  spec.action = {kDogfightActionDim, std::vector<float>(kDogfightActionDim, -1.f),
                 std::vector<float>(kDogfightActionDim, 1.f), "1",
                 fmt::format("velocity set-point += a[0..2] * {:g} m/s ({}), |v_sp| capped "
                             "at {:g} m/s; yaw set-point += a[3] * {:g} rad, wrapped (headless "
                             "velocity cascade). Components outside [-1, 1] are clipped; a "
                             "non-finite component is replaced by 0 and the action counted",
                             config.action.max_delta_speed_mps,
                             ParseActionFrame(config.action.frame) == ActionFrame::kHeading
                                 ? "own heading frame: forward, left, up"
                                 : "world ENU",
                             config.action.max_speed_mps, config.action.max_delta_yaw_rad)};
  // One env step = one decision held for action.repeat ticks.
  spec.dt_s = config.tick_s() * config.action.repeat;
  spec.max_ticks = config.max_steps();
  const auto& r = config.reward;
  const auto& sh = config.shaping;
  spec.rewards = fmt::format(
      "per agent (mirrored): -{:g} per tick; {:g} to the victor and {:g} to the loser on the "
      "final tick; generations 1..{}: -{:g} * alpha * {:g}^t * |p_trainer - p_trainee|^2 "
      "(alpha: {} anneal from step {} over {} steps of a {}-step generation, scaled to "
      "shorter generations){}. team_reward = the trainee's return",
      r.time_penalty, r.win, r.loss, sh.last_generation, sh.scale, sh.gamma, sh.anneal,
      sh.anneal_start_step, sh.anneal_length_steps, sh.reference_generation_steps,
      config.aim_shaping.scale > 0
          ? fmt::format("; every step +/- ({:g} * Phi' - Phi), Phi = {:g} * (cos ATA_self - "
                        "cos ATA_opponent) / 2 at the step's start and end (0 at a terminal "
                        "state)",
                        config.aim_shaping.gamma, config.aim_shaping.scale)
          : std::string());
  spec.terminations = fmt::format(
      "first of, in order: 2 trainee crash (ground below {:g} m, landed, arena |x|,|y| > {:g} "
      "m or z > {:g} m, physics crash, NaN, drone-drone contact) -> trainer; 1 trainer crash "
      "-> trainee; 7 both interdicted -> trainer; 5 trainer interdicted -> trainee; 6 trainee "
      "interdicted -> trainer; 4 separation > the row's termination distance -> trainer; 3 "
      "time-out at {} ticks -> trainer ({}). win/loss = the trainee's",
      config.ground_height_m, config.arena_half_extent_m, config.ceiling_m, config.max_ticks(),
      config.time_out_terminates ? "terminated" : "truncated");
  spec.episode_stats = {"termination_case", "confrontation", "min_distance_m",
                        "trainee_lock_ticks"};
  spec.Validate();
  return spec;
}

DogfightEnv::DogfightEnv(const DogfightConfig& config)
    : config_(config),
      cone_axis_(ParseConeAxis(config.cone_axis)),
      frame_(ParseObsFrame(config.obs.frame)),
      action_frame_(ParseActionFrame(config.action.frame)),
      spec_(MakeEnvSpec(config)),
      // The world's own rng is never drawn from: all randomness comes from Reset's Rng.
      world_(ArenaScene(config), config.physics, /*seed=*/0) {
  const physics::QuadrotorParams airframe = physics::LoadAirframeByName(config_.airframe);
  const double hover = physics::HoverSignal(airframe);
  ThrowUnless(hover > 0 && hover < 1,
              "airframe '{}' cannot hover (hover signal {}); the dogfight env needs one that can",
              config_.airframe, hover);
  // Drone-drone contact is checked by the env (one distance), not the world's grid.
  world_.set_drone_collisions(false);
  for (int i = 0; i < kNumAgents; ++i) {
    world_.AddDrone(airframe, config_.control,
                    physics::HoveringState(airframe, Eigen::Vector3d(10.0 * i, 0, 40), 0.0),
                    i == kTrainee ? "trainee" : "trainer");
  }
  collision_distance_m_ = 2.0 * airframe.collision_radius_m;
  max_ticks_ = config_.max_ticks();
  generation_ = config_.generation;
  episode_generation_ = generation_;
  generation_steps_ = config_.generation_steps;
  row_ = config_.Row(generation_);
  UpdateAlpha();
}

void DogfightEnv::set_generation(int generation) {
  ThrowUnless(generation >= 1, "dogfight env: generation must be >= 1, got {}", generation);
  generation_ = generation;
}

void DogfightEnv::set_training_step(int64_t step) {
  ThrowUnless(step >= 0, "dogfight env: training step must be >= 0, got {}", step);
  training_step_ = step;
  UpdateAlpha();
}

void DogfightEnv::set_generation_steps(int64_t steps) {
  ThrowUnless(steps >= 1, "dogfight env: generation_steps must be >= 1, got {}", steps);
  generation_steps_ = steps;
  UpdateAlpha();
}

void DogfightEnv::UpdateAlpha() {
  alpha_ = ShapingAlpha(config_.shaping, episode_generation_, training_step_, generation_steps_);
}

void DogfightEnv::Reset(Rng& rng) {
  const auto& c = config_;
  const DogfightGeneration& row = c.Row(generation_);
  const double half = 0.5 * c.spawn_cube_m;
  // Cube A at -x, cube B at +x; the trainee takes A in even episodes.
  const bool swap = (episodes_ % 2) != 0;
  std::array<physics::QuadrotorState, kNumAgents> s;
  for (int i = 0; i < kNumAgents; ++i) {
    const bool in_a = (i == kTrainee) != swap;
    const Eigen::Vector3d centre((in_a ? -0.5 : 0.5) * row.spawn_separation_m, 0.0,
                                 c.spawn_height_m);
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a) p[a] = centre[a] + rng.Uniform(-half, half);
    const double yaw = rng.Uniform(-kPi, kPi);
    s[i] = physics::HoveringState(world_.airframe(i), p, yaw);
  }
  ResetTo(s[kTrainee], s[kTrainer]);
}

void DogfightEnv::ResetTo(const physics::QuadrotorState& trainee,
                          const physics::QuadrotorState& trainer) {
  done_ = true;  // a state refused below leaves the env needing a Reset
  world_.SetDroneState(kTrainee, trainee);
  world_.SetDroneState(kTrainer, trainer);
  StartEpisode();
}

void DogfightEnv::StartEpisode() {
  ++episodes_;
  episode_generation_ = generation_;
  row_ = config_.Row(generation_);
  UpdateAlpha();
  for (int i = 0; i < kNumAgents; ++i) {
    const physics::QuadrotorState& x = world_.state(i);
    Eigen::Vector3d v = x.v_WB;
    const double n = v.norm();
    if (n > config_.action.max_speed_mps) v *= config_.action.max_speed_mps / n;
    v_sp_[i] = v;
    yaw_sp_[i] = math::YawOf(x.q_WB);
    health_[i] = row_.health;
    locking_[i] = 0;
    crashed_[i] = 0;
    rewards_[i] = 0.f;
    returns_[i] = 0.0;
  }
  tick_ = 0;
  trainee_lock_ticks_ = 0;
  min_distance_m_ = (world_.state(kTrainer).p_WB - world_.state(kTrainee).p_WB).norm();
  done_ = false;
  termination_ = Termination::kNone;
}

StepOutcome DogfightEnv::Step(std::span<const float> actions) {
  ThrowUnless(!done_, "dogfight env: Step after the episode ended (call Reset)");
  ThrowUnless(actions.size() == kNumAgents * kDogfightActionDim,
              "dogfight env: {} action numbers, expected {} (2 agents x {})", actions.size(),
              kNumAgents * kDogfightActionDim, kDogfightActionDim);
  // 1. Sanitise the agents' actions once; they are held for action.repeat ticks.
  for (int i = 0; i < kNumAgents; ++i) {
    bool bad = false;
    for (int k = 0; k < kDogfightActionDim; ++k) {
      const float x = actions[i * kDogfightActionDim + k];
      if (!std::isfinite(x)) {
        bad = true;
        held_[i][k] = 0.0;
      } else {
        held_[i][k] = std::clamp(static_cast<double>(x), -1.0, 1.0);
      }
    }
    if (bad) ++sanitized_actions_;
  }
  for (int i = 0; i < kNumAgents; ++i) rewards_[i] = 0.f;
  const double phi0 = TraineeAimPotential();
  Termination term = Termination::kNone;
  for (int r = 0; r < config_.action.repeat && term == Termination::kNone; ++r) term = Tick();
  termination_ = term;

  const int victor = Victor(term);
  StepOutcome o;
  const bool time_out = term == Termination::kTimeOut;
  o.truncated = time_out && !config_.time_out_terminates;
  o.terminated = term != Termination::kNone && !o.truncated;
  if (config_.aim_shaping.scale > 0.0) {  // F = γΦ(s') − Φ(s); a terminal state's Φ is 0
    const double phi1 = o.terminated ? 0.0 : TraineeAimPotential();
    const double f = config_.aim_shaping.gamma * phi1 - phi0;
    rewards_[kTrainee] += static_cast<float>(f);
    rewards_[kTrainer] -= static_cast<float>(f);
  }
  for (int i = 0; i < kNumAgents; ++i) returns_[i] += rewards_[i];
  o.win = victor == kTrainee;
  o.loss = victor == kTrainer;
  done_ = term != Termination::kNone;
  return o;
}

double DogfightEnv::TraineeAimPotential() const {
  if (config_.aim_shaping.scale <= 0.0) return 0.0;
  const physics::QuadrotorState& a = world_.state(kTrainee);
  const physics::QuadrotorState& b = world_.state(kTrainer);
  if (a.invalid || b.invalid || !a.q_WB.coeffs().allFinite() || !b.q_WB.coeffs().allFinite())
    return 0.0;
  return AimPotential(a.p_WB, ConeAxisOf(cone_axis_, a.q_WB), b.p_WB,
                      ConeAxisOf(cone_axis_, b.q_WB), config_.aim_shaping.scale);
}

Termination DogfightEnv::Tick() {
  const auto& ac = config_.action;
  // 1. Apply each agent's held action to its set-points.
  for (int i = 0; i < kNumAgents; ++i) {
    const std::array<double, kDogfightActionDim>& a = held_[i];
    Eigen::Vector3d& v = v_sp_[i];
    Eigen::Vector3d dv(a[0], a[1], a[2]);
    if (action_frame_ == ActionFrame::kHeading) {
      dv = math::HeadingToWorld(math::YawOf(world_.state(i).q_WB), dv);
      if (!dv.allFinite()) dv.setZero();  // a drone whose state went non-finite this tick
    }
    v += dv * ac.max_delta_speed_mps;
    const double n2 = v.squaredNorm();
    if (n2 > ac.max_speed_mps * ac.max_speed_mps) v *= ac.max_speed_mps / std::sqrt(n2);
    yaw_sp_[i] = math::WrapAngle(yaw_sp_[i] + a[3] * ac.max_delta_yaw_rad);
    world_.SetVelocityHeadless(i, v, yaw_sp_[i]);
  }

  // 2. One tick.
  world_.Step(1);
  const int t = tick_;  // ticks before this one (the shaping's t)
  ++tick_;

  // 3. Crashes.
  bool finite[kNumAgents];
  for (int i = 0; i < kNumAgents; ++i) {
    const physics::QuadrotorState& x = world_.state(i);
    finite[i] = !x.invalid && x.p_WB.allFinite() && x.v_WB.allFinite() &&
                x.q_WB.coeffs().allFinite() && x.w_WB_B.allFinite();
    bool crash = !finite[i] || x.crashed || x.landed;
    if (finite[i]) {
      crash = crash || x.p_WB.z() < world_.scene().ground_z + config_.ground_height_m ||
              std::abs(x.p_WB.x()) > config_.arena_half_extent_m ||
              std::abs(x.p_WB.y()) > config_.arena_half_extent_m ||
              x.p_WB.z() > config_.ceiling_m;
    }
    crashed_[i] = crash ? 1 : 0;
  }
  for (const world::WorldEvent& e : world_.events()) {
    if (e.kind == world::WorldEvent::Kind::kCrash ||
        e.kind == world::WorldEvent::Kind::kOutOfBounds)
      crashed_[e.drone] = 1;
  }
  const Eigen::Vector3d& p0 = world_.state(kTrainee).p_WB;
  const Eigen::Vector3d& p1 = world_.state(kTrainer).p_WB;
  const bool both_finite = finite[kTrainee] && finite[kTrainer];
  const double d2 = both_finite ? (p1 - p0).squaredNorm() : 0.0;
  const double distance = std::sqrt(d2);
  if (both_finite) min_distance_m_ = std::min(min_distance_m_, distance);
  if (config_.drone_collisions && both_finite && d2 < collision_distance_m_ * collision_distance_m_) {
    crashed_[kTrainee] = crashed_[kTrainer] = 1;
  }

  // 4. Locks and health: agent i's cone over its opponent drains the opponent's health.
  bool interdicted[kNumAgents] = {false, false};
  for (int i = 0; i < kNumAgents; ++i) {
    const int o = 1 - i;
    const physics::QuadrotorState& xi = world_.state(i);
    const bool lock = both_finite &&
                      InsideCone(xi.p_WB, ConeAxisOf(cone_axis_, xi.q_WB), world_.state(o).p_WB,
                                 row_.cone_length_m, row_.cone_radius_m);
    locking_[i] = lock ? 1 : 0;
    health_[o] = lock ? health_[o] - 1 : row_.health;
    interdicted[o] = health_[o] <= 0;
  }
  if (locking_[kTrainee]) ++trainee_lock_ticks_;

  // 5. The termination case (order: see the card).
  Termination term = Termination::kNone;
  if (crashed_[kTrainee]) {
    term = Termination::kTraineeCrash;
  } else if (crashed_[kTrainer]) {
    term = Termination::kTrainerCrash;
  } else if (interdicted[kTrainee] && interdicted[kTrainer]) {
    term = Termination::kBothInterdict;
  } else if (interdicted[kTrainer]) {
    term = Termination::kTraineeInterdicts;
  } else if (interdicted[kTrainee]) {
    term = Termination::kTrainerInterdicts;
  } else if (distance > row_.termination_distance_m) {
    term = Termination::kDistance;
  } else if (tick_ >= max_ticks_) {
    term = Termination::kTimeOut;
  }

  // 6. Rewards (mirrored).
  const auto& rw = config_.reward;
  double shaped = 0.0;
  if (alpha_ > 0.0 && both_finite) {
    shaped = -config_.shaping.scale * alpha_ * std::pow(config_.shaping.gamma, t) * d2;
  }
  const int victor = Victor(term);
  for (int i = 0; i < kNumAgents; ++i) {
    double r = -rw.time_penalty + shaped;
    if (victor >= 0) r += victor == i ? rw.win : rw.loss;
    if (!std::isfinite(r)) r = rw.loss;
    rewards_[i] += static_cast<float>(r);
  }
  return term;
}

void DogfightEnv::WriteObservation(const ObsView& out) const {
  out.Check(spec_);
  const double h = config_.arena_half_extent_m;
  const double zc = 0.5 * config_.ceiling_m;
  const double inv_v = 1.0 / config_.action.max_speed_mps;
  const double inv_health = 1.0 / row_.health;
  const float vb = kVelocityBound;
  DroneView d[kNumAgents];
  for (int i = 0; i < kNumAgents; ++i) {
    const physics::QuadrotorState& x = world_.state(i);
    d[i] = {x.p_WB, x.v_WB, math::YawOf(x.q_WB), std::max(0, health_[i]) * inv_health};
  }
  for (int i = 0; i < kNumAgents; ++i) {
    float* self = &out[kSelf][i * kDroneObsDim];
    float* opp = &out[kOpponent][i * kDroneObsDim];
    const DroneView& s = d[i];
    const DroneView& o = d[1 - i];
    auto world_drone = [&](float* dst, const DroneView& v, bool heading_velocity) {
      dst[0] = Clip(v.p.x() / h, -1, 1);
      dst[1] = Clip(v.p.y() / h, -1, 1);
      dst[2] = Clip((v.p.z() - zc) / zc, -1, 1);
      const Eigen::Vector3d vel = heading_velocity ? math::WorldToHeading(s.yaw, v.v) : v.v;
      dst[3] = Clip(vel.x() * inv_v, -vb, vb);
      dst[4] = Clip(vel.y() * inv_v, -vb, vb);
      dst[5] = Clip(vel.z() * inv_v, -vb, vb);
      dst[6] = Clip(v.yaw / kPi, -1, 1);
      dst[7] = Clip(v.health, 0, 1);
    };
    if (frame_ == ObsFrame::kWorld) {
      world_drone(self, s, false);
      world_drone(opp, o, false);
    } else {
      world_drone(self, s, true);
      const Eigen::Vector3d dp = math::WorldToHeading(s.yaw, o.p - s.p);
      const Eigen::Vector3d ov = math::WorldToHeading(s.yaw, o.v);
      const double inv_rel = 1.0 / config_.obs.relative_scale_m;
      opp[0] = Clip(dp.x() * inv_rel, -1, 1);
      opp[1] = Clip(dp.y() * inv_rel, -1, 1);
      opp[2] = Clip(dp.z() * inv_rel, -1, 1);
      opp[3] = Clip(ov.x() * inv_v, -vb, vb);
      opp[4] = Clip(ov.y() * inv_v, -vb, vb);
      opp[5] = Clip(ov.z() * inv_v, -vb, vb);
      opp[6] = Clip(std::isfinite(o.yaw - s.yaw) ? math::WrapAngle(o.yaw - s.yaw) / kPi : 0.0, -1, 1);
      opp[7] = Clip(o.health, 0, 1);
    }
    if (config_.obs.setpoints) {
      float* sp = &out[kSetpoint][i * kSetpointObsDim];
      const Eigen::Vector3d v = frame_ == ObsFrame::kWorld ? v_sp_[i] : math::WorldToHeading(s.yaw, v_sp_[i]);
      for (int a = 0; a < 3; ++a) sp[a] = Clip(v[a] * inv_v, -1, 1);
      const double e = yaw_sp_[i] - s.yaw;
      sp[3] = Clip(std::isfinite(e) ? math::WrapAngle(e) / kPi : 0.0, -1, 1);
    }
  }
}

EpisodeStats DogfightEnv::Episode() const {
  EpisodeStats s;
  s.team_reward = returns_[kTrainee];
  s.length = tick_;
  const int victor = Victor(termination_);
  s.win = victor == kTrainee;
  s.loss = victor == kTrainer;
  s.extra[kCaseStat] = static_cast<double>(static_cast<int>(termination_));
  s.extra[kConfrontationStat] = IsConfrontation(termination_) ? 1.0 : 0.0;
  s.extra[kMinDistanceStat] = min_distance_m_;
  s.extra[kLockTicksStat] = trainee_lock_ticks_;
  return s;
}

uint64_t DogfightEnv::StateHash() const {
  uint64_t h = HashCombine(world_.StateHash(), static_cast<uint64_t>(tick_));
  h = HashCombine(h, static_cast<uint64_t>(episodes_));
  h = HashCombine(h, static_cast<uint64_t>(episode_generation_));
  for (int i = 0; i < kNumAgents; ++i) {
    for (int a = 0; a < 3; ++a) h = HashCombine(h, Bits(v_sp_[i][a]));
    h = HashCombine(h, Bits(yaw_sp_[i]));
    h = HashCombine(h, static_cast<uint64_t>(static_cast<uint32_t>(health_[i])));
    h = HashCombine(h, (locking_[i] ? 1u : 0u) | (crashed_[i] ? 2u : 0u));
    h = HashCombine(h, std::bit_cast<uint32_t>(rewards_[i]));
  }
  h = HashCombine(h, (done_ ? 1u : 0u) | (static_cast<uint64_t>(termination_) << 1));
  return h;
}

}  // namespace counterswarm::env::dogfight
