// Validation of the rotor, air, model options and case descriptions (MODEL.md 1-2). Each validate() names
// the field (cyclo/rotor/validation.h); IsValid() gives the same issue's sentence.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "cyclo/rotor/aerofoil.h"
#include "cyclo/rotor/case.h"
#include "cyclo/rotor/validation.h"
#include "format.h"

namespace cyclo::rotor {
namespace {

using detail::fmt;

FieldIssue issue(std::string field, std::string expected, std::string got, std::string message,
                 Violation kind = Violation::kOutOfRange) {
  return {{std::move(field)}, std::move(expected), std::move(got), std::move(message), kind};
}

bool report(const Validation& v, std::string* why) {
  if (v && why) *why = v->message;
  return !v;
}

}  // namespace

Validation RotorGeometry::validate() const {
  if (!(radius_m > 0)) return issue("radius_m", "a number > 0 (the radius, m)", quote(radius_m), "rotor radius must be > 0");
  if (!(span_m > 0)) return issue("span_m", "a number > 0 (the span, m)", quote(span_m), "rotor span must be > 0");
  if (!(chord_m > 0)) return issue("chord_m", "a number > 0 (the chord, m)", quote(chord_m), "blade chord must be > 0");
  if (blade_count < 1)
    return issue("blade_count", "an integer >= 1 (blades)", std::to_string(blade_count), "blade count must be >= 1");
  if (!(pitch_axis_chord_fraction >= 0 && pitch_axis_chord_fraction <= 1))
    return issue("pitch_axis_chord_fraction", "a number in [0, 1] (the pitch axis lies on the chord)",
                 quote(pitch_axis_chord_fraction), "pitch axis must lie on the chord (fraction in [0, 1])");
  if (!(pitch_pin_chord_fraction <= 1.5))
    return issue("pitch_pin_chord_fraction", "a number <= 1.5 (chords from the leading edge)", quote(pitch_pin_chord_fraction),
                 "pitch pin must lie behind the pitch axis, at most 1.5 chords from the leading edge");
  if (!(pitch_pin_chord_fraction > pitch_axis_chord_fraction))
    return issue("pitch_pin_chord_fraction", "a pin position behind the pitch axis (> " + quote(pitch_axis_chord_fraction) + ")",
                 quote(pitch_pin_chord_fraction), "pitch pin must lie behind the pitch axis");
  if (!(lift_slope_2d_per_rad > 0))
    return issue("lift_slope_2d_per_rad", "a number > 0 (the lift slope, per rad)", quote(lift_slope_2d_per_rad), "lift slope must be > 0");
  for (auto [name, v] : {std::pair{"drag_d0", drag_d0}, {"drag_d1", drag_d1}, {"drag_d2", drag_d2}}) {
    if (!(v >= 0)) return issue(name, "a number >= 0 (a drag coefficient)", quote(v), "drag coefficients must be >= 0");
  }
  if (!(pin_offset_m() < radius_m))
    return issue("pitch_pin_chord_fraction",
                 "a pin offset (x_pin - x_p) c smaller than the radius " + quote(radius_m) + " m",
                 quote(pin_offset_m()) + " m", "pin offset must be smaller than the radius");
  if (aerofoil_reynolds && !(std::isfinite(*aerofoil_reynolds) && *aerofoil_reynolds > 0))
    return issue("aerofoil_reynolds", "a finite number > 0 (a Reynolds number)", quote(*aerofoil_reynolds),
                 fmt("rotor.aerofoil_reynolds must be a finite Reynolds number > 0; got %g", *aerofoil_reynolds));
  if (aerofoil) {
    try {
      validate_aerofoil(*aerofoil);
    } catch (const AerofoilError& e) {
      return issue("aerofoil", "a valid aerofoil", e.what(), std::string("rotor.aerofoil: ") + e.what(), Violation::kInvalid);
    }
  }
  return blade_mass().validate();
}

bool RotorGeometry::IsValid(std::string* why) const { return report(validate(), why); }

Validation AirProperties::validate() const {
  if (!(pressure_pa > 0)) return issue("pressure_pa", "a number > 0 (the pressure, Pa)", quote(pressure_pa), "pressure must be > 0");
  if (!(temperature_k > 0))
    return issue("temperature_k", "a number > 0 (the temperature, K)", quote(temperature_k), "temperature must be > 0");
  if (!(gas_constant_j_per_kg_k > 0))
    return issue("gas_constant_j_per_kg_k", "a number > 0 (the gas constant, J/(kg K))", quote(gas_constant_j_per_kg_k),
                 "gas constant must be > 0");
  if (!(gamma > 1)) return issue("gamma", "a number > 1 (the ratio of specific heats)", quote(gamma), "gamma must be > 1");
  if (!(viscosity_pa_s > 0))
    return issue("viscosity_pa_s", "a number > 0 (the viscosity, Pa s)", quote(viscosity_pa_s), "viscosity must be > 0");
  return std::nullopt;
}

bool AirProperties::IsValid(std::string* why) const { return report(validate(), why); }

Validation VortexModelOptions::validate() const {
  auto fail = [](std::string field, std::string expected, double got, const std::string& m) {
    return issue(std::move(field), std::move(expected), quote(got), "vortex: " + m);
  };
  if (steps_per_revolution < 16)
    return fail("steps_per_revolution", "an integer >= 16 (steps)", steps_per_revolution,
                "steps per revolution must be >= 16, got " + std::to_string(steps_per_revolution));
  if (min_revolutions < 2)
    return fail("min_revolutions", "an integer >= 2 (revolutions)", min_revolutions,
                "minimum revolutions must be >= 2, got " + std::to_string(min_revolutions));
  if (max_revolutions < min_revolutions)
    return fail("max_revolutions", "at least min_revolutions (" + std::to_string(min_revolutions) + ")", max_revolutions,
                "maximum revolutions must be >= minimum revolutions (" + std::to_string(min_revolutions) + "), got " +
                    std::to_string(max_revolutions));
  if (average_revolutions < 1)
    return fail("average_revolutions", "an integer >= 1 (revolutions)", average_revolutions,
                "averaged revolutions must be >= 1, got " + std::to_string(average_revolutions));
  if (!(periodicity_tolerance > 0.0))
    return fail("periodicity_tolerance", "a number > 0 (a tolerance)", periodicity_tolerance, "periodicity tolerance must be > 0");
  if (!(lesp_critical > 0.0)) return fail("lesp_critical", "a number > 0 (the critical LESP)", lesp_critical, "critical LESP must be > 0");
  if (flow_frames < 0 || flow_frames > steps_per_revolution)
    return fail("flow_frames", "an integer in [0, steps_per_revolution] (frames)", flow_frames,
                "flow frames must be in [0, " + std::to_string(steps_per_revolution) + "], got " + std::to_string(flow_frames));
  if (periodicity != "change" && periodicity != "standard_error")
    return issue("periodicity", "\"change\" or \"standard_error\"", "\"" + periodicity + "\"",
                 "vortex: periodicity must be \"change\" or \"standard_error\", got \"" + periodicity + "\"");
  if (!(standard_error_tolerance > 0.0))
    return fail("standard_error_tolerance", "a number > 0 (C_T units)", standard_error_tolerance,
                "standard error tolerance must be > 0");
  if (transient_revolutions < 0)
    return fail("transient_revolutions", "an integer >= 0 (revolutions)", transient_revolutions,
                "transient revolutions must be >= 0, got " + std::to_string(transient_revolutions));
  if (periodicity == "standard_error" && max_revolutions < transient_revolutions + 3)
    return fail("max_revolutions", "at least transient_revolutions + 3 (" + std::to_string(transient_revolutions + 3) + ")",
                max_revolutions,
                "maximum revolutions must be at least transient revolutions + 3 (the standard error needs 3 averaged "
                "revolutions), got " + std::to_string(max_revolutions));
  return std::nullopt;
}

bool VortexModelOptions::IsValid(std::string* why) const { return report(validate(), why); }

Validation ModelOptions::validate() const {
  if (steps_per_revolution < 16)
    return issue("steps_per_revolution", "an integer >= 16 (steps)", std::to_string(steps_per_revolution),
                 "steps per revolution must be >= 16");
  if (!(inflow_factor >= 0))
    return issue("inflow_factor", "a number >= 0 (the inflow factor)", quote(inflow_factor), "inflow factor must be >= 0");
  if (!(inflow_relaxation > 0 && inflow_relaxation <= 1))
    return issue("inflow_relaxation", "a number in (0, 1] (the relaxation factor)", quote(inflow_relaxation),
                 "inflow relaxation must be in (0, 1]");
  if (!(inflow_tolerance > 0 && inflow_tolerance < 1))
    return issue("inflow_tolerance", "a number in (0, 1) (a tolerance)", quote(inflow_tolerance), "inflow tolerance must be in (0, 1)");
  if (max_inflow_iterations < 1)
    return issue("max_inflow_iterations", "an integer >= 1 (iterations)", std::to_string(max_inflow_iterations),
                 "max inflow iterations must be >= 1");
  if (vibration_harmonic_count < 1)
    return issue("vibration_harmonic_count", "an integer >= 1 (harmonics)", std::to_string(vibration_harmonic_count),
                 "vibration harmonic count must be >= 1");
  if (harmonic_count < 1)
    return issue("harmonic_count", "an integer >= 1 (harmonics)", std::to_string(harmonic_count), "harmonic count must be >= 1");
  if (aerodynamics.empty())
    return issue("aerodynamics", "a registered aerodynamics model's name", "\"\"",
                 "an aerodynamics model name is needed (e.g. \"attached\")", Violation::kInvalid);
  if (inflow.empty())
    return issue("inflow", "a registered inflow model's name", "\"\"", "an inflow model name is needed (e.g. \"uniform\")",
                 Violation::kInvalid);
  const DynamicStallSettings& ds = dynamic_stall;
  for (auto [name, v] : {std::pair{"t_f0", ds.t_f0}, {"t_p", ds.t_p}, {"t_v0", ds.t_v0}, {"t_vl", ds.t_vl}}) {
    if (!(std::isfinite(v) && v > 0)) {
      const std::string documented = name == std::string("t_f0") ? "T_f0" : name == std::string("t_p") ? "T_p"
                                     : name == std::string("t_v0") ? "T_V0" : "T_VL";
      return FieldIssue{{"dynamic_stall", name}, "a number > 0 (a time constant, semichords)", quote(v),
                        "model.dynamic_stall." + documented + fmt(" must be a time constant > 0 semichords; got %g", v)};
    }
  }
  if (!(ds.periodic_tolerance > 0 && ds.periodic_tolerance < 1))
    return FieldIssue{{"dynamic_stall", "periodic_tolerance"}, "a number in (0, 1) (a tolerance)", quote(ds.periodic_tolerance),
                      fmt("model.dynamic_stall periodic tolerance must be in (0, 1); got %g", ds.periodic_tolerance)};
  if (ds.max_revolutions < 2)
    return FieldIssue{{"dynamic_stall", "max_revolutions"}, "an integer >= 2 (revolutions)", std::to_string(ds.max_revolutions),
                      fmt("model.dynamic_stall max revolutions must be >= 2; got %g", ds.max_revolutions)};
  if (dmst_tubes < 1 || dmst_tubes > 1000)
    return issue("dmst_tubes", "an integer in [1, 1000] (tubes)", std::to_string(dmst_tubes),
                 "dmst tubes must lie in [1, 1000] (got " + std::to_string(dmst_tubes) + ")");
  if (auto v = vortex.validate()) return std::move(*v).within("vortex");
  for (std::size_t i = 0; i < extra_loads.size(); ++i) {
    const std::string index = std::to_string(i);
    if (extra_loads[i].empty() || extra_loads[i] == "aerodynamic")
      return FieldIssue{{"extra_loads", index}, "a registered contribution other than \"aerodynamic\"",
                        "\"" + extra_loads[i] + "\"",
                        "extra load " + index + " must name a registered contribution other than \"aerodynamic\"",
                        Violation::kInvalid};
    if (std::find(extra_loads.begin(), extra_loads.begin() + i, extra_loads[i]) != extra_loads.begin() + i)
      return FieldIssue{{"extra_loads", index}, "each contribution at most once", "\"" + extra_loads[i] + "\" (repeated)",
                        "extra load \"" + extra_loads[i] + "\" is listed twice", Violation::kInvalid};
  }
  return std::nullopt;
}

bool ModelOptions::IsValid(std::string* why) const { return report(validate(), why); }

Validation PerformanceCase::validate() const {
  if (auto v = rotor.validate()) return std::move(*v).within("rotor");
  if (auto v = air.validate()) return std::move(*v).within("air");
  if (auto v = model.validate()) return std::move(*v).within("model");
  if (!(rpm > 0)) return issue("rpm", "a number > 0 (the speed, rpm)", quote(rpm), "rpm must be > 0");
  const int top = std::max(model.harmonic_count, model.vibration_harmonic_count * rotor.blade_count);
  if (2 * top >= model.steps_per_revolution) {
    return FieldIssue{{"model", "steps_per_revolution"},
                      "more than twice the highest harmonic analysed (" + std::to_string(2 * top) + ")",
                      std::to_string(model.steps_per_revolution),
                      fmt("steps per revolution (%g) must exceed twice the highest harmonic analysed (%g)",
                          model.steps_per_revolution, top)};
  }
  return std::nullopt;
}

bool PerformanceCase::IsValid(std::string* why) const { return report(validate(), why); }

}  // namespace cyclo::rotor
