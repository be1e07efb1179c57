#include "cyclo/rig/reduction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace cyclo::rig {
namespace {

constexpr double kPi = std::numbers::pi;

struct Synthetic {
  double rpm = 600, drift_rpm_per_s = 2.0, noise_n = 0.02, seconds = 6.0, rate_hz = 5000;
  double mean_fx = -0.1, mean_fy = 0.56, mean_mz = 0.047;
  // Harmonics (n, cosine, sine) of fx and fy.
  std::vector<std::tuple<int, double, double>> fx_h = {{4, -0.052, -0.002}, {8, 0.001, 0.002}};
  std::vector<std::tuple<int, double, double>> fy_h = {{4, -0.001, -0.057}, {1, 0.01, 0.0}};
  double pulse_azimuth = 0.0;
  unsigned seed = 7;
};

// A record whose rotor azimuth follows a drifting speed; the force is a known function of azimuth.
Record make(const Synthetic& s, std::vector<double>* psi_out = nullptr) {
  Record r;
  std::mt19937 rng(s.seed);
  std::normal_distribution<double> noise(0.0, s.noise_n);
  const int n = int(s.seconds * s.rate_hz);
  double psi = 0.3;  // rotor azimuth at t = 0
  for (int i = 0; i < n; ++i) {
    const double t = i / s.rate_hz;
    const double omega = 2 * kPi * (s.rpm + s.drift_rpm_per_s * t) / 60.0;
    if (i > 0) psi += omega / s.rate_hz;
    double fx = s.mean_fx, fy = s.mean_fy;
    for (auto [h, c, sn] : s.fx_h) fx += c * std::cos(h * psi) + sn * std::sin(h * psi);
    for (auto [h, c, sn] : s.fy_h) fy += c * std::cos(h * psi) + sn * std::sin(h * psi);
    r.time_s.push_back(t);
    r.fx_n.push_back(fx + noise(rng));
    r.fy_n.push_back(fy + noise(rng));
    r.mz_n_m.push_back(s.mean_mz + 0.1 * noise(rng));
    // Pulse high for 2 % of a revolution after the rotor passes the pulse azimuth.
    const double rel = std::fmod(psi - s.pulse_azimuth + 100 * 2 * kPi, 2 * kPi);
    r.pulse.push_back(rel < 0.02 * 2 * kPi ? 5.0 : 0.0);
    if (psi_out) psi_out->push_back(psi);
  }
  r.pulse_azimuth_rad = s.pulse_azimuth;
  return r;
}

const HarmonicEstimate& at(const ChannelReduction& c, int n) { return c.harmonics[n - 1]; }

TEST(Reduction, RecoversKnownHarmonicsWithinStatedConfidence) {
  const Synthetic s;
  const Reduction red = reduce(make(s));
  EXPECT_GE(red.revolutions, 55);
  EXPECT_NEAR(red.rpm_mean, 606.0, 1.0);  // 600 RPM + 2 RPM/s over 6 s
  EXPECT_GT(red.rpm_std, 0.5);
  for (auto [h, c, sn] : s.fx_h) {
    const auto& e = at(red.fx, h);
    // Within the stated 95 % half-width, with a margin for the pulse-timing (sampling) error.
    EXPECT_NEAR(e.cosine, c, 1.5 * e.cosine_ci95 + 2e-4) << h;
    EXPECT_NEAR(e.sine, sn, 1.5 * e.sine_ci95 + 2e-4) << h;
    EXPECT_GT(e.cosine_ci95, 0.0);
    EXPECT_LT(e.cosine_ci95, 0.01);
  }
  for (auto [h, c, sn] : s.fy_h) {
    EXPECT_NEAR(at(red.fy, h).cosine, c, 1.5 * at(red.fy, h).cosine_ci95 + 2e-4) << h;
    EXPECT_NEAR(at(red.fy, h).sine, sn, 1.5 * at(red.fy, h).sine_ci95 + 2e-4) << h;
  }
  EXPECT_NEAR(red.fx.overall_mean, s.mean_fx, 1e-3);
  EXPECT_NEAR(red.fy.overall_mean, s.mean_fy, 1e-3);
  EXPECT_NEAR(at(red.fx, 3).amplitude, 0.0, 3 * at(red.fx, 3).amplitude_ci95 + 2e-4);
  ASSERT_EQ(red.fx.scatter.size(), 360u);
  EXPECT_NEAR(red.fx.scatter[100], s.noise_n, 0.3 * s.noise_n);  // per-bin scatter is the noise level
}

TEST(Reduction, ConfidenceShrinksWithRevolutions) {
  Synthetic s;
  s.seconds = 2.0;
  const Reduction short_run = reduce(make(s));
  s.seconds = 8.0;
  const Reduction long_run = reduce(make(s));
  EXPECT_LT(at(long_run.fx, 4).cosine_ci95, 0.7 * at(short_run.fx, 4).cosine_ci95);
}

TEST(Reduction, PulseAzimuthSetsThePhaseReference) {
  Synthetic s;
  s.pulse_azimuth = 30.0 * kPi / 180.0;
  s.noise_n = 0.0;
  const Reduction red = reduce(make(s));
  EXPECT_NEAR(at(red.fx, 4).cosine, -0.052, 5e-4);
  EXPECT_NEAR(at(red.fx, 4).sine, -0.002, 5e-4);
}

TEST(Reduction, EncoderAngleGivesTheSameAnswer) {
  Synthetic s;
  s.noise_n = 0.0;
  std::vector<double> psi;
  Record r = make(s, &psi);
  r.pulse.clear();
  for (double p : psi) r.angle_rad.push_back(std::remainder(p, 2 * kPi));  // wrapped encoder
  const Reduction red = reduce(r);
  EXPECT_NEAR(at(red.fx, 4).cosine, -0.052, 2e-4);
  EXPECT_NEAR(at(red.fy, 4).sine, -0.057, 2e-4);
}

TEST(Reduction, TareIsSubtractedAndDriftReported) {
  Synthetic s;
  s.noise_n = 0.0;
  const Record r = make(s);
  TareRecord before, after;
  for (int i = 0; i < 100; ++i) {
    before.time_s.push_back(-2.0 + 0.01 * i), before.fx_n.push_back(0.05), before.fy_n.push_back(0.02), before.mz_n_m.push_back(0.001);
    after.time_s.push_back(8.0 + 0.01 * i), after.fx_n.push_back(0.07), after.fy_n.push_back(0.02), after.mz_n_m.push_back(0.001);
  }
  Record shifted = r;
  // Add the drifting offset to the record itself: the tare must take it out again.
  for (std::size_t i = 0; i < r.time_s.size(); ++i) {
    const double w = (r.time_s[i] - (-1.505)) / (8.495 - (-1.505));
    shifted.fx_n[i] += 0.05 + w * 0.02;
    shifted.fy_n[i] += 0.02;
  }
  const Reduction red = reduce(shifted, {}, &before, &after);
  EXPECT_TRUE(red.tare.applied);
  EXPECT_NEAR(red.tare.drift_fx_n, 0.02, 1e-12);
  EXPECT_NEAR(red.fx.overall_mean, s.mean_fx, 2e-4);
  EXPECT_NEAR(red.fy.overall_mean, s.mean_fy, 1e-4);
}

TEST(Reduction, OptionsNameTheField) {
  ReductionOptions o;
  EXPECT_FALSE(o.validate());
  o.harmonics = 0;
  ASSERT_TRUE(o.validate());
  EXPECT_EQ(o.validate()->dotted(), "harmonics");
  o = {};
  o.bins = 64;
  o.harmonics = 32;
  ASSERT_TRUE(o.validate());
  EXPECT_EQ(o.validate()->dotted(), "bins");
  EXPECT_EQ(o.validate()->kind, rotor::Violation::kConflict);
  EXPECT_EQ(o.validate()->got, "64");
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, o.validate()->message);
  o = {};
  o.max_period_deviation = 0;
  ASSERT_TRUE(o.validate());
  EXPECT_EQ(o.validate()->dotted(), "max_period_deviation");
}

