#include "counterswarm/world/mission.h"

#include <cmath>

#include "counterswarm/common/check.h"

namespace counterswarm::world {

void MissionStep::Validate() const {
  ThrowUnless(action == "takeoff" || action == "goto" || action == "velocity" ||
                  action == "hover" || action == "yaw" || action == "land",
              "action must be one of takeoff, goto, velocity, hover, yaw, land; got \"{}\"",
              action);
  for (double x : target_m) ThrowUnless(std::isfinite(x), "target_m must be finite");
  for (double x : velocity_mps) {
    ThrowUnless(std::isfinite(x) && std::abs(x) <= 50.0,
                "velocity_mps entries must be finite and within +-50 m/s, got {}", x);
  }
  ThrowUnless(std::isfinite(altitude_m) && altitude_m > 0 && altitude_m < 500,
              "altitude_m must be in (0, 500) m, got {}", altitude_m);
  ThrowUnless(speed_mps > 0 && speed_mps <= 50, "speed_mps must be in (0, 50] m/s, got {}",
              speed_mps);
  ThrowUnless(std::isfinite(yaw_deg), "yaw_deg must be finite, got {}", yaw_deg);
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
