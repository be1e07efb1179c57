// Simulated campaigns (campaign_simulation.h) on the rotor model and on linear plants: the model as its own
// plant needs one cam, progress and cancel behave like the sweep's, bad settings are errors naming the setting,
// a seed gives one campaign, and the rig's gains and noise enter as stated.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "cyclo/hhc/campaign_simulation.h"
#include "cyclo/hhc/optimise.h"
#include "test_case.h"

namespace cyclo::hhc {
namespace {

using rotor::kRadPerDeg;

class RotorCampaign : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = new rotor::RotorModel(test::default_case()); }
  static void TearDownTestSuite() { delete model_; }
  static rotor::RotorModel* model_;
};
rotor::RotorModel* RotorCampaign::model_ = nullptr;

TEST_F(RotorCampaign, ModelAsItsOwnPlantNeedsOneCamAfterTheBaseline) {
  const RotorResponse r(*model_, {3}, {.warm_start = true, .pitch_extrema = false});
  // The independent route: the single step of optimise() with the exact matrix (MODEL 8).
  OptimisationOptions oo;
  const OptimisationSummary step = optimise(r, oo);
  ASSERT_TRUE(step.usable());
  const double step_v_reduction = 1.0 - std::sqrt(step.residual_optimised / step.residual_baseline);
  for (Identification id : {Identification::kFixed, Identification::kBatch, Identification::kRls,
                            Identification::kKalman}) {
    CampaignSimulationOptions o;
    o.controller.identification = id;
    const CampaignSimulation s = simulate_campaign(r, r, o, {}, nullptr);
    ASSERT_TRUE(s.usable()) << s.message;
    ASSERT_GE(s.runs.size(), 2u);
    EXPECT_EQ(s.start_matrix_error, 0.0);
    // The first cam is the single step (same matrix, same baseline: round-off of the 16 x 2 SVD).
    EXPECT_LT((s.runs[1].u_commanded - step.u).norm() / step.u.norm(), 1e-12) << to_string(id);
    EXPECT_NEAR(1.0 - s.runs[1].v_true / s.runs[0].v_true, step_v_reduction, 1e-12);
    if (step_v_reduction >= 0.9) {
      EXPECT_EQ(s.cams_to_v_reduction[1], 1) << to_string(id);
      EXPECT_EQ(s.status, LoopStatus::kTargetReached) << s.message;
      EXPECT_EQ(s.cams, 1);
    }
    EXPECT_EQ(s.cams_to_v_reduction[0], 1);
    // The matrix error after the cam: the plant's own exact matrix, re-linearised at the new point.
    EXPECT_LT(s.runs[1].matrix_error, 0.2);
  }
  // Reached on this case: the README's single step reduces V by 91.3 %.
  EXPECT_GE(step_v_reduction, 0.9);
}

TEST_F(RotorCampaign, PerturbationStartPrintsOneCamPerInputFirst) {
  const RotorResponse r(*model_, {3}, {.warm_start = true, .pitch_extrema = false});
  CampaignSimulationOptions o;
  o.start = Start::kPerturbations;
  o.controller.identification = Identification::kBatch;
  const CampaignSimulation s = simulate_campaign(r, r, o, {}, nullptr);
  ASSERT_TRUE(s.usable()) << s.message;
  EXPECT_EQ(s.perturbation_cams, 2);
  EXPECT_EQ(s.runs[1].kind, RunKind::kPerturbation);
  EXPECT_NEAR(s.runs[1].u_commanded[0], 3.0 * kRadPerDeg, 1e-15);
  EXPECT_NEAR(s.runs[2].u_commanded[1], 3.0 * kRadPerDeg, 1e-15);
  EXPECT_EQ(s.cams, s.perturbation_cams + s.control_iterations);
  // The 3 deg secant against the tangent at the second perturbation's point: the same matrix up to the
  // rotor's curvature over 3 deg (a first-order effect, a few per cent here).
  EXPECT_LT(s.runs[2].matrix_error, 0.1);
  EXPECT_GE(s.cams_to_v_reduction[1], 3);
}

