// Exact derivatives through plugged-in models: the implicit function theorem with m inflow unknowns
// (m = 0, 4, 40; the built-in uniform inflow has m = 2), against central differences of the converged
// model, and a double-only model falling back to differences.
#include <gtest/gtest.h>

#include "../rotor/test_models.h"
#include "cyclo/hhc/optimise.h"
#include "cyclo/hhc/sensitivity.h"
#include "test_case.h"

namespace cyclo::hhc {
namespace {

using rotor::kRadPerDeg;

struct RegisterTestModels : ::testing::Environment {
  void SetUp() override { rotor::test::register_test_models(); }
};
const auto* const kEnvironment = ::testing::AddGlobalTestEnvironment(new RegisterTestModels);

// The fixed points are solved to 1e-12 here, so central differences with a 0.01 deg step carry a
// truncation error ~h^2 (1e-8 relative) and a fixed-point error ~1e-12 / h (1e-8): the exact matrix
// must agree far inside MODEL 10.6's 1%.
constexpr double kTightTolerance = 1e-12;
constexpr double kStepRad = 0.01 * kRadPerDeg;
constexpr double kExactVsCentralRel = 1e-5;

double column_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& exact, Eigen::Index col) {
  return (a.col(col) - exact.col(col)).norm() / exact.col(col).norm();
}

rotor::PerformanceCase with(const char* aerodynamics, const char* inflow) {
  rotor::PerformanceCase c = test::default_case();
  c.model.aerodynamics = aerodynamics;
  c.model.inflow = inflow;
  c.model.inflow_tolerance = kTightTolerance;
  c.model.max_inflow_iterations = 2000;
  return c;
}

void expect_exact_matches_central(const rotor::PerformanceCase& c, const std::vector<int>& harmonics) {
  const rotor::RotorModel model(c);
  const RotorResponse response(model, harmonics, {.warm_start = true, .pitch_extrema = false});
  Eigen::VectorXd u = Eigen::VectorXd::Zero(response.input_count());
  for (Eigen::Index i = 0; i < u.size(); ++i) u[i] = (i % 2 ? -0.5 : 1.0) * kRadPerDeg;
  const Evaluation at = response.Evaluate(u, nullptr);
  ASSERT_TRUE(at.converged);
  Jacobian exact, central;
  sensitivity_at(response, u, at, Scheme::kExact, 0.0, &exact);
  sensitivity_at(response, u, at, Scheme::kCentral, kStepRad, &central);
  for (Eigen::Index j = 0; j < u.size(); ++j)
    EXPECT_LT(column_error(central.z, exact.z, j), kExactVsCentralRel) << c.model.inflow << " column " << j;
  EXPECT_LT((central.thrust_n - exact.thrust_n).norm(), kExactVsCentralRel * exact.thrust_n.norm()) << c.model.inflow;
  EXPECT_LT((central.power_w - exact.power_w).norm(), kExactVsCentralRel * exact.power_w.norm()) << c.model.inflow;
}

TEST(PluggedModels, ConstantLiftWithoutInflowUnknowns) {
  // m = 0: no implicit function, dz/du = z_u.
  expect_exact_matches_central(with("test_constant_lift", "test_still_air"), {3, 5});
}

TEST(PluggedModels, ConstantLiftWithUniformInflow) { expect_exact_matches_central(with("test_constant_lift", "uniform"), {3}); }

TEST(PluggedModels, FourInflowUnknowns) {
  // m = 4 with 16 harmonics: 36 directions, carried in two passes (34 + 2).
  expect_exact_matches_central(with("attached", "test_sector_inflow_4"), {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16});
}

TEST(PluggedModels, FortyInflowUnknowns) {
  // m = 40 (more unknowns than one Jet<34> carries) with 2 inputs: 42 directions in two passes (34 + 8).
  expect_exact_matches_central(with("attached", "test_sector_inflow_40"), {3});
}

TEST(PluggedModels, CartesianUniformInflowGivesTheSameMatrixAsTheBuiltIn) {
  // The sector model with its sectors switched off is MODEL 5 written in Cartesian unknowns (u_x, u_y)
  // rather than the built-in (V_i, direction): the fixed point is the same, so the implicit function
  // theorem must give the same dz/du through a different g_x.
  constexpr double kSameFixedPointRel = 1e-8;
  const std::vector<int> h = {3, 5};
  const rotor::RotorModel cartesian(with("attached", "test_sector_inflow_0gain")), polar(with("attached", "uniform"));
  const RotorResponse a(cartesian, h), b(polar, h);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(4, 0.5 * kRadPerDeg);
  Jacobian ja, jb;
  a.Evaluate(u, &ja);
  b.Evaluate(u, &jb);
  EXPECT_LT((ja.z - jb.z).norm(), kSameFixedPointRel * jb.z.norm());
  EXPECT_LT((ja.power_w - jb.power_w).norm(), kSameFixedPointRel * jb.power_w.norm());
}

TEST(PluggedModels, DoubleOnlyModelRefusesExactDerivativesButDifferencesWork) {
  const rotor::RotorModel model(with("test_constant_lift_double", "uniform"));
  const RotorResponse response(model, {3});
  Jacobian jac;
  EXPECT_THROW(response.Evaluate(Eigen::VectorXd::Zero(2), &jac), rotor::UnsupportedScalarError);
  std::string why;
  EXPECT_FALSE(response.exact_derivatives(&why));
  EXPECT_NE(why.find("test_constant_lift_double"), std::string::npos) << why;
  SensitivityOptions o;
  o.harmonics = {3};
  o.scheme = Scheme::kForward;
  const SensitivitySummary forward = compute_sensitivity(response, o);
  EXPECT_EQ(forward.matrix.cols(), 2);
  EXPECT_GT(forward.matrix.norm(), 0.0);
  EXPECT_EQ(forward.scheme, Scheme::kForward);
  EXPECT_TRUE(forward.note.empty());
  // Exact asked of a double-only model: forward differences with the same perturbation, and the
  // summary says why. The same runs, so the same matrix to the bit.
  o.scheme = Scheme::kExact;
  const SensitivitySummary fallback = compute_sensitivity(response, o);
  EXPECT_EQ(fallback.scheme, Scheme::kForward);
  EXPECT_NE(fallback.note.find("supports double only"), std::string::npos) << fallback.note;
  EXPECT_NE(fallback.note.find("forward differences with a 1 deg perturbation"), std::string::npos) << fallback.note;
  EXPECT_EQ(fallback.matrix, forward.matrix);
}

TEST(PluggedModels, OptimisersFallBackToDifferencesForADoubleOnlyModel) {
  // The single step with an exact matrix asked for becomes the forward-difference single step (same
  // answer to the bit as asking for it); Ipopt with exact gradients runs on central differences.
  const rotor::RotorModel model(with("test_constant_lift_double", "uniform"));
  const RotorResponse response(model, {3}, {.warm_start = true, .pitch_extrema = false});
  OptimisationOptions o;
  o.single_step_scheme = Scheme::kExact;
  const OptimisationSummary fallback = optimise(response, o);
  o.single_step_scheme = Scheme::kForward;
  const OptimisationSummary forward = optimise(response, o);
  EXPECT_EQ(fallback.gradient, "finite_difference");
  EXPECT_NE(fallback.derivatives_note.find("supports double only"), std::string::npos) << fallback.derivatives_note;
  EXPECT_NE(fallback.message.find(fallback.derivatives_note), std::string::npos);
  EXPECT_TRUE(forward.derivatives_note.empty());
  EXPECT_EQ(fallback.u, forward.u);
  o.method = Method::kIpopt;
  o.gradient = Gradient::kExact;
  const OptimisationSummary ipopt = optimise(response, o);
  EXPECT_TRUE(ipopt.usable()) << ipopt.message;
  EXPECT_EQ(ipopt.gradient, "finite_difference");
  EXPECT_NE(ipopt.derivatives_note.find("central-difference gradients"), std::string::npos) << ipopt.derivatives_note;
  // A model with exact derivatives keeps them.
  const rotor::RotorModel exact_model(with("test_constant_lift", "uniform"));
  const RotorResponse exact(exact_model, {3}, {.warm_start = true, .pitch_extrema = false});
  o.method = Method::kSingleStep;
  o.single_step_scheme = Scheme::kExact;
  const OptimisationSummary kept = optimise(exact, o);
  EXPECT_EQ(kept.gradient, "exact");
  EXPECT_TRUE(kept.derivatives_note.empty());
}

TEST(PluggedModels, VortexModelGivesAFiniteSensitivityMatrixByDifferences) {
  // The discrete-vortex model (double only) at a small step count: 48 steps of the march (7.5 deg),
  // 3 revolutions, one blade-passage harmonic pair. The matrix comes by forward differences (the
  // fallback) and is finite; its 4/Rev entries are not zero (the 3/Rev input moves the 4/Rev load).
  rotor::PerformanceCase c = test::default_case();
  c.model.aerodynamics = "vortex";
  c.model.inflow = "none";
  c.model.steps_per_revolution = 48;
  c.model.vibration_harmonic_count = 1;
  c.model.vortex.steps_per_revolution = 48;
  c.model.vortex.min_revolutions = c.model.vortex.max_revolutions = 3;
  c.model.vortex.average_revolutions = 1;
  const rotor::RotorModel model(c);
  EXPECT_FALSE(model.supports_exact_derivatives());
  const RotorResponse response(model, {3}, {.warm_start = false, .pitch_extrema = false});
  SensitivityOptions o;
  o.harmonics = {3};
  o.scheme = Scheme::kExact;
  const SensitivitySummary s = compute_sensitivity(response, o);
  EXPECT_EQ(s.scheme, Scheme::kForward);
  EXPECT_NE(s.note.find("'vortex'"), std::string::npos) << s.note;
  ASSERT_EQ(s.matrix.rows(), 4);
  ASSERT_EQ(s.matrix.cols(), 2);
  EXPECT_TRUE(s.matrix.allFinite());
  EXPECT_GT(s.matrix.norm(), 0.0);
  EXPECT_EQ(s.work.solves, 3);
}

}  // namespace
}  // namespace cyclo::hhc
