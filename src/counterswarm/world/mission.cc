#include "counterswarm/world/mission.h"

#include <cmath>

#include "counterswarm/common/check.h"
#include "counterswarm/world/config_file.h"

namespace counterswarm::world {

void MissionStep::Validate() const {
  ThrowUnless(action == "takeoff" || action == "goto" || action == "velocity" ||
                  action == "hover" || action == "yaw" || action == "land",
              "action must be one of takeoff, goto, velocity, hover, yaw, land; got \"{}\"",
              action);
  // The world bounds are checked when the mission runs in a world (MissionRunner); this
  // limit also holds where the bounds are off.
  for (double x : target_m) {
    ThrowUnless(std::isfinite(x) && std::abs(x) <= 1e5,
                "target_m entries must be finite and within ±100000 m, got [{}, {}, {}]",
                target_m[0], target_m[1], target_m[2]);
  }
  for (double x : velocity_mps) {
    ThrowUnless(std::isfinite(x) && std::abs(x) <= 50.0,
                "velocity_mps entries must be finite and within +-50 m/s, got {}", x);
  }
  ThrowUnless(std::isfinite(altitude_m) && altitude_m > 0 && altitude_m < 500,
              "altitude_m must be in (0, 500) m, got {}", altitude_m);
  ThrowUnless(speed_mps > 0 && speed_mps <= 50, "speed_mps must be in (0, 50] m/s, got {}",
              speed_mps);
  ThrowUnless(std::isfinite(yaw_deg) && std::abs(yaw_deg) <= 360,
              "yaw_deg must be in [-360, 360] deg, got {}", yaw_deg);
  ThrowUnless(duration_s >= 0 && duration_s < 3600, "duration_s must be in [0, 3600) s, got {}",
              duration_s);
  ThrowUnless(tolerance_m > 0, "tolerance_m must be > 0, got {}", tolerance_m);
  ThrowUnless(tolerance_deg > 0, "tolerance_deg must be > 0, got {}", tolerance_deg);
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
