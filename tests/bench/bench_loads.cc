// Inertial loads and the DMST update beside the evaluation they will join, in one run:
//   build/bin/cyclo-bench-loads
// The goals (issue 13): inertial loads under 10 % of an evaluation, DMST with 36 tube pairs within 3x the
// uniform model's time, both measured here in the same run: converged evaluations at the defaults with and
// without the "inertial" contribution, and with uniform and "dmst" inflow; then the kernels' own costs.
#include <benchmark/benchmark.h>

#include <cmath>

#include "cyclo/rotor/dmst.h"
#include "cyclo/rotor/inertial_loads.h"
#include "cyclo/rotor/model.h"

namespace {

using namespace cyclo::rotor;

PerformanceCase default_case() {
  PerformanceCase c;
  c.rpm = 600.0;
  c.eccentricity_m = EccentricLinkage(c.rotor).eccentricity_for_peak(40.0 * kRadPerDeg);
  return c;
}

// The model's kinematics as PitchSample grids (the field-by-field copy an adapter does).
std::vector<std::vector<PitchSample<double>>> grids_of(const RotorModel::Kinematics<double>& kin) {
  std::vector<std::vector<PitchSample<double>>> g(kin.grids.size());
  for (std::size_t q = 0; q < kin.grids.size(); ++q) {
    g[q].reserve(kin.grids[q].size());
    for (const auto& s : kin.grids[q]) g[q].push_back({s.sin_theta, s.cos_theta, s.dtheta_rad_s, s.d2theta_rad_s2});
  }
  return g;
}

// Reference: one converged evaluation at the defaults (as cyclo-bench's BM_EvaluateDefaultCase).
void BM_Evaluate(benchmark::State& state) {
  const PerformanceCase c = default_case();
  for (auto _ : state) {
    RotorModel model(c);
    benchmark::DoNotOptimize(model.evaluate());
  }
}
BENCHMARK(BM_Evaluate)->Unit(benchmark::kMicrosecond);

// Wired: a converged evaluation without and with the "inertial" contribution (the default has it).
void BM_EvaluateAerodynamicOnly(benchmark::State& state) {
  PerformanceCase c = default_case();
  c.model.extra_loads.clear();
  for (auto _ : state) {
    RotorModel model(c);
    benchmark::DoNotOptimize(model.evaluate());
  }
}
BENCHMARK(BM_EvaluateAerodynamicOnly)->Unit(benchmark::kMicrosecond);

void BM_EvaluateWithInertial(benchmark::State& state) {
  PerformanceCase c = default_case();
  c.model.extra_loads = {"inertial"};
  c.model.hub_loads = HubLoads::kTotal;
  for (auto _ : state) {
    RotorModel model(c);
    benchmark::DoNotOptimize(model.evaluate());
  }
}
BENCHMARK(BM_EvaluateWithInertial)->Unit(benchmark::kMicrosecond);

// Wired: a converged evaluation with DMST inflow, state.range(0) tube pairs (uniform: BM_Evaluate above).
void BM_EvaluateDmst(benchmark::State& state) {
  PerformanceCase c = default_case();
  c.model.inflow = "dmst";
  c.model.dmst_tubes = static_cast<int>(state.range(0));
  int iterations = 0;
  for (auto _ : state) {
    RotorModel model(c);
    const PerformanceResult r = model.evaluate();
    iterations = r.inflow.iterations;
    benchmark::DoNotOptimize(r);
  }
  state.counters["inflow_iterations"] = iterations;
}
BENCHMARK(BM_EvaluateDmst)->Arg(18)->Arg(36)->Unit(benchmark::kMicrosecond);

// Reference: one aerodynamic revolution at a fixed inflow (one inflow iteration of the uniform model).
void BM_AeroRevolution(benchmark::State& state) {
  const RotorModel model(default_case());
  const auto kin = model.kinematics<double>({});
  for (auto _ : state) benchmark::DoNotOptimize(model.revolution<double>(kin, 0.4, -2.2));
}
BENCHMARK(BM_AeroRevolution)->Unit(benchmark::kMicrosecond);

// Inertial hub loads over one revolution, 360 steps, 4 blades (blades 2-4 shifted copies, as the model runs),
// including the copy from the model's kinematics.
void BM_InertialRevolution(benchmark::State& state) {
  const PerformanceCase c = default_case();
  const RotorModel model(c);
  const auto kin = model.kinematics<double>({});
  const RotorFrame frame{c.omega_rad_s(), c.rotor.radius_m, c.rotor.blade_count};
  const BladeMassProperties mass;
  for (auto _ : state) {
    const auto g = grids_of(kin);
    benchmark::DoNotOptimize(inertial_hub_loads<double>(inertial_hub_basis<double>(frame, g), mass));
  }
}
BENCHMARK(BM_InertialRevolution)->Unit(benchmark::kMicrosecond);

// The same with every blade on its own grid (N not a multiple of Nb, or non-identical blades).
void BM_InertialRevolutionFourGrids(benchmark::State& state) {
  const PerformanceCase c = default_case();
  const RotorFrame frame{c.omega_rad_s(), c.rotor.radius_m, c.rotor.blade_count};
  const PitchSchedule s(EccentricLinkage(c.rotor), c.eccentricity_m, 0.0);
  std::vector<std::vector<PitchSample<double>>> g(4);
  for (int q = 0; q < 4; ++q)
    for (int j = 0; j < 360; ++j) {
      const PitchState<double> p = s(2.0 * kPi * j / 360 + 0.5 * kPi * q);
      const double w = frame.omega_rad_s;
      g[q].push_back({std::sin(p.theta), std::cos(p.theta), p.dtheta_dpsi * w, p.d2theta_dpsi2 * w * w});
    }
  const BladeMassProperties mass;
  for (auto _ : state) benchmark::DoNotOptimize(inertial_hub_loads<double>(inertial_hub_basis<double>(frame, g), mass));
}
BENCHMARK(BM_InertialRevolutionFourGrids)->Unit(benchmark::kMicrosecond);

// One DMST iteration's own work with 36 tube pairs: the inflow at 360 blade samples and the update g(x) from one
// force series standing for 4 blades (what an inflow stage adds per iteration besides the aerodynamic revolution).
void BM_DmstUpdate36(benchmark::State& state) {
  DmstGeometry geo;
  geo.tube_pairs = 36;
  geo.density_kg_m3 = AirProperties{}.density_kg_m3();
  const DmstInflow dmst(geo);
  std::vector<double> psi(360), fx(360), fy(360), vx(360), vy(360);
  for (int j = 0; j < 360; ++j) {
    psi[j] = 2.0 * kPi * j / 360;
    fx[j] = -0.02 + 0.05 * std::cos(psi[j]);
    fy[j] = 0.15 * (1.0 + 0.4 * std::cos(2 * psi[j]));
  }
  std::vector<double> x = dmst.uniform_start(0.57, 100.0 * kRadPerDeg), g(x.size());
  const DmstForces<double> f{psi, fx, fy, 4.0};
  for (auto _ : state) {
    dmst.induced_velocity<double>(x, psi, vx, vy);
    benchmark::DoNotOptimize(dmst.update<double>(x, {&f, 1}, g));
    benchmark::DoNotOptimize(vx.data());
  }
}
BENCHMARK(BM_DmstUpdate36)->Unit(benchmark::kMicrosecond);


}  // namespace

BENCHMARK_MAIN();
