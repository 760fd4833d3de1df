#include "counterswarm/env/flight/flight_env.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "counterswarm/math/rotations.h"
#include "counterswarm/physics/airframe.h"

namespace counterswarm::env::flight {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// The flight volume's scene: the ground plane at z = 0, no boxes; the world's own bounds
// are left wide (the env checks its flight volume itself, so "bounds" and "physics" crashes
// stay distinguishable).
physics::Scene FlightScene() { return physics::Scene{}; }

std::string ActionText(const FlightConfig& c, double hover) {
  const auto& a = c.action;
  switch (ParseActionLevel(a.level)) {
    case ActionLevel::kRates:
      return fmt::format(
          "level rates: roll, pitch, yaw rate = a[0..2] * {:g} rad/s (body FLU); throttle = "
          "clip({:.3f} + a[3] * {:g}, 0, 1). Components outside [-1, 1] are clipped; a "
          "non-finite component is replaced by 0 (hover value) and the action counted",
          a.max_rate_radps, hover, a.throttle_range);
    case ActionLevel::kVelocity:
      return fmt::format(
          "level velocity: v_W = a[0..2] * {:g} m/s (world ENU), yaw rate = a[3] * {:g} rad/s. "
          "Components outside [-1, 1] are clipped; a non-finite component is replaced by 0 "
          "and the action counted",
          a.max_speed_mps, a.max_yaw_rate_radps);
    case ActionLevel::kMotors:
      return fmt::format(
          "level motors: u_i = clip({:.3f} + a[i] * {:g}, 0, 1), rotors 0 FR, 1 RL, 2 FL, 3 "
          "RR. Components outside [-1, 1] are clipped; a non-finite component is replaced by "
          "0 (hover signal) and the action counted",
          hover, a.motor_range);
  }
  return "";
}

uint64_t Bits(double x) { return std::bit_cast<uint64_t>(x); }

}  // namespace

EnvSpec MakeEnvSpec(const FlightConfig& config) {
  config.Validate();
  const physics::QuadrotorParams airframe = physics::LoadAirframeByName(config.airframe);
  const double hover = physics::HoverSignal(airframe);
  EnvSpec spec;
  spec.name = "flight";
  spec.description = fmt::format(
      "Fly one {} quadrotor (real physics + SimpleFlight cascade, {:g} Hz) from a random "
      "start to a random goal and hold it: {:g} s approach + {:g} s hold; success = within "
      "{:g} m of the goal below {:g} m/s, {:g} s into the hold phase. Action level: {}. "
      "Observation: {}.",
      config.airframe, 1.0 / config.tick_s(), config.approach_s, config.hold_s,
      config.success_distance_m, config.success_speed_mps, config.success_after_s,
      config.action.level,
      ParseObservationSource(config.observation.sensors) == ObservationSource::kNoisy
          ? "noisy on-board sensors (AirSim's IMU/GPS models)"
          : "ground truth");
  spec.agents_per_env = 1;
  spec.teams = {"drone"};
  spec.team_of = {0};
  const std::vector<float> inf3_lo(3, -kInf), inf3_hi(3, kInf);
  const bool noisy = ParseObservationSource(config.observation.sensors) == ObservationSource::kNoisy;
  const auto& sn = config.sensors;
  const char* gps = noisy && sn.gps.enabled ? " (GPS: noisy, delayed)" : "";
  const char* imu = noisy && sn.imu.enabled ? " (IMU)" : "";
  spec.obs.push_back({"goal_error", FieldKind::kVector, {3}, inf3_lo, inf3_hi, "m",
                      fmt::format("goal - position{}, world ENU (x east, y north, z up)", gps),
                      "", ""});
  spec.obs.push_back({"velocity", FieldKind::kVector, {3}, inf3_lo, inf3_hi, "m/s",
                      fmt::format("linear velocity{}, world ENU", gps), "", ""});
  spec.obs.push_back({"rotation", FieldKind::kVector, {9}, std::vector<float>(9, -1.f),
                      std::vector<float>(9, 1.f), "1",
                      fmt::format("R_WB row-major{} (columns = body x fwd, y left, z up in world)",
                                  imu),
                      "", ""});
  spec.obs.push_back({"body_rates", FieldKind::kVector, {3}, inf3_lo, inf3_hi, "rad/s",
                      fmt::format("angular velocity in the body frame{} (FLU: roll, pitch, yaw "
                                  "rate)",
                                  noisy && sn.imu.enabled ? " (IMU gyro: noisy)" : ""),
                      "", ""});
  spec.obs.push_back({"prev_action", FieldKind::kVector, {kFlightActionDim},
                      std::vector<float>(kFlightActionDim, -1.f),
                      std::vector<float>(kFlightActionDim, 1.f), "1",
                      "the action applied last tick (clipped, sanitised; 0 after reset)", "", ""});
  spec.action = {kFlightActionDim, std::vector<float>(kFlightActionDim, -1.f),
                 std::vector<float>(kFlightActionDim, 1.f), "1", ActionText(config, hover)};
  spec.dt_s = config.tick_s();
  spec.max_ticks = config.max_ticks();
  const auto& r = config.reward;
  spec.rewards = fmt::format(
      "per tick r = {:g} - dt * ({:g} |goal - p|^2 + {:g} |v|^2 + {:g} |w|^2 + {:g} |a|^2 + "
      "{:g} |goal - p|), dt = {:g} s, a = the applied action; on the crashing tick {:g} "
      "replaces the alive bonus",
      r.alive, r.position, r.velocity, r.body_rate, r.action, r.position_abs, config.tick_s(),
      r.crash);
  spec.terminations = fmt::format(
      "terminated (loss) on a crash: CG below {:g} m (ground), outside [{:g}, {:g}] x [{:g}, "
      "{:g}] x [{:g}, {:g}] m (bounds), a physics crash / out-of-bounds event, or a NaN/Inf "
      "state; truncated at {} ticks; win = success at tick {} (within {:g} m, below {:g} m/s) "
      "and no crash",
      config.ground_height_m, config.bounds_min_m[0], config.bounds_max_m[0],
      config.bounds_min_m[1], config.bounds_max_m[1], config.bounds_min_m[2],
      config.bounds_max_m[2], config.max_ticks(), config.success_tick(),
      config.success_distance_m, config.success_speed_mps);
  spec.episode_stats = {"final_distance_m", "final_speed_mps", "success", "crashed"};
  spec.Validate();
  return spec;
}

