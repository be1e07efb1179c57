// Validation of the rotor, air, model options and case descriptions (MODEL.md 1-2).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "cyclo/rotor/aerofoil.h"
#include "cyclo/rotor/case.h"
#include "format.h"

namespace cyclo::rotor {
namespace {

using detail::fmt;

}  // namespace

bool RotorGeometry::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) { if (why) *why = m; return false; };
  if (!(radius_m > 0)) return fail("rotor radius must be > 0");
  if (!(span_m > 0)) return fail("rotor span must be > 0");
  if (!(chord_m > 0)) return fail("blade chord must be > 0");
  if (blade_count < 1) return fail("blade count must be >= 1");
  if (!(pitch_axis_chord_fraction >= 0 && pitch_axis_chord_fraction <= 1))
    return fail("pitch axis must lie on the chord (fraction in [0, 1])");
  if (!(pitch_pin_chord_fraction > pitch_axis_chord_fraction && pitch_pin_chord_fraction <= 1.5))
    return fail("pitch pin must lie behind the pitch axis");
  if (!(lift_slope_2d_per_rad > 0)) return fail("lift slope must be > 0");
  if (!(drag_d0 >= 0 && drag_d1 >= 0 && drag_d2 >= 0)) return fail("drag coefficients must be >= 0");
  if (!(pin_offset_m() < radius_m)) return fail("pin offset must be smaller than the radius");
  if (aerofoil_reynolds && !(std::isfinite(*aerofoil_reynolds) && *aerofoil_reynolds > 0))
    return fail(fmt("rotor.aerofoil_reynolds must be a finite Reynolds number > 0; got %g", *aerofoil_reynolds));
  if (aerofoil) {
    try {
      validate_aerofoil(*aerofoil);
    } catch (const AerofoilError& e) {
      return fail(std::string("rotor.aerofoil: ") + e.what());
    }
  }
  if (!blade_mass().IsValid(why)) return false;
  return true;
}

bool AirProperties::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) { if (why) *why = m; return false; };
  if (!(pressure_pa > 0)) return fail("pressure must be > 0");
  if (!(temperature_k > 0)) return fail("temperature must be > 0");
  if (!(gas_constant_j_per_kg_k > 0)) return fail("gas constant must be > 0");
  if (!(gamma > 1)) return fail("gamma must be > 1");
  if (!(viscosity_pa_s > 0)) return fail("viscosity must be > 0");
  return true;
}

bool VortexModelOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) { if (why) *why = "vortex: " + m; return false; };
  if (steps_per_revolution < 16) return fail("steps per revolution must be >= 16, got " + std::to_string(steps_per_revolution));
  if (min_revolutions < 2) return fail("minimum revolutions must be >= 2, got " + std::to_string(min_revolutions));
  if (max_revolutions < min_revolutions)
    return fail("maximum revolutions must be >= minimum revolutions (" + std::to_string(min_revolutions) + "), got " +
                std::to_string(max_revolutions));
  if (average_revolutions < 1) return fail("averaged revolutions must be >= 1, got " + std::to_string(average_revolutions));
  if (!(periodicity_tolerance > 0.0)) return fail("periodicity tolerance must be > 0");
  if (!(lesp_critical > 0.0)) return fail("critical LESP must be > 0");
  return true;
}

bool ModelOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) { if (why) *why = m; return false; };
  if (steps_per_revolution < 16) return fail("steps per revolution must be >= 16");
  if (!(inflow_factor >= 0)) return fail("inflow factor must be >= 0");
  if (!(inflow_relaxation > 0 && inflow_relaxation <= 1)) return fail("inflow relaxation must be in (0, 1]");
  if (!(inflow_tolerance > 0 && inflow_tolerance < 1)) return fail("inflow tolerance must be in (0, 1)");
  if (max_inflow_iterations < 1) return fail("max inflow iterations must be >= 1");
  if (vibration_harmonic_count < 1) return fail("vibration harmonic count must be >= 1");
  if (harmonic_count < 1) return fail("harmonic count must be >= 1");
  if (aerodynamics.empty()) return fail("an aerodynamics model name is needed (e.g. \"attached\")");
  if (inflow.empty()) return fail("an inflow model name is needed (e.g. \"uniform\")");
  const DynamicStallSettings& ds = dynamic_stall;
  for (auto [name, v] : {std::pair{"T_f0", ds.t_f0}, {"T_p", ds.t_p}, {"T_V0", ds.t_v0}, {"T_VL", ds.t_vl}}) {
    if (!(std::isfinite(v) && v > 0))
      return fail(std::string("model.dynamic_stall.") + name + fmt(" must be a time constant > 0 semichords; got %g", v));
  }
  if (!(ds.periodic_tolerance > 0 && ds.periodic_tolerance < 1))
    return fail(fmt("model.dynamic_stall periodic tolerance must be in (0, 1); got %g", ds.periodic_tolerance));
  if (ds.max_revolutions < 2)
    return fail(fmt("model.dynamic_stall max revolutions must be >= 2; got %g", ds.max_revolutions));
  if (dmst_tubes < 1 || dmst_tubes > 1000) return fail("dmst tubes must lie in [1, 1000] (got " + std::to_string(dmst_tubes) + ")");
  if (!vortex.IsValid(why)) return false;
  for (std::size_t i = 0; i < extra_loads.size(); ++i) {
    if (extra_loads[i].empty() || extra_loads[i] == "aerodynamic")
      return fail("extra load " + std::to_string(i) + " must name a registered contribution other than \"aerodynamic\"");
    if (std::find(extra_loads.begin(), extra_loads.begin() + i, extra_loads[i]) != extra_loads.begin() + i)
      return fail("extra load \"" + extra_loads[i] + "\" is listed twice");
  }
  return true;
}

bool PerformanceCase::IsValid(std::string* why) const {
  if (!rotor.IsValid(why) || !air.IsValid(why) || !model.IsValid(why)) return false;
  if (!(rpm > 0)) {
    if (why) *why = "rpm must be > 0";
    return false;
  }
  const int top = std::max(model.harmonic_count, model.vibration_harmonic_count * rotor.blade_count);
  if (2 * top >= model.steps_per_revolution) {
    if (why) *why = fmt("steps per revolution (%g) must exceed twice the highest harmonic analysed (%g)",
                        model.steps_per_revolution, top);
    return false;
  }
  return true;
}

}  // namespace cyclo::rotor
