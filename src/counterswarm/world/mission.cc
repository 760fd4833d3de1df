#include "counterswarm/world/mission.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "counterswarm/common/check.h"
#include "counterswarm/world/config_file.h"

namespace counterswarm::world {

const std::vector<std::string>& MissionActions() {
  static const std::vector<std::string> actions = {
      "takeoff", "goto",     "path",          "altitude",          "yaw",      "land",
      "hover",   "velocity", "velocity_body", "velocity_yaw_rate", "yaw_rate", "attitude",
      "rates",   "motors",   "free"};
  return actions;
}

bool MissionStep::timed() const {
  return action != "takeoff" && action != "goto" && action != "path" && action != "altitude" &&
         action != "yaw" && action != "land";
}

void MissionStep::Validate() const {
  const auto& actions = MissionActions();
  if (std::find(actions.begin(), actions.end(), action) == actions.end()) {
    throw Error(fmt::format("action must be one of {}; got \"{}\"", fmt::join(actions, ", "),
                            action));
  }
  // The world bounds are checked when the mission runs in a world (MissionRunner); this
  // limit also holds where the bounds are off.
  for (double x : target_m) {
    ThrowUnless(std::isfinite(x) && std::abs(x) <= 1e5,
                "target_m entries must be finite and within ±100000 m, got [{}, {}, {}]",
                target_m[0], target_m[1], target_m[2]);
  }
  ThrowUnless(waypoints_m.size() % 3 == 0,
              "waypoints_m must hold x, y, z triples [x0, y0, z0, x1, y1, z1, ...], got {} "
              "numbers",
              waypoints_m.size());
  ThrowUnless(waypoints_m.size() <= 3 * 10000, "waypoints_m holds at most 10000 points, got {}",
              waypoints_m.size() / 3);
  for (double x : waypoints_m) {
    ThrowUnless(std::isfinite(x) && std::abs(x) <= 1e5,
                "waypoints_m entries must be finite and within ±100000 m, got {}", x);
  }
  ThrowUnless(action != "path" || !waypoints_m.empty(),
              "a path step needs waypoints_m (x, y, z triples), got none");
  for (double x : velocity_mps) {
    ThrowUnless(std::isfinite(x) && std::abs(x) <= 50.0,
                "velocity_mps entries must be finite and within +-50 m/s, got {}", x);
  }
  ThrowUnless(std::isfinite(altitude_m) && altitude_m > 0 && altitude_m < 500,
              "altitude_m must be in (0, 500) m, got {}", altitude_m);
  ThrowUnless(std::isfinite(z_m) && std::abs(z_m) <= 1e5,
              "z_m must be finite and within ±100000 m, got {}", z_m);
  ThrowUnless(speed_mps > 0 && speed_mps <= 50, "speed_mps must be in (0, 50] m/s, got {}",
              speed_mps);
  ThrowUnless(lookahead_m > 0 && lookahead_m <= 100, "lookahead_m must be in (0, 100] m, got {}",
              lookahead_m);
  ThrowUnless(std::isfinite(yaw_deg) && std::abs(yaw_deg) <= 360,
              "yaw_deg must be in [-360, 360] deg, got {}", yaw_deg);
  for (const auto& [key, rate] : {std::pair{"yaw_rate_dps", yaw_rate_dps},
                                  std::pair{"roll_rate_dps", roll_rate_dps},
                                  std::pair{"pitch_rate_dps", pitch_rate_dps}}) {
    ThrowUnless(std::isfinite(rate) && std::abs(rate) <= 2000,
                "{} must be in [-2000, 2000] deg/s, got {}", key, rate);
  }
  ThrowUnless(std::isfinite(roll_deg) && std::abs(roll_deg) <= 90,
              "roll_deg must be in [-90, 90] deg, got {}", roll_deg);
  ThrowUnless(std::isfinite(pitch_deg) && std::abs(pitch_deg) <= 90,
              "pitch_deg must be in [-90, 90] deg, got {}", pitch_deg);
  ThrowUnless(throttle == -1.0 || (throttle >= 0 && throttle <= 1),
              "throttle must be in [0, 1] or -1 (the hover signal), got {}", throttle);
  for (double u : motors) {
    ThrowUnless(u >= 0 && u <= 1, "motors entries must be in [0, 1], got [{}, {}, {}, {}]",
                motors[0], motors[1], motors[2], motors[3]);
  }
  ThrowUnless(duration_s >= 0 && duration_s < 3600, "duration_s must be in [0, 3600) s, got {}",
              duration_s);
  ThrowUnless(tolerance_m > 0, "tolerance_m must be > 0, got {}", tolerance_m);
  ThrowUnless(speed_tolerance_mps > 0, "speed_tolerance_mps must be > 0, got {}",
              speed_tolerance_mps);
  ThrowUnless(tolerance_deg > 0, "tolerance_deg must be > 0, got {}", tolerance_deg);
  ThrowUnless(yaw_rate_tolerance_dps > 0, "yaw_rate_tolerance_dps must be > 0, got {}",
              yaw_rate_tolerance_dps);
  ThrowUnless(timeout_s > 0 && timeout_s < 36000, "timeout_s must be in (0, 36000) s, got {}",
              timeout_s);
}

void Mission::Validate() const {
  ThrowUnless(frame == "start" || frame == "world",
              "mission.frame must be \"start\" or \"world\", got \"{}\"", frame);
  ThrowUnless(!steps.empty(), "mission '{}' has no steps ([[steps]] tables)", name);
  for (size_t i = 0; i < steps.size(); ++i) {
    try {
      steps[i].Validate();
    } catch (const Error& e) {
      throw Error("mission step " + std::to_string(i) + " (steps[" + std::to_string(i) +
                  "]): " + e.what());
    }
  }
}

Mission LoadMission(const std::filesystem::path& path) {
  const toml::table t = config::ParseTomlFile(path);
  ThrowUnless(t.contains("steps"),
              "{}: mission has no steps (no [[steps]] tables); the built-in square "
              "(configs/missions/square.toml) is flown only when no mission is given",
              path.string());
  return FromTableLocated<Mission>(t, path.string());
}

std::vector<MissionStep> Mission::DefaultSquareSteps() {
  std::vector<MissionStep> s;
  auto add = [&s](const std::string& action) -> MissionStep& {
    s.emplace_back();
    s.back().action = action;
    return s.back();
  };
  add("takeoff").altitude_m = 3.0;
  add("hover").duration_s = 1.0;
  const std::array<std::array<double, 3>, 3> corners = {{{10, 0, 3}, {10, 10, 4}, {0, 10, 4}}};
  for (const auto& c : corners) {
    MissionStep& g = add("goto");
    g.target_m = c;
    g.speed_mps = 4.0;
  }
  MissionStep& y = add("yaw");
  y.yaw_deg = -90.0;
  MissionStep& v = add("velocity");  // headless: travel -y while facing -y, then keep heading
  v.velocity_mps = {0.0, -2.0, -0.2};
  v.duration_s = 3.0;
  MissionStep& home = add("goto");
  home.target_m = {0, 0, 3};
  home.speed_mps = 3.0;
  add("hover").duration_s = 1.0;
  add("land").timeout_s = 30.0;
  return s;
}

}  // namespace counterswarm::world
