// Mission scripts: what `counterswarm fly` makes each drone do, as a TOML list of steps.
//
//   name = "square"
//   frame = "start"          # "start": targets are offsets from each drone's start position
//                            # (so several drones fly the same pattern side by side);
//                            # "world": targets are absolute world coordinates (ENU, m)
//   [[steps]]
//   action = "takeoff"       # takeoff | goto | velocity | hover | yaw | land
//   altitude_m = 3.0
//   [[steps]]
//   action = "goto"
//   target_m = [8.0, 0.0, 3.0]
//   speed_mps = 3.0
//
// Each step runs until its completion condition holds (see MissionStep) or until timeout_s;
// a timed-out step is recorded as failed and the mission moves on, so a drone still lands.
// The mission is "completed" when every step succeeded and the drone never crashed.
// docs/fly.md documents every key.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace counterswarm::world {

/// One step of a mission. Which keys matter depends on `action` (others are ignored):
///   takeoff   climb to altitude_m above the start; done within tolerance_m of it
///   goto      fly to target_m at up to speed_mps (facing yaw_deg if hold_yaw, else keeping
///             the heading); done within tolerance_m
///   velocity  fly velocity_mps (world frame) for duration_s, "headless": the heading is
///             held (at yaw_deg if hold_yaw, else at the heading of the step start)
///   hover     hold the current position for duration_s
///   yaw       rotate to yaw_deg (world, CCW from +x); done within tolerance_deg
///   land      descend and settle on the ground; done when the drone is landed
struct MissionStep {
  std::string action = "hover";
  std::array<double, 3> target_m = {0.0, 0.0, 3.0};      // m, goto target (see frame)
  std::array<double, 3> velocity_mps = {0.0, 0.0, 0.0};  // m/s, velocity command (world)
  double altitude_m = 3.0;     // m, takeoff height above the start position
  double speed_mps = 3.0;      // m/s, goto speed limit
  double yaw_deg = 0.0;        // deg, heading for yaw (and goto/velocity when hold_yaw)
  bool hold_yaw = false;       // goto/velocity: also command yaw_deg (else keep heading)
  double duration_s = 2.0;     // s, velocity and hover duration
  double tolerance_m = 0.5;    // m, goto/takeoff arrival radius
  double tolerance_deg = 3.0;  // deg, yaw arrival tolerance
  double timeout_s = 30.0;     // s, a step that takes longer fails (mission goes on)

  template <class V>
  void Visit(V& v) {
    v("action", action);
    v("target_m", target_m);
    v("velocity_mps", velocity_mps);
    v("altitude_m", altitude_m);
    v("speed_mps", speed_mps);
    v("yaw_deg", yaw_deg);
    v("hold_yaw", hold_yaw);
    v("duration_s", duration_s);
    v("tolerance_m", tolerance_m);
    v("tolerance_deg", tolerance_deg);
    v("timeout_s", timeout_s);
  }
  void Validate() const;
};

/// A mission script (the --mission file of `counterswarm fly`).
struct Mission {
  std::string name = "square";
  std::string frame = "start";  // "start" (offsets from each drone's start) or "world"
  std::vector<MissionStep> steps = DefaultSquareSteps();

  template <class V>
  void Visit(V& v) {
    v("name", name);
    v("frame", frame);
    v.List("steps", steps);
  }
  /// Checks the frame and each step; errors name the step index and key.
  void Validate() const;

  /// The built-in mission (configs/missions/square.toml): take off to 3 m, fly a 10 m
  /// square with a headless velocity leg, a yaw turn and hovers, return and land.
  static std::vector<MissionStep> DefaultSquareSteps();
};

/// Loads a mission file (strict, range errors naming FILE:LINE). A file without `steps`
/// (an empty file included) is an error naming the file: the built-in square is flown only
/// when no mission is given, never in place of a mission that lists nothing.
Mission LoadMission(const std::filesystem::path& path);

}  // namespace counterswarm::world
