// Pin and groove loads of a cam (loads.h): the rotor's pin-load kernel on one blade's revolution, then Hertz contact.
#include "cyclo/camgen/loads.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "cyclo/rotor/inertial_loads.h"

namespace cyclo::camgen {
namespace {

std::string fmt(const char* f, double a) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

}  // namespace

bool CamLoadOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) { if (why) *why = m; return false; };
  if (!(std::isfinite(bearing_width_mm) && bearing_width_mm > 0.0))
    return fail(fmt("bearing_width_mm must be > 0 (got %g)", bearing_width_mm));
  if (!(std::isfinite(allowable_contact_pressure_mpa) && allowable_contact_pressure_mpa > 0.0))
    return fail(fmt("allowable_contact_pressure_mpa must be > 0 (got %g)", allowable_contact_pressure_mpa));
  if (bearing_load_rating_n && !(std::isfinite(*bearing_load_rating_n) && *bearing_load_rating_n > 0.0))
    return fail(fmt("bearing_load_rating_n must be > 0 when given (got %g)", *bearing_load_rating_n));
  if (!(std::isfinite(friction_coefficient) && friction_coefficient >= 0.0))
    return fail(fmt("friction_coefficient must be >= 0 (got %g)", friction_coefficient));
  return true;
}

CamLoads cam_loads(const rotor::PitchSchedule& schedule, const rotor::RotorGeometry& g, double rpm,
                   const BladeRevolution& blade, const CamOptions& cam, const CamLoadOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("cam loads: " + why);
  if (!g.IsValid(&why)) throw std::invalid_argument("cam loads: " + why);
  if (!(rpm > 0.0)) throw std::invalid_argument("cam loads: rpm must be > 0");
  const std::size_t n = blade.psi_rad.size();
  for (auto s : {blade.aero_moment_n_m, blade.aero_fx_n, blade.aero_fy_n}) {
    if (!s.empty() && s.size() != n) throw std::invalid_argument("cam loads: every blade series needs one value per azimuth");
  }
  const double omega = 2.0 * rotor::kPi * rpm / 60.0;
  const rotor::RotorFrame frame{omega, g.radius_m, g.blade_count};
  const rotor::BladeMassProperties mass = g.blade_mass();
  const std::vector<rotor::PitchSample<double>> pitch = rotor::pitch_samples(schedule, omega, blade.psi_rad);
  std::vector<double> m_in(n), f_x(n), f_y(n), m_aero;
  for (std::size_t j = 0; j < n; ++j) {
    const rotor::BladeInertialSample<double> s = rotor::blade_inertial_sample<double>(mass, frame, blade.psi_rad[j], pitch[j]);
    m_in[j] = s.m_pin, f_x[j] = s.fx, f_y[j] = s.fy;
  }
  for (double m : blade.aero_moment_n_m) m_aero.push_back(-m);  // M_pin's aerodynamic part is -M_aero
  rotor::PinLoadInput in;
  in.psi_rad = blade.psi_rad;
  in.pitch = pitch;
  in.m_pin_inertial_n_m = m_in;
  in.m_pin_aero_n_m = m_aero;
  in.aero_fx_n = blade.aero_fx_n;
  in.aero_fy_n = blade.aero_fy_n;
  in.inertial_fx_n = f_x;
  in.inertial_fy_n = f_y;
  CamLoads out;
  out.pin = rotor::pin_loads({g.radius_m, g.pin_offset_m(), omega, g.blade_count}, in,
                             {.friction_coefficient = o.friction_coefficient});
  GrooveContactOptions c;
  c.bearing_od_mm = cam.bearing_od_mm;
  c.bearing_width_mm = o.bearing_width_mm;
  c.clearance_mm = cam.clearance_mm;
  c.allowable_contact_pressure_mpa = o.allowable_contact_pressure_mpa;
  c.bearing_load_rating_n = o.bearing_load_rating_n;
  out.contact = groove_contact(out.pin, c);
  out.mean_absorbed_power_w = out.pin.mean_friction_power_w;
  return out;
}

}  // namespace cyclo::camgen