TEST_F(RotorCampaign, ProgressIsReportedAndCancelStopsIt) {
  const RotorResponse r(*model_, {3}, {.warm_start = true, .pitch_extrema = false});
  CampaignSimulationOptions o;
  o.start = Start::kPerturbations;
  o.perturbation_both_signs = true;
  std::vector<double> seen;
  const CampaignSimulation s = simulate_campaign(r, r, o, [&](double f) { seen.push_back(f); }, nullptr);
  ASSERT_FALSE(seen.empty());
  for (std::size_t k = 1; k < seen.size(); ++k) EXPECT_GE(seen[k], seen[k - 1]);
  EXPECT_EQ(seen.back(), 1.0);
  EXPECT_GE(seen.size(), s.runs.size());

  std::atomic<bool> stop{false};
  int calls = 0;
  const CampaignSimulation c = simulate_campaign(
      r, r, o, [&](double) { if (++calls == 2) stop = true; }, &stop);
  EXPECT_EQ(c.status, LoopStatus::kCancelled);
  EXPECT_FALSE(c.usable());
  EXPECT_EQ(c.runs.size(), 2u);  // the baseline and one perturbation cam
}

TEST_F(RotorCampaign, NamedPairingsDifferFromTheModelAsStated) {
  const auto pairs = model_pairings(test::default_case());
  ASSERT_EQ(pairs.size(), 5u);
  EXPECT_EQ(pairs[0].name, "model");
  for (const auto& pr : pairs) {
    const rotor::RotorModel plant_model(pr.plant), controller_model(pr.controller);
    const RotorResponse plant(plant_model, {3}, {.warm_start = true, .pitch_extrema = false});
    const RotorResponse controller(controller_model, {3}, {.warm_start = true, .pitch_extrema = false});
    CampaignSimulationOptions o;
    o.controller.max_iterations = 1;
    const CampaignSimulation s = simulate_campaign(plant, controller, o, {}, nullptr);
    ASSERT_TRUE(s.usable()) << pr.name << ": " << s.message;
    if (pr.name == "model") EXPECT_EQ(s.start_matrix_error, 0.0);
    else EXPECT_GT(s.start_matrix_error, 1e-4) << pr.name;
  }
}

TEST(CampaignSimulation, ValidateNamesTheSettingByItsPath) {
  CampaignSimulationOptions o;
  EXPECT_FALSE(o.validate(4));
  o.controller.forgetting_factor = 2;
  ASSERT_TRUE(o.validate(4));
  EXPECT_EQ(o.validate(4)->dotted(), "controller.forgetting_factor");
  o = {};
  o.perturbation_amplitude_rad = -0.01;
  ASSERT_TRUE(o.validate(4));
  EXPECT_EQ(o.validate(4)->dotted(), "perturbation_amplitude_rad");
  EXPECT_EQ(o.validate(4)->unit, "rad");
  o = {};
  o.rig.measurement_sd = Eigen::VectorXd::Constant(4, 1e-4);
  o.rig.measurement_sd[2] = -1;
  ASSERT_TRUE(o.validate(4));
  EXPECT_EQ(o.validate(4)->dotted(), "rig.measurement_sd.2");
}

TEST(CampaignSimulation, MonteCarloValidateNamesTheSetting) {
  MonteCarloOptions mc;
  EXPECT_FALSE(mc.validate());
  mc.seeds = 0;
  ASSERT_TRUE(mc.validate());
  EXPECT_EQ(mc.validate()->dotted(), "seeds");
  EXPECT_EQ(mc.validate()->got, "0");
  std::string why;
  EXPECT_FALSE(mc.IsValid(&why));
  EXPECT_EQ(why, mc.validate()->message);
  mc = {};
  mc.threads = -1;
  ASSERT_TRUE(mc.validate());
  EXPECT_EQ(mc.validate()->dotted(), "threads");
}

