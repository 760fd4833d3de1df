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
  bool succeeded = false;  // completion condition met before timeout_s (and no crash)
  bool timed_out = false;
  double start_s = 0.0;    // s, world time when the step started
  double end_s = 0.0;      // s, world time when it ended
};

class MissionRunner {
 public:
  /// Runs `mission` on drone `drone` of `world` (both borrowed; the mission is copied).
  /// Targets of frame "start" are offsets from the drone's position at construction.
  /// Throws Error for an invalid mission and for a goto target outside the world bounds.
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
  Eigen::Vector3d Target(const MissionStep& step) const;

  Mission mission_;
  World* world_;
  int drone_;
  Eigen::Vector3d start_p_W_;
  size_t current_ = 0;
  bool started_ = false;  // the current step's command has been issued
  double step_start_s_ = 0.0;
  double step_yaw_rad_ = 0.0;  // heading used by the current step
  std::vector<StepOutcome> outcomes_;
};

}  // namespace counterswarm::world
