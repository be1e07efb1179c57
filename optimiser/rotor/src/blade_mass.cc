#include "cyclo/rotor/blade_mass.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <utility>
#include "format.h"

namespace cyclo::rotor {
namespace {

using detail::fmt;

// NACA 4-digit thickness coefficients (open trailing edge, the published form).
constexpr std::array<double, 5> kNaca = {0.2969, 0.1260, 0.3516, 0.2843, 0.1015};

// Half thickness and its u-derivative at x = c u^2, per unit of 5 tau c.
double half_thickness(double u) {
  const double u2 = u * u, u4 = u2 * u2;
  return kNaca[0] * u - kNaca[1] * u2 - kNaca[2] * u4 + kNaca[3] * u4 * u2 - kNaca[4] * u4 * u4;
}
double half_thickness_du(double u) {
  const double u2 = u * u, u3 = u2 * u, u5 = u3 * u2, u7 = u5 * u2;
  return kNaca[0] - 2.0 * kNaca[1] * u - 4.0 * kNaca[2] * u3 + 6.0 * kNaca[3] * u5 - 8.0 * kNaca[4] * u7;
}

// Composite 8-point Gauss-Legendre on [0, 1]: exact for the polynomial area integrals (degree <= 25 in u
// per panel is far inside 15), and at round-off for the smooth arc-length integrand.
template <typename F>
double integrate01(F f) {
  static constexpr std::array<double, 4> x = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                              0.9602898564975363};
  static constexpr std::array<double, 4> w = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                              0.1012285362903763};
  constexpr int kPanels = 64;
  double sum = 0.0;
  for (int p = 0; p < kPanels; ++p) {
    const double a = double(p) / kPanels, h = 1.0 / kPanels, mid = a + 0.5 * h;
    for (int i = 0; i < 4; ++i) {
      sum += w[i] * 0.5 * h * (f(mid - 0.5 * h * x[i]) + f(mid + 0.5 * h * x[i]));
    }
  }
  return sum;
}

}  // namespace

double AerofoilSection::area_polar_moment_m4(double a) const {
  // integral of (x - a)^2 + y^2 over the area.
  return area_second_moment_x_m4 - 2.0 * a * area_centroid_from_le_m * area_m2 + a * a * area_m2 +
         area_second_moment_y_m4;
}

double AerofoilSection::perimeter_polar_moment_m3(double a) const {
  return perimeter_second_moment_x_m3 - 2.0 * a * perimeter_centroid_from_le_m * perimeter_m +
         a * a * perimeter_m + perimeter_second_moment_y_m3;
}

double AerofoilSection::area_radius_of_gyration_m() const {
  return std::sqrt(area_polar_moment_m4(area_centroid_from_le_m) / area_m2);
}

AerofoilSection naca00xx_section(double c, double tau) {
  if (!(c > 0.0) || !(tau > 0.0 && tau < 1.0)) {
    throw std::invalid_argument("aerofoil section: chord must be > 0 and thickness ratio in (0, 1)");
  }
  AerofoilSection s;
  s.chord_m = c;
  s.thickness_ratio = tau;
  const double k = 5.0 * tau * c;  // y_t = k * half_thickness(u), x = c u^2, dx = 2 c u du
  // Area integrals, both halves (factor 2).
  const double area = 2.0 * integrate01([&](double u) { return k * half_thickness(u) * 2.0 * c * u; });
  const double sx = 2.0 * integrate01([&](double u) { return c * u * u * k * half_thickness(u) * 2.0 * c * u; });
  const double ixx = 2.0 * integrate01([&](double u) {
    const double x = c * u * u;
    return x * x * k * half_thickness(u) * 2.0 * c * u;
  });
  const double iyy = 2.0 * integrate01([&](double u) {
    const double y = k * half_thickness(u);
    return y * y * y / 3.0 * 2.0 * c * u;
  });
  // Outline: both surfaces by arc length, plus the open trailing edge (a straight segment at x = c).
  auto ds = [&](double u) { return std::hypot(2.0 * c * u, k * half_thickness_du(u)); };
  const double y_te = k * half_thickness(1.0);
  const double p = 2.0 * integrate01(ds) + 2.0 * y_te;
  const double px = 2.0 * integrate01([&](double u) { return c * u * u * ds(u); }) + c * 2.0 * y_te;
  const double pxx = 2.0 * integrate01([&](double u) {
    const double x = c * u * u;
    return x * x * ds(u);
  }) + c * c * 2.0 * y_te;
  const double pyy = 2.0 * integrate01([&](double u) {
    const double y = k * half_thickness(u);
    return y * y * ds(u);
  }) + 2.0 * y_te * y_te * y_te / 3.0;
  s.area_m2 = area;
  s.area_centroid_from_le_m = sx / area;
  s.area_second_moment_x_m4 = ixx;
  s.area_second_moment_y_m4 = iyy;
  s.perimeter_m = p;
  s.perimeter_centroid_from_le_m = px / p;
  s.perimeter_second_moment_x_m3 = pxx;
  s.perimeter_second_moment_y_m3 = pyy;
  return s;
}

