// Suite "physics": quadrotor substeps per second on one core, for one drone and for a
// batch of 1024 drones (a plain loop over a vector of states, as a batched env steps them),
// with the motors commanded directly ("open loop") and with the full control cascade
// computing the motor signals every substep. Counters:
//   items_per_second  substeps (drone-steps) per second
//   rtf               real-time factor at the default 2 ms substep / 50 Hz control:
//                     simulated drone-seconds per wall-clock second (all drones together)
// Run: counterswarm bench physics [-- --benchmark_format=json ...]
#include <benchmark/benchmark.h>

#include <vector>

#include "bench_registry.h"
#include "counterswarm/control/cascade.h"
#include "counterswarm/physics/airframe.h"
#include "counterswarm/physics/dynamics.h"

namespace counterswarm::bench {
namespace {

using physics::QuadrotorState;

struct Fixture {
  physics::QuadrotorParams airframe = physics::GenericQuad();
  physics::PhysicsParams physics;
  physics::Scene scene;
  control::CascadeParams cascade;
};

// Drones hovering on a grid, each with its own command (so the batch is not one repeated case).
std::vector<QuadrotorState> Grid(const Fixture& f, int n) {
  std::vector<QuadrotorState> xs;
  xs.reserve(n);
  for (int i = 0; i < n; ++i) {
    xs.push_back(physics::HoveringState(f.airframe, Eigen::Vector3d(2.0 * (i % 32), 2.0 * (i / 32), 10), 0.01 * i,
                                        f.physics.DensityRatioAt(10)));
  }
  return xs;
}

control::Command CommandFor(int i) {
  // A moving target: velocity commands exercise every stage (position would too).
  return control::Command::VelocityHeadless(Eigen::Vector3d(1.0 + 0.001 * i, 0.5, 0.1), 0.2);
}

// Fraction of drones airborne at the end: a benchmark of resting drones would measure the
// cheap landed path, so this must read 1.
double Airborne(const std::vector<QuadrotorState>& xs) {
  int n = 0;
  for (const auto& x : xs) n += !x.landed && !x.invalid;
  return static_cast<double>(n) / xs.size();
}

void SetCounters(benchmark::State& state, const Fixture& f, int drones) {
  const double steps = static_cast<double>(state.iterations()) * drones;
  state.SetItemsProcessed(static_cast<int64_t>(steps));
  state.counters["rtf"] = benchmark::Counter(steps * f.physics.substep_s, benchmark::Counter::kIsRate);
  state.counters["drones"] = drones;
}

void BM_OpenLoop(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Fixture f;
  std::vector<QuadrotorState> xs = Grid(f, n);
  std::vector<physics::MotorCommand> cmds(n);
  const double u = physics::HoverSignal(f.airframe, f.physics.DensityRatioAt(10));
  for (int i = 0; i < n; ++i) cmds[i].u = {u, u, u, u};  // exact hover at 10 m: stays airborne
  int k = 0;
  for (auto _ : state) {
    for (int i = 0; i < n; ++i) {
      physics::ContactEvent e;
      physics::StepQuadrotor(f.airframe, f.scene, f.physics, cmds[i], &xs[i], &e);
    }
    benchmark::DoNotOptimize(xs.data());
    // Keep drones airborne and valid over long runs (outside the measured work is fine too,
    // but a reset every 50 000 steps costs nothing measurable).
    if (++k == 50000) {
      k = 0;
      state.counters["airborne"] = Airborne(xs);
      xs = Grid(f, n);
    }
  }
  SetCounters(state, f, n);
  state.counters["airborne"] = Airborne(xs);
}

void BM_Cascade(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Fixture f;
  std::vector<QuadrotorState> xs = Grid(f, n);
  std::vector<control::CascadeState> cs(n);
  std::vector<control::Command> cmds(n);
  for (int i = 0; i < n; ++i) cmds[i] = CommandFor(i);
  int k = 0;
  for (auto _ : state) {
    for (int i = 0; i < n; ++i) {
      const physics::MotorCommand m =
          control::CascadeStep(f.cascade, &cs[i], cmds[i], xs[i], f.airframe, f.physics.substep_s);
      physics::ContactEvent e;
      physics::StepQuadrotor(f.airframe, f.scene, f.physics, m, &xs[i], &e);
    }
    benchmark::DoNotOptimize(xs.data());
    if (++k == 50000) {
      k = 0;
      state.counters["airborne"] = Airborne(xs);
      xs = Grid(f, n);
    }
  }
  SetCounters(state, f, n);
  state.counters["airborne"] = Airborne(xs);
}

// One 50 Hz control tick (10 substeps) through the public tick helper, with 64 boxes in
// the scene, as `counterswarm fly` in the blocks world steps it.
void BM_ControlledTickBlocks(benchmark::State& state) {
  Fixture f;
  for (int i = 0; i < 64; ++i) {
    const Eigen::Vector3d c(-100 + 25.0 * (i % 8), -100 + 25.0 * (i / 8), 0);
    f.scene.boxes.push_back(physics::Box{c - Eigen::Vector3d(2, 2, 0), c + Eigen::Vector3d(2, 2, 8)});
  }
  QuadrotorState x = physics::HoveringState(f.airframe, Eigen::Vector3d(0, 0, 15), 0);
  control::CascadeState cs;
  const control::Command cmd = CommandFor(0);
  int k = 0;
  for (auto _ : state) {
    physics::ContactEvent e;
    control::StepControlledTick(f.cascade, &cs, cmd, f.airframe, f.scene, f.physics, &x, &e);
    benchmark::DoNotOptimize(x);
    if (++k == 5000) {
      k = 0;
      x = physics::HoveringState(f.airframe, Eigen::Vector3d(0, 0, 15), 0);
    }
  }
  SetCounters(state, f, f.physics.substeps_per_tick);
  state.counters["airborne"] = !x.landed && !x.invalid;
}

RegisterSuite suite("physics", "quadrotor substeps/s (1 and 1024 drones, with and without the cascade)", [] {
  benchmark::RegisterBenchmark("physics/open_loop", BM_OpenLoop)->Arg(1)->Arg(1024)->ArgName("drones");
  benchmark::RegisterBenchmark("physics/cascade", BM_Cascade)->Arg(1)->Arg(1024)->ArgName("drones");
  benchmark::RegisterBenchmark("physics/controlled_tick_64_boxes", BM_ControlledTickBlocks);
});

}  // namespace
}  // namespace counterswarm::bench
