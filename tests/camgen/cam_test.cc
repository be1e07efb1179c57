// The cam part: the solid is a valid closed mesh with the analytic volume, the checks accept the
// rig's own schedules and reject an undercutting one by name, and the plate layout obeys its rules.
#include "cyclo/camgen/cam.h"

#include <gtest/gtest.h>

#include <cmath>

#include "cyclo/camgen/centreline.h"
#include "test_util.h"

namespace cyclo::camgen {
namespace {

using rotor::kPi;
using rotor::kRadPerDeg;
using testing::hhc_inputs;
using testing::schedule;

// Issue 4: mesh volume against the analytic plate volume within 0.1%. The mesh's circles and offset
// curves are inscribed chords within 0.01 mm; the relative area error this leaves is ~(2/3) tol / r
// ~ 1e-4 for the plate, well inside the figure.
constexpr double kVolumeRelTol = 1e-3;

const Check* find(const CamResult& r, const std::string& name) {
  for (const auto& c : r.checks)
    if (c.name == name) return &c;
  return nullptr;
}

/// Volume by the divergence theorem (signed tetrahedra to the origin), independent of CGAL.
double soup_volume(const TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) {
    const auto& a = m.vertices_mm[t[0]];
    const auto& b = m.vertices_mm[t[1]];
    const auto& c = m.vertices_mm[t[2]];
    v += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0;
  }
  return v;
}

void expect_valid_solid(const CamResult& r) {
  const MeshReport& m = r.mesh_report;
  EXPECT_TRUE(m.built) << m.message;
  EXPECT_TRUE(m.two_manifold);
  EXPECT_TRUE(m.closed);
  EXPECT_TRUE(m.outward_oriented);
  EXPECT_FALSE(m.self_intersecting);
  EXPECT_GT(m.volume_mm3, 0.0);  // bounds a volume, and outward normals make it positive
  EXPECT_NEAR(m.volume_mm3 / m.analytic_volume_mm3, 1.0, kVolumeRelTol);
  EXPECT_NEAR(soup_volume(r.mesh) / m.analytic_volume_mm3, 1.0, kVolumeRelTol);
  // The analytic figure itself, from the drawn dimensions.
  const CamGeometry& g = r.geometry;
  const double ro = g.outer_diameter_mm / 2, rb = g.bore_diameter_mm / 2, rh = g.bolt_diameter_mm / 2;
  const double h = g.notch_width_mm / 2, x0 = ro - g.notch_depth_mm;
  const double notch = 2 * (0.5 * (h * std::sqrt(ro * ro - h * h) + ro * ro * std::asin(h / ro))) - 2 * h * x0;
  const double plate = (kPi * (ro * ro - rb * rb) - g.bolt_count * kPi * rh * rh - notch) * g.plate_thickness_mm;
  const double pocket = 2 * g.groove_half_width_mm * g.centreline_length_mm * g.groove_depth_mm;
  EXPECT_NEAR(m.analytic_volume_mm3, plate - pocket, 1e-6 * plate);
}

// Invalid options name their field by its path from the options (cyclo/rotor/validation.h), with what was
// expected and what was given; a bore at or past the outer diameter is a conflict between the two.
TEST(Cam, InvalidOptionsNameTheirField) {
  CamOptions o;
  EXPECT_FALSE(o.validate());
  o.groove_depth_mm = o.plate_thickness_mm;  // a groove through the plate
  ASSERT_TRUE(o.validate());
  EXPECT_EQ(o.validate()->dotted(), "groove_depth_mm");
  EXPECT_EQ(o.validate()->got, "10");
  o = CamOptions{};
  o.outer_diameter_mm = 100, o.bore_diameter_mm = 120;
  ASSERT_TRUE(o.validate());
  EXPECT_EQ(o.validate()->dotted(), "bore_diameter_mm");
  EXPECT_EQ(o.validate()->kind, rotor::Violation::kConflict);
  o = CamOptions{};
  o.bolts.count = 2, o.bolts.diameter_mm = 0;
  ASSERT_TRUE(o.validate());
  EXPECT_EQ(o.validate()->dotted(), "bolts.diameter_mm");
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "bolt hole diameter must be > 0 mm");
}

TEST(Cam, BaselineSolidIsClosedOutwardAndHasTheAnalyticVolume) {
  const CamResult r = generate_cam(schedule(40.0), CamOptions{}, 600.0);
  EXPECT_TRUE(r.passed());
  expect_valid_solid(r);
}

