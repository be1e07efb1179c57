// MODEL 10.6: differences agree with the exact derivatives carried through the model.
#include <gtest/gtest.h>

#include "cyclo/hhc/sensitivity.h"
#include "test_case.h"

namespace cyclo::hhc {
namespace {

using rotor::kRadPerDeg;

// MODEL 10.6 states 1%. Compared column by column (relative to the column's norm), because single
// entries near zero are dominated by the difference's truncation error and the inflow tolerance.
constexpr double kDerivativeRelTol = 0.01;
// Central differences with this step: truncation O(h^2) is well below 1% (measured 0.3% worst
// column at 1 deg), and the step is large against the inflow fixed point's 1e-4 tolerance.
constexpr double kCentralStepRad = 0.5 * kRadPerDeg;
// DMST inflow: a step that stays inside one smooth piece of the tube field (see its test).
constexpr double kDmstCentralStepRad = 0.1 * kRadPerDeg;

double column_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& exact, Eigen::Index col) {
  return (a.col(col) - exact.col(col)).norm() / exact.col(col).norm();
}

double row_error(const Eigen::RowVectorXd& a, const Eigen::RowVectorXd& exact) {
  return (a - exact).norm() / exact.norm();
}

// validate() names the member; the perturbation keeps its unit and number, and is checked with the exact scheme
// too (a model without derivatives falls back to differences with it).
TEST(SensitivityOptions, ValidateNamesTheMemberAndThePerturbationsUnit) {
  SensitivityOptions o;
  EXPECT_FALSE(o.validate());
  o.scheme = Scheme::kExact;
  o.perturbation_rad = 0;
  auto v = o.validate();
  ASSERT_TRUE(v);
  EXPECT_EQ(v->dotted(), "perturbation_rad");
  EXPECT_EQ(v->unit, "rad");
  EXPECT_EQ(v->value, 0);
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, v->message);
  o = {};
  o.harmonics = {5, 5};
  v = o.validate();
  ASSERT_TRUE(v);
  EXPECT_EQ(v->dotted(), "harmonics.1");
  EXPECT_EQ(v->kind, rotor::Violation::kInvalid);
}

TEST(ExactDerivatives, SixteenHarmonicMatrixMatchesCentralDifferences) {
  const rotor::RotorModel model(test::default_case());
  SensitivityOptions o;  // harmonics 1..16: the thesis figure 8.3 layout
  const RotorResponse response(model, o.harmonics, {.warm_start = true, .pitch_extrema = false});
  o.scheme = Scheme::kExact;
  const SensitivitySummary exact = compute_sensitivity(response, o);
  o.scheme = Scheme::kCentral;
  o.perturbation_rad = kCentralStepRad;
  const SensitivitySummary central = compute_sensitivity(response, o);
  ASSERT_EQ(exact.matrix.rows(), 16);
  ASSERT_EQ(exact.matrix.cols(), 32);
  EXPECT_EQ(exact.columns.front(), "1s");
  EXPECT_EQ(exact.columns.back(), "16c");
  for (Eigen::Index j = 0; j < 32; ++j)
    EXPECT_LT(column_error(central.matrix, exact.matrix, j), kDerivativeRelTol) << "column " << exact.columns[j];
  // The exact matrix takes one model solve plus one derivative pass (two chunks of 32 + 2 directions: one pass).
  EXPECT_EQ(exact.work.derivative_passes, 1);
}

