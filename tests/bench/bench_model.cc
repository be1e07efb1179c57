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

// The aerodynamics models side by side in one run (issue 14): 0 attached, 1 quasi_steady_table,
// 2 dynamic_stall hgm, 3 hgm_vortex, 4 oye. "Evaluate" is the converged solve on a built model (what an
// HHC or sweep evaluation costs); "Request" adds the construction (what one performance request costs).
PerformanceCase aero_case(int which) {
  PerformanceCase c = default_case();
  c.model.aerodynamics = which == 0 ? "attached" : which == 1 ? "quasi_steady_table" : "dynamic_stall";
  c.model.dynamic_stall.formulation = which == 3   ? DynamicStallFormulation::hgm_vortex
                                      : which == 4 ? DynamicStallFormulation::oye
                                                   : DynamicStallFormulation::hgm;
  return c;
}
const char* aero_label(int which) {
  static const char* names[] = {"attached", "quasi_steady_table", "dynamic_stall_hgm", "dynamic_stall_hgm_vortex",
                                "dynamic_stall_oye"};
  return names[which];
}

void BM_EvaluateAerodynamics(benchmark::State& state) {
  const RotorModel model(aero_case(static_cast<int>(state.range(0))));
  int iterations = 0, revolutions = 0;
  for (auto _ : state) {
    PerformanceResult r = model.evaluate();
    iterations = r.inflow.iterations;
    revolutions = r.aerodynamics.revolutions;
    benchmark::DoNotOptimize(r);
  }
  state.SetLabel(aero_label(static_cast<int>(state.range(0))));
  state.counters["inflow_iterations"] = iterations;
  state.counters["revolutions"] = revolutions;
}
BENCHMARK(BM_EvaluateAerodynamics)->DenseRange(0, 4)->Unit(benchmark::kMicrosecond);

void BM_RequestAerodynamics(benchmark::State& state) {
  const PerformanceCase c = aero_case(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    RotorModel model(c);
    benchmark::DoNotOptimize(model.evaluate());
  }
  state.SetLabel(aero_label(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_RequestAerodynamics)->DenseRange(0, 4)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