TEST(CampaignSimulation, BadSettingsAreErrorsNamingTheSetting) {
  const LinearResponse plant({3}, Eigen::VectorXd::Constant(4, 0.01), Eigen::MatrixXd::Identity(4, 2) * 0.05);
  auto why = [&](const CampaignSimulationOptions& o) {
    std::string w;
    EXPECT_FALSE(o.IsValid(4, &w));
    try {
      simulate_campaign(plant, plant, o, {}, nullptr);
      ADD_FAILURE() << "no error for: " << w;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(w, e.what());
    }
    return w;
  };
  CampaignSimulationOptions o;
  o.controller.forgetting_factor = 0.0;
  EXPECT_NE(why(o).find("forgetting_factor must be in (0, 1], got 0"), std::string::npos);
  o.controller.forgetting_factor = 1.01;
  EXPECT_NE(why(o).find("forgetting_factor"), std::string::npos);
  o = {};
  o.rig.measurement_sd = Eigen::VectorXd::Constant(1, -1e-3);
  EXPECT_NE(why(o).find("rig.measurement_sd must be >= 0"), std::string::npos);
  o = {};
  o.rig.cam_error_sd_rad = -0.1 * kRadPerDeg;
  EXPECT_NE(why(o).find("rig.cam_error_sd must be >= 0"), std::string::npos);
  o = {};
  o.controller.measurement_sd = Eigen::VectorXd::Zero(1);
  EXPECT_NE(why(o).find("measurement_sd must be > 0"), std::string::npos);
  o = {};
  o.perturbation_amplitude_rad = 0;
  EXPECT_NE(why(o).find("perturbation_amplitude"), std::string::npos);
  o = {};
  o.rig.gains = Eigen::VectorXcd::Ones(3);
  EXPECT_NE(why(o).find("rig.gains"), std::string::npos);
  o = {};
  o.controller.harmonics = {5};
  EXPECT_THROW(simulate_campaign(plant, plant, o, {}, nullptr), std::invalid_argument);
  MonteCarloOptions mc;
  mc.seeds = 0;
  std::string w;
  EXPECT_FALSE(mc.IsValid(&w));
  EXPECT_NE(w.find("seeds"), std::string::npos);
}

struct Linear {
  Eigen::MatrixXd t{8, 2};
  Eigen::VectorXd z0{8};
  Linear() {
    t << 0.8, -0.3, 0.3, 0.8, 0.1, 0.5, -0.5, 0.1, 0.2, 0.05, -0.05, 0.2, 0.02, 0.01, -0.01, 0.02;
    t *= 0.02;  // per rad: a 2 deg input cancels z of about 6e-4
    z0 = -t * Eigen::Vector2d(2.0 * kRadPerDeg, 1.0 * kRadPerDeg);
    z0[6] += 2e-4;
  }
};

TEST(CampaignSimulation, ASeedGivesOneCampaignAndTheThreadsDoNotMatter) {
  const Linear f;
  const LinearResponse plant({3}, f.z0, f.t);
  const LinearResponse model({3}, f.z0, 0.8 * f.t);
  CampaignSimulationOptions o;
  o.rig.measurement_sd = Eigen::VectorXd::Constant(1, 2e-6);
  o.rig.cam_error_sd_rad = 0.1 * kRadPerDeg;
  o.controller.measurement_sd = o.rig.measurement_sd;
  o.seed = 42;
  const CampaignSimulation a = simulate_campaign(plant, model, o, {}, nullptr);
  const CampaignSimulation b = simulate_campaign(plant, model, o, {}, nullptr);
  ASSERT_EQ(a.runs.size(), b.runs.size());
  for (std::size_t k = 0; k < a.runs.size(); ++k) {
    EXPECT_EQ(a.runs[k].z_measured, b.runs[k].z_measured);
    EXPECT_EQ(a.runs[k].u_applied, b.runs[k].u_applied);
  }
  // The cam error is applied; the controller only knows the commanded inputs.
  EXPECT_NE(a.runs[1].u_applied, a.runs[1].u_commanded);
  o.seed = 43;
  const CampaignSimulation c = simulate_campaign(plant, model, o, {}, nullptr);
  EXPECT_NE(a.runs[0].z_measured, c.runs[0].z_measured);
  // Switching the cam error off leaves the measurement noise's draws as they were.
  o.seed = 42;
  o.rig.cam_error_sd_rad = 0;
  const CampaignSimulation d = simulate_campaign(plant, model, o, {}, nullptr);
  EXPECT_EQ((d.runs[0].z_measured - d.runs[0].z_true), (a.runs[0].z_measured - a.runs[0].z_true));

  o.rig.cam_error_sd_rad = 0.1 * kRadPerDeg;
  MonteCarloOptions mc;
  mc.seeds = 6;
  mc.first_seed = 40;
  const MonteCarloSummary one = monte_carlo_campaigns(plant, model, o, mc, {}, nullptr);
  mc.threads = 2;
  const MonteCarloSummary two = monte_carlo_campaigns(plant, model, o, mc, {}, nullptr);
  EXPECT_EQ(one.cams_per_seed, two.cams_per_seed);
  EXPECT_EQ(one.finished, 6);
  EXPECT_EQ(one.median_cams, two.median_cams);
  // Seed 42 is the third.
  EXPECT_EQ(one.cams_per_seed[2], a.cams_to_v_reduction);
}