FlightEnv::FlightEnv(const FlightConfig& config)
    : config_(config),
      level_(ParseActionLevel(config.action.level)),
      noisy_(ParseObservationSource(config.observation.sensors) == ObservationSource::kNoisy),
      spec_(MakeEnvSpec(config)),
      // The world's own rng is never drawn from (no SpawnInRegions): all randomness comes
      // from the Rng passed to Reset.
      world_(FlightScene(), config.physics, /*seed=*/0) {
  const physics::QuadrotorParams airframe = physics::LoadAirframeByName(config_.airframe);
  hover_ = physics::HoverSignal(airframe);
  ThrowUnless(hover_ > 0 && hover_ < 1,
              "airframe '{}' cannot hover (hover signal {}); the flight env needs one that can",
              config_.airframe, hover_);
  world_.set_drone_collisions(false);
  world_.AddDrone(airframe, config_.control,
                  physics::HoveringState(airframe, Eigen::Vector3d(0, 0, 1), 0.0), "drone");
  max_ticks_ = config_.max_ticks();
  success_tick_ = config_.success_tick();
  if (noisy_) world_.ConfigureSensors(config_.sensors);
}

void FlightEnv::Reset(Rng& rng) {
  const auto& c = config_;
  Eigen::Vector3d goal, p, v, w;
  for (int a = 0; a < 3; ++a) goal[a] = rng.Uniform(c.goal_min_m[a], c.goal_max_m[a]);
  for (int a = 0; a < 3; ++a) p[a] = rng.Uniform(c.start_min_m[a], c.start_max_m[a]);
  for (int a = 0; a < 3; ++a) v[a] = rng.Uniform(-c.start_speed_mps, c.start_speed_mps);
  const double roll = rng.Uniform(-c.start_tilt_rad, c.start_tilt_rad);
  const double pitch = rng.Uniform(-c.start_tilt_rad, c.start_tilt_rad);
  const double yaw = rng.Uniform(-c.start_yaw_rad, c.start_yaw_rad);
  for (int a = 0; a < 3; ++a) w[a] = rng.Uniform(-c.start_rate_radps, c.start_rate_radps);
  physics::QuadrotorState s = physics::HoveringState(world_.airframe(0), p, 0.0);
  s.q_WB = math::QuatFromEuler(roll, pitch, yaw);
  s.v_WB = v;
  s.w_WB_B = w;
  world_.SetDroneState(0, s);
  if (noisy_) world_.ResetSensors(0, rng.NextU64(), /*hot=*/true);
  goal_ = goal;
  StartEpisode();
}