TEST(ExactDerivatives, PerformanceGradientsMatchCentralDifferencesAwayFromZero) {
  // Power changes by only ~0.3% per degree of input, so at the default inflow tolerance (1e-4) the
  // differences of power are dominated by where each fixed point stopped; and the pitch peak
  // moves in azimuth with u (curvature), so its differences need a small step. Here the fixed
  // point is tightened to take its tolerance out of the comparison: the derivatives are exact up to it.
  rotor::PerformanceCase c = test::default_case();
  c.model.inflow_tolerance = 1e-10;
  constexpr double kSmallStepRad = 0.01 * kRadPerDeg;
  const rotor::RotorModel model(c);
  const RotorResponse response(model, {3, 5});
  Eigen::VectorXd u(4);
  u << 2.0 * kRadPerDeg, 1.0 * kRadPerDeg, -0.5 * kRadPerDeg, 0.3 * kRadPerDeg;
  const Evaluation at = response.Evaluate(u, nullptr);
  Jacobian exact, central;
  sensitivity_at(response, u, at, Scheme::kExact, 0.0, &exact);
  sensitivity_at(response, u, at, Scheme::kCentral, kSmallStepRad, &central);
  for (Eigen::Index j = 0; j < 4; ++j) EXPECT_LT(column_error(central.z, exact.z, j), kDerivativeRelTol) << j;
  EXPECT_LT(row_error(central.thrust_n, exact.thrust_n), kDerivativeRelTol);
  EXPECT_LT(row_error(central.power_w, exact.power_w), kDerivativeRelTol);
  EXPECT_LT(row_error(central.power_loading_n_per_w, exact.power_loading_n_per_w), kDerivativeRelTol);
  EXPECT_LT(row_error(central.peak_pitch_rad, exact.peak_pitch_rad), kDerivativeRelTol);
  EXPECT_LT(row_error(central.trough_pitch_rad, exact.trough_pitch_rad), kDerivativeRelTol);
}

TEST(ExactDerivatives, InflowCouplingIsIncluded) {
  // The implicit-function correction z_x dx/du matters: freezing the inflow (derivatives at a fixed
  // inflow vector) gives a visibly different matrix, and the exact one is the one that agrees with
  // differences of the converged model.
  const rotor::RotorModel model(test::default_case());
  const RotorResponse response(model, {3});
  const Eigen::VectorXd u0 = Eigen::VectorXd::Zero(2);
  const Evaluation at = response.Evaluate(u0, nullptr);
  const Eigen::MatrixXd exact = sensitivity_at(response, u0, at, Scheme::kExact, 0.0);
  const Eigen::MatrixXd central = sensitivity_at(response, u0, at, Scheme::kCentral, kCentralStepRad);

  const auto& c = model.performance_case();
  const auto inflow = response.baseline_inflow();
  auto frozen_z = [&](const Eigen::VectorXd& u) {
    const auto kin = model.kinematics<double>(response.schedule(u));
    const auto hub = model.revolution<double>(kin, inflow.velocity_m_s * std::cos(inflow.direction_rad),
                                              inflow.velocity_m_s * std::sin(inflow.direction_rad));
    const auto z = model.vibration_vector<double>(hub);
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(z.data(), static_cast<Eigen::Index>(z.size())));
  };
  (void)c;
  Eigen::MatrixXd frozen(exact.rows(), 2);
  for (int j = 0; j < 2; ++j) {
    Eigen::VectorXd up = u0, um = u0;
    up[j] += kCentralStepRad, um[j] -= kCentralStepRad;
    frozen.col(j) = (frozen_z(up) - frozen_z(um)) / (2 * kCentralStepRad);
  }
  for (int j = 0; j < 2; ++j) {
    EXPECT_LT(column_error(central, exact, j), kDerivativeRelTol);
    EXPECT_GT(column_error(frozen, exact, j), column_error(central, exact, j));
  }
}

TEST(ExactDerivatives, TotalHubLoadsMatchCentralDifferences) {
  // hub_loads "total" (MODEL 11.3): the vibration vector of aerodynamic + inertial hub loads. The inertial part
  // is carried through the same Jet pass, so the matrix stays exact; a blade with a sizeable mass moment makes
  // the inertial part dominate (40 g, CG 4 mm aft).
  rotor::PerformanceCase c = test::default_case();
  c.model.hub_loads = rotor::HubLoads::kTotal;
  c.rotor.blade_mass_kg = 0.040;
  c.rotor.cg_behind_pitch_axis_m = 0.004;
  c.rotor.pitch_inertia_kg_m2 = 1.2e-5;
  const rotor::RotorModel model(c);
  SensitivityOptions o;
  o.harmonics = {2, 3, 5};
  const RotorResponse response(model, o.harmonics, {.warm_start = true, .pitch_extrema = false});
  o.scheme = Scheme::kExact;
  const SensitivitySummary exact = compute_sensitivity(response, o);
  o.scheme = Scheme::kCentral;
  o.perturbation_rad = kCentralStepRad;
  const SensitivitySummary central = compute_sensitivity(response, o);
  for (Eigen::Index j = 0; j < exact.matrix.cols(); ++j)
    EXPECT_LT(column_error(central.matrix, exact.matrix, j), kDerivativeRelTol) << "column " << exact.columns[j];
  // And it differs from the aerodynamic-only matrix (the inertial part is there).
  c.model.hub_loads = rotor::HubLoads::kAerodynamic;
  const rotor::RotorModel aero_model(c);
  const RotorResponse aero(aero_model, o.harmonics, {.warm_start = true, .pitch_extrema = false});
  o.scheme = Scheme::kExact;
  const SensitivitySummary a = compute_sensitivity(aero, o);
  EXPECT_GT((a.matrix - exact.matrix).norm(), 0.1 * exact.matrix.norm());
}

