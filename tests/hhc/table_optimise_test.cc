// Ipopt on the aerofoil-table models (issue 14): at n = 3 on the default case it converges (optimal, or the
// acceptable level for the reason ipopt_solver.cc gives: the optimum lies on a kink of J(u)) and reaches
// the NLopt SLSQP optimum; the single step, linearised, is no better.
#include <gtest/gtest.h>

#include <cstdio>

#include "cyclo/hhc/optimise.h"
#include "test_case.h"

namespace cyclo::hhc {
namespace {

using rotor::kRadPerDeg;

// Ipopt and SLSQP stop on either side of the kink the optimum sits on: measured 9.6e-4 deg apart
// (quasi_steady_table), 1.1e-4 deg (hgm), 1.9e-3 and 2.8e-3 deg (hgm_vortex, oye with the openfast f_st),
// with J / J(0) equal to 1e-6 or better. The point within 0.05 deg; J / J(0) within 1e-4 (the acceptable
// level's own objective-change tolerance).
constexpr double kPointDeg = 0.05;
constexpr double kObjective = 1e-4;
// Ipopt's own limit (OptimisationOptions::max_iterations): before, both runs spent it all.
constexpr int kIterationLimit = 100;

void check(const char* aerodynamics, const char* label,
           rotor::DynamicStallFormulation form = rotor::DynamicStallFormulation::hgm,
           rotor::SeparationConstruction f_st = rotor::SeparationConstruction::monotone) {
  SCOPED_TRACE(label);
  rotor::PerformanceCase c = test::default_case();
  c.model.aerodynamics = aerodynamics;
  c.model.dynamic_stall.formulation = form;
  c.model.dynamic_stall.f_st = f_st;
  const rotor::RotorModel model(c);
  const RotorResponse r(model, {3}, {.warm_start = true, .pitch_extrema = false});
  OptimisationOptions o;  // n = 3, exact gradients
  const OptimisationSummary step = optimise(r, o);
  o.method = Method::kIpopt;
  const OptimisationSummary ip = optimise(r, o);
  o.method = Method::kNlopt;
  const OptimisationSummary nl = optimise(r, o);
  ASSERT_EQ(ip.status, Status::kConverged) << ip.message;
  ASSERT_EQ(nl.status, Status::kConverged) << nl.message;
  EXPECT_LT(ip.iterations, kIterationLimit);
  const double j0 = ip.objective_baseline;
  EXPECT_LT((ip.u - nl.u).norm(), kPointDeg * kRadPerDeg);
  EXPECT_NEAR(ip.objective_optimised / j0, nl.objective_optimised / j0, kObjective);
  // The linearised single step lands near but not below the nonlinear optimum.
  EXPECT_GE(step.objective_optimised / j0, ip.objective_optimised / j0 - kObjective);
  EXPECT_LT(ip.objective_optimised, 0.6 * j0);
  std::printf("[ ipopt    ] %s: %s after %d iterations (%s); 3/Rev %.4f, %.4f deg, J/J0 %.6f; SLSQP %.1e deg away; "
              "single step J/J0 %.6f\n",
              label, to_string(ip.status), ip.iterations, ip.message.c_str(), ip.u[0] / kRadPerDeg,
              ip.u[1] / kRadPerDeg, ip.objective_optimised / j0, (ip.u - nl.u).norm() / kRadPerDeg,
              step.objective_optimised / j0);
}

// The four rows of the README's table of options that stopped at the iteration limit before.
TEST(TableOptimise, IpoptConvergesOnTheQuasiSteadyTableModel) { check("quasi_steady_table", "quasi_steady_table"); }
TEST(TableOptimise, IpoptConvergesOnTheDynamicStallModel) {
  check("dynamic_stall", "dynamic_stall hgm");
  check("dynamic_stall", "dynamic_stall hgm_vortex", rotor::DynamicStallFormulation::hgm_vortex);
  check("dynamic_stall", "dynamic_stall oye, f_st openfast", rotor::DynamicStallFormulation::oye,
        rotor::SeparationConstruction::openfast);
}

}  // namespace
}  // namespace cyclo::hhc
