#include "cyclo/rotor/kinematics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cyclo::rotor {
namespace {

// The closed form and the vector geometry are the same function; only round-off separates them.
constexpr double kGeometryTolRad = 1e-10;  // MODEL 10.1
// Central differences with h = 1e-4 rad: truncation ~h^2/6 |theta'''| ~ 1e-9 and, for the second
// difference, round-off ~4 eps / h^2 ~ 1e-7.
constexpr double kRateTol = 1e-8;
constexpr double kAccelTol = 1e-6;

const EccentricLinkage kBath(0.100, 0.020);  // R = 100 mm, t = (0.65 - 0.25) 50 mm

TEST(Kinematics, FourBarGeometryEqualsThesisClosedForm) {
  for (double e_mm : {0.5, 5.0, 10.0, 13.5, 16.0, 17.9}) {
    const Vec2 E = kBath.eccentric_point(e_mm * 1e-3, 0.0);
    double worst = 0.0;
    for (int i = 0; i < 3600; ++i) {
      const double psi = 2.0 * kPi * i / 3600.0;
      worst = std::max(worst, std::abs(kBath.pitch(psi, E).theta - kBath.pitch_closed_form(psi, e_mm * 1e-3)));
    }
    EXPECT_LT(worst, kGeometryTolRad) << "e = " << e_mm << " mm";
  }
}

TEST(Kinematics, PinStaysOnLinkCircleAndArm) {
  // The solved pitch puts the pin at distance L from E and t from the pivot.
  const Vec2 E = kBath.eccentric_point(0.0135, 0.4);
  for (int i = 0; i < 360; ++i) {
    const double psi = 2.0 * kPi * i / 360.0;
    const Vec2 P = kBath.pin(psi, kBath.pitch(psi, E).theta);
    const Vec2 p = kBath.pivot(psi);
    EXPECT_NEAR(std::hypot(P.x - E.x, P.y - E.y), kBath.link_length_m(), 1e-12);
    EXPECT_NEAR(std::hypot(P.x - p.x, P.y - p.y), kBath.pin_offset_m(), 1e-12);
  }
}

TEST(Kinematics, DefaultEccentricityGivesMODELPeakAndTrough) {
  // MODEL 3.1: e = 13.50 mm gives +40.0 deg near 88.7 deg and -47.2 deg near 265.4 deg.
  const PitchSchedule s(kBath, 0.01350, 0.0);
  EXPECT_NEAR(s.peak().value_rad * kDegPerRad, 40.0, 0.05);
  EXPECT_NEAR(s.peak().psi_rad * kDegPerRad, 88.7, 0.05);
  EXPECT_NEAR(s.trough().value_rad * kDegPerRad, -47.2, 0.05);
  EXPECT_NEAR(s.trough().psi_rad * kDegPerRad, 265.4, 0.1);
}

TEST(Kinematics, AnalyticRateAndAccelerationMatchCentralDifferences) {
  const PitchSchedule s(kBath, 0.0135, 0.3, {{3, 0.03, -0.02}, {5, -0.01, 0.015}});
  const double h = 1e-4;
  for (int i = 0; i < 72; ++i) {
    const double psi = 2.0 * kPi * i / 72.0;
    const auto a = s(psi), p = s(psi + h), m = s(psi - h);
    EXPECT_NEAR(a.dtheta_dpsi, (p.theta - m.theta) / (2 * h), kRateTol) << "psi " << psi;
    EXPECT_NEAR(a.d2theta_dpsi2, (p.theta - 2 * a.theta + m.theta) / (h * h), kAccelTol) << "psi " << psi;
  }
}

TEST(Kinematics, EccentricitySolveRoundTrip) {
  for (double deg : {1.0, 10.0, 25.0, 40.0, 45.0, 55.0}) {
    const double e = kBath.eccentricity_for_peak(deg * kRadPerDeg);
    EXPECT_NEAR(kBath.peak_for_eccentricity(e), deg * kRadPerDeg, 1e-10) << deg << " deg";
  }
}

TEST(Kinematics, ImpossibleAmplitudeNamesReachableRange) {
  try {
    kBath.eccentricity_for_peak(70.0 * kRadPerDeg);
    FAIL() << "expected GeometryError";
  } catch (const GeometryError& e) {
    EXPECT_NEAR(e.reachable_max * kDegPerRad, kBath.max_peak_rad() * kDegPerRad, 1e-12);
    EXPECT_NE(std::string(e.what()).find("reaches peaks in (0, 56.89"), std::string::npos) << e.what();
  }
  EXPECT_THROW(kBath.eccentricity_for_peak(0.0), GeometryError);
}

TEST(Kinematics, EccentricityBeyondToggleIsRejectedWithRange) {
  EXPECT_NEAR(kBath.max_eccentricity_m(), 0.020 + 0.100 - std::hypot(0.100, 0.020), 1e-15);
  try {
    PitchSchedule(kBath, 0.019, 0.0);
    FAIL() << "expected GeometryError";
  } catch (const GeometryError& e) {
    EXPECT_NEAR(e.reachable_max, kBath.max_eccentricity_m(), 1e-15);
    EXPECT_NE(std::string(e.what()).find("18.0196"), std::string::npos) << e.what();
  }
}

TEST(Kinematics, EccentricRotationShiftsTheSchedule) {
  const double delta = 0.7;
  const PitchSchedule base(kBath, 0.0135, 0.0), rotated(kBath, 0.0135, delta);
  for (int i = 0; i < 360; ++i) {
    const double psi = 2.0 * kPi * i / 360.0;
    EXPECT_NEAR(rotated.baseline(psi).theta, base.baseline(psi - delta).theta, 1e-12);
  }
}

TEST(Kinematics, HarmonicPolarAndCartesianFormsAgree) {
  for (int n : {1, 3, 5, 16}) {
    const double amp = 0.05, phase = 0.3 / n;
    const HarmonicInput h = harmonic_from_polar(n, amp, phase);
    const PitchSchedule s(kBath, 0.0, 0.0, {h});
    for (double psi : {0.1, 1.0, 2.5, 4.0}) {
      EXPECT_NEAR(s(psi).theta, amp * std::sin(n * (psi + phase)), 1e-15);
    }
    const HarmonicPolar p = harmonic_to_polar(h);
    EXPECT_NEAR(p.amplitude_rad, amp, 1e-15);
    EXPECT_NEAR(p.phase_rad, phase, 1e-14);
  }
  // Phases are reported in [0, 2 pi / n).
  const HarmonicPolar p = harmonic_to_polar(harmonic_from_polar(3, 0.02, -0.1));
  EXPECT_GE(p.phase_rad, 0.0);
  EXPECT_LT(p.phase_rad, 2.0 * kPi / 3.0);
  EXPECT_NEAR(p.phase_rad, 2.0 * kPi / 3.0 - 0.1, 1e-12);
}

TEST(Kinematics, ZeroEccentricityIsZeroPitch) {
  const PitchSchedule s(kBath, 0.0, 0.0);
  for (int i = 0; i < 36; ++i) EXPECT_NEAR(s(2.0 * kPi * i / 36).theta, 0.0, 1e-15);
}

}  // namespace
}  // namespace cyclo::rotor