TEST(ExactDerivatives, DmstInflowMatchesCentralDifferences) {
  // inflow "dmst" (MODEL 11.5): 2 n + 1 inflow unknowns through the implicit function theorem. The fixed point is
  // tightened so that where each difference's solve stopped does not enter the comparison. The DMST field is
  // piecewise smooth in u: at 18 tubes an edge tube's half switches between loaded and unloaded (README, "unloaded
  // halves") within 0.5 deg of u = 0, so the 0.5 deg step of the other tests straddles a kink (9-13 % off in the
  // 3c, 5s, 5c columns). With 0.1 deg the differences converge on the exact matrix at O(h^2) (measured 3e-5 worst
  // column; 2e-9 at 0.004 deg), so the step, not the derivative, was the difference.
  for (auto hub : {rotor::HubLoads::kAerodynamic, rotor::HubLoads::kTotal}) {
    rotor::PerformanceCase c = test::default_case();
    c.model.inflow = "dmst";
    c.model.dmst_tubes = 18;
    c.model.hub_loads = hub;
    c.model.inflow_tolerance = 1e-10;
    const rotor::RotorModel model(c);
    SensitivityOptions o;
    o.harmonics = {3, 5};
    const RotorResponse response(model, o.harmonics, {.warm_start = true, .pitch_extrema = false});
    o.scheme = Scheme::kExact;
    const SensitivitySummary exact = compute_sensitivity(response, o);
    o.scheme = Scheme::kCentral;
    o.perturbation_rad = kDmstCentralStepRad;
    const SensitivitySummary central = compute_sensitivity(response, o);
    for (Eigen::Index j = 0; j < exact.matrix.cols(); ++j)
      EXPECT_LT(column_error(central.matrix, exact.matrix, j), kDerivativeRelTol) << "column " << exact.columns[j];
  }
}

TEST(Differences, ForwardMatrixUsesOneRunPerColumnPlusBaseline) {
  const rotor::RotorModel model(test::default_case());
  SensitivityOptions o;
  o.harmonics = {3, 5};
  const RotorResponse response(model, o.harmonics, {.warm_start = true, .pitch_extrema = false});
  const SensitivitySummary s = compute_sensitivity(response, o);
  EXPECT_EQ(s.work.solves, 1 + 4);
  EXPECT_EQ(s.rows.size(), 16u);
  EXPECT_EQ(s.columns, (std::vector<std::string>{"3s", "3c", "5s", "5c"}));
}

TEST(WarmStart, AgreesWithColdStartToTheInflowTolerance) {
  const rotor::RotorModel model(test::default_case());
  const RotorResponse warm(model, {3}, {.warm_start = true, .pitch_extrema = false});
  const RotorResponse cold(model, {3}, {.warm_start = false, .pitch_extrema = false});
  const Eigen::Vector2d u(2.0 * kRadPerDeg, 1.0 * kRadPerDeg);
  const Evaluation a = warm.Evaluate(u, nullptr), b = cold.Evaluate(u, nullptr);
  // Both stop within the 1e-4 inflow tolerance of the same fixed point; z moves by well under 1%
  // of its size for that.
  constexpr double kWarmColdRelTol = 1e-3;
  EXPECT_LT((a.z - b.z).norm() / b.z.norm(), kWarmColdRelTol);
  EXPECT_NEAR(a.thrust_n, b.thrust_n, kWarmColdRelTol * b.thrust_n);
}

}  // namespace
}  // namespace cyclo::hhc
