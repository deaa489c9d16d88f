// NMPC solve time per control step (target: ≤ 10 ms median at N = 20 on one core).
//
// Each benchmark iteration is one control step of a closed loop: build the terrain-following
// reference, solve the warm-started NMPC (fixed iteration budget, one thread), apply the first
// input to the model. Run with --benchmark_repetitions=N to get the median over repetitions.

#include <benchmark/benchmark.h>

#include <cmath>

#include "reefmap/core/navigation/multirotor_model.h"
#include "reefmap/core/navigation/nmpc.h"

namespace reefmap {
namespace {

// Scarp: the reference keeps changing, so every step needs real iterations.
double Scarp(double x, double) {
  return 10.0 * (1.0 + std::tanh((std::fmod(x, 120.0) - 40.0) / 12.0));
}
double Flat(double, double) { return 0.0; }

void RunControlSteps(benchmark::State& state, NmpcJacobian jacobian,
                     double (*terrain)(double, double)) {
  NmpcOptions o;
  o.horizon_steps = static_cast<int>(state.range(0));
  o.jacobian = jacobian;
  NmpcController nmpc(o);
  TerrainFollowingReferenceOptions r;
  MultirotorState x = MultirotorState::Zero();
  x[2] = 5.0;
  double iterations = 0.0;
  for (auto _ : state) {
    const NmpcReference ref = TerrainFollowingReference(x, terrain, r, o);
    const NmpcSolution sol = nmpc.Solve(x, ref);
    iterations += sol.iterations;
    x = SimulateMultirotor(o.model, x, sol.inputs[0], o.step_s);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["iterations_per_step"] = benchmark::Counter(iterations / state.iterations());
}

void BM_NmpcStepScarpAutoDiff(benchmark::State& state) {
  RunControlSteps(state, NmpcJacobian::kAutoDiff, Scarp);
}
void BM_NmpcStepFlatAutoDiff(benchmark::State& state) {
  RunControlSteps(state, NmpcJacobian::kAutoDiff, Flat);
}
void BM_NmpcStepScarpNumericDiff(benchmark::State& state) {
  RunControlSteps(state, NmpcJacobian::kNumericDiff, Scarp);
}

BENCHMARK(BM_NmpcStepScarpAutoDiff)->Arg(20)->Arg(40)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NmpcStepFlatAutoDiff)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NmpcStepScarpNumericDiff)->Arg(20)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace reefmap

BENCHMARK_MAIN();
