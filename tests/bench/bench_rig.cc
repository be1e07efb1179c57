// The experimental loop's data path: a rig record reduced, and a shaker calibration resolved.
//   build/bin/cyclo-bench-rig
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "cyclo/api/rig.h"
#include "cyclo/rig/calibration.h"
#include "cyclo/rig/reduction.h"

namespace {

constexpr double kPi = std::numbers::pi;

// 600 RPM sampled at 5 kHz with a once-per-revolution pulse: `samples` of 4/Rev hub force.
cyclo::rig::Record record(int samples) {
  cyclo::rig::Record r;
  for (int i = 0; i < samples; ++i) {
    const double t = i / 5000.0, psi = 2 * kPi * 10 * t;
    r.time_s.push_back(t);
    r.fx_n.push_back(-0.1 - 0.05 * std::cos(4 * psi));
    r.fy_n.push_back(0.56 - 0.06 * std::sin(4 * psi));
    r.mz_n_m.push_back(0.047);
    r.pulse.push_back(std::fmod(psi, 2 * kPi) < 0.1 ? 1.0 : 0.0);
  }
  return r;
}

// The core alone: revolutions found, resampled onto 360 bins, phase-averaged, harmonics 1..16.
void BM_ReduceRecord(benchmark::State& state) {
  const auto r = record(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(cyclo::rig::reduce(r));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_ReduceRecord)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

// The whole request as the service sees it: the record as CSV text in JSON, parsed, reduced, answered.
void BM_ReductionRequest(benchmark::State& state) {
  const auto r = record(static_cast<int>(state.range(0)));
  std::string csv = "time,fx,fy,mz,pulse\n";
  char line[128];
  for (std::size_t i = 0; i < r.time_s.size(); ++i) {
    std::snprintf(line, sizeof line, "%.5f,%.6f,%.6f,%.6f,%g\n", r.time_s[i], r.fx_n[i], r.fy_n[i], r.mz_n_m[i], r.pulse[i]);
    csv += line;
  }
  const cyclo::api::json body = {{"record", {{"units", {{"time", "s"}, {"force", "N"}, {"torque", "N m"}}}, {"csv", csv}}}};
  for (auto _ : state) benchmark::DoNotOptimize(cyclo::api::run_reduction(body));
  state.counters["csv_MB"] = csv.size() / 1e6;
}
BENCHMARK(BM_ReductionRequest)->Arg(100000)->Unit(benchmark::kMillisecond);

// A shaker calibration: 12 test frequencies, 0.4 s at 2 kHz each, single-frequency ratios.
void BM_ShakerCalibration(benchmark::State& state) {
  std::vector<cyclo::rig::ShakerRecord> tests;
  for (double f : {5, 10, 20, 40, 60, 80, 100, 120, 140, 160, 180, 200}) {
    cyclo::rig::ShakerRecord s{f, {}, {}, {}};
    for (int i = 0; i < 800; ++i) {
      const double t = i / 2000.0;
      s.time_s.push_back(t);
      s.input_n.push_back(std::sin(2 * kPi * f * t));
      s.output_n.push_back(1.1 * std::sin(2 * kPi * f * t - 0.2));
    }
    tests.push_back(std::move(s));
  }
  for (auto _ : state) benchmark::DoNotOptimize(cyclo::rig::TransferFunction::from_shaker(tests));
}
BENCHMARK(BM_ShakerCalibration)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