Validation BladeMassProperties::validate() const {
  auto fail = [](const char* field, std::string expected, double got, std::string m) {
    return FieldIssue{{field}, std::move(expected), fmt("%g", got), std::move(m)};
  };
  if (!(std::isfinite(blade_mass_kg) && blade_mass_kg >= 0.0))
    return fail("blade_mass_kg", "a finite number >= 0 (the mass, kg)", blade_mass_kg,
                fmt("blade_mass_kg must be a finite number >= 0 (got %g)", blade_mass_kg));
  if (!std::isfinite(cg_behind_pitch_axis_m))
    return fail("cg_behind_pitch_axis_m", "a finite number (the offset, m)", cg_behind_pitch_axis_m,
                fmt("cg_behind_pitch_axis_m must be finite (got %g)", cg_behind_pitch_axis_m));
  if (!(std::isfinite(pitch_inertia_kg_m2) && pitch_inertia_kg_m2 >= 0.0))
    return fail("pitch_inertia_kg_m2", "a finite number >= 0 (the inertia, kg m^2)", pitch_inertia_kg_m2,
                fmt("pitch_inertia_kg_m2 must be a finite number >= 0 (got %g)", pitch_inertia_kg_m2));
  const double parallel_axis = blade_mass_kg * cg_behind_pitch_axis_m * cg_behind_pitch_axis_m;
  // Relative round-off allowance so that a point mass (I_p = m x_g^2 exactly) passes.
  if (pitch_inertia_kg_m2 < parallel_axis * (1.0 - 1e-12)) {
    return fail("pitch_inertia_kg_m2",
                fmt("at least blade_mass_kg x cg_behind_pitch_axis_m^2 = %g kg m^2 (the parallel-axis theorem)",
                    parallel_axis),
                pitch_inertia_kg_m2,
                fmt("pitch_inertia_kg_m2 must be at least blade mass x cg offset^2 = %g kg m^2 "
                    "(the parallel-axis theorem)", parallel_axis) +
                    fmt(" (got %g)", pitch_inertia_kg_m2));
  }
  return std::nullopt;
}

bool BladeMassProperties::IsValid(std::string* why) const {
  const Validation v = validate();
  if (v && why) *why = v->message;
  return !v;
}

bool BladeConstruction::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) { if (why) *why = m; return false; };
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!positive(chord_m)) return fail(fmt("chord_m must be > 0 (got %g)", chord_m));
  if (!positive(span_m)) return fail(fmt("span_m must be > 0 (got %g)", span_m));
  if (!(thickness_ratio > 0.0 && thickness_ratio < 0.5))
    return fail(fmt("thickness_ratio must lie in (0, 0.5) (got %g)", thickness_ratio));
  if (!(pitch_axis_chord_fraction >= 0.0 && pitch_axis_chord_fraction <= 1.0))
    return fail(fmt("pitch_axis_chord_fraction must lie in [0, 1] (got %g)", pitch_axis_chord_fraction));
  if (!std::isfinite(pitch_pin_chord_fraction))
    return fail(fmt("pitch_pin_chord_fraction must be finite (got %g)", pitch_pin_chord_fraction));
  if (!non_negative(skin_thickness_m)) return fail(fmt("skin_thickness_m must be >= 0 (got %g)", skin_thickness_m));
  if (!non_negative(skin_density_kg_m3)) return fail(fmt("skin_density_kg_m3 must be >= 0 (got %g)", skin_density_kg_m3));
  if (!non_negative(core_density_kg_m3)) return fail(fmt("core_density_kg_m3 must be >= 0 (got %g)", core_density_kg_m3));
  if (end_fitting_count < 0) return fail(fmt("end_fitting_count must be >= 0 (got %g)", end_fitting_count));
  if (!non_negative(end_fitting_thickness_m))
    return fail(fmt("end_fitting_thickness_m must be >= 0 (got %g)", end_fitting_thickness_m));
  if (!non_negative(end_fitting_density_kg_m3))
    return fail(fmt("end_fitting_density_kg_m3 must be >= 0 (got %g)", end_fitting_density_kg_m3));
  if (pivot_pin_count < 0) return fail(fmt("pivot_pin_count must be >= 0 (got %g)", pivot_pin_count));
  for (double v : {pivot_pin_diameter_m, pivot_pin_length_m, pitch_pin_diameter_m, pitch_pin_length_m,
                   pin_bearing_mass_kg, steel_density_kg_m3}) {
    if (!non_negative(v)) return fail(fmt("pin sizes, the pin bearing mass and the steel density must be >= 0 (got %g)", v));
  }
  return true;
}

