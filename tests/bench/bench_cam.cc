// Cam generation at the defaults (623 bearing, SLS PA12 walls, 0.01 mm chords): groove sampling,
// plate layout, every check, the CGAL-verified solid, then the STL and DXF writers.
#include <benchmark/benchmark.h>

#include "cyclo/camgen/cam.h"
#include "cyclo/camgen/export.h"

namespace {

using namespace cyclo;

rotor::PitchSchedule schedule(bool hhc) {
  const rotor::EccentricLinkage lk{rotor::RotorGeometry{}};
  std::vector<rotor::HarmonicInput> h;
  if (hhc) h.push_back(rotor::harmonic_from_polar(3, 2.0 * rotor::kRadPerDeg, 10.0 * rotor::kRadPerDeg));
  return rotor::PitchSchedule(lk, lk.eccentricity_for_peak(40.0 * rotor::kRadPerDeg), 0.0, h);
}

void BM_CamGeneration(benchmark::State& state) {
  const rotor::PitchSchedule s = schedule(state.range(0) != 0);
  const camgen::CamOptions o;
  std::size_t bytes = 0;
  for (auto _ : state) {
    const camgen::CamResult r = camgen::generate_cam(s, o, 600.0);
    const std::string stl = camgen::stl_binary(r.mesh, "bench");
    const std::string dxf = camgen::dxf_r2000(r.geometry, {"bench"});
    bytes = stl.size() + dxf.size();
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["output_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_CamGeneration)->Arg(0)->Arg(1)->ArgName("hhc")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