TEST(Cam, HhcSolidIsClosedOutwardAndHasTheAnalyticVolume) {
  const CamResult r = generate_cam(schedule(40.0, hhc_inputs()), CamOptions{}, 600.0);
  EXPECT_TRUE(r.passed());
  expect_valid_solid(r);
}

TEST(Cam, NoBoltsAndGivenDiametersStillGiveAValidSolid) {
  CamOptions o;
  o.bolts.count = 0;
  o.outer_diameter_mm = 270.0;
  o.bore_diameter_mm = 150.0;
  const CamResult r = generate_cam(schedule(30.0, hhc_inputs()), o, 600.0);
  EXPECT_TRUE(r.passed());
  EXPECT_DOUBLE_EQ(r.geometry.outer_diameter_mm, 270.0);
  EXPECT_DOUBLE_EQ(r.geometry.bore_diameter_mm, 150.0);
  expect_valid_solid(r);
}

TEST(Cam, RigScheduleReachesTheThesisPressureAngles) {
  // Issue 4: the rig's eccentric cam reaches about 54 deg at 40 deg pitch and 61 deg at 45 deg; the
  // default limit (65 deg) must accept both, with a warning (above 45 deg).
  // 0.5 deg: "about" in the issue; the definition here gives 54.42 and 61.04 deg.
  const CamResult a = generate_cam(schedule(40.0), CamOptions{}, 600.0);
  const CamResult b = generate_cam(schedule(45.0), CamOptions{}, 600.0);
  EXPECT_NEAR(a.figures.max_pressure_angle_deg, 54.0, 0.5);
  EXPECT_NEAR(b.figures.max_pressure_angle_deg, 61.0, 0.5);
  for (const CamResult* r : {&a, &b}) {
    EXPECT_TRUE(r->passed());
    const Check* pa = find(*r, "pressure_angle");
    ASSERT_NE(pa, nullptr);
    EXPECT_EQ(pa->severity, Severity::kWarning);
    EXPECT_NEAR(r->figures.pin_load_factor, 1.0 / std::cos(r->figures.max_pressure_angle_deg * kRadPerDeg), 1e-12);
  }
  // It occurs where the eccentric points, psi = 270 deg - eps (eps = atan(t / R) = 11.31 deg).
  EXPECT_NEAR(a.figures.max_pressure_angle_azimuth_deg, 270.0 - std::atan(0.2) / kRadPerDeg, 0.05);
}

TEST(Cam, BaselineFigures) {
  const CamResult r = generate_cam(schedule(40.0), CamOptions{}, 600.0);
  // The baseline centreline is the circle of radius L: its radius of curvature is L everywhere.
  EXPECT_NEAR(r.figures.min_radius_of_curvature_mm, r.geometry.link_length_mm, 1e-6);
  EXPECT_NEAR(r.figures.peak_deg, 40.0, 1e-6);
  EXPECT_NEAR(r.figures.trough_deg, -47.2, 0.05);  // MODEL 3.1
  EXPECT_NEAR(r.figures.max_rate_deg_s, r.figures.max_rate_deg_per_deg * 360.0 * 600.0 / 60.0, 1e-9);
  for (double d : r.geometry.departure_mm) EXPECT_LT(std::abs(d), 1e-6);
  // Layout rules: bore and outer edge sit a minimum wall from the groove (rounded to 0.1 mm).
  const Check* bore = find(r, "wall_bore");
  const Check* edge = find(r, "wall_outer_edge");
  ASSERT_TRUE(bore && edge);
  EXPECT_GE(bore->margin, 0.0);
  EXPECT_LT(bore->margin, 0.1 + 0.02);
  EXPECT_GE(edge->value, 1.5);
  EXPECT_EQ(r.geometry.holes.size(), 6u);
}

TEST(Cam, UndercuttingScheduleFailsOnCurvature) {
  // A large 16/rev input with a 30 mm bearing: the centreline's radius of curvature (~7 mm) falls
  // below the groove half-width (15.3 mm), so the inner wall would cusp.
  CamOptions o;
  o.bearing_od_mm = 30.0;
  const CamResult r = generate_cam(schedule(40.0, {rotor::harmonic_from_polar(16, 10 * kRadPerDeg, 0.0)}), o, 600.0);
  EXPECT_FALSE(r.passed());
  const Check* c = find(r, "radius_of_curvature");
  ASSERT_NE(c, nullptr);
  EXPECT_FALSE(c->passed);
  EXPECT_LT(c->margin, 0.0);
  EXPECT_FALSE(c->advice.empty());
  ASSERT_TRUE(c->azimuth_deg.has_value());
  bool named = false;
  for (const Check* f : r.failures()) named |= f->name == "radius_of_curvature";
  EXPECT_TRUE(named);
}

