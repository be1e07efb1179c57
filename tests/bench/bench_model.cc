// One converged model evaluation at the defaults (600 RPM, 40 deg, 360 steps/rev).
//   build/bin/cyclo-bench --benchmark_filter=Evaluate
#include <benchmark/benchmark.h>

#include "cyclo/rotor/model.h"

namespace {

using namespace cyclo::rotor;

PerformanceCase default_case() {
  PerformanceCase c;
  c.rpm = 600.0;
  c.eccentricity_m = EccentricLinkage(c.rotor).eccentricity_for_peak(40.0 * kRadPerDeg);
  return c;
}

// Construction (baseline kinematics table) plus the converged solve, as one request costs.
void BM_EvaluateDefaultCase(benchmark::State& state) {
  const PerformanceCase c = default_case();
  int iterations = 0;
  for (auto _ : state) {
    RotorModel model(c);
    PerformanceResult r = model.evaluate();
    iterations = r.inflow.iterations;
    benchmark::DoNotOptimize(r);
  }
  const double blade_steps = double(c.model.steps_per_revolution) * c.rotor.blade_count * iterations;
  state.counters["inflow_iterations"] = iterations;
  // Seconds per (blade x step x inflow iteration); shown with an SI prefix (n = ns).
  state.counters["per_blade_step"] = benchmark::Counter(
      blade_steps, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_EvaluateDefaultCase)->Unit(benchmark::kMicrosecond);

// One periodic revolution at a fixed inflow (the kernel alone).
void BM_Revolution(benchmark::State& state) {
  const RotorModel model(default_case());
  const auto kin = model.kinematics<double>({});
  for (auto _ : state) benchmark::DoNotOptimize(model.revolution<double>(kin, 0.4, -2.2));
}
BENCHMARK(BM_Revolution)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
