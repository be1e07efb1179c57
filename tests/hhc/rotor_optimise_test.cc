// HHC optimisation on the default Bath rig case (600 RPM, 40 deg nominal pitch, n = 3).
#include <gtest/gtest.h>

#include <thread>

#include "cyclo/hhc/optimise.h"
#include "test_case.h"

namespace cyclo::hhc {
namespace {

using rotor::kDegPerRad;
using rotor::kRadPerDeg;

// The agreement bar between the linearised single step and the nonlinear optimum.
constexpr double kStepVsIpoptRelTol = 0.05;
// Constraint margin: the solvers' constraint tolerance is 1e-6 in ratio units.
constexpr double kConstraintTol = 1e-5;

class DefaultCase : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = new rotor::RotorModel(test::default_case()); }
  static void TearDownTestSuite() { delete model_; }
  static OptimisationSummary run(OptimisationOptions o, bool pitch = false) {
    const RotorResponse r(*model_, o.harmonics, {.warm_start = true, .pitch_extrema = pitch});
    return optimise(r, o);
  }
  static rotor::RotorModel* model_;
};
rotor::RotorModel* DefaultCase::model_ = nullptr;

double relative(const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return (a - b).norm() / b.norm(); }

TEST_F(DefaultCase, SingleStepAndIpoptAgreeAndEachReducesJ) {
  OptimisationOptions o;  // n = 3
  const auto step = run(o);
  o.method = Method::kIpopt;
  const auto ipopt = run(o);
  ASSERT_EQ(step.status, Status::kConverged) << step.message;
  ASSERT_EQ(ipopt.status, Status::kConverged) << ipopt.message;
  EXPECT_LT(step.residual_optimised, step.residual_baseline);
  EXPECT_LT(ipopt.residual_optimised, ipopt.residual_baseline);
  EXPECT_LT(relative(step.u, ipopt.u), kStepVsIpoptRelTol);
  EXPECT_NEAR(step.residual_optimised, ipopt.residual_optimised, kStepVsIpoptRelTol * ipopt.residual_optimised);
  // The nonlinear optimum is at least as good as the single step (up to its tolerance).
  EXPECT_LE(ipopt.residual_optimised, step.residual_optimised * (1 + 1e-6));
  // Beside the re-run the single step reports its linear prediction.
  ASSERT_TRUE(step.predicted_z.has_value());
  EXPECT_GT(step.predicted_residual, 0.0);
  EXPECT_EQ(step.gradient, "exact");
}

TEST_F(DefaultCase, NloptAndFiniteDifferenceGradientsReachTheIpoptPoint) {
  OptimisationOptions o;
  o.method = Method::kIpopt;
  const auto ipopt = run(o);
  // Different solvers and gradients stop at slightly different points of a shallow minimum.
  constexpr double kSolverRelTol = 0.01;
  o.gradient = Gradient::kFiniteDifference;
  const auto fd = run(o);
  EXPECT_EQ(fd.status, Status::kConverged) << fd.message;
  EXPECT_EQ(fd.gradient, "finite_difference");
  EXPECT_EQ(fd.work.derivative_passes, 0);
  EXPECT_LT(relative(fd.u, ipopt.u), kSolverRelTol);
  o.gradient = Gradient::kExact;
  o.method = Method::kNlopt;
  for (auto alg : {NloptAlgorithm::kSlsqp, NloptAlgorithm::kCobyla}) {
    o.nlopt_algorithm = alg;
    const auto s = run(o);
    EXPECT_EQ(s.status, Status::kConverged) << s.message;
    EXPECT_LT(relative(s.u, ipopt.u), kSolverRelTol) << to_string(alg);
  }
}

TEST_F(DefaultCase, SeveralHarmonicsAtOnce) {
  OptimisationOptions o;
  o.method = Method::kIpopt;
  const auto three = run(o);
  o.harmonics = {3, 5};
  const auto both = run(o);
  ASSERT_EQ(both.status, Status::kConverged) << both.message;
  ASSERT_EQ(both.u.size(), 4);
  // A superset of inputs can only do better.
  EXPECT_LE(both.residual_optimised, three.residual_optimised * (1 + 1e-6));
  o.method = Method::kSingleStep;
  const auto step = run(o);
  EXPECT_LT(step.residual_optimised, step.residual_baseline);
}

TEST_F(DefaultCase, BindingAmplitudeLimitIsHonoured) {
  OptimisationOptions o;
  o.method = Method::kIpopt;
  o.max_amplitude_rad = {1.0 * kRadPerDeg};  // the unconstrained optimum is about 2.2 deg
  const auto s = run(o);
  ASSERT_EQ(s.status, Status::kConverged) << s.message;
  const double a = std::hypot(s.u[0], s.u[1]) * kDegPerRad;
  EXPECT_LE(a, 1.0 + kConstraintTol);
  EXPECT_GT(a, 1.0 - 1e-3);
  EXPECT_LT(s.residual_optimised, s.residual_baseline);
}

