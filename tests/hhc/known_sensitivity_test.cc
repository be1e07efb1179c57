// OptimisationOptions::known_sensitivity / known_baseline (a cache's matrix): the single step uses them instead
// of evaluating the baseline and the differences again, on an exactly linear response whose optimum is known.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <stdexcept>

#include "cyclo/hhc/optimise.h"
#include "cyclo/hhc/response.h"

namespace cyclo::hhc {
namespace {

struct Linear {
  Eigen::VectorXd z0 = (Eigen::VectorXd(4) << 0.02, -0.01, 0.015, 0.005).finished();
  Eigen::MatrixXd t = (Eigen::MatrixXd(4, 2) << 0.8, -0.3, 0.2, 0.9, -0.5, 0.4, 0.1, -0.7).finished();
};

OptimisationOptions forward_step() {
  OptimisationOptions o;
  o.method = Method::kSingleStep;
  o.harmonics = {3};
  o.single_step_scheme = Scheme::kForward;
  o.max_amplitude_rad = {30.0 * rotor::kRadPerDeg};
  return o;
}

TEST(KnownSensitivity, TheSingleStepUsesItAndEvaluatesOnlyTheOptimisedInputs) {
  const Linear l;
  const LinearResponse response({3}, l.z0, l.t);
  const OptimisationSummary computed = optimise(response, forward_step());
  // Forward differences of an exactly linear response are its matrix: the least-squares optimum of z0 + T u.
  const Eigen::VectorXd exact = -(l.t.transpose() * l.t).ldlt().solve(l.t.transpose() * l.z0);
  ASSERT_TRUE(computed.u.isApprox(exact, 1e-9));
  EXPECT_EQ(computed.work.solves, 1 + 2 + 1);  // baseline, two columns, the optimised inputs

  OptimisationOptions known = forward_step();
  known.known_sensitivity = computed.sensitivity;
  known.known_baseline = computed.baseline;
  const OptimisationSummary reused = optimise(response, known);
  EXPECT_EQ(reused.work.solves, 1) << "only the optimised inputs are evaluated";
  EXPECT_TRUE(reused.u.isApprox(computed.u, 1e-12));
  EXPECT_TRUE(reused.sensitivity.isApprox(computed.sensitivity, 0.0));

  // The matrix given is the one used: twice T gives half the inputs.
  OptimisationOptions doubled = known;
  doubled.known_sensitivity = 2.0 * computed.sensitivity;
  EXPECT_TRUE(optimise(response, doubled).u.isApprox(0.5 * computed.u, 1e-9));

  OptimisationOptions wrong = known;
  wrong.known_sensitivity = Eigen::MatrixXd::Zero(3, 2);
  EXPECT_THROW(optimise(response, wrong), std::invalid_argument);
}

}  // namespace
}  // namespace cyclo::hhc