TEST(Reduction, MalformedRecordsNameTheField) {
  const Record good = make(Synthetic{});
  auto expect_field = [](const Record& r, const std::string& field) {
    try {
      reduce(r);
      FAIL() << "accepted; expected error at " << field;
    } catch (const RecordError& e) {
      EXPECT_EQ(e.field, field) << e.what();
    }
  };
  Record r = good;
  std::swap(r.time_s[10], r.time_s[11]);
  expect_field(r, "time_s/11");
  r = good;
  r.fy_n[42] = std::nan("");
  expect_field(r, "fy_n/42");
  r = good;
  r.mz_n_m.pop_back();
  expect_field(r, "mz_n_m");
  r = good;
  std::fill(r.pulse.begin(), r.pulse.end(), 0.0);
  expect_field(r, "pulse");
  r = good;  // drop one pulse in the middle: one revolution twice as long
  {
    const std::size_t mid = r.pulse.size() / 2;
    std::size_t i = mid;
    while (r.pulse[i] == 0.0) ++i;
    while (r.pulse[i] != 0.0) r.pulse[i++] = 0.0;
  }
  expect_field(r, "pulse");
  r = good;
  r.angle_rad.assign(r.time_s.size(), 0.0);  // both pulse and encoder
  expect_field(r, "angle_rad");
}

}  // namespace
}  // namespace cyclo::rig
