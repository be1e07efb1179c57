#include "cyclo/rig/identification.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace cyclo::rig {
namespace {

Eigen::MatrixXd true_T() {
  Eigen::MatrixXd T(4, 2);
  T << 0.8, -0.1, 0.2, 0.5, -0.3, 0.9, 0.05, 0.4;
  return T;
}

std::vector<IdentificationRun> runs(double noise, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd(0.0, noise);
  const Eigen::Vector4d z0(0.05, -0.02, 0.01, 0.03);
  std::vector<IdentificationRun> out;
  for (double a : {0.03, 0.06}) {
    for (int k = 0; k < 2; ++k) {
      IdentificationRun r;
      r.u = Eigen::Vector2d(k == 0 ? a : 0.0, k == 1 ? a : 0.0);
      r.z = z0 + true_T() * r.u;
      for (int i = 0; i < 4; ++i) r.z(i) += nd(rng);
      out.push_back(r);
    }
  }
  return out;
}

const Eigen::Vector4d kZ0(0.05, -0.02, 0.01, 0.03);

TEST(Identification, ExactOnNoiseFreeLinearData) {
  const Identification id = identify(kZ0, runs(0.0));
  EXPECT_LT((id.T - true_T()).norm(), 1e-12);
  EXPECT_LT(id.residual_rms, 1e-14);
  EXPECT_NEAR(id.condition_number, 1.0, 1e-12);  // sine and cosine perturbed equally and separately
}

TEST(Identification, DegradesGracefullyWithNoise) {
  const Identification id = identify(kZ0, runs(1e-4));
  EXPECT_LT((id.T - true_T()).norm(), 0.02);
  EXPECT_GT(id.residual_rms, 1e-5);  // the residual reports the noise
  EXPECT_LT(id.residual_rms, 3e-4);
}

TEST(Identification, TooFewOrCollinearRunsAreClearErrors) {
  auto r = runs(0.0);
  std::vector<IdentificationRun> one = {r[0]};
  try {
    identify(kZ0, one);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("too few"), std::string::npos) << e.what();
  }
  std::vector<IdentificationRun> collinear = {r[0], r[2]};  // both perturb the sine only
  try {
    identify(kZ0, collinear);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("collinear"), std::string::npos) << e.what();
  }
}

// The mass-moment fit against a case small enough to do by hand: g = (1, 2, 2), y = (1, 2, 3) in one run (the
// aerodynamic z zero). mu = g.y / g.g = 11/9; residuals (-2, -4, 5)/9, |e|^2 = 5/9, s^2 = 5/18 over N - 1 = 2,
// sd = s / |g| = sqrt(5/18) / 3; Student's t(0.975, 2) = 4.302652729749464 (tables).
TEST(MassMomentFit, MatchesTheHandWorkedLeastSquares) {
  MassMomentRun r{Eigen::Vector3d(1, 2, 3), Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 2, 2)};
  const MassMomentFit f = fit_mass_moment({r}, 1.0);
  EXPECT_NEAR(f.estimate_kg_m, 11.0 / 9.0, 1e-15);
  EXPECT_EQ(f.dof, 2);
  EXPECT_EQ(f.entries, 3);
  EXPECT_NEAR(f.residual_rms, std::sqrt(5.0 / 18.0), 1e-15);
  EXPECT_NEAR(f.sd_kg_m, std::sqrt(5.0 / 18.0) / 3.0, 1e-15);
  EXPECT_NEAR(f.ci95_kg_m, 4.302652729749464 * f.sd_kg_m, 1e-12);
  EXPECT_NEAR(f.residual_norm(0), std::sqrt(5.0) / 3.0, 1e-15);
  // The aerodynamic part is subtracted: measured = aero + mu g exactly gives mu with no scatter.
  MassMomentRun exact{Eigen::Vector3d(0.5 + 2.0, -1.0 + 4.0, 0.25 + 4.0), Eigen::Vector3d(0.5, -1.0, 0.25), Eigen::Vector3d(1, 2, 2)};
  const MassMomentFit e = fit_mass_moment({exact, exact}, 1.0);
  EXPECT_NEAR(e.estimate_kg_m, 2.0, 1e-15);
  EXPECT_LT(e.sd_kg_m, 1e-15);
}

TEST(MassMomentFit, RunsThatCannotDetermineItAreClearErrors) {
  const MassMomentRun none{Eigen::Vector2d(1, 2), Eigen::Vector2d::Zero(), Eigen::Vector2d(1e-15, 0)};
  try {
    fit_mass_moment({none}, 1.0);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("indistinguishable from none"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fit_mass_moment({}, 1.0), std::invalid_argument);
  const MassMomentRun one{Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1)};
  EXPECT_THROW(fit_mass_moment({one}, 1.0), std::invalid_argument);  // no scatter from one entry
  const MassMomentRun odd{Eigen::Vector2d(1, 2), Eigen::Vector3d::Zero(), Eigen::Vector2d(1, 1)};
  EXPECT_THROW(fit_mass_moment({odd}, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace cyclo::rig
