// Pitch-pin and groove loads of a cam (MODEL.md 11.4): from one blade's periodic revolution to what the groove wall,
// the pin bearing and the pivot bearings carry, with the checks a cam's manifest reports and a plot.
//
//   rotor::PerformanceCase c = ...;  c.model.time_history = true;
//   const rotor::PerformanceResult r = rotor::RotorModel(c).evaluate();
//   BladeRevolution blade{r.history.psi_rad, r.history.blade_moment_n_m, r.history.blade_fx_n, r.history.blade_fy_n};
//   CamLoads l = cam_loads(schedule, c.rotor, c.rpm, blade, cam_options, CamLoadOptions{});
//   l.pin.peak_contact_force;  l.contact.peak.contact.max_pressure_pa;  l.contact.checks;
//   std::string svg = loads_svg(l, "600 RPM, 40 deg");
//
// Per azimuth of blade 1 (every blade runs the same function of its own azimuth, so one blade's revolution
// describes the groove):
//
//   M_pin = I_p theta'' + m x_g R omega^2 cos(theta) - M_aero      (inertial part: rotor/inertial_loads.h)
//   groove force N along the groove normal with |F| = |M_pin| / (t cos(pressure angle)) frictionless, and a
//   friction part mu |N| against the pin's motion (rotor/pin_loads.h); the wall that carries it (outer for N > 0)
//   pivot bearing force F_aero + F_in + F (the blade's momentum balance), Hertz line contact of the bearing's
//   outer ring on that wall (contact.h), the mean power the pitch mechanism absorbs: mu |N| |v_P| summed over the
//   blades (frictionless: zero; the mean of M_pin theta' is reported beside it).
//
// The mass properties are RotorGeometry's (blade_mass_kg, cg_behind_pitch_axis_m, pitch_inertia_kg_m2); theta,
// theta', theta'' come from the schedule analytically (rotor::pitch_samples), M_aero and the aerodynamic force from
// the model's revolution (empty spans: zero).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cyclo/camgen/cam.h"
#include "cyclo/camgen/contact.h"
#include "cyclo/rotor/kinematics.h"
#include "cyclo/rotor/pin_loads.h"
#include "cyclo/rotor/rotor.h"

namespace cyclo::camgen {

/// Blade 1 over one periodic revolution, at its azimuths psi_j (increasing, one revolution).
struct BladeRevolution {
  std::span<const double> psi_rad;
  std::span<const double> aero_moment_n_m;  ///< M_aero about the pitch axis, nose-up positive (empty: zero)
  std::span<const double> aero_fx_n, aero_fy_n;  ///< aerodynamic force on the blade (empty: zero)
};

/// What the loads check besides the cam's geometry (the bearing OD and the clearance are CamOptions').
struct CamLoadOptions {
  double bearing_width_mm = 4.0;                  ///< b: the ring width in contact (623: 4 mm)
  double allowable_contact_pressure_mpa = 40.0;   ///< SLS PA12 default, see contact.h for the reasoning
  std::optional<double> bearing_load_rating_n;    ///< the pin bearing's rating (e.g. C_0), checked when given
  double friction_coefficient = 0.0;              ///< mu between pin and groove (0: a rolling bearing, ideal)
  /// False with a reason naming the field for a width or allowable <= 0, a rating <= 0, mu < 0.
  bool IsValid(std::string* why) const;
};

struct CamLoads {
  rotor::PinLoads pin;
  GrooveContact contact;
  double mean_absorbed_power_w = 0.0;  ///< friction, whole rotor (mu |N| |v_P| over Nb blades)
};

/// Throws std::invalid_argument for invalid options, an invalid rotor or mismatched spans.
CamLoads cam_loads(const rotor::PitchSchedule& schedule, const rotor::RotorGeometry& rotor, double rpm,
                   const BladeRevolution& blade, const CamOptions& cam, const CamLoadOptions& options);

/// M_pin, the groove force (coloured by the wall that carries it) and the contact pressure against the allowable,
/// over the revolution; wall changes marked. Azimuth in degrees, loads in N m, N and MPa.
std::string loads_svg(const CamLoads& loads, std::string_view caption);

}  // namespace cyclo::camgen
