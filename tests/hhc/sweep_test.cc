#include <gtest/gtest.h>

#include <atomic>
#include <mutex>

#include "cyclo/hhc/sweep.h"
#include "test_case.h"

namespace cyclo::hhc {
namespace {

using rotor::kRadPerDeg;

TEST(Sweep, GridReductionsAndBestPoint) {
  const rotor::RotorModel model(test::default_case());
  SweepOptions o;
  o.harmonics = {3};
  o.max_amplitude_rad = 4.0 * kRadPerDeg;
  o.amplitude_count = 5;
  o.phase_count = 12;
  std::vector<double> seen;
  std::mutex m;
  const auto s = run_sweep(model, o, [&](double f) { std::lock_guard<std::mutex> l(m); seen.push_back(f); }, nullptr);
  ASSERT_EQ(s.harmonics.size(), 1u);
  const auto& h = s.harmonics[0];
  EXPECT_EQ(h.points.size(), 60u);
  EXPECT_FALSE(s.cancelled);
  EXPECT_EQ(s.points_done, 60);
  EXPECT_EQ(s.work.solves, 1 + 48 + 1);  // per-harmonic baseline inflow, 48 non-zero points, summary baseline
  for (const auto& p : h.points) {
    EXPECT_TRUE(p.done);
    EXPECT_NEAR(p.reduction_j, 1 - p.j / s.j_baseline, 1e-15);
    EXPECT_NEAR(p.reduction_v, 1 - p.v / s.v_baseline, 1e-15);
  }
  // Amplitude zero is the baseline.
  EXPECT_DOUBLE_EQ(h.points[0].j, s.j_baseline);
  // The best point of a 1 deg / 15 deg grid lies near the optimum (about 2.2 deg for n = 3) and
  // reduces J substantially.
  ASSERT_GE(h.best, 0);
  EXPECT_GT(h.points[h.best].reduction_j, 0.5);
  EXPECT_NEAR(h.points[h.best].amplitude_rad, 2.0 * kRadPerDeg, 1.01 * kRadPerDeg);
  // Progress: non-decreasing, ends at 1.
  ASSERT_FALSE(seen.empty());
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i], seen[i - 1]);
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
}

TEST(Sweep, CancelStopsEarly) {
  const rotor::RotorModel model(test::default_case());
  SweepOptions o;  // 16 harmonics x 11 x 24: far more work than is done before the flag is seen
  std::atomic<bool> cancel{false};
  const auto s = run_sweep(model, o, [&](double f) { if (f > 0.02) cancel = true; }, &cancel);
  EXPECT_TRUE(s.cancelled);
  EXPECT_LT(s.points_done, s.points);
  long done = 0;
  for (const auto& h : s.harmonics)
    for (const auto& p : h.points) done += p.done;
  EXPECT_EQ(done, s.points_done);
}

// validate() names the member; an amplitude keeps its unit and the given number (radians), IsValid's sentence
// is the message.
TEST(Sweep, ValidateNamesTheMemberAndAnAmplitudesUnit) {
  SweepOptions o;
  EXPECT_FALSE(o.validate());
  o.min_amplitude_rad = -0.01;
  auto v = o.validate();
  ASSERT_TRUE(v);
  EXPECT_EQ(v->dotted(), "min_amplitude_rad");
  EXPECT_EQ(v->unit, "rad");
  EXPECT_EQ(v->value, -0.01);
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, v->message);
  o = {};
  o.min_amplitude_rad = 0.1;
  o.max_amplitude_rad = 0.05;
  v = o.validate();
  ASSERT_TRUE(v);
  EXPECT_EQ(v->dotted(), "max_amplitude_rad");
  EXPECT_EQ(v->value, 0.05);
  o.max_amplitude_rad = 0.1;  // one amplitude only when max equals min
  v = o.validate();
  ASSERT_TRUE(v);
  EXPECT_EQ(v->dotted(), "amplitude_count");
  o.amplitude_count = 1;
  EXPECT_FALSE(o.validate());
  o = {};
  o.harmonics = {3, 0};
  v = o.validate();
  ASSERT_TRUE(v);
  EXPECT_EQ(v->dotted(), "harmonics.1");
  o = {};
  o.threads = 0;
  ASSERT_TRUE(o.validate());
  EXPECT_EQ(o.validate()->dotted(), "threads");
  EXPECT_TRUE(o.validate()->unit.empty());
}

TEST(Sweep, InvalidOptions) {
  SweepOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.phase_count = 0;
  EXPECT_FALSE(o.IsValid(&why));
  o.phase_count = 4;
  o.harmonics = {2, 2};
  EXPECT_FALSE(o.IsValid(&why));
}

}  // namespace
}  // namespace cyclo::hhc
