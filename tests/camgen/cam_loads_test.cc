// Pin and groove loads of a cam from the rotor model's revolution (MODEL 11.4, camgen/loads.h): invariant 12 on the
// wired pipeline (the groove force against the pin velocity and the pitch moment computed here from the schedule
// alone), the inertial part of M_pin against a difference of theta, zero moment giving zero force, and the plot.
#include "cyclo/camgen/loads.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cyclo/rotor/model.h"

namespace cyclo::camgen {
namespace {

using rotor::kPi;
using rotor::kRadPerDeg;

// MODEL 11.6, invariant 12: |F . v_P| <= 1e-9 |F| |v_P|, moment = M_pin to 1e-9 relative. v_P here is a
// fourth-order central difference of the pin position with omega h = 1e-4 rad: truncation ~(omega h)^4 times the
// schedule's fifth derivative ratio, ~1e-13, round-off ~1e-16 R / (h |v_P|) ~ 1e-12.
constexpr double kNormalRel = 1e-9;
constexpr double kMomentRel = 1e-9;
constexpr double kStepRad = 1e-4;
// theta'' by a fourth-order difference with omega h = 1e-3 rad: ~1e-9 truncation, ~1e-8 round-off (1e-16 / h^2).
constexpr double kSecondDifferenceRel = 1e-6;

struct Wired {
  rotor::PerformanceCase c;
  rotor::PerformanceResult r;
  rotor::PitchSchedule schedule;
  CamLoads loads;
};

Wired run(rotor::RotorGeometry g, const std::vector<rotor::HarmonicInput>& hhc) {
  rotor::PerformanceCase c;
  c.rotor = g;
  c.rpm = 600.0;
  c.eccentricity_m = rotor::EccentricLinkage(c.rotor).eccentricity_for_peak(40.0 * kRadPerDeg);
  c.harmonics = hhc;
  c.model.time_history = true;
  const rotor::PerformanceResult r = rotor::RotorModel(c).evaluate();
  const rotor::PitchSchedule s(rotor::EccentricLinkage(c.rotor), c.eccentricity_m, 0.0, hhc);
  const auto& h = r.history;
  CamLoads l = cam_loads(s, c.rotor, c.rpm, {h.psi_rad, h.blade_moment_n_m, h.blade_fx_n, h.blade_fy_n}, CamOptions{},
                         CamLoadOptions{});
  return {c, r, s, std::move(l)};
}

struct V {
  double x, y;
};
// Pin centre P = R r - t c from the schedule (MODEL 3.1, 9), c = cos(theta) t + sin(theta) r.
V pin(const rotor::PitchSchedule& s, double R, double t, double psi) {
  const double th = s(psi).theta;
  const double cx = std::sin(th) * std::cos(psi) - std::cos(th) * std::sin(psi);
  const double cy = std::sin(th) * std::sin(psi) + std::cos(th) * std::cos(psi);
  return {R * std::cos(psi) - t * cx, R * std::sin(psi) - t * cy};
}

TEST(CamLoads, Invariant12GrooveForceIsNormalToThePinVelocityAndItsMomentIsMpin) {
  rotor::RotorGeometry g;
  g.blade_mass_kg = 0.040;
  g.cg_behind_pitch_axis_m = 0.004;
  g.pitch_inertia_kg_m2 = 1.2e-5;
  for (const auto& hhc : {std::vector<rotor::HarmonicInput>{}, {rotor::harmonic_from_polar(3, 3 * kRadPerDeg, 0.4)}}) {
    const Wired w = run(g, hhc);
    const double R = g.radius_m, t = g.pin_offset_m(), omega = w.c.omega_rad_s(), h = kStepRad / omega;
    ASSERT_EQ(w.loads.pin.samples.size(), 360u);
    double largest = 0.0;
    for (const rotor::PinLoadSample& p : w.loads.pin.samples) {
      auto at = [&](double dt) { return pin(w.schedule, R, t, p.psi_rad + omega * dt); };
      const V a = at(-2 * h), b = at(-h), c = at(h), d = at(2 * h);
      const V v{(a.x - 8 * b.x + 8 * c.x - d.x) / (12 * h), (a.y - 8 * b.y + 8 * c.y - d.y) / (12 * h)};
      const V f{p.contact_force_n.x, p.contact_force_n.y};
      const double fm = std::hypot(f.x, f.y), vm = std::hypot(v.x, v.y);
      EXPECT_LE(std::abs(f.x * v.x + f.y * v.y), kNormalRel * fm * vm) << p.psi_rad;
      // Moment about the pitch axis, positive increasing theta: t (c x F)_z with c from the schedule.
      const double th = w.schedule(p.psi_rad).theta;
      const double cx = std::sin(th) * std::cos(p.psi_rad) - std::cos(th) * std::sin(p.psi_rad);
      const double cy = std::sin(th) * std::sin(p.psi_rad) + std::cos(th) * std::cos(p.psi_rad);
      EXPECT_NEAR(t * (cx * f.y - cy * f.x), p.m_pin_n_m, kMomentRel * std::abs(p.m_pin_n_m)) << p.psi_rad;
      largest = std::max(largest, std::abs(p.m_pin_n_m));
    }
    EXPECT_GT(largest, 0.0);
  }
}

TEST(CamLoads, InertialPinMomentIsIpThetaDdotPlusTheCentrifugalRestoringMoment) {
  // M_pin,inertial = I_p theta'' + m x_g R omega^2 cos(theta) (MODEL 11.4) with theta'' from a difference of the
  // schedule; the attached-flow model has no moment about the pitch axis, so M_pin's aerodynamic part is zero.
  rotor::RotorGeometry g;
  const Wired w = run(g, {});
  const double omega = w.c.omega_rad_s(), h = 1e-3 / omega;
  for (const rotor::PinLoadSample& p : w.loads.pin.samples) {
    auto th = [&](double dt) { return w.schedule(p.psi_rad + omega * dt).theta; };
    const double dd = (-th(-2 * h) + 16 * th(-h) - 30 * th(0) + 16 * th(h) - th(2 * h)) / (12 * h * h);
    const double expect = g.pitch_inertia_kg_m2 * dd +
                          g.blade_mass_kg * g.cg_behind_pitch_axis_m * g.radius_m * omega * omega * std::cos(th(0));
    EXPECT_NEAR(p.m_pin_inertial_n_m, expect, kSecondDifferenceRel * (std::abs(expect) + 1e-3)) << p.psi_rad;
    EXPECT_EQ(p.m_pin_aero_n_m, 0.0);
  }
}

TEST(CamLoads, Invariant12ZeroMomentGivesZeroForce) {
  rotor::RotorGeometry g;
  g.blade_mass_kg = 0.0, g.cg_behind_pitch_axis_m = 0.0, g.pitch_inertia_kg_m2 = 0.0;
  const Wired w = run(g, {});
  for (const rotor::PinLoadSample& p : w.loads.pin.samples) {
    EXPECT_EQ(p.m_pin_n_m, 0.0);
    EXPECT_EQ(p.contact_force_magnitude_n, 0.0);
  }
  EXPECT_EQ(w.loads.pin.peak_contact_force.value, 0.0);
}

TEST(CamLoads, PlotAndBadOptions) {
  const Wired w = run(rotor::RotorGeometry{}, {});
  const std::string svg = loads_svg(w.loads, "default");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("contact pressure (MPa)"), std::string::npos);
  CamLoadOptions o;
  o.allowable_contact_pressure_mpa = -1.0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("allowable_contact_pressure_mpa"), std::string::npos);
  const auto& h = w.r.history;
  EXPECT_THROW(cam_loads(w.schedule, w.c.rotor, 600.0, {h.psi_rad, {}, h.blade_fx_n, h.blade_fy_n}, CamOptions{}, o),
               std::invalid_argument);
}

}  // namespace
}  // namespace cyclo::camgen
