// HHC benchmarks on the default Bath rig case (600 RPM, 40 deg nominal pitch). Goals (issue 3):
// 16-harmonic forward-difference matrix <= 50 ms, Ipopt at n = 3 from zero <= 200 ms.
//   build/bin/cyclo-bench-hhc
#include <benchmark/benchmark.h>

#include "cyclo/hhc/optimise.h"
#include "cyclo/hhc/sensitivity.h"

namespace {

using namespace cyclo;

const rotor::RotorModel& default_model() {
  static const rotor::RotorModel model = [] {
    rotor::PerformanceCase c;
    c.eccentricity_m = rotor::EccentricLinkage(c.rotor).eccentricity_for_peak(40.0 * rotor::kRadPerDeg);
    return rotor::RotorModel(c);
  }();
  return model;
}

// The full 32-column matrix (harmonics 1..16), thesis figure 8.3 layout. Includes the baseline
// solve and the response set-up (the baseline inflow for warm starts), as a request would.
void BM_SensitivityMatrix16(benchmark::State& state, hhc::Scheme scheme) {
  hhc::SensitivityOptions o;
  o.scheme = scheme;
  long solves = 0;
  for (auto _ : state) {
    const hhc::RotorResponse r(default_model(), o.harmonics, {.warm_start = true, .pitch_extrema = false});
    const auto s = hhc::compute_sensitivity(r, o);
    benchmark::DoNotOptimize(s.matrix.data());
    solves = r.counters().solves;
  }
  state.counters["model_solves"] = static_cast<double>(solves);
}
BENCHMARK_CAPTURE(BM_SensitivityMatrix16, forward, hhc::Scheme::kForward)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SensitivityMatrix16, central, hhc::Scheme::kCentral)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SensitivityMatrix16, exact, hhc::Scheme::kExact)->Unit(benchmark::kMillisecond);

// The same exact matrix with dynamic stall (issue 14: within 10x the attached one in the same run).
void BM_SensitivityMatrix16DynamicStall(benchmark::State& state) {
  static const rotor::RotorModel model = [] {
    rotor::PerformanceCase c;
    c.eccentricity_m = rotor::EccentricLinkage(c.rotor).eccentricity_for_peak(40.0 * rotor::kRadPerDeg);
    c.model.aerodynamics = "dynamic_stall";
    return rotor::RotorModel(c);
  }();
  hhc::SensitivityOptions o;
  o.scheme = hhc::Scheme::kExact;
  for (auto _ : state) {
    const hhc::RotorResponse r(model, o.harmonics, {.warm_start = true, .pitch_extrema = false});
    benchmark::DoNotOptimize(hhc::compute_sensitivity(r, o).matrix.data());
  }
}
BENCHMARK(BM_SensitivityMatrix16DynamicStall)->Unit(benchmark::kMillisecond);

void BM_Optimise(benchmark::State& state, hhc::Method method, hhc::Gradient gradient) {
  hhc::OptimisationOptions o;  // n = 3, start from zero
  o.method = method;
  o.gradient = gradient;
  int iterations = 0;
  long solves = 0;
  for (auto _ : state) {
    const hhc::RotorResponse r(default_model(), o.harmonics, {.warm_start = true, .pitch_extrema = false});
    const auto s = hhc::optimise(r, o);
    benchmark::DoNotOptimize(s.u.data());
    iterations = s.iterations;
    solves = s.work.solves;
  }
  state.counters["iterations"] = iterations;
  state.counters["model_solves"] = static_cast<double>(solves);
}
BENCHMARK_CAPTURE(BM_Optimise, single_step_n3, hhc::Method::kSingleStep, hhc::Gradient::kExact)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Optimise, ipopt_n3_from_zero, hhc::Method::kIpopt, hhc::Gradient::kExact)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Optimise, ipopt_n3_from_zero_fd, hhc::Method::kIpopt, hhc::Gradient::kFiniteDifference)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Optimise, nlopt_slsqp_n3_from_zero, hhc::Method::kNlopt, hhc::Gradient::kExact)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
