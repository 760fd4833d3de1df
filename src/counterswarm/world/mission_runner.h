// Executes a Mission (world/mission.h) for one drone of a World, one control tick at a
// time: Update() before each World::Step(1) issues the step's command when the step starts
// and checks its completion condition afterwards.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "counterswarm/world/mission.h"
#include "counterswarm/world/world.h"

namespace counterswarm::world {

/// Outcome of one mission step.
struct StepOutcome {
  std::string action;
  bool succeeded = false;  // completion condition met before timeout_s, or the timed step
                           // ran its duration (and no crash, no lost altitude)
  bool timed_out = false;
  // "succeeded", "timed_out", "altitude_lost" (hover), "crashed" (during the step) or
  // "not_run" (after a crash)
  std::string result;
  double start_s = 0.0;    // s, world time when the step started
  double end_s = 0.0;      // s, world time when it ended
};

class MissionRunner {
 public:
  /// Runs `mission` on drone `drone` of `world` (both borrowed; the mission is copied).
  /// Targets of frame "start" are offsets from the drone's position at construction.
  /// Throws Error for an invalid mission and for a goto target, path waypoint or altitude
  /// target outside the world bounds.
  MissionRunner(const Mission& mission, World* world, int drone);

  /// Call once before every World::Step(1): advances through finished steps and issues the
  /// command of the current one. Does nothing once the mission is finished.
  void Update();

  bool finished() const { return current_ >= mission_.steps.size(); }
  /// Every step succeeded and the drone never crashed.
  bool completed() const;
  /// Index of the running step (== steps.size() when finished).
  size_t current_step() const { return current_; }
  const std::vector<StepOutcome>& outcomes() const { return outcomes_; }
  const Mission& mission() const { return mission_; }

 private:
  void StartStep();
  bool StepDone(const MissionStep& step) const;
  /// Re-issues the path step's velocity toward its carrot (every tick of a path step).
  void FollowPath(const MissionStep& step);
  Eigen::Vector3d Target(const MissionStep& step) const;
  /// A point of `step` given in the mission frame (offset from the start, or world).
  Eigen::Vector3d InFrame(double x, double y, double z) const;
  double HeadingFor(const MissionStep& step) const;

  Mission mission_;
  World* world_;
  int drone_;
  Eigen::Vector3d start_p_W_;
  size_t current_ = 0;
  bool started_ = false;  // the current step's command has been issued
  double step_start_s_ = 0.0;
  double step_yaw_rad_ = 0.0;  // heading used by the current step
  double step_start_z_ = 0.0;  // altitude at the step start (hover's altitude check)
  // path step: start point then waypoints (world), the segment being followed, and whether
  // the final approach (a goto of the last waypoint) has been issued
  std::vector<Eigen::Vector3d> path_;
  size_t path_segment_ = 0;
  bool path_final_ = false;
  std::vector<StepOutcome> outcomes_;
};

}  // namespace counterswarm::world
