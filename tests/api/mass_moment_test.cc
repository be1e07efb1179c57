// The blade's mass moment m x_g identified from a campaign's measured runs (issue 13 item 5): synthetic campaigns
// whose plant is the model with a known blade (its total hub load) plus stated noise, fitted against the
// aerodynamic model; the identified model as the model side of the comparison; refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "cyclo/api/campaign.h"
#include "cyclo/api/performance.h"

namespace cyclo::api {
namespace {

// The plant's blade: the 40 g with its centre of gravity 4 mm behind the axis (m x_g = 1.6e-4 kg m), not
// the case's default estimate (2.22e-4 kg m), so that the fit has something to find.
constexpr double kPlantMass = 0.040, kPlantCg = 0.004, kPlantInertia = 1.2e-5;
constexpr double kPlantMassMoment = kPlantMass * kPlantCg;
// Zero noise: the measured z is the aerodynamic z plus m x_g times the unit response to round-off (the registered
// "inertial" contribution and the regressor are two codings of MODEL 11.3), so the estimate is exact to
// round-off in the 16-entry sums: 1e-9 relative leaves room for the harmonics' summation order.
constexpr double kRoundOffRel = 1e-9;
// Noise: a stated measurement sd on every z entry (C_T units; the default 4/Rev inertial amplitude is ~0.28 and
// the aerodynamic 0.05), the same order as the reduced records' scatter of the README's campaign.
constexpr double kNoiseSd = 2e-3;
// The fit's sd against the one known noise gives, sigma / |g|: with 79 degrees of freedom the sample sd is
// within 25 % of sigma with probability > 0.99 (chi-square 79: 0.56 to 1.56 of the variance).
constexpr double kSdAgreement = 0.25;

json base_case(double amplitude_deg = 40) {
  return {{"operating_point", {{"rpm", 600}, {"pitch", {{"amplitude_deg", amplitude_deg}}}}}};
}

json plant_case(const json& c, const char* hub_loads) {
  json p = c;
  p["rotor"] = {{"blade_mass_kg", kPlantMass}, {"cg_behind_pitch_axis_m", kPlantCg}, {"pitch_inertia_kg_m2", kPlantInertia}};
  p["model"] = {{"hub_loads", hub_loads}};
  return p;
}

json resolved(const json& c, double sine_deg, double cosine_deg) {
  if (sine_deg == 0 && cosine_deg == 0) return json::array();
  return decode_case_hhc(case_with(c, json::array({{{"harmonic", 3}, {"sine_deg", sine_deg}, {"cosine_deg", cosine_deg}}})));
}

std::vector<double> z_of(const json& vibration) { return vibration.at("z").get<std::vector<double>>(); }

// A baseline and +-3 deg sine and cosine perturbations at 3/Rev, measured on the plant (total hub load) with
// Gaussian noise of sd `noise` (fixed seed).
std::vector<CampaignRunRef> plant_runs(const json& c, double noise, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const json plant = plant_case(c, "total");
  std::vector<CampaignRunRef> runs;
  const std::vector<std::pair<double, double>> inputs = {{0, 0}, {3, 0}, {0, 3}, {-3, 0}, {0, -3}};
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const json hhc = resolved(c, inputs[k].first, inputs[k].second);
    std::vector<double> z = z_of(campaign_model(plant, hhc));
    for (double& x : z) x += noise * n(rng);
    runs.push_back({"runs/" + std::to_string(k), k == 0 ? RunKind::kBaseline : RunKind::kPerturbation, hhc, json(z)});
  }
  return runs;
}

TEST(MassMoment, ZeroNoiseRecoversThePlantsMassMomentToRoundOff) {
  const json c = base_case();
  const json r = identify_mass_moment(c, plant_runs(c, 0.0));
  EXPECT_EQ(r["status"], "identified");
  EXPECT_NEAR(r["estimate_kg_m"].get<double>(), kPlantMassMoment, kRoundOffRel * kPlantMassMoment);
  EXPECT_LT(r["sd_kg_m"].get<double>(), kRoundOffRel * kPlantMassMoment);
  EXPECT_EQ(r["entries"], 80);
  EXPECT_EQ(r["dof"], 79);
  EXPECT_NEAR(r["case_kg_m"].get<double>(), 2.22e-4, 0.01e-4);  // the default estimate, for comparison
  ASSERT_EQ(r["runs"].size(), 5u);
  // The identified model's z at each run is the plant's.
  const std::vector<double> plant0 = z_of(campaign_model(plant_case(c, "total"), json::array()));
  const std::vector<double> model0 = r["runs"][0]["model_z"].get<std::vector<double>>();
  for (std::size_t i = 0; i < plant0.size(); ++i) EXPECT_NEAR(model0[i], plant0[i], 1e-12) << i;
}

TEST(MassMoment, WithStatedNoiseTheEstimateIsWithinItsConfidenceAndItsSdIsTheNoises) {
  const json c = base_case();
  // The regressor by an independent route: the plant's total minus its aerodynamic z, per unit m x_g, at each
  // run's inputs; sigma / |g| is the sd a known noise gives.
  double gg = 0;
  for (const auto& run : plant_runs(c, 0.0)) {
    const auto tot = z_of(campaign_model(plant_case(c, "total"), run.hhc));
    const auto aer = z_of(campaign_model(plant_case(c, "aerodynamic"), run.hhc));
    for (std::size_t i = 0; i < tot.size(); ++i) gg += std::pow((tot[i] - aer[i]) / kPlantMassMoment, 2);
  }
  const double expected_sd = kNoiseSd / std::sqrt(gg);
  for (unsigned seed : {7u, 11u, 13u}) {
    const json r = identify_mass_moment(c, plant_runs(c, kNoiseSd, seed));
    const double est = r["estimate_kg_m"].get<double>(), sd = r["sd_kg_m"].get<double>(), ci = r["ci95_kg_m"].get<double>();
    EXPECT_LE(std::abs(est - kPlantMassMoment), ci) << seed << ": " << est << " +- " << ci;
    EXPECT_NEAR(sd, expected_sd, kSdAgreement * expected_sd) << seed;
    EXPECT_NEAR(ci / sd, 1.990, 0.001);  // Student's t(0.975, 79)
    EXPECT_NEAR(r["residual_rms"].get<double>(), kNoiseSd, kSdAgreement * kNoiseSd);
  }
}

TEST(MassMoment, TheIdentifiedModelIsTheComparisonsModelWhenAsked) {
  const json c = base_case();
  const auto runs = plant_runs(c, 0.0);
  const CamCutter no_cut = [](const json&) -> json { throw std::logic_error("no cam ordered"); };
  // Default: the case's model (aerodynamic hub load, default blade), which is far from the plant's matrix.
  const json as_case = run_campaign_identification(c, json({3}), runs, decode_identification_params(json::object()), {}, no_cut);
  EXPECT_EQ(as_case["mass_moment"]["model"], "case");
  EXPECT_EQ(as_case["mass_moment"]["status"], "identified");
  const double case_diff = as_case["identification"]["model"]["relative_difference"].get<double>();
  // "identified": the total hub load with the identified m x_g. The identified matrix (+-3 deg central
  // differences of the plant) is then the model's exact one to the differences' truncation (README: 0.0008 at
  // 3 deg for the aerodynamic load; 1 % allows for the total's larger curvature).
  const json as_identified = run_campaign_identification(
      c, json({3}), runs, decode_identification_params(json{{"mass_moment", "identified"}}), {}, no_cut);
  const json& mm = as_identified["mass_moment"];
  EXPECT_EQ(mm["model"], "identified");
  EXPECT_EQ(mm["model_case"]["hub_loads"], "total");
  EXPECT_NEAR(mm["model_case"]["cg_behind_pitch_axis_m"].get<double>() * mm["model_case"]["blade_mass_kg"].get<double>(),
              kPlantMassMoment, kRoundOffRel * kPlantMassMoment);
  const double identified_diff = as_identified["identification"]["model"]["relative_difference"].get<double>();
  EXPECT_LT(identified_diff, 0.01);
  EXPECT_GT(case_diff, 0.5) << "the aerodynamic-only matrix against a plant with inertia (README: thesis-inertia, 1.058)";
  // The model's baseline z is the plant's.
  const auto plant0 = z_of(campaign_model(plant_case(c, "total"), json::array()));
  const auto model0 = as_identified["identification"]["model"]["baseline_z"].get<std::vector<double>>();
  for (std::size_t i = 0; i < plant0.size(); ++i) EXPECT_NEAR(model0[i], plant0[i], 1e-12) << i;
}

TEST(MassMoment, RunsThatCannotDetermineItAreRefusedNamingWhy) {
  // No pitch motion at all (zero amplitude, every run at u = 0): the inertial response is zero to round-off.
  const json c = base_case(0);
  std::vector<CampaignRunRef> runs;
  for (int k = 0; k < 3; ++k)
    runs.push_back({"runs/" + std::to_string(k), k == 0 ? RunKind::kBaseline : RunKind::kOther, json::array(),
                    json(std::vector<double>(16, 1e-4 * (k + 1)))});
  try {
    identify_mass_moment(c, runs);
    FAIL() << "no error";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.code, code::kInfeasible);
    EXPECT_EQ(e.pointer, "/runs");
    EXPECT_NE(std::string(e.what()).find("cannot determine the mass moment"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("indistinguishable from none"), std::string::npos) << e.what();
  }
  // Without "identified" the step reports it and goes on with the case's model; with it, the same 422.
  const MassMomentStep step = campaign_mass_moment(c, runs, decode_identification_params(json::object()));
  EXPECT_EQ(step.report["status"], "undetermined");
  EXPECT_NE(step.report["reason"].get<std::string>().find("indistinguishable"), std::string::npos);
  EXPECT_EQ(step.model_case, c);
  EXPECT_THROW(campaign_mass_moment(c, runs, decode_identification_params(json{{"mass_moment", "identified"}})), FieldError);
  // A blade without mass cannot carry an identified mass moment; an unknown choice names the field.
  json massless = base_case();
  massless["rotor"] = {{"blade_mass_kg", 0}, {"cg_behind_pitch_axis_m", 0}, {"pitch_inertia_kg_m2", 0}};
  try {
    case_with_mass_moment(massless, 1e-4, "/mass_moment");
    FAIL() << "no error";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.code, code::kInfeasible);
    EXPECT_EQ(e.pointer, "/mass_moment");
  }
  try {
    decode_identification_params(json{{"mass_moment", "guessed"}});
    FAIL() << "no error";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.code, code::kInvalidValue);
    EXPECT_EQ(e.pointer, "/mass_moment");
  }
}

}  // namespace
}  // namespace cyclo::api