BladeMassEstimate estimate_blade_mass(const BladeConstruction& b) {
  std::string why;
  if (!b.IsValid(&why)) throw std::invalid_argument("blade construction: " + why);
  const AerofoilSection s = naca00xx_section(b.chord_m, b.thickness_ratio);
  const double xp = b.pitch_axis_chord_fraction * b.chord_m;  // pitch axis from the leading edge
  const double t_pin = (b.pitch_pin_chord_fraction - b.pitch_axis_chord_fraction) * b.chord_m;
  const double S = b.span_m;
  const double ts = b.skin_thickness_m;
  // Skin: a shell of thickness ts on the outline (ts << c).
  MassComponent skin{"carbon skin", b.skin_density_kg_m3 * ts * s.perimeter_m * S,
                     s.perimeter_centroid_from_le_m - xp,
                     b.skin_density_kg_m3 * ts * S * s.perimeter_polar_moment_m3(xp)};
  // Core: the section less the skin's shell (its first and second moments less the shell's).
  const double core_area = s.area_m2 - ts * s.perimeter_m;
  const double core_first = s.area_centroid_from_le_m * s.area_m2 - ts * s.perimeter_centroid_from_le_m * s.perimeter_m;
  const double core_polar = s.area_polar_moment_m4(xp) - ts * s.perimeter_polar_moment_m3(xp);
  MassComponent core{"foam core", b.core_density_kg_m3 * core_area * S, core_first / core_area - xp,
                     b.core_density_kg_m3 * S * core_polar};
  // End fittings: plates of the outline, thickness tf, in the plane of the section.
  const double plate = b.end_fitting_count * b.end_fitting_density_kg_m3 * b.end_fitting_thickness_m;
  MassComponent fittings{"aluminium end fittings", plate * s.area_m2, s.area_centroid_from_le_m - xp,
                         plate * s.area_polar_moment_m4(xp)};
  // Pins: steel cylinders with their axes along the span; own inertia m d^2 / 8.
  auto pin_mass = [&](double d, double l) { return b.steel_density_kg_m3 * std::numbers::pi * d * d / 4.0 * l; };
  const double m_pivot = b.pivot_pin_count * pin_mass(b.pivot_pin_diameter_m, b.pivot_pin_length_m);
  MassComponent pivots{"pivot pins", m_pivot, 0.0, m_pivot * b.pivot_pin_diameter_m * b.pivot_pin_diameter_m / 8.0};
  const double m_pin = pin_mass(b.pitch_pin_diameter_m, b.pitch_pin_length_m);
  MassComponent pin{"pitch pin", m_pin, t_pin,
                    m_pin * (t_pin * t_pin + b.pitch_pin_diameter_m * b.pitch_pin_diameter_m / 8.0)};
  // The bearing's rings turn on the pin, so only its mass at the pin offset counts about the pitch axis.
  MassComponent bearing{"pin bearing", b.pin_bearing_mass_kg, t_pin, b.pin_bearing_mass_kg * t_pin * t_pin};
  std::vector<MassComponent> parts = {skin, core, fittings, pivots, pin, bearing};
  double m = 0.0, mx = 0.0, ip = 0.0;
  for (const MassComponent& c : parts) {
    m += c.mass_kg;
    mx += c.mass_kg * c.cg_behind_pitch_axis_m;
    ip += c.inertia_about_pitch_axis_kg_m2;
  }
  // Every member given explicitly: BladeMassProperties' default initialisers are this very estimate, and
  // evaluating them here would recurse into it.
  return BladeMassEstimate{BladeMassProperties{m, m > 0.0 ? mx / m : 0.0, ip}, std::move(parts), s};
}

namespace {
const BladeMassProperties& bath_estimate() {
  static const BladeMassProperties p = estimate_blade_mass(BladeConstruction{}).properties;
  return p;
}
}  // namespace

double default_blade_mass_kg() { return bath_estimate().blade_mass_kg; }
double default_cg_behind_pitch_axis_m() { return bath_estimate().cg_behind_pitch_axis_m; }
double default_pitch_inertia_kg_m2() { return bath_estimate().pitch_inertia_kg_m2; }

}  // namespace cyclo::rotor