TEST(CampaignSimulation, NearestRankPercentilesCountUnreachedCampaignsLast) {
  // A plant the inputs cannot reach (T = 0 on z): no campaign reaches any reduction.
  const Linear f;
  const LinearResponse plant({3}, f.z0, Eigen::MatrixXd::Zero(8, 2));
  const LinearResponse model({3}, f.z0, f.t);
  CampaignSimulationOptions o;
  o.controller.identification = Identification::kFixed;
  MonteCarloOptions mc;
  mc.seeds = 3;
  const MonteCarloSummary s = monte_carlo_campaigns(plant, model, o, mc, {}, nullptr);
  EXPECT_EQ(s.reached[0], 0);
  EXPECT_EQ(s.median_cams[0], -1);
  EXPECT_EQ(s.p90_cams[0], -1);
}

TEST(CampaignSimulation, RigGainsRotateAndScaleEachPairsPhasor) {
  // H = 0.5 e^{-i 90 deg} on x, 1 on y: (cos - i sin) -> 0.5 (-i)(cos - i sin) = 0.5 (-sin - i cos).
  const std::vector<std::string> labels = {"ctx_s_4", "ctx_c_4", "cty_s_4", "cty_c_4"};
  auto hx = [](double hz) {
    EXPECT_NEAR(hz, 40.0, 1e-12);
    return std::polar(0.5, -rotor::kPi / 2);
  };
  const Eigen::VectorXcd g = rig_gains(labels, 10.0, hx, {});
  ASSERT_EQ(g.size(), 2);
  EXPECT_NEAR(std::abs(g[0] - std::polar(0.5, -rotor::kPi / 2)), 0.0, 1e-15);
  EXPECT_EQ(g[1], std::complex<double>(1.0));
  EXPECT_THROW(rig_gains({"z0", "z1"}, 10.0, hx, hx), std::invalid_argument);
  EXPECT_THROW(rig_gains(labels, 0.0, hx, hx), std::invalid_argument);

  const Eigen::Vector4d z0(0.01, 0.02, 0.03, 0.04);
  const LinearResponse plant({3}, z0, Eigen::MatrixXd::Identity(4, 2) * 0.05);
  CampaignSimulationOptions o;
  o.rig.gains = g;
  o.controller.max_iterations = 1;
  const CampaignSimulation s = simulate_campaign(plant, plant, o, {}, nullptr);
  const Eigen::VectorXd& zm = s.runs[0].z_measured;
  // measured phasor c' - i s' = 0.5 (-s - i c): c' = -0.5 s, s' = 0.5 c.
  EXPECT_NEAR(zm[0], 0.5 * 0.02, 1e-15);
  EXPECT_NEAR(zm[1], -0.5 * 0.01, 1e-15);
  EXPECT_NEAR(zm[2], 0.03, 1e-15);
  EXPECT_NEAR(zm[3], 0.04, 1e-15);
  EXPECT_EQ(s.runs[0].z_true, z0);
}

}  // namespace
}  // namespace cyclo::hhc
