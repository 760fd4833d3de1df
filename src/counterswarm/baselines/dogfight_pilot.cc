#include "counterswarm/baselines/dogfight_pilot.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Core>

#include "counterswarm/common/check.h"
#include "counterswarm/env/dogfight/dogfight_env.h"
#include "counterswarm/math/rotations.h"

namespace counterswarm::baselines {

namespace {

constexpr double kPi = std::numbers::pi;

// An observation number: non-finite -> 0, then clipped to its declared bounds.
double Read(float x, double lo, double hi) {
  return std::isfinite(x) ? std::clamp(static_cast<double>(x), lo, hi) : 0.0;
}

float ClipAction(double a) {
  return std::isfinite(a) ? static_cast<float>(std::clamp(a, -1.0, 1.0)) : 0.f;
}

// v scaled down to norm <= cap.
Eigen::Vector3d Capped(const Eigen::Vector3d& v, double cap) {
  const double n = v.norm();
  return n > cap && n > 0.0 ? Eigen::Vector3d(v * (cap / n)) : v;
}

// World vector of (forward, left, up) components in the heading frame of yaw (c, s).
Eigen::Vector3d FromHeading(double c, double s, double f, double l, double u) {
  return {c * f - s * l, s * f + c * l, u};
}

void CheckParam(bool ok, const char* key, double value, const char* expected) {
  ThrowUnless(ok, "dogfight pilot: {} must be {}, got {}", key, expected, value);
}

}  // namespace

void DogfightPilotParams::Validate() const {
  auto finite = [](double x) { return std::isfinite(x); };
  CheckParam(finite(lead_time_s) && lead_time_s >= 0, "lead_time_s", lead_time_s, ">= 0 s");
  CheckParam(finite(yaw_gain_per_s) && yaw_gain_per_s > 0, "yaw_gain_per_s", yaw_gain_per_s,
             "> 0 1/s");
  CheckParam(finite(max_turn_rate_radps) && max_turn_rate_radps > 0, "max_turn_rate_radps",
             max_turn_rate_radps, "> 0 rad/s");
  CheckParam(finite(velocity_gain_per_s) && velocity_gain_per_s > 0, "velocity_gain_per_s",
             velocity_gain_per_s, "> 0 1/s");
  CheckParam(finite(max_accel_mps2) && max_accel_mps2 > 0, "max_accel_mps2", max_accel_mps2,
             "> 0 m/s²");
  CheckParam(finite(position_gain_per_s) && position_gain_per_s > 0, "position_gain_per_s",
             position_gain_per_s, "> 0 1/s");
  CheckParam(finite(altitude_gain_per_s) && altitude_gain_per_s > 0, "altitude_gain_per_s",
             altitude_gain_per_s, "> 0 1/s");
  CheckParam(finite(approach_speed_mps) && approach_speed_mps > 0, "approach_speed_mps",
             approach_speed_mps, "> 0 m/s");
  CheckParam(finite(standoff_m) && standoff_m >= 0, "standoff_m", standoff_m, ">= 0 m");
  CheckParam(finite(flank_angle_rad) && flank_angle_rad >= 0 && flank_angle_rad <= kPi,
             "flank_angle_rad", flank_angle_rad, "in [0, π] rad");
  CheckParam(finite(evade_cone_scale) && evade_cone_scale >= 1, "evade_cone_scale",
             evade_cone_scale, ">= 1");
  CheckParam(finite(evade_lookahead_s) && evade_lookahead_s >= 0, "evade_lookahead_s",
             evade_lookahead_s, ">= 0 s");
  CheckParam(finite(evade_speed_mps) && evade_speed_mps >= 0, "evade_speed_mps",
             evade_speed_mps, ">= 0 m/s");
  CheckParam(finite(evade_climb_mps) && evade_climb_mps >= 0, "evade_climb_mps",
             evade_climb_mps, ">= 0 m/s");
  CheckParam(finite(min_altitude_m) && min_altitude_m >= 0, "min_altitude_m", min_altitude_m,
             ">= 0 m");
  CheckParam(finite(ceiling_margin_m) && ceiling_margin_m >= 0, "ceiling_margin_m",
             ceiling_margin_m, ">= 0 m");
  CheckParam(finite(arena_margin_m) && arena_margin_m >= 0, "arena_margin_m", arena_margin_m,
             ">= 0 m");
}

DogfightPilot::DogfightPilot(const env::dogfight::DogfightConfig& env,
                             const DogfightPilotParams& params)
    : params_(params) {
  env.Validate();
  params_.Validate();
  egocentric_ = env::dogfight::ParseObsFrame(env.obs.frame) == env::dogfight::ObsFrame::kEgocentric;
  half_extent_m_ = env.arena_half_extent_m;
  half_ceiling_m_ = 0.5 * env.ceiling_m;
  max_speed_mps_ = env.action.max_speed_mps;
  relative_scale_m_ = env.obs.relative_scale_m;
  max_delta_speed_mps_ = env.action.max_delta_speed_mps;
  max_delta_yaw_rad_ = env.action.max_delta_yaw_rad;
  ceiling_m_ = env.ceiling_m;
  tick_s_ = env.tick_s();
  const env::dogfight::DogfightGeneration& row = env.Row(env.generation);
  cone_length_m_ = row.cone_length_m;
  cone_radius_m_ = row.cone_radius_m;
  const double top = ceiling_m_ - params_.ceiling_margin_m;
  ThrowUnless(params_.min_altitude_m < top,
              "dogfight pilot: min_altitude_m ({} m) must be below ceiling_m - ceiling_margin_m "
              "({} m)",
              params_.min_altitude_m, top);
  ThrowUnless(params_.arena_margin_m < half_extent_m_,
              "dogfight pilot: arena_margin_m ({} m) must be below arena_half_extent_m ({} m)",
              params_.arena_margin_m, half_extent_m_);
}

void DogfightPilot::Act(std::span<const float> obs, std::span<float> action) const {
  ThrowUnless(obs.size() >= static_cast<size_t>(kDogfightPilotObsDim),
              "dogfight pilot: observation has {} numbers, expected {}", obs.size(),
              kDogfightPilotObsDim);
  ThrowUnless(action.size() >= static_cast<size_t>(env::dogfight::kDogfightActionDim),
              "dogfight pilot: action has room for {} numbers, expected {}", action.size(),
              env::dogfight::kDogfightActionDim);
  ActOne(obs.data(), obs.data() + env::dogfight::kDroneObsDim, action.data());
}

void DogfightPilot::ActBatch(std::span<const float> obs, int64_t n, std::span<float> actions,
                             int stride) const {
  constexpr int64_t kA = env::dogfight::kDogfightActionDim;
  ThrowUnless(n >= 0, "dogfight pilot: batch size must be >= 0, got {}", n);
  ThrowUnless(stride >= kDogfightPilotObsDim,
              "dogfight pilot: observation rows of {} numbers, expected at least {}", stride,
              kDogfightPilotObsDim);
  ThrowUnless(static_cast<int64_t>(obs.size()) >= n * stride,
              "dogfight pilot: {} observation numbers for a batch of {} (need {})", obs.size(), n,
              n * stride);
  ThrowUnless(static_cast<int64_t>(actions.size()) >= n * kA,
              "dogfight pilot: room for {} action numbers for a batch of {} (need {})",
              actions.size(), n, n * kA);
  for (int64_t i = 0; i < n; ++i) {
    const float* row = obs.data() + i * stride;
    ActOne(row, row + env::dogfight::kDroneObsDim, actions.data() + i * kA);
  }
}

void DogfightPilot::ActFields(std::span<const float> self, std::span<const float> opponent,
                              int64_t n, std::span<float> actions) const {
  constexpr int64_t kA = env::dogfight::kDogfightActionDim;
  constexpr int64_t kD = env::dogfight::kDroneObsDim;
  ThrowUnless(n >= 0, "dogfight pilot: batch size must be >= 0, got {}", n);
  ThrowUnless(static_cast<int64_t>(self.size()) >= n * kD &&
                  static_cast<int64_t>(opponent.size()) >= n * kD,
              "dogfight pilot: {} self and {} opponent numbers for a batch of {} (need {} each)",
              self.size(), opponent.size(), n, n * kD);
  ThrowUnless(static_cast<int64_t>(actions.size()) >= n * kA,
              "dogfight pilot: room for {} action numbers for a batch of {} (need {})",
              actions.size(), n, n * kA);
  for (int64_t i = 0; i < n; ++i) {
    ActOne(self.data() + i * kD, opponent.data() + i * kD, actions.data() + i * kA);
  }
}

void DogfightPilot::ActOne(const float* o, const float* q, float* action) const {
  const DogfightPilotParams& P = params_;
  // --- Decode (the inverse of DogfightEnv::WriteObservation), everything to world ENU.
  const Eigen::Vector3d p_s(Read(o[0], -1, 1) * half_extent_m_, Read(o[1], -1, 1) * half_extent_m_,
                            (Read(o[2], -1, 1) + 1.0) * half_ceiling_m_);
  const double yaw_s = Read(o[6], -1, 1) * kPi;
  const double health_s = Read(o[7], 0, 1);
  const double cs = std::cos(yaw_s), ss = std::sin(yaw_s);
  Eigen::Vector3d v_s(Read(o[3], -2, 2), Read(o[4], -2, 2), Read(o[5], -2, 2));
  v_s *= max_speed_mps_;
  Eigen::Vector3d dp, v_o;
  double yaw_o;
  if (egocentric_) {
    v_s = FromHeading(cs, ss, v_s.x(), v_s.y(), v_s.z());
    dp = FromHeading(cs, ss, Read(q[0], -1, 1), Read(q[1], -1, 1), Read(q[2], -1, 1)) *
         relative_scale_m_;
    v_o = FromHeading(cs, ss, Read(q[3], -2, 2), Read(q[4], -2, 2), Read(q[5], -2, 2)) *
          max_speed_mps_;
    yaw_o = yaw_s + Read(q[6], -1, 1) * kPi;
  } else {
    const Eigen::Vector3d p_o(Read(q[0], -1, 1) * half_extent_m_,
                              Read(q[1], -1, 1) * half_extent_m_,
                              (Read(q[2], -1, 1) + 1.0) * half_ceiling_m_);
    dp = p_o - p_s;
    v_o = Eigen::Vector3d(Read(q[3], -2, 2), Read(q[4], -2, 2), Read(q[5], -2, 2)) *
          max_speed_mps_;
    yaw_o = Read(q[6], -1, 1) * kPi;
  }
  const Eigen::Vector3d p_o = p_s + dp;

  // --- Aim: turn the heading onto the lead-predicted relative position.
  const Eigen::Vector3d r = dp + (v_o - v_s) * P.lead_time_s;
  double yaw_error = 0.0;
  if (r.x() * r.x() + r.y() * r.y() > 1e-4) {
    yaw_error = math::WrapAngle(std::atan2(r.y(), r.x()) - yaw_s);
  }

  // --- Position: a standoff point beside or behind the predicted opponent.
  const Eigen::Vector3d p_pred = p_o + v_o * P.lead_time_s;
  const Eigen::Vector2d h_o(std::cos(yaw_o), std::sin(yaw_o));  // opponent's cone axis
  Eigen::Vector2d u(p_s.x() - p_pred.x(), p_s.y() - p_pred.y());  // opponent -> self
  const double un = u.norm();
  u = un > 1e-6 ? Eigen::Vector2d(u / un) : Eigen::Vector2d(-h_o);
  // Rotate u towards the tail (−h_o) by at most flank_angle_rad; dead ahead -> to its left.
  const double cross = u.x() * (-h_o.y()) - u.y() * (-h_o.x());  // sin of the angle u -> tail
  const double dot = -u.dot(h_o);
  double to_tail = std::atan2(cross, dot);  // in (-π, π]
  if (std::abs(to_tail) >= kPi - 1e-9) to_tail = kPi;  // dead ahead: pass on its left
  const double turn = std::clamp(to_tail, -P.flank_angle_rad, P.flank_angle_rad);
  const double ct = std::cos(turn), st = std::sin(turn);
  const Eigen::Vector2d g(ct * u.x() - st * u.y(), st * u.x() + ct * u.y());
  const double top = ceiling_m_ - P.ceiling_margin_m;
  const double wall = half_extent_m_ - P.arena_margin_m;
  const Eigen::Vector3d goal(std::clamp(p_pred.x() + P.standoff_m * g.x(), -wall, wall),
                             std::clamp(p_pred.y() + P.standoff_m * g.y(), -wall, wall),
                             std::clamp(p_pred.z(), P.min_altitude_m, top));
  Eigen::Vector3d v_des(v_o.x() + P.position_gain_per_s * (goal.x() - p_s.x()),
                        v_o.y() + P.position_gain_per_s * (goal.y() - p_s.y()),
                        P.altitude_gain_per_s * (goal.z() - p_s.z()));
  // Do not follow the opponent's vertical speed into the ground or the ceiling.
  if (p_s.z() > P.min_altitude_m && p_s.z() < top) v_des.z() += v_o.z();
  v_des = Capped(v_des, P.approach_speed_mps);

  // --- Evade: inside the opponent's inflated cone now or evade_lookahead_s from now (at the
  // current relative velocity: the velocity loop needs about that long to turn us), or being
  // locked now.
  const Eigen::Vector3d h3(h_o.x(), h_o.y(), 0.0);
  const double L = cone_length_m_ * P.evade_cone_scale;
  const double R = cone_radius_m_ * P.evade_cone_scale;
  auto inflated_cone = [&](const Eigen::Vector3d& from_o) {
    const double a = from_o.dot(h3);
    return a >= 0.0 && a <= L && (from_o - a * h3).norm() <= R * a / L + 1.0;
  };
  const Eigen::Vector3d from_o = -dp;  // opponent -> self
  const Eigen::Vector3d from_o_ahead = from_o + (v_s - v_o) * P.evade_lookahead_s;
  const double along = from_o.dot(h3);
  if (inflated_cone(from_o) || inflated_cone(from_o_ahead) || health_s < 1.0) {
    // Stop closing in along the axis while outside the real cone length (wait out there
    // until the sidestep has taken us off the axis), then sidestep.
    if (P.evade_hold && along > cone_length_m_) {
      const double closing = -(v_des - v_o).dot(h3);  // speed towards the opponent along its axis
      if (closing > 0.0) v_des += closing * h3;
    }
    // Sidestep away from the axis on the side we will be on (we keep crossing rather than
    // reverse against the lag); exactly on it: to the opponent's left.
    const Eigen::Vector3d radial = from_o_ahead - from_o_ahead.dot(h3) * h3;
    Eigen::Vector2d side(radial.x(), radial.y());
    const double sn = side.norm();
    side = sn > 0.1 ? Eigen::Vector2d(side / sn) : Eigen::Vector2d(-h_o.y(), h_o.x());
    v_des.x() += P.evade_speed_mps * side.x();
    v_des.y() += P.evade_speed_mps * side.y();
    v_des.z() += p_s.z() < top ? P.evade_climb_mps : -P.evade_climb_mps;
    v_des = Capped(v_des, P.approach_speed_mps + P.evade_speed_mps);
  }

  // --- Actions: move the set-points at a rate proportional to the observed error.
  const Eigen::Vector3d dv =
      Capped((v_des - v_s) * P.velocity_gain_per_s, P.max_accel_mps2) * tick_s_;
  const double dyaw =
      std::clamp(P.yaw_gain_per_s * yaw_error, -P.max_turn_rate_radps, P.max_turn_rate_radps) *
      tick_s_;
  action[0] = ClipAction(dv.x() / max_delta_speed_mps_);
  action[1] = ClipAction(dv.y() / max_delta_speed_mps_);
  action[2] = ClipAction(dv.z() / max_delta_speed_mps_);
  action[3] = ClipAction(dyaw / max_delta_yaw_rad_);
}

}  // namespace counterswarm::baselines
