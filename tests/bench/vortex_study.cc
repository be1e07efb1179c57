// The vortex rotor (issue 17) at chosen settings, for the README's cost and periodicity figures: one
// run, its CPU time, the reported (phase-averaged) loads and, per revolution, the mean and 4/Rev hub
// loads. A program, not a benchmark (one run, figures printed).
//
//   build/bin/cyclo-vortex-study amp=10                          # the defaults at 10 deg
//   build/bin/cyclo-vortex-study amp=40 revs=6                   # 6 revolutions, no early stop
//   build/bin/cyclo-vortex-study amp=40 steps=120 revs=30 order=10 leaf=64 method=direct
//
// Keys: amp (deg), rpm, steps, revs (min = max), min, max, avg, order, leaf, theta, method (tree or
// direct), threads, amalg, criterion (change or standard_error), se_tol, transient, per_rev (0 or 1).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <map>
#include <stdexcept>
#include <string>

#include "cyclo/rotor/vortex/rotor.h"

namespace {

using namespace cyclo::rotor;
using namespace cyclo::rotor::vortex;

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    const auto eq = s.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "argument %s: expected key=value\n", argv[i]);
      return 2;
    }
    a[s.substr(0, eq)] = s.substr(eq + 1);
  }
  auto num = [&](const char* k, double d) { return a.count(k) ? std::stod(a[k]) : d; };
  VortexRotorOptions o;
  o.steps_per_revolution = static_cast<int>(num("steps", o.steps_per_revolution));
  if (a.count("revs")) o.min_revolutions = o.max_revolutions = static_cast<int>(num("revs", 0));
  o.min_revolutions = static_cast<int>(num("min", o.min_revolutions));
  o.max_revolutions = static_cast<int>(num("max", o.max_revolutions));
  o.average_revolutions = static_cast<int>(num("avg", o.average_revolutions));
  o.amalgamation_tolerance = num("amalg", o.amalgamation_tolerance);
  o.summation.expansion_order = static_cast<int>(num("order", o.summation.expansion_order));
  o.summation.leaf_size = static_cast<int>(num("leaf", o.summation.leaf_size));
  o.summation.opening_angle = num("theta", o.summation.opening_angle);
  o.summation.threads = static_cast<int>(num("threads", o.summation.threads));
  if (a.count("method") && a["method"] == "direct") o.summation.method = SummationOptions::Method::kDirect;
  if (a.count("criterion") && a["criterion"] == "standard_error")
    o.periodicity = VortexRotorOptions::Periodicity::kStandardError;
  o.standard_error_tolerance = num("se_tol", o.standard_error_tolerance);
  o.transient_revolutions = static_cast<int>(num("transient", o.transient_revolutions));
  const double amp = num("amp", 40.0), rpm = num("rpm", 600.0);
  const bool per_rev = num("per_rev", 1.0) != 0.0;

  const RotorGeometry g;
  const EccentricLinkage link(g);
  const PitchSchedule s(link, link.eccentricity_for_peak(amp * kRadPerDeg), 0.0);
  const double c0 = cpu_seconds();
  VortexRotorResult r;
  try {
    r = run_vortex_rotor(g, AirProperties{}, rpm, s, o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  const double cpu = cpu_seconds() - c0;
  std::printf("amp %.1f deg, %d steps, order %d, leaf %d, theta %.2f, %s\n", amp, o.steps_per_revolution,
              o.summation.expansion_order, o.summation.leaf_size, o.summation.opening_angle,
              o.summation.method == SummationOptions::Method::kDirect ? "direct" : "tree");
  std::printf("cpu_s %.3f wall_s %.3f revolutions %d converged %d last_change %.4g averaged %d vortices %zu\n",
              cpu, r.elapsed_s, r.convergence.revolutions, r.convergence.converged ? 1 : 0,
              r.convergence.last_change, r.convergence.averaged_revolutions, r.wake.free_vortices);
  std::printf("ct %.7g ctx %.7g cty %.7g cp %.7g x4 %.7g y4 %.7g x4s %.7g x4c %.7g y4s %.7g y4c %.7g\n", r.mean.ct,
              r.mean.ctx, r.mean.cty, r.mean.cp, r.ctx[3].amplitude, r.cty[3].amplitude, r.ctx[3].sine,
              r.ctx[3].cosine, r.cty[3].sine, r.cty[3].cosine);
  std::printf("criterion %s first_averaged %d standard_error %.4g lag1 %.3g se_ct %.4g se_4rev %.4g\n",
              r.convergence.criterion.c_str(), r.convergence.first_averaged_revolution,
              r.convergence.standard_error, r.convergence.lag1_correlation, r.convergence.standard_error_ct,
              r.convergence.standard_error_blade_passage);
  if (per_rev) {
    // Per revolution: its own mean C_T, C_Tx, C_Ty and 4/Rev (sine, cosine) of C_Tx and C_Ty.
    for (std::size_t k = 0; k < r.convergence.per_revolution.size(); ++k) {
      const VortexRevolutionLoads& l = r.convergence.per_revolution[k];
      std::printf("rev %zu ct %.6g ctx %.6g cty %.6g x4s %.6g x4c %.6g y4s %.6g y4c %.6g change %.4g\n", k + 1,
                  r.convergence.ct_per_revolution[k], l.ctx, l.cty, l.ctx_harmonics[3].sine,
                  l.ctx_harmonics[3].cosine, l.cty_harmonics[3].sine, l.cty_harmonics[3].cosine,
                  k > 0 ? r.convergence.change_per_revolution[k - 1] : 0.0);
    }
  }
  return 0;
}
