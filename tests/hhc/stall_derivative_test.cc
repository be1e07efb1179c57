// Exact HHC derivatives through the dynamic-stall states (issue 14): the sensitivity matrix by Jets against
// central differences, entry by entry.
#include <gtest/gtest.h>

#include <cstdio>

#include "cyclo/hhc/sensitivity.h"
#include "test_case.h"

namespace cyclo::hhc {
namespace {

using rotor::kRadPerDeg;

// Issue 14: within 1 % for every entry above 1e-3 of the largest. The inflow fixed point is tightened
// (1e-10) so that where it stopped does not enter the differences, and the step is small (1e-4 deg) because
// the tables are piecewise linear in alpha with 1 deg rows whose slopes jump in stall: a sample whose angle
// crosses a row inside the step sees the average of two slopes, the exact derivative one of them. Measured
// worst entries: 8.6 % (hgm) and 22 % (quasi-steady) at 0.01 deg, 0.002 % and 0.001 % at 0.001 deg. oye,
// which reads f_st and C_L,fs at the unlagged angle, still differs by up to 118 % at 0.001 deg (columns 9s and
// up), and agrees at 1e-4 deg: its response has features sharper than 0.001 deg of input.
constexpr double kEntryRelTol = 0.01;
constexpr double kEntriesAbove = 1e-3;
constexpr double kCentralStepRad = 1e-4 * kRadPerDeg;

void check(const rotor::PerformanceCase& c, const char* label) {
  const rotor::RotorModel model(c);
  SensitivityOptions o;
  const RotorResponse response(model, o.harmonics);
  o.scheme = Scheme::kExact;
  const SensitivitySummary exact = compute_sensitivity(response, o);
  o.scheme = Scheme::kCentral;
  o.perturbation_rad = kCentralStepRad;
  const SensitivitySummary central = compute_sensitivity(response, o);
  const double largest = exact.matrix.cwiseAbs().maxCoeff();
  double worst = 0.0;
  int checked = 0;
  for (Eigen::Index i = 0; i < exact.matrix.rows(); ++i) {
    for (Eigen::Index j = 0; j < exact.matrix.cols(); ++j) {
      const double e = exact.matrix(i, j);
      if (std::abs(e) <= kEntriesAbove * largest) continue;
      ++checked;
      const double err = std::abs(central.matrix(i, j) - e) / std::abs(e);
      worst = std::max(worst, err);
      EXPECT_LT(err, kEntryRelTol) << exact.rows[i] << " / " << exact.columns[j];
    }
  }
  std::printf("[ exact    ] %s: %d entries above 1e-3 of the largest, worst %.3f %% from central differences\n",
              label, checked, 100.0 * worst);
  EXPECT_GT(checked, 100);
}

TEST(StallDerivatives, DynamicStallSensitivityMatchesCentralDifferences) {
  rotor::PerformanceCase c = test::default_case();
  c.model.aerodynamics = "dynamic_stall";
  c.model.inflow_tolerance = 1e-10;
  for (auto form : {rotor::DynamicStallFormulation::hgm, rotor::DynamicStallFormulation::hgm_vortex,
                    rotor::DynamicStallFormulation::oye}) {
    c.model.dynamic_stall.formulation = form;
    check(c, form == rotor::DynamicStallFormulation::hgm ? "dynamic_stall hgm"
             : form == rotor::DynamicStallFormulation::oye ? "dynamic_stall oye" : "dynamic_stall hgm_vortex");
  }
}

TEST(StallDerivatives, QuasiSteadyTableSensitivityMatchesCentralDifferences) {
  rotor::PerformanceCase c = test::default_case();
  c.model.aerodynamics = "quasi_steady_table";
  c.model.inflow_tolerance = 1e-10;
  check(c, "quasi_steady_table");
}

}  // namespace
}  // namespace cyclo::hhc
