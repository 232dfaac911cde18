// Benchmarks of the grid model on the IEEE 68-bus case:
//  - power flow + Kron reduction + linearization + ZOH discretization (target <= 50 ms);
//  - a 20 s 6th-order simulation at dt = 0.01 s with a three-phase fault (target <= 0.2 s),
//    under the LQR reference gain (the open loop loses synchronism within 3 s).
// Run: build/bench/wadc_bench --benchmark_repetitions=7 --benchmark_report_aggregates_only
// The peak resident memory of the process is printed at the end.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cstdio>

#include "core/analysis/linear_model.hpp"
#include "core/analysis/power_flow.hpp"
#include "core/models/grid_ode.hpp"
#include "core/simulation/simulation.hpp"

namespace wadc {
namespace {

std::string Source(const std::string& relative) {
  return std::string(WADC_SOURCE_DIR) + "/" + relative;
}

void BM_LoadCase(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(LoadCase(Source("scenarios/cases/ieee68.yaml")));
}
BENCHMARK(BM_LoadCase)->Unit(benchmark::kMillisecond);

void BM_PowerFlowKronLinearizeDiscretize(benchmark::State& state) {
  const Case c = LoadCase(Source("scenarios/cases/ieee68.yaml"));
  for (auto _ : state) {
    const PowerFlowResult pf = SolvePowerFlow(c);
    const auto model = MakeMachineModel(c, pf, ModelOrder::kFourth, ExciterChoice::kPaper);
    const LinearModel lin = LinearizeFluxDecay(MakeGridOde(c, pf, model), NominalVscPower(c), 0.01);
    benchmark::DoNotOptimize(lin.a.data());
  }
}
BENCHMARK(BM_PowerFlowKronLinearizeDiscretize)->Unit(benchmark::kMillisecond);

// The scenario's trajectory, without writing CSV.
void RunScenario(benchmark::State& state, const Scenario& s) {
  for (auto _ : state) {
    const Trajectory traj = Simulate(s);
    if (!traj.failure.empty()) state.SkipWithError(traj.failure.c_str());
    benchmark::DoNotOptimize(traj.steps.back().state.data());
  }
  state.counters["simulated_s"] = s.horizon_s;
}

// The shipped fault scenario: a 50 ms fault at bus 29 under the LQR reference gain, so that
// the input changes at every step.
void BM_Simulate20sSixthOrderFault(benchmark::State& state) {
  RunScenario(state, LoadScenario(Source("scenarios/simulate/fault.yaml")));
}
BENCHMARK(BM_Simulate20sSixthOrderFault)->Unit(benchmark::kMillisecond);

// The same on the 4th-order plant.
void BM_Simulate20sFourthOrderFault(benchmark::State& state) {
  Scenario s = LoadScenario(Source("scenarios/simulate/fault.yaml"));
  s.model = ModelOrder::kFourth;
  RunScenario(state, s);
}
BENCHMARK(BM_Simulate20sFourthOrderFault)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace wadc

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("peak resident memory: %.1f MiB\n", usage.ru_maxrss / 1024.0);
  return 0;
}