TEST_F(DefaultCase, BindingThrustConstraintIsHonoured) {
  OptimisationOptions o;
  o.method = Method::kIpopt;
  const auto free = run(o);
  const double free_ratio = free.optimised.thrust_n / free.baseline.thrust_n;
  ASSERT_LT(free_ratio, 0.999);  // the unconstrained optimum costs thrust, so this constraint binds
  o.constraints.min_thrust_ratio = 1.0;
  for (auto method : {Method::kIpopt, Method::kNlopt}) {
    o.method = method;
    const auto s = run(o);
    ASSERT_EQ(s.status, Status::kConverged) << s.message;
    const double ratio = s.optimised.thrust_n / s.baseline.thrust_n;
    EXPECT_GE(ratio, 1.0 - kConstraintTol) << to_string(method);
    EXPECT_LT(ratio, 1.0 + 1e-3) << to_string(method);  // binding
    EXPECT_GT(s.residual_optimised, free.residual_optimised);
    EXPECT_LT(s.residual_optimised, s.residual_baseline);
    bool found = false;
    for (const auto& c : s.constraints)
      if (c.name == "min_thrust_ratio") {
        found = true;
        EXPECT_TRUE(c.satisfied);
      }
    EXPECT_TRUE(found);
  }
}

TEST_F(DefaultCase, PitchLimitIsHonoured) {
  OptimisationOptions o;
  o.method = Method::kIpopt;
  o.constraints.max_abs_pitch_rad = 46.0 * kRadPerDeg;  // the baseline trough is -47.2 deg
  const auto s = run(o, /*pitch=*/true);
  ASSERT_EQ(s.status, Status::kConverged) << s.message;
  EXPECT_LE(-s.optimised.trough_pitch_rad * kDegPerRad, 46.0 * (1 + kConstraintTol));
  EXPECT_LE(s.optimised.peak_pitch_rad * kDegPerRad, 46.0 * (1 + kConstraintTol));
}

TEST_F(DefaultCase, InfeasibleConstraintSetIsAStatusNotACrash) {
  OptimisationOptions o;
  o.constraints.min_thrust_ratio = 3.0;  // no 10 deg third harmonic triples the thrust
  for (auto method : {Method::kIpopt, Method::kNlopt, Method::kSingleStep}) {
    o.method = method;
    OptimisationSummary s;
    ASSERT_NO_THROW(s = run(o));
    EXPECT_EQ(s.status, Status::kInfeasible) << to_string(method) << ": " << s.message;
    EXPECT_FALSE(s.message.empty());
  }
}

TEST_F(DefaultCase, IterationLimitReturnsTheBestPoint) {
  OptimisationOptions o;
  o.method = Method::kIpopt;
  o.max_iterations = 2;
  const auto s = run(o);
  EXPECT_EQ(s.status, Status::kIterationLimit) << s.message;
  EXPECT_TRUE(s.usable());
  EXPECT_LT(s.residual_optimised, s.residual_baseline);
}

TEST_F(DefaultCase, HeavyInputWeightShrinksTheSolutionTowardZero) {
  OptimisationOptions o;
  double last = std::numeric_limits<double>::infinity();
  // Per rad^2, J in C_T^2 units. T^T T is about 4 per rad^2 for n = 3, so w = 1e4 leaves ~4e-4 of u.
  for (double w : {0.0, 1e-4, 1e-3, 1e-2, 1e-1, 1.0, 10.0, 100.0, 1e3, 1e4}) {
    o.input_weights = Eigen::VectorXd::Constant(1, w);
    const auto s = run(o);
    EXPECT_LT(s.u.norm(), last) << w;
    last = s.u.norm();
  }
  EXPECT_LT(last * kDegPerRad, 0.01);
  o.method = Method::kIpopt;
  o.input_weights = Eigen::VectorXd::Constant(1, 1e-2);
  const auto ipopt = run(o);
  o.method = Method::kSingleStep;
  const auto step = run(o);
  EXPECT_LT(relative(step.u, ipopt.u), kStepVsIpoptRelTol);
}

TEST_F(DefaultCase, StartFromTheSingleStep) {
  OptimisationOptions o;
  o.method = Method::kIpopt;
  const auto zero = run(o);
  o.start = StartPoint::kSingleStep;
  const auto warm = run(o);
  ASSERT_EQ(warm.status, Status::kConverged) << warm.message;
  EXPECT_LT(relative(warm.u, zero.u), 0.01);
  EXPECT_LE(warm.iterations, zero.iterations);
}

TEST_F(DefaultCase, ConcurrentIpoptSolvesAreSerialisedAndAgree) {
  OptimisationOptions o;
  o.method = Method::kIpopt;
  OptimisationSummary a, b;
  std::thread t1([&] { a = run(o); });
  std::thread t2([&] { b = run(o); });
  t1.join();
  t2.join();
  EXPECT_EQ(a.status, Status::kConverged);
  EXPECT_EQ(b.status, Status::kConverged);
  EXPECT_LT((a.u - b.u).norm(), 1e-12);
}

}  // namespace
}  // namespace cyclo::hhc
