#include "cyclo/rig/identification.h"

#include <gtest/gtest.h>

#include <random>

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

}  // namespace
}  // namespace cyclo::rig