void FlightEnv::ResetTo(const physics::QuadrotorState& state, const Eigen::Vector3d& goal) {
  ThrowUnless(goal.allFinite(), "FlightEnv::ResetTo: non-finite goal");
  world_.SetDroneState(0, state);
  if (noisy_) world_.ResetSensors(0, /*seed=*/0, /*hot=*/true);
  goal_ = goal;
  StartEpisode();
}

void FlightEnv::StartEpisode() {
  prev_action_.fill(0.f);
  tick_ = 0;
  done_ = false;
  success_ = false;
  crash_ = CrashKind::kNone;
  reward_ = 0.f;
  episode_reward_ = 0.0;
}

StepOutcome FlightEnv::Step(std::span<const float> actions) {
  ThrowUnless(!done_, "flight env: Step after the episode ended (call Reset)");
  ThrowUnless(actions.size() == kFlightActionDim, "flight env: {} action numbers, expected {}",
              actions.size(), kFlightActionDim);
  // 1. Sanitise: non-finite -> 0, clip to [-1, 1].
  bool bad = false;
  std::array<double, kFlightActionDim> a{};
  for (int k = 0; k < kFlightActionDim; ++k) {
    const float x = actions[k];
    if (!std::isfinite(x)) {
      bad = true;
      a[k] = 0.0;
    } else {
      a[k] = std::clamp(static_cast<double>(x), -1.0, 1.0);
    }
    prev_action_[k] = static_cast<float>(a[k]);
  }
  if (bad) ++sanitized_actions_;

  // 2. The command of the configured level (always valid: throttle/motors clipped to [0, 1]).
  const auto& ac = config_.action;
  control::Command cmd;
  switch (level_) {
    case ActionLevel::kRates:
      cmd = control::Command::Rates(a[0] * ac.max_rate_radps, a[1] * ac.max_rate_radps,
                                    a[2] * ac.max_rate_radps,
                                    std::clamp(hover_ + a[3] * ac.throttle_range, 0.0, 1.0));
      break;
    case ActionLevel::kVelocity:
      cmd = control::Command::VelocityYawRate(
          Eigen::Vector3d(a[0], a[1], a[2]) * ac.max_speed_mps, a[3] * ac.max_yaw_rate_radps);
      break;
    case ActionLevel::kMotors:
      cmd = control::Command::Motors(std::clamp(hover_ + a[0] * ac.motor_range, 0.0, 1.0),
                                     std::clamp(hover_ + a[1] * ac.motor_range, 0.0, 1.0),
                                     std::clamp(hover_ + a[2] * ac.motor_range, 0.0, 1.0),
                                     std::clamp(hover_ + a[3] * ac.motor_range, 0.0, 1.0));
      break;
  }
  world_.SetCommand(0, cmd);

  // 3. One tick.
  world_.Step(1);
  ++tick_;
  const physics::QuadrotorState& x = world_.state(0);

  // 4. Terminations.
  const bool finite = x.p_WB.allFinite() && x.v_WB.allFinite() && x.w_WB_B.allFinite() &&
                      x.q_WB.coeffs().allFinite();
  if (x.invalid || !finite) {
    crash_ = CrashKind::kInvalid;
    ++invalid_states_;
  } else {
    for (const world::WorldEvent& e : world_.events()) {
      if (e.kind == world::WorldEvent::Kind::kCrash ||
          e.kind == world::WorldEvent::Kind::kOutOfBounds)
        crash_ = CrashKind::kPhysics;
    }
    if (x.p_WB.z() < world_.scene().ground_z + config_.ground_height_m) {
      crash_ = CrashKind::kGround;
    } else {
      for (int k = 0; k < 3; ++k) {
        if (x.p_WB[k] < config_.bounds_min_m[k] || x.p_WB[k] > config_.bounds_max_m[k])
          crash_ = CrashKind::kBounds;
      }
    }
  }
  const bool crashed = crash_ != CrashKind::kNone;

  // 5. Reward.
  const auto& rw = config_.reward;
  double r = crashed ? rw.crash : rw.alive;
  if (finite) {
    const double a2 = a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + a[3] * a[3];
    r -= config_.tick_s() * (rw.position * (goal_ - x.p_WB).squaredNorm() +
                             rw.velocity * x.v_WB.squaredNorm() +
                             rw.body_rate * x.w_WB_B.squaredNorm() + rw.action * a2 +
                             rw.position_abs * (goal_ - x.p_WB).norm());
  }
  if (!std::isfinite(r)) r = rw.crash;
  reward_ = static_cast<float>(r);
  episode_reward_ += reward_;

  // 6. Success metric, time limit.
  if (!crashed && tick_ == success_tick_) {
    success_ = (goal_ - x.p_WB).norm() < config_.success_distance_m &&
               x.v_WB.norm() < config_.success_speed_mps;
  }
  StepOutcome o;
  o.terminated = crashed;
  o.truncated = !crashed && tick_ >= max_ticks_;
  o.loss = crashed;
  o.win = o.truncated && success_;
  done_ = o.terminated || o.truncated;
  return o;
}

