// An exactly linear stand-in z(u) = z0 + T u (MODEL 10.6): the single step lands on the optimum,
// and Ipopt and NLopt reach the same point. Also weights, bounds and infeasible constraint sets,
// where the linear answer is known in closed form.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "cyclo/hhc/optimise.h"

namespace cyclo::hhc {
namespace {

using rotor::kRadPerDeg;

// Round-off: J after one exact step relative to J(0), for a well-conditioned 16 x 4 T.
constexpr double kRoundOffJ = 1e-20;
// Solver agreement on the inputs (relative to |u|): Ipopt's tol 1e-8 and NLopt's ftol on a
// problem of order one leave the point good to about sqrt(tol).
constexpr double kSolverInputRelTol = 1e-3;
// COBYLA is derivative-free (linear models of the constraints): looser.
constexpr double kCobylaInputRelTol = 1e-2;

struct Fixture {
  std::vector<int> harmonics = {3, 5};
  Eigen::MatrixXd t;
  Eigen::VectorXd u_true;  // inputs that cancel z exactly (rad)
  Eigen::VectorXd z0;
  Fixture() {
    std::mt19937 gen(7);
    std::normal_distribution<double> n(0.0, 1.0);
    t.resize(16, 4);
    for (int i = 0; i < 16; ++i)
      for (int j = 0; j < 4; ++j) t(i, j) = 0.05 * n(gen);  // C_T per rad, the rotor's order
    u_true.resize(4);
    u_true << 2.0, -1.0, 0.5, 1.5;
    u_true *= kRadPerDeg;
    z0 = -t * u_true;
  }
};

OptimisationSummary run(const ResponseModel& m, OptimisationOptions o, Method method,
                        NloptAlgorithm alg = NloptAlgorithm::kSlsqp) {
  o.method = method;
  o.nlopt_algorithm = alg;
  return optimise(m, o);
}

TEST(LinearStandIn, SingleStepLandsOnTheOptimum) {
  Fixture f;
  const LinearResponse m(f.harmonics, f.z0, f.t);
  OptimisationOptions o;
  o.harmonics = f.harmonics;
  const auto s = run(m, o, Method::kSingleStep);
  EXPECT_EQ(s.status, Status::kConverged);
  EXPECT_LT(s.residual_optimised / s.residual_baseline, kRoundOffJ);
  EXPECT_LT((s.u - f.u_true).norm() / f.u_true.norm(), 1e-10);
  ASSERT_TRUE(s.predicted_z.has_value());
  EXPECT_LT((*s.predicted_z - s.optimised.z).norm(), 1e-14);  // linear: prediction = re-run
}

TEST(LinearStandIn, SingleStepIsTheLeastSquaresPointWhenZCannotBeCancelled) {
  Fixture f;
  Eigen::VectorXd z0 = f.z0;
  z0[0] += 0.01;  // out of T's range
  const LinearResponse m(f.harmonics, z0, f.t);
  OptimisationOptions o;
  o.harmonics = f.harmonics;
  const auto s = run(m, o, Method::kSingleStep);
  const Eigen::VectorXd ls = f.t.colPivHouseholderQr().solve(-z0);
  EXPECT_LT((s.u - ls).norm() / ls.norm(), 1e-10);
  // Optimality: the gradient T^T z vanishes at round-off.
  EXPECT_LT((f.t.transpose() * s.optimised.z).norm(), 1e-14);
}

TEST(LinearStandIn, IpoptAndNloptReachTheSamePoint) {
  Fixture f;
  Eigen::VectorXd z0 = f.z0;
  z0[3] -= 0.005;  // a non-zero optimum J, so the solvers must find a true minimum
  const LinearResponse m(f.harmonics, z0, f.t);
  OptimisationOptions o;
  o.harmonics = f.harmonics;
  const Eigen::VectorXd ls = f.t.colPivHouseholderQr().solve(-z0);
  const auto ipopt = run(m, o, Method::kIpopt);
  EXPECT_EQ(ipopt.status, Status::kConverged) << ipopt.message;
  EXPECT_LT((ipopt.u - ls).norm() / ls.norm(), kSolverInputRelTol);
  for (auto alg : {NloptAlgorithm::kSlsqp, NloptAlgorithm::kMma}) {
    const auto s = run(m, o, Method::kNlopt, alg);
    EXPECT_EQ(s.status, Status::kConverged) << to_string(alg) << ": " << s.message;
    EXPECT_LT((s.u - ipopt.u).norm() / ls.norm(), kSolverInputRelTol) << to_string(alg);
  }
  const auto cobyla = run(m, o, Method::kNlopt, NloptAlgorithm::kCobyla);
  EXPECT_EQ(cobyla.status, Status::kConverged) << cobyla.message;
  EXPECT_LT((cobyla.u - ipopt.u).norm() / ls.norm(), kCobylaInputRelTol);
  // Global search with a small budget: runs to its limit, stays inside the bounds, reduces J.
  o.max_evaluations = 300;
  const auto isres = run(m, o, Method::kNlopt, NloptAlgorithm::kIsres);
  EXPECT_EQ(isres.status, Status::kIterationLimit);
  EXPECT_LT(isres.residual_optimised, isres.residual_baseline);
  for (const auto& c : isres.constraints) EXPECT_TRUE(c.satisfied) << c.name;
}

TEST(LinearStandIn, BindingAmplitudeLimitIsHonoured) {
  Fixture f;
  const LinearResponse m(f.harmonics, f.z0, f.t);
  OptimisationOptions o;
  o.harmonics = f.harmonics;
  o.max_amplitude_rad = {1.0 * kRadPerDeg, 10.0 * kRadPerDeg};  // n = 3 wants 2.24 deg
  for (auto method : {Method::kIpopt, Method::kNlopt}) {
    const auto s = run(m, o, method);
    EXPECT_EQ(s.status, Status::kConverged) << s.message;
    const double a3 = std::hypot(s.u[0], s.u[1]);
    EXPECT_LE(a3, 1.0 * kRadPerDeg * (1 + 1e-6));
    EXPECT_GT(a3, 1.0 * kRadPerDeg * (1 - 1e-4));  // binding
    ASSERT_FALSE(s.constraints.empty());
    EXPECT_EQ(s.constraints[0].name, "amplitude_3");
    EXPECT_TRUE(s.constraints[0].satisfied);
  }
  // The single step scales the harmonic back onto its limit and says so.
  const auto step = run(m, o, Method::kSingleStep);
  EXPECT_NEAR(std::hypot(step.u[0], step.u[1]), 1.0 * kRadPerDeg, 1e-12);
  EXPECT_NE(step.message.find("scaled back"), std::string::npos);
}

TEST(LinearStandIn, InfeasibleConstraintSetIsAStatus) {
  Fixture f;
  LinearResponse m(f.harmonics, f.z0, f.t);
  m.dthrust = Eigen::RowVectorXd::Constant(4, 0.1);  // thrust 1 + 0.1 sum(u): < 1.04 within the bounds
  OptimisationOptions o;
  o.harmonics = f.harmonics;
  o.constraints.min_thrust_ratio = 2.0;
  for (auto method : {Method::kIpopt, Method::kNlopt, Method::kSingleStep}) {
    OptimisationSummary s;
    ASSERT_NO_THROW(s = run(m, o, method));
    EXPECT_EQ(s.status, Status::kInfeasible) << to_string(method) << ": " << s.message;
    EXPECT_FALSE(s.usable());
  }
}

TEST(LinearStandIn, HeavyInputWeightShrinksTheSolutionContinuouslyToZero) {
  Fixture f;
  const LinearResponse m(f.harmonics, f.z0, f.t);
  OptimisationOptions o;
  o.harmonics = f.harmonics;
  double last = std::numeric_limits<double>::infinity();
  Eigen::VectorXd last_u;
  // Closed form: u(w) = (T^T T + w I)^-1 T^T (-z0): monotone in w, and continuous.
  // Steps of 10^(1/8) in w: |du / d ln w| = |w (T^T T + w I)^-1 u| <= |u|, so no step may move u
  // by more than ln(10) / 8 = 0.29 of its size.
  const double factor = std::pow(10.0, 0.125);
  for (double w = 1e-6; w <= 1e3; w *= factor) {
    o.input_weights = Eigen::VectorXd::Constant(1, w);
    const auto s = run(m, o, Method::kSingleStep);
    const Eigen::VectorXd closed =
        (f.t.transpose() * f.t + w * Eigen::MatrixXd::Identity(4, 4)).ldlt().solve(-f.t.transpose() * f.z0);
    EXPECT_LT((s.u - closed).norm(), 1e-12 + 1e-9 * closed.norm()) << w;
    EXPECT_LT(s.u.norm(), last) << w;
    if (last_u.size()) EXPECT_LE((s.u - last_u).norm(), std::log(factor) * last_u.norm()) << "jump at w = " << w;
    last = s.u.norm();
    last_u = s.u;
  }
  EXPECT_LT(last, 1e-3 * f.u_true.norm());
  // Ipopt minimises the same weighted J.
  o.input_weights = Eigen::VectorXd::Constant(1, 0.01);
  const auto step = run(m, o, Method::kSingleStep);
  const auto ipopt = run(m, o, Method::kIpopt);
  EXPECT_LT((ipopt.u - step.u).norm() / step.u.norm(), kSolverInputRelTol);
}

TEST(Options, ValidateNamesTheMemberByItsPath) {
  OptimisationOptions o;
  EXPECT_FALSE(o.validate(16));
  o.constraints.max_abs_pitch_rad = -0.1;
  auto v = o.validate(16);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->dotted(), "constraints.max_abs_pitch_rad");
  EXPECT_EQ(v->unit, "rad");
  EXPECT_EQ(v->value, -0.1);
  o = {};
  o.input_weights = Eigen::VectorXd::Constant(2, 1.0);
  o.input_weights[1] = -1;
  v = o.validate(16);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->dotted(), "input_weights.1");
  EXPECT_EQ(v->unit, "1/rad^2");
  o = {};
  o.tolerance = 0;
  v = o.validate(16);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->dotted(), "tolerance");
  EXPECT_TRUE(v->unit.empty());
  std::string why;
  EXPECT_FALSE(o.IsValid(16, &why));
  EXPECT_EQ(why, v->message);
}

TEST(Options, InvalidOptionsAreRejectedWithAReason) {
  OptimisationOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(16, &why)) << why;
  o.harmonics = {0};
  EXPECT_FALSE(o.IsValid(16, &why));
  EXPECT_NE(why.find(">= 1"), std::string::npos);
  o.harmonics = {3};
  o.max_amplitude_rad = {-1.0};
  EXPECT_FALSE(o.IsValid(16, &why));
  o.max_amplitude_rad = {0.1};
  o.reference_z = Eigen::VectorXd::Zero(3);
  EXPECT_FALSE(o.IsValid(16, &why));
  const LinearResponse m({3}, Eigen::VectorXd::Zero(16), Eigen::MatrixXd::Identity(16, 2));
  EXPECT_THROW(optimise(m, o), std::invalid_argument);
}

}  // namespace
}  // namespace cyclo::hhc