TEST(Cam, TooSmallOuterDiameterFailsTheEdgeWallWithAdvice) {
  CamOptions o;
  o.outer_diameter_mm = 240.0;
  const CamResult r = generate_cam(schedule(40.0), o, 600.0);
  const Check* c = find(r, "wall_outer_edge");
  ASSERT_NE(c, nullptr);
  EXPECT_FALSE(c->passed);
  EXPECT_NE(c->advice.find("outer diameter"), std::string::npos);
  EXPECT_FALSE(r.passed());
}

TEST(Cam, BoltsInsideTheGrooveFailTheHoleWall) {
  CamOptions o;
  o.bolts.pitch_circle_mm = 2 * 102.0;  // on the groove
  const CamResult r = generate_cam(schedule(20.0), o, 600.0);
  const Check* c = find(r, "wall_bolt_holes");
  ASSERT_NE(c, nullptr);
  EXPECT_FALSE(c->passed);
  EXPECT_LT(c->value, 0.0);
}

TEST(Cam, CrowdedHolesOnTheComputedPitchCircleAdviseFewerOrSmallerHoles) {
  // 64 holes of 12 mm on the pitch circle placed outside the groove (about 252 mm): pi * 252 / 64 = 12.4 mm
  // centre to centre, less than a hole plus the 1.5 mm minimum wall, so neighbouring holes crowd each other.
  CamOptions o;
  o.bolts.count = 64;
  o.bolts.diameter_mm = 12.0;
  const CamResult r = generate_cam(schedule(20.0), o, 600.0);
  const Check* c = find(r, "wall_bolt_holes");
  ASSERT_NE(c, nullptr);
  EXPECT_FALSE(c->passed);
  // No pitch circle was given, so the advice does not say to leave one out (the web form has none).
  EXPECT_EQ(c->advice.find("pitch_circle_mm"), std::string::npos) << c->advice;
  EXPECT_NE(c->advice.find("fewer or smaller"), std::string::npos) << c->advice;
}

TEST(Cam, BoltsOnAGivenPitchCircleAdviseMovingIt) {
  CamOptions o;
  o.bolts.pitch_circle_mm = 2 * 102.0;  // on the groove
  const CamResult r = generate_cam(schedule(20.0), o, 600.0);
  const Check* c = find(r, "wall_bolt_holes");
  ASSERT_NE(c, nullptr);
  EXPECT_NE(c->advice.find("leave bolts.pitch_circle_mm out"), std::string::npos) << c->advice;
}

TEST(Cam, InvalidOptionsThrow) {
  CamOptions o;
  o.groove_depth_mm = 12.0;  // deeper than the plate
  EXPECT_THROW(generate_cam(schedule(40.0), o, 600.0), std::invalid_argument);
}

TEST(Cam, WallsMatchTheExactOffsetCurvesWithinTheChordTolerance) {
  // Issue 4: the largest distance between the exported walls and the exact offset curve is within
  // the chord tolerance. Exact points between each pair of vertices against the wall segment.
  CamOptions o;
  const CamResult r = generate_cam(schedule(40.0, hhc_inputs()), o, 600.0);
  const auto s = schedule(40.0, hhc_inputs());
  const CamGeometry& g = r.geometry;
  const double w = g.groove_half_width_mm * 1e-3;
  double worst = 0;
  const std::size_t n = g.psi_rad.size();
  for (const auto& [wall, d] : {std::pair{&g.inner_wall, w}, std::pair{&g.outer_wall, -w}}) {
    for (std::size_t i = 0; i < n; ++i) {
      const Point2 A = wall->points[i], B = wall->points[(i + 1) % n];
      const double p0 = g.psi_rad[i], p1 = i + 1 == n ? 2 * kPi : g.psi_rad[i + 1];
      const double ux = B.x - A.x, uy = B.y - A.y, len = std::hypot(ux, uy);
      for (int k = 0; k <= 20; ++k) {
        const Vec2 e = offset_point(centreline_point(s, p0 + (p1 - p0) * k / 20.0), d);
        const double mx = e.x * 1e3, my = e.y * 1e3;
        worst = std::max(worst, std::abs(ux * (my - A.y) - uy * (mx - A.x)) / len);
      }
    }
  }
  EXPECT_LE(worst, o.chord_tolerance_mm);
  EXPECT_GT(worst, 0.1 * o.chord_tolerance_mm);  // and not wastefully fine
}

}  // namespace
}  // namespace cyclo::camgen
