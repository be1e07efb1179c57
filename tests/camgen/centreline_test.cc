// MODEL.md 10.7 and the centreline's calculus: the baseline groove is the four-bar circle, the
// inverse map recovers the schedule, the analytic derivatives agree with differences, and the
// pressure angle has its closed-form anchor.
#include "cyclo/camgen/centreline.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cyclo/camgen/cam.h"
#include "test_util.h"

namespace cyclo::camgen {
namespace {

using rotor::kPi;
using rotor::kRadPerDeg;
using testing::hhc_inputs;
using testing::rig;
using testing::schedule;

// MODEL 10.7: the four-bar locus is exactly a circle; 1e-9 m is the invariant's own figure and sits
// six orders above the ~1e-16 m round-off of the position formula.
constexpr double kCircleTolM = 1e-9;
// MODEL 10.7: round trip within 1e-6 rad. The inverse is closed form, so the achieved error is
// round-off amplified by 1/sin of the pivot-circle intersection angle (about 5), ~1e-14 rad.
constexpr double kRoundTripTolRad = 1e-6;
// Central differences with h = 1e-5 rad: truncation ~h^2 ~ 1e-10 and round-off ~1e-16 / h ~ 1e-11,
// both relative; a wrong term in P' or P'' would be O(t / R) ~ 0.2 relative.
constexpr double kDerivRelTol = 1e-6;

double wrap_diff(double a, double b) {
  double d = std::fmod(a - b, 2 * kPi);
  if (d > kPi) d -= 2 * kPi;
  if (d < -kPi) d += 2 * kPi;
  return d;
}

TEST(Centreline, BaselineIsTheFourBarCircle) {
  for (double amp : {5.0, 25.0, 40.0, 45.0}) {
    for (double rot : {0.0, 30.0, -75.0}) {
      const auto s = schedule(amp, {}, rot);
      const Vec2 E = s.eccentric_point();
      const double L = s.linkage().link_length_m();
      const auto pts = sample_centreline(s, {.chord_tolerance_m = 1e-5, .offset_m = 5.3e-3});
      ASSERT_GT(pts.size(), 100u);
      double worst = 0;
      for (const auto& p : pts) worst = std::max(worst, std::abs(std::hypot(p.position_m.x - E.x, p.position_m.y - E.y) - L));
      for (int i = 0; i < 3600; ++i) {
        const Vec2 P = centreline_point(s, 2 * kPi * i / 3600).position_m;
        worst = std::max(worst, std::abs(std::hypot(P.x - E.x, P.y - E.y) - L));
      }
      EXPECT_LT(worst, kCircleTolM) << "amplitude " << amp << " deg, rotation " << rot << " deg";
      // Its curvature is 1/L everywhere.
      EXPECT_NEAR(centreline_point(s, 1.234).curvature_per_m, 1.0 / L, 1e-9 / L);
    }
  }
}

void expect_round_trip(const rotor::PitchSchedule& s) {
  const auto pts = sample_centreline(s, {.chord_tolerance_m = 1e-5, .offset_m = 5.3e-3});
  std::vector<Vec2> line;
  double worst_theta = 0, worst_psi = 0;
  for (const auto& p : pts) {
    line.push_back(p.position_m);
    const RecoveredPitch r = pitch_from_pin(s.linkage(), p.position_m);
    ASSERT_TRUE(r.reachable);
    worst_psi = std::max(worst_psi, std::abs(wrap_diff(r.psi_rad, p.psi_rad)));
    worst_theta = std::max(worst_theta, std::abs(r.theta_rad - s(r.psi_rad).theta));
  }
  EXPECT_LT(worst_theta, kRoundTripTolRad);
  EXPECT_LT(worst_psi, kRoundTripTolRad);
  // The sampled schedule recovered from the whole polyline agrees at its own samples too.
  const RecoveredSchedule rs = schedule_from_centreline(s.linkage(), line);
  EXPECT_TRUE(rs.complete);
  ASSERT_EQ(rs.psi_rad.size(), pts.size());
  for (std::size_t i = 0; i < rs.psi_rad.size(); i += 7) {
    EXPECT_NEAR(rs(rs.psi_rad[i]), s(rs.psi_rad[i]).theta, kRoundTripTolRad);
  }
}

TEST(Centreline, RoundTripWithoutHhc) { expect_round_trip(schedule(40.0)); }
TEST(Centreline, RoundTripWithHhc) { expect_round_trip(schedule(40.0, hhc_inputs())); }
TEST(Centreline, RoundTripWithRotatedEccentricAndHighHarmonic) {
  expect_round_trip(schedule(30.0, {rotor::harmonic_from_polar(8, 3 * kRadPerDeg, 5 * kRadPerDeg)}, 50.0));
}

TEST(Centreline, AnalyticDerivativesMatchCentralDifferences) {
  const auto s = schedule(40.0, hhc_inputs());
  const double h = 1e-5;
  for (double psi : {0.1, 1.3, 2.9, 4.4, 5.8}) {
    const auto c = centreline_point(s, psi);
    const auto a = centreline_point(s, psi - h), b = centreline_point(s, psi + h);
    const double dx = (b.position_m.x - a.position_m.x) / (2 * h), dy = (b.position_m.y - a.position_m.y) / (2 * h);
    const double scale1 = std::hypot(c.tangent_m.x, c.tangent_m.y);
    EXPECT_NEAR(c.tangent_m.x, dx, kDerivRelTol * scale1);
    EXPECT_NEAR(c.tangent_m.y, dy, kDerivRelTol * scale1);
    const double ddx = (b.tangent_m.x - a.tangent_m.x) / (2 * h), ddy = (b.tangent_m.y - a.tangent_m.y) / (2 * h);
    const double scale2 = std::hypot(c.second_m.x, c.second_m.y);
    EXPECT_NEAR(c.second_m.x, ddx, kDerivRelTol * scale2);
    EXPECT_NEAR(c.second_m.y, ddy, kDerivRelTol * scale2);
  }
}

TEST(Centreline, SamplingMeetsTheChordToleranceOnCentrelineAndWalls) {
  // Dense exact points between consecutive samples against the chord joining them.
  const auto s = schedule(40.0, hhc_inputs());
  const double tol = 1e-5, w = 5.3e-3;
  const auto pts = sample_centreline(s, {.chord_tolerance_m = tol, .offset_m = w});
  double worst = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto& a = pts[i];
    const auto& b = pts[(i + 1) % pts.size()];
    const double pb = i + 1 == pts.size() ? 2 * kPi : b.psi_rad;
    for (double d : {0.0, w, -w}) {
      const Vec2 A = offset_point(a, d), B = offset_point(b, d);
      const double ux = B.x - A.x, uy = B.y - A.y, len = std::hypot(ux, uy);
      for (int k = 1; k < 16; ++k) {
        const Vec2 M = offset_point(centreline_point(s, a.psi_rad + (pb - a.psi_rad) * k / 16.0), d);
        worst = std::max(worst, std::abs(ux * (M.y - A.y) - uy * (M.x - A.x)) / len);
      }
    }
  }
  EXPECT_LE(worst, tol);
}

TEST(Centreline, PressureAngleAtZeroEccentricityIsTheArmAngle) {
  // e = 0: the pin sits on the circle |P| = L and the groove normal is P/L, while the pin moves
  // along r_hat; the angle between them is atan(t / R) exactly, at every azimuth.
  const auto lk = rig();
  const rotor::PitchSchedule s(lk, 0.0, 0.0);
  rotor::RotorGeometry g;
  const double expect = std::atan2(g.pin_offset_m(), g.radius_m);
  for (double psi : {0.0, 1.0, 3.0, 5.5}) {
    const auto c = centreline_point(s, psi);
    const double ang = std::acos(std::abs(c.normal.x * c.chord_normal.x + c.normal.y * c.chord_normal.y));
    EXPECT_NEAR(ang, expect, 1e-12);
  }
}

TEST(Centreline, LengthOfTheBaselineCircle) {
  const auto s = schedule(40.0);
  // Gauss-Legendre on a smooth periodic integrand: far below 1e-9 relative.
  EXPECT_NEAR(centreline_length_m(s), 2 * kPi * s.linkage().link_length_m(), 1e-12);
}

}  // namespace
}  // namespace cyclo::camgen