void FlightEnv::WriteObservation(const ObsView& out) const {
  out.Check(spec_);
  const physics::QuadrotorState& x = world_.state(0);
  auto put = [](float* dst, double v) {
    const float f = static_cast<float>(v);
    *dst = std::isfinite(f) ? f : 0.f;
  };
  // The truth, or what the sensors read (a sensor that is off leaves the truth).
  const Eigen::Vector3d* p = &x.p_WB;
  const Eigen::Vector3d* v = &x.v_WB;
  const Eigen::Vector3d* w = &x.w_WB_B;
  const Eigen::Quaterniond* q = &x.q_WB;
  if (noisy_) {
    const auto& sn = world_.sensor_settings();
    if (sn.gps.enabled) {
      const world::sensors::GpsReading& gps = world_.ReadGps(0);
      p = &gps.p_W;
      v = &gps.v_W;
    }
    if (sn.imu.enabled) {
      const world::sensors::ImuReading& imu = world_.ReadImu(0);
      w = &imu.angular_velocity_B;
      q = &imu.orientation;
    }
  }
  const Eigen::Vector3d e = goal_ - *p;
  for (int k = 0; k < 3; ++k) {
    put(&out[kGoalError][k], e[k]);
    put(&out[kVelocity][k], (*v)[k]);
    put(&out[kBodyRates][k], (*w)[k]);
  }
  const Eigen::Matrix3d R = q->normalized().toRotationMatrix();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      float* dst = &out[kRotation][3 * i + j];
      put(dst, R(i, j));
      *dst = std::clamp(*dst, -1.f, 1.f);
    }
  }
  for (int k = 0; k < kFlightActionDim; ++k) out[kPrevAction][k] = prev_action_[k];
}

EpisodeStats FlightEnv::Episode() const {
  const physics::QuadrotorState& x = world_.state(0);
  EpisodeStats s;
  s.team_reward = episode_reward_;
  s.length = tick_;
  s.loss = crash_ != CrashKind::kNone;
  s.win = !s.loss && success_ && tick_ >= max_ticks_;
  s.extra[kFinalDistanceStat] = (goal_ - x.p_WB).norm();
  s.extra[kFinalSpeedStat] = x.v_WB.norm();
  s.extra[kSuccessStat] = success_ ? 1.0 : 0.0;
  s.extra[kCrashedStat] = s.loss ? 1.0 : 0.0;
  return s;
}

uint64_t FlightEnv::StateHash() const {
  uint64_t h = HashCombine(world_.StateHash(), static_cast<uint64_t>(tick_));
  for (int a = 0; a < 3; ++a) h = HashCombine(h, Bits(goal_[a]));
  for (float f : prev_action_) h = HashCombine(h, std::bit_cast<uint32_t>(f));
  h = HashCombine(h, (done_ ? 1u : 0u) | (success_ ? 2u : 0u) |
                         (static_cast<uint64_t>(crash_) << 2));
  return h;
}

}  // namespace counterswarm::env::flight
