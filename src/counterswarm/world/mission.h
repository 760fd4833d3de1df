// Mission scripts: what `counterswarm fly` makes each drone do, as a TOML list of steps.
//
//   name = "square"
//   frame = "start"          # "start": targets are offsets from each drone's start position
//                            # (so several drones fly the same pattern side by side);
//                            # "world": targets are absolute world coordinates (ENU, m)
//   [[steps]]
//   action = "takeoff"       # one of MissionActions(), see MissionStep
//   altitude_m = 3.0
//   [[steps]]
//   action = "goto"
//   target_m = [8.0, 0.0, 3.0]
//   speed_mps = 3.0
//
// A timed step runs for its duration_s; any other step until its completion condition holds
// (see MissionStep) or until timeout_s. A failed step (timed out, or a hover that lost
// altitude) is recorded and the mission moves on, so a drone still lands.
// The mission is "completed" when every step succeeded and the drone never crashed.
// docs/fly.md documents every key.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace counterswarm::world {

/// One step of a mission: one command mode of the drone API (world/world.h) with a duration
/// or a completion condition. Which keys matter depends on `action` (others are ignored):
///
///   position and heading (end on a completion condition, or fail at timeout_s)
///   takeoff            climb to altitude_m above the start; done within tolerance_m of it
///                      and slower than speed_tolerance_mps
///   goto               fly to target_m at up to speed_mps (facing yaw_deg if hold_yaw, else
///                      keeping the heading); done within tolerance_m and slower than
///                      speed_tolerance_mps
///   path               follow the polyline start → waypoints_m at speed_mps (a carrot
///                      lookahead_m ahead on the path; the last waypoint is approached as a
///                      goto); done like goto at the last waypoint
///   altitude           go to height z_m (AirSim's moveToZ), holding xy and heading; done
///                      within tolerance_m of it and slower than speed_tolerance_mps
///   yaw                rotate to yaw_deg (world, CCW from +x); done within tolerance_deg
///                      and turning slower than yaw_rate_tolerance_dps
///   land               descend and settle on the ground; done when landed and slower than
///                      0.1 m/s
///   timed (run for duration_s; timeout_s does not apply)
///   hover              hold the position of the step start; FAILS as soon as the drone is
///                      more than tolerance_m below the altitude of the step start
///   velocity           world velocity_mps, heading held (yaw_deg if hold_yaw, else the
///                      heading of the step start)
///   velocity_body      velocity_mps in the body frame of the step start (x forward, y left,
///                      z up; AirSim's moveByVelocityBodyFrame), heading held as above
///   velocity_yaw_rate  world velocity_mps while turning at yaw_rate_dps
///   yaw_rate           hold the position while turning at yaw_rate_dps
///   attitude           roll_deg, pitch_deg, heading (as velocity) + collective throttle
///   rates              body rates roll/pitch/yaw_rate_dps (FLU) + collective throttle
///   motors             per-rotor motor signals `motors` (PWM, [0, 1], rotor order of
///                      physics/quadrotor.h)
///   free               motors off (the drone falls)
struct MissionStep {
  std::string action = "hover";
  std::array<double, 3> target_m = {0.0, 0.0, 3.0};      // m, goto target (see frame)
  std::vector<double> waypoints_m;                       // m, path: x, y, z triples (see frame)
  std::array<double, 3> velocity_mps = {0.0, 0.0, 0.0};  // m/s, velocity command
  double altitude_m = 3.0;     // m, takeoff height above the start position
  double z_m = 3.0;            // m, altitude target (frame "start": above the start)
  double speed_mps = 3.0;      // m/s, goto and path speed limit
  double lookahead_m = 2.0;    // m, path: carrot distance ahead on the path
  double yaw_deg = 0.0;        // deg, heading for yaw (and others when hold_yaw)
  bool hold_yaw = false;       // goto/path/velocity*/attitude: command yaw_deg (else keep heading)
  double yaw_rate_dps = 0.0;   // deg/s, velocity_yaw_rate, yaw_rate, rates
  double roll_deg = 0.0;       // deg, attitude
  double pitch_deg = 0.0;      // deg, attitude
  double roll_rate_dps = 0.0;  // deg/s, rates (body x)
  double pitch_rate_dps = 0.0; // deg/s, rates (body y)
  double throttle = -1.0;      // attitude/rates collective in [0, 1]; -1: the hover signal
  std::array<double, 4> motors = {0.0, 0.0, 0.0, 0.0};  // motors: signal per rotor, [0, 1]
  double duration_s = 2.0;     // s, duration of the timed actions
  double tolerance_m = 0.5;    // m, arrival radius; hover: allowed altitude loss
  double speed_tolerance_mps = 0.3;     // m/s, arrival speed (takeoff, goto, path, altitude)
  double tolerance_deg = 3.0;           // deg, yaw arrival tolerance
  double yaw_rate_tolerance_dps = 5.0;  // deg/s, yaw arrival turn rate
  double timeout_s = 30.0;     // s, a conditional step that takes longer fails (mission goes on)

  template <class V>
  void Visit(V& v) {
    v("action", action);
    v("target_m", target_m);
    v("waypoints_m", waypoints_m);
    v("velocity_mps", velocity_mps);
    v("altitude_m", altitude_m);
    v("z_m", z_m);
    v("speed_mps", speed_mps);
    v("lookahead_m", lookahead_m);
    v("yaw_deg", yaw_deg);
    v("hold_yaw", hold_yaw);
    v("yaw_rate_dps", yaw_rate_dps);
    v("roll_deg", roll_deg);
    v("pitch_deg", pitch_deg);
    v("roll_rate_dps", roll_rate_dps);
    v("pitch_rate_dps", pitch_rate_dps);
    v("throttle", throttle);
    v("motors", motors);
    v("duration_s", duration_s);
    v("tolerance_m", tolerance_m);
    v("speed_tolerance_mps", speed_tolerance_mps);
    v("tolerance_deg", tolerance_deg);
    v("yaw_rate_tolerance_dps", yaw_rate_tolerance_dps);
    v("timeout_s", timeout_s);
  }
  void Validate() const;
  /// Whether the action runs for duration_s (else it ends on its completion condition).
  bool timed() const;
};

/// Every action name, in the order of the table above.
const std::vector<std::string>& MissionActions();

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
