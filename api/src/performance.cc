#include "cyclo/api/performance.h"

#include "cyclo/api/aerofoil.h"
#include "cyclo/api/stall_parameters.h"
#include "cyclo/api/issues.h"

#include "cyclo/hhc/response.h"
#include "cyclo/rotor/aerofoil_io.h"
#include "cyclo/rotor/vortex/svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

namespace cyclo::api {
namespace {

using rotor::kDegPerRad;
using rotor::kRadPerDeg;

// rotor.aerofoil: an inline table as text, {"format": "csv", "reynolds": 40000, "text": "alpha_deg,cl,cd\n..."}
// or {"format": "aerodyn", "text": "<an AeroDyn v15 airfoil file>"}, optional "name". A bad table is an
// invalid_value at /rotor/aerofoil/text naming the line (the readers' AerofoilError).
std::shared_ptr<const rotor::Aerofoil> decode_aerofoil(Reader a) {
  const std::string format = a.string("format", "csv", {"csv", "aerodyn"});
  const std::string name = a.string("name", "aerofoil");
  const std::string text_ptr = a.pointer_of("text");
  const json* text = a.raw("text");
  if (!text) throw FieldError(code::kMissingField, text_ptr, "the table as a string (" + format + ")", "absent");
  if (!text->is_string()) throw FieldError(code::kWrongType, text_ptr, "a string", text->dump().substr(0, 80));
  const double reynolds = format == "csv" ? a.required_number("reynolds", {.min = 1, .max = 1e9}) : 0.0;
  a.finish();
  try {
    const std::string& t = text->get_ref<const std::string&>();
    rotor::Aerofoil foil = format == "csv" ? rotor::parse_csv(t, name, reynolds) : rotor::parse_aerodyn(t, name);
    return std::make_shared<const rotor::Aerofoil>(std::move(foil));
  } catch (const rotor::AerofoilError& e) {
    const std::string where = e.line() > 0 ? "line " + std::to_string(e.line()) : "the table";
    throw FieldError(code::kInvalidValue, text_ptr, "a valid " + format + " aerofoil table", where + ": " + e.message(),
                     "bad aerofoil table at " + where + ": " + e.message());
  }
}

void decode_dynamic_stall(Reader d, rotor::DynamicStallSettings& s) {
  const std::string form = d.string("formulation", "hgm", {"hgm", "hgm_vortex", "oye"});
  s.formulation = form == "hgm"          ? rotor::DynamicStallFormulation::hgm
                  : form == "hgm_vortex" ? rotor::DynamicStallFormulation::hgm_vortex
                                         : rotor::DynamicStallFormulation::oye;
  s.f_st = d.string("f_st", "monotone", {"monotone", "openfast"}) == "monotone" ? rotor::SeparationConstruction::monotone
                                                                                : rotor::SeparationConstruction::openfast;
  const Range tc{.max = 1000};  // and > 0: ModelOptions::validate
  s.t_f0 = d.number("T_f0", s.t_f0, tc);
  s.t_p = d.number("T_p", s.t_p, tc);
  s.t_v0 = d.number("T_V0", s.t_v0, tc);
  s.t_vl = d.number("T_VL", s.t_vl, tc);
  s.max_revolutions = d.integer("max_revolutions", s.max_revolutions, {.max = 1000});
  d.finish();
}

json encode_stall(const rotor::StallSummary& s) {
  json ranges = json::array();
  for (const auto& [b, e] : s.ranges_rad) ranges.push_back({b * kDegPerRad, e * kDegPerRad});
  return {{"separated_below_f", rotor::StallSummary::kSeparatedBelow},
          {"separated_fraction", s.separated_fraction},
          {"azimuth_ranges_deg", ranges},
          {"min_f", s.min_f},
          {"peak_alpha_deg", s.peak_alpha_rad * kDegPerRad},
          {"peak_alpha_azimuth_deg", s.peak_alpha_at_rad * kDegPerRad},
          {"peak_table_alpha_deg", s.peak_table_alpha_rad * kDegPerRad}};
}

// Blade mass properties (MODEL 11.3-11.4): the contract's upper limits here; >= 0 and the parallel-axis theorem
// (the inertia about the pitch axis at least m x_g^2) are RotorGeometry::validate's.
void decode_blade_mass(Reader& r, rotor::RotorGeometry& g) {
  g.blade_mass_kg = r.number("blade_mass_kg", g.blade_mass_kg, {.max = 100});
  g.cg_behind_pitch_axis_m = r.number("cg_behind_pitch_axis_m", g.cg_behind_pitch_axis_m, {.min = -2, .max = 2});
  g.pitch_inertia_kg_m2 = r.number("pitch_inertia_kg_m2", g.pitch_inertia_kg_m2, {.max = 100});
}

}  // namespace

void decode_rotor(Reader r, rotor::RotorGeometry& g) { decode_rotor(std::move(r), g, Limits{}); }

void decode_rotor(Reader r, rotor::RotorGeometry& g, const Limits& limits) {
  g.radius_m = r.number("radius_m", g.radius_m, {.min = 0.005, .max = 5.0});
  g.span_m = r.number("span_m", g.span_m, {.min = 0.005, .max = 20.0});
  g.chord_m = r.number("chord_m", g.chord_m, {.min = 0.001, .max = 2.0});
  g.blade_count = r.integer("blade_count", g.blade_count, {.min = 1, .max = 12});
  // The chord fractions' ranges, the positive lift slope and drag coefficients: RotorGeometry::validate.
  g.pitch_axis_chord_fraction = r.number("pitch_axis_chord_fraction", g.pitch_axis_chord_fraction);
  g.pitch_pin_chord_fraction = r.number("pitch_pin_chord_fraction", g.pitch_pin_chord_fraction);
  g.lift_slope_2d_per_rad = r.number("lift_slope_2d_per_rad", g.lift_slope_2d_per_rad, {.max = 10});
  if (auto d = r.optional_object("drag")) {
    g.drag_d0 = d->number("d0", g.drag_d0, {.max = 1});
    g.drag_d1 = d->number("d1", g.drag_d1, {.max = 10});
    g.drag_d2 = d->number("d2", g.drag_d2, {.max = 100});
    d->finish();
  }
  g.end_plate_diameter_m = r.number("end_plate_diameter_m", g.end_plate_diameter_m, {.min = 0, .max = 20});
  g.end_plate_thickness_m = r.number("end_plate_thickness_m", g.end_plate_thickness_m, {.min = 0, .max = 1});
  // rotor.aerofoil: a stored aerofoil's name (resolved here, before the core sees it) or an inline table.
  if (const json* a = r.has("aerofoil") ? r.raw("aerofoil") : nullptr; a && a->is_string()) {
    g.aerofoil = std::make_shared<const rotor::Aerofoil>(resolve_aerofoil_name(*a, r.pointer_of("aerofoil"), limits.aerofoils));
  } else if (auto a = r.optional_object("aerofoil")) {
    g.aerofoil = decode_aerofoil(*a);
  }
  g.aerofoil_reynolds = r.optional_number("aerofoil_reynolds", {.min = 1, .max = 1e9});
  decode_blade_mass(r, g);
  r.finish();
  require_valid(g.validate(), r.pointer());
}

void decode_air(Reader r, rotor::AirProperties& a) {
  a.pressure_pa = r.number("pressure_pa", a.pressure_pa, {.min = 1000, .max = 2e6});
  a.temperature_k = r.number("temperature_k", a.temperature_k, {.min = 150, .max = 500});
  a.gas_constant_j_per_kg_k = r.number("gas_constant_j_per_kg_k", a.gas_constant_j_per_kg_k, {.min = 50, .max = 5000});
  a.gamma = r.number("gamma", a.gamma, {.max = 2});  // > 1: AirProperties::validate
  a.viscosity_pa_s = r.number("viscosity_pa_s", a.viscosity_pa_s, {.min = 1e-7, .max = 1e-2});
  r.finish();
  require_valid(a.validate(), r.pointer());
}

namespace {

// MODEL 11.3 and 11.5: which hub series the vibration vector uses, and the inflow model (with its tubes).
// "none" (still air at the blades, no unknowns) is an inflow model of its own for any aerodynamics model.
// The vortex model carries the induced flow in its wake: it takes "none" when the inflow is not given, and an
// explicit other inflow with it is a conflict (the induced velocity would be counted twice).
void decode_loads_and_inflow(Reader& r, rotor::ModelOptions& m, bool vortex) {
  const std::string hub = r.string("hub_loads", "aerodynamic", {"aerodynamic", "total"});
  m.hub_loads = hub == "total" ? rotor::HubLoads::kTotal : rotor::HubLoads::kAerodynamic;
  const bool given = r.has("inflow");
  m.inflow = r.string("inflow", vortex ? std::string("none") : m.inflow, {"uniform", "dmst", "none"});
  if (vortex && given && m.inflow != "none")
    throw FieldError(code::kConflict, r.pointer_of("inflow"),
                     "inflow \"none\" (or absent) with model.aerodynamics \"vortex\", whose wake carries the induced flow",
                     "\"" + m.inflow + "\"");
  m.dmst_tubes = r.integer("dmst_tubes", m.dmst_tubes, {.max = 180});
}

// model.vortex (the "vortex" model's settings, rotor.h VortexModelOptions): the contract's limits here (they
// bound the work: the march's cost grows as (steps x revolutions)^2); the core checks the rest.
void decode_vortex(Reader v, rotor::VortexModelOptions& o, int grid_steps, bool grid_given) {
  o.steps_per_revolution = v.integer("steps_per_revolution", o.steps_per_revolution, {.min = 36, .max = 1440});
  o.min_revolutions = v.integer("min_revolutions", o.min_revolutions, {.min = 2, .max = 50});
  o.max_revolutions = v.integer("max_revolutions", o.max_revolutions, {.min = 2, .max = 100});
  if (o.max_revolutions < o.min_revolutions)
    throw FieldError(code::kConflict, v.pointer_of("max_revolutions"),
                     "at least min_revolutions (" + std::to_string(o.min_revolutions) + ")",
                     std::to_string(o.max_revolutions));
  o.average_revolutions = v.integer("average_revolutions", o.average_revolutions, {.min = 1, .max = 50});
  o.periodicity_tolerance =
      v.number("periodicity_tolerance", o.periodicity_tolerance, {.min = 0, .max = 1, .min_exclusive = true});
  o.lesp_critical = v.number("lesp_critical", o.lesp_critical, {.min = 0, .max = 2, .min_exclusive = true});
  o.leading_edge_shedding = v.boolean("leading_edge_shedding", o.leading_edge_shedding);
  o.finite_span = v.boolean("finite_span", o.finite_span);
  o.flow_frames = v.integer("flow_frames", o.flow_frames, {.min = 0, .max = 72});
  o.periodicity = v.string("periodicity", o.periodicity, {"change", "standard_error"});
  o.standard_error_tolerance =
      v.number("standard_error_tolerance", o.standard_error_tolerance, {.min = 0, .max = 1, .min_exclusive = true});
  o.transient_revolutions = v.integer("transient_revolutions", o.transient_revolutions, {.min = 0, .max = 50});
  if (grid_steps % o.steps_per_revolution != 0)
    throw FieldError(code::kConflict, v.pointer_of("steps_per_revolution"),
                     "a divisor of model.steps_per_revolution (" + std::to_string(grid_steps) +
                         (grid_given ? ")" : ", its default)") + ": the march's forces are carried to the model's grid",
                     std::to_string(o.steps_per_revolution));
  v.finish();
}

void decode_model(Reader r, rotor::ModelOptions& m, const Limits& limits) {
  m.steps_per_revolution = r.integer("steps_per_revolution", m.steps_per_revolution,
                                     {.min = 36, .max = double(limits.max_steps_per_revolution)});
  // The contract's upper limits here; the lower ones, and the relaxation's (0, 1], are ModelOptions::validate's.
  m.inflow_factor = r.number("inflow_factor", m.inflow_factor, {.max = 5});
  m.inflow_relaxation = r.number("inflow_relaxation", m.inflow_relaxation);
  m.inflow_tolerance = r.number("inflow_tolerance", m.inflow_tolerance, {.min = 1e-12, .max = 1e-2});
  m.max_inflow_iterations = r.integer("max_inflow_iterations", m.max_inflow_iterations, {.max = 10000});
  // "indicial" and "quasi_steady" are the attached model's two forms (kept from before the table models);
  // "attached" is "indicial".
  const std::string aero = r.string("aerodynamics", "indicial",
                                    {"indicial", "quasi_steady", "attached", "quasi_steady_table", "dynamic_stall", "vortex"});
  m.aero = aero == "quasi_steady" ? rotor::AeroModel::kQuasiSteady : rotor::AeroModel::kIndicial;
  m.aerodynamics = aero == "quasi_steady_table" || aero == "dynamic_stall" || aero == "vortex" ? aero : "attached";
  m.table_angle = r.string("table_angle", "virtual_camber", {"virtual_camber", "three_quarter_chord"}) == "virtual_camber"
                      ? rotor::TableAngle::kVirtualCamber
                      : rotor::TableAngle::kThreeQuarterChord;
  if (auto d = r.optional_object("dynamic_stall")) {
    if (aero != "dynamic_stall")
      throw FieldError(code::kConflict, r.pointer_of("dynamic_stall"), "model.aerodynamics \"dynamic_stall\" with it",
                       "\"" + aero + "\"");
    decode_dynamic_stall(*d, m.dynamic_stall);
  }
  if (r.has("vortex") && aero != "vortex")
    throw FieldError(code::kConflict, r.pointer_of("vortex"), "model.aerodynamics \"vortex\" with it", "\"" + aero + "\"");
  if (auto v = r.optional_object("vortex")) decode_vortex(*v, m.vortex, m.steps_per_revolution, r.has("steps_per_revolution"));
  else if (aero == "vortex" && m.steps_per_revolution % m.vortex.steps_per_revolution != 0)
    throw FieldError(code::kConflict, r.pointer_of("steps_per_revolution"),
                     "a multiple of model.vortex.steps_per_revolution (" + std::to_string(m.vortex.steps_per_revolution) +
                         ", its default)",
                     std::to_string(m.steps_per_revolution));
  m.apparent_mass = r.boolean("apparent_mass", m.apparent_mass);
  m.end_plates = r.boolean("end_plates", m.end_plates);
  m.vibration_harmonic_count = r.integer("vibration_harmonics", m.vibration_harmonic_count, {.max = 8});
  m.harmonic_count = r.integer("harmonics", m.harmonic_count, {.max = double(limits.max_harmonic)});
  m.time_history = r.boolean("time_history", m.time_history);
  decode_loads_and_inflow(r, m, aero == "vortex");
  r.finish();
  require_valid(m.validate(), r.pointer());
}

std::vector<rotor::HarmonicInput> decode_hhc(const json& arr, const std::string& ptr, const Limits& limits) {
  std::vector<rotor::HarmonicInput> out;
  std::set<int> seen;
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const std::string p = pointer_index(ptr, i);
    Reader h(arr[i], p);
    const int n = [&] {
      const json* v = h.raw("harmonic");
      if (!v) throw FieldError(code::kMissingField, h.pointer_of("harmonic"), "an integer in [1, " + std::to_string(limits.max_harmonic) + "]", "absent");
      return Reader::check_integer(*v, h.pointer_of("harmonic"), {.min = 1, .max = double(limits.max_harmonic)});
    }();
    if (!seen.insert(n).second) {
      throw FieldError(code::kInvalidValue, h.pointer_of("harmonic"), "each harmonic at most once",
                       std::to_string(n) + " (repeated)");
    }
    const bool polar = h.has("amplitude_deg") || h.has("phase_deg");
    const bool cart = h.has("sine_deg") || h.has("cosine_deg");
    if (polar && cart) {
      throw FieldError(code::kConflict, h.pointer_of(h.has("sine_deg") ? "sine_deg" : "cosine_deg"),
                       "either amplitude_deg/phase_deg or sine_deg/cosine_deg, not both", "both forms");
    }
    const double amax = limits.max_hhc_amplitude_deg;
    if (polar) {
      const double a = h.required_number("amplitude_deg", {.min = 0, .max = amax});
      const double ph = h.number("phase_deg", 0.0, {.min = -3600, .max = 3600});
      out.push_back(rotor::harmonic_from_polar(n, a * kRadPerDeg, ph * kRadPerDeg));
    } else {
      const double s = h.number("sine_deg", 0.0, {.min = -amax, .max = amax});
      const double c = h.number("cosine_deg", 0.0, {.min = -amax, .max = amax});
      if (std::hypot(s, c) > amax) {
        throw FieldError(code::kOutOfRange, p, "an amplitude hypot(sine_deg, cosine_deg) <= " + format_number(amax),
                         format_number(std::hypot(s, c)));
      }
      out.push_back({n, s * kRadPerDeg, c * kRadPerDeg});
    }
    h.finish();
  }
  return out;
}

json encode_harmonics(const std::vector<rotor::Harmonic>& hs) {
  json a = json::array();
  for (const auto& h : hs) {
    a.push_back({{"n", h.n}, {"sine", h.sine}, {"cosine", h.cosine}, {"amplitude", h.amplitude},
                 {"phase_deg", h.phase_rad * kDegPerRad}});
  }
  return a;
}

// Every hub series side by side (MODEL 11.3): aerodynamic, inertial, total, and which one the vibration uses.
json encode_hub_loads(const rotor::PerformanceResult& r, const rotor::ModelOptions& m) {
  json out = {{"vibration_from", m.hub_loads == rotor::HubLoads::kTotal ? "total" : "aerodynamic"}};
  for (const auto& h : r.hub_loads) {
    out[h.name] = {{"mean_ctx", h.mean_ctx}, {"mean_cty", h.mean_cty}, {"mean_cq", h.mean_cq},
                   {"ctx", encode_harmonics(h.ctx)}, {"cty", encode_harmonics(h.cty)}, {"cq", encode_harmonics(h.cq)}};
  }
  return out;
}

}  // namespace

PerformanceRequest decode_case(Reader& root, const Limits& limits) {
  PerformanceRequest req;
  rotor::PerformanceCase& c = req.rotor_case;
  decode_rotor(root.object("rotor"), c.rotor, limits);
  decode_air(root.object("air"), c.air);
  decode_model(root.object("model"), c.model, limits);

  Reader op = root.object("operating_point");
  c.rpm = op.number("rpm", 600.0, {.max = limits.max_rpm});
  // rpm > 0 and the sampling against the highest harmonic analysed: PerformanceCase::validate.
  require_valid(c.validate(), root.pointer());
  {
    // The coefficients divide by rho A_R (omega R)^2 and the power by one more omega R: below the speed at
    // which rho A_R (omega R)^3 leaves the normal doubles the answers would be 0/0.
    const double area = c.rotor.planform_area_m2(), rho = c.air.density_kg_m3(), r = c.rotor.radius_m;
    const double tip = c.rpm * 2.0 * rotor::kPi / 60.0 * r;
    if (!(rho * area * tip * tip * tip >= std::numeric_limits<double>::min())) {
      const double least = std::cbrt(std::numeric_limits<double>::min() / (rho * area)) / r * 60.0 / (2.0 * rotor::kPi);
      throw FieldError(code::kOutOfRange, op.pointer_of("rpm"),
                       "a speed at which rho A_R (omega R)^3 is a normal double (at least " + format_number(least) +
                           " rpm for this rotor and air)",
                       format_number(c.rpm));
    }
  }
  Reader pitch = op.object("pitch");
  const rotor::EccentricLinkage linkage(c.rotor);
  const auto amp = pitch.optional_number("amplitude_deg", {.min = 0, .max = 90});
  const auto ecc = pitch.optional_number("eccentricity_mm", {.min = 0});
  if (amp && ecc) {
    throw FieldError(code::kConflict, pitch.pointer_of("eccentricity_mm"),
                     "either amplitude_deg or eccentricity_mm, not both", "both");
  }
  if (ecc) {
    const double emax_mm = linkage.max_eccentricity_m() * 1e3;
    if (!(*ecc < emax_mm)) {
      throw FieldError(code::kInfeasible, pitch.pointer_of("eccentricity_mm"),
                       "an eccentricity in [0, " + format_number(emax_mm) + ") mm (the linkage toggles at e_max = t + R - L)",
                       format_number(*ecc));
    }
    c.eccentricity_m = *ecc * 1e-3;
  } else {
    const double a = amp.value_or(40.0);
    const double top_deg = linkage.max_peak_rad() * kDegPerRad;
    if (!(a > 0.0)) {
      c.eccentricity_m = 0.0;
    } else if (!(a <= top_deg)) {
      throw FieldError(code::kInfeasible, pitch.pointer_of("amplitude_deg"),
                       "a nominal amplitude in (0, " + format_number(top_deg) + "] deg, the peaks this linkage reaches",
                       format_number(a));
    } else {
      c.eccentricity_m = linkage.eccentricity_for_peak(a * kRadPerDeg);
    }
  }
  c.eccentric_rotation_rad = pitch.number("phase_deg", 0.0, {.min = -360, .max = 360}) * kRadPerDeg;
  pitch.finish();
  op.finish();
  req.nominal_amplitude_deg =
      c.eccentricity_m > 0 ? linkage.peak_for_eccentricity(c.eccentricity_m) * kDegPerRad : 0.0;

  const std::string hhc_ptr = root.pointer_of("hhc");
  c.harmonics = decode_hhc(root.array("hhc", limits.max_hhc_inputs), hhc_ptr, limits);
  {
    // The case as given, members in order (json objects keep their keys sorted), a stored aerofoil by its text.
    json key = json::object();
    for (const char* m : {"operating_point", "hhc", "rotor", "air", "model"}) {
      const json* v = root.raw(m);
      key[m] = v ? *v : json(nullptr);
    }
    if (const json& a = key["rotor"]; a.is_object() && a.contains("aerofoil") && a["aerofoil"].is_string() && limits.aerofoils)
      key["stored_aerofoil"] = limits.aerofoils(a["aerofoil"].get<std::string>()).value_or("");
    req.case_key = key.dump(-1, ' ', false, json::error_handler_t::replace);
  }
  return req;
}

PerformanceRequest decode_performance_request(const json& body, const Limits& limits) {
  Reader root(body);
  PerformanceRequest req = decode_case(root, limits);
  root.finish();
  return req;
}

json encode_hhc_input(const rotor::HarmonicInput& h) {
  const auto p = rotor::harmonic_to_polar(h);
  return {{"harmonic", h.harmonic}, {"sine_deg", h.sine_rad * kDegPerRad}, {"cosine_deg", h.cosine_rad * kDegPerRad},
          {"amplitude_deg", p.amplitude_rad * kDegPerRad}, {"phase_deg", p.phase_rad * kDegPerRad}};
}

json encode_pitch(const rotor::PerformanceResult& r, const rotor::PerformanceCase& c, double nominal_amplitude_deg,
                  std::span<const rotor::HarmonicInput> hhc) {
  json inputs = json::array();
  for (const auto& h : hhc) inputs.push_back(encode_hhc_input(h));
  return {{"eccentricity_mm", c.eccentricity_m * 1e3},
          {"amplitude_deg", nominal_amplitude_deg},
          {"phase_deg", c.eccentric_rotation_rad * kDegPerRad},
          {"peak_deg", r.peak.value_rad * kDegPerRad},
          {"peak_azimuth_deg", r.peak.psi_rad * kDegPerRad},
          {"trough_deg", r.trough.value_rad * kDegPerRad},
          {"trough_azimuth_deg", r.trough.psi_rad * kDegPerRad},
          {"hhc", inputs}};
}

json encode_mean(const rotor::PerformanceResult& r) {
  const auto& m = r.mean;
  return {{"ct", m.ct},
          {"ctx", m.ctx},
          {"cty", m.cty},
          {"cp", m.cp},
          {"cq", m.cq},
          {"thrust_n", m.thrust_n},
          {"fx_n", m.fx_n},
          {"fy_n", m.fy_n},
          {"thrust_direction_deg", m.thrust_direction_rad * kDegPerRad},
          {"power_w", m.power_w},
          {"aero_power_w", m.aero_power_w},
          {"end_plate_power_w", m.end_plate_power_w},
          {"torque_n_m", m.torque_n_m},
          {"power_loading_n_per_w", m.power_loading_n_per_w},
          {"disc_loading_n_per_m2", m.disc_loading_n_per_m2}};
}

json encode_vibration(const rotor::Vibration& v) {
  return {{"labels", v.labels}, {"z", v.z}, {"j", v.j}, {"v", v.v}};
}

json encode_flow(std::span<const rotor::vortex::FlowSnapshot> frames) {
  json az = json::array(), t = json::array(), n = json::array(), svg = json::array();
  for (const auto& f : frames) {
    az.push_back(f.psi_rad * kDegPerRad);
    t.push_back(f.time_s);
    n.push_back(f.vortices.size());
  }
  for (auto& text : rotor::vortex::flow_svg_frames(frames)) svg.push_back(std::move(text));
  return {{"frames", frames.size()}, {"azimuth_deg", az}, {"time_s", t}, {"vortices", n}, {"svg", svg},
          {"drawing", "seen from +Z, X right, Y up; discs of area ~ |circulation|, red counter-clockwise, blue "
                      "clockwise, dark outline: shed at a leading edge; one scale for every frame"}};
}

json encode_performance(const rotor::PerformanceResult& r, const PerformanceRequest& req) {
  const auto& c = req.rotor_case;
  json out;
  out["operating_point"] = {{"rpm", c.rpm},
                            {"omega_rad_s", r.omega_rad_s},
                            {"tip_speed_m_s", r.tip_speed_m_s},
                            {"density_kg_m3", r.density_kg_m3},
                            {"steps_per_revolution", c.model.steps_per_revolution}};
  out["pitch"] = encode_pitch(r, c, req.nominal_amplitude_deg, c.harmonics);
  out["mean"] = encode_mean(r);
  out["inflow"] = {{"velocity_m_s", r.inflow.velocity_m_s}, {"direction_deg", r.inflow.direction_rad * kDegPerRad}};
  out["harmonics"] = {{"ctx", encode_harmonics(r.ctx)}, {"cty", encode_harmonics(r.cty)}, {"cq", encode_harmonics(r.cq)}};
  out["hub_loads"] = encode_hub_loads(r, c.model);
  out["inflow"]["model"] = c.model.inflow;
  if (c.model.inflow == "dmst") out["inflow"]["dmst_tubes"] = c.model.dmst_tubes;
  out["vibration"] = encode_vibration(r.vibration);
  out["convergence"] = {{"converged", r.inflow.converged},
                        {"inflow_iterations", r.inflow.iterations},
                        {"inflow_residual_velocity", r.inflow.residual_velocity},
                        {"inflow_residual_direction_rad", r.inflow.residual_direction_rad},
                        {"inflow_tolerance", c.model.inflow_tolerance},
                        {"periodic_solution", r.aerodynamics.revolutions > 0 ? "march" : "closed_form"}};
  const bool vortex = c.model.aerodynamics == "vortex";
  if (r.aerodynamics.revolutions > 0) {
    out["convergence"]["periodic_converged"] = r.aerodynamics.converged;
    out["convergence"]["periodic_revolutions"] = r.aerodynamics.revolutions;
    out["convergence"]["periodic_residual"] = r.aerodynamics.periodicity_residual;
    const bool by_standard_error = vortex && c.model.vortex.periodicity == "standard_error";
    out["convergence"]["periodic_tolerance"] =
        !vortex ? c.model.dynamic_stall.periodic_tolerance
                : by_standard_error ? c.model.vortex.standard_error_tolerance : c.model.vortex.periodicity_tolerance;
  }
  if (vortex) {  // the march's own record: the residual is the last revolution-to-revolution change, or the
                 // standard error of the phase average (model.vortex.periodicity), in C_T units
    out["convergence"]["periodic_residual_units"] = "ct";
    out["convergence"]["periodic_criterion"] = c.model.vortex.periodicity;
    out["convergence"]["averaged_revolutions"] = r.aerodynamics.averaged_revolutions;
  }
  if (c.model.aerodynamics != "attached") {
    out["aerodynamics"] = {{"model", c.model.aerodynamics},
                           {"reynolds_clamped_samples", r.aerodynamics.reynolds_clamped_samples}};
    if (r.aerodynamics.stall.available) out["stall"] = encode_stall(r.aerodynamics.stall);
    if (c.model.aerodynamics == "dynamic_stall") {  // the parameters derived from the table, and the time constants
      const auto& ds = c.model.dynamic_stall;
      rotor::DynamicStallOptions used;
      used.formulation = ds.formulation;
      used.construction = ds.f_st;
      used.T_f0 = ds.t_f0, used.T_p = ds.t_p, used.T_V0 = ds.t_v0, used.T_VL = ds.t_vl;
      out["aerodynamics"]["dynamic_stall_parameters"] =
          encode_dynamic_stall_parameters(c.rotor.aerofoil ? *c.rotor.aerofoil : rotor::default_aerofoil(), used);
    }
    if (vortex) {  // the settings used, and what the march ended with
      const auto& v = c.model.vortex;
      json& a = out["aerodynamics"];
      a["vortex"] = {{"steps_per_revolution", v.steps_per_revolution},
                     {"min_revolutions", v.min_revolutions},
                     {"max_revolutions", v.max_revolutions},
                     {"average_revolutions", v.average_revolutions},
                     {"periodicity_tolerance", v.periodicity_tolerance},
                     {"lesp_critical", v.lesp_critical},
                     {"leading_edge_shedding", v.leading_edge_shedding},
                     {"finite_span", v.finite_span},
                     {"flow_frames", v.flow_frames},
                     {"periodicity", v.periodicity},
                     {"standard_error_tolerance", v.standard_error_tolerance},
                     {"transient_revolutions", v.transient_revolutions}};
      a["revolutions"] = r.aerodynamics.revolutions;
      a["last_change"] = r.aerodynamics.last_change;
      a["averaged_revolutions"] = r.aerodynamics.averaged_revolutions;
      a["standard_error"] = r.aerodynamics.standard_error;
      a["standard_error_ct"] = r.aerodynamics.standard_error_ct;
      a["standard_error_blade_passage"] = r.aerodynamics.standard_error_blade_passage;
      a["free_vortices"] = r.aerodynamics.free_vortices;
      a["lev_fraction"] = r.aerodynamics.lev_fraction;
    }
  }
  if (r.aerodynamics.flow && !r.aerodynamics.flow->empty()) out["flow"] = encode_flow(*r.aerodynamics.flow);
  if (c.model.time_history) {
    const auto& h = r.history;
    std::vector<double> psi_deg, theta_deg, alpha_deg, alpha_e_deg;
    for (std::size_t j = 0; j < h.psi_rad.size(); ++j) {
      psi_deg.push_back(h.psi_rad[j] * kDegPerRad);
      theta_deg.push_back(h.theta_rad[j] * kDegPerRad);
      alpha_deg.push_back(h.alpha_rad[j] * kDegPerRad);
      alpha_e_deg.push_back(h.alpha_e_rad[j] * kDegPerRad);
    }
    out["time_history"] = {
        {"azimuth_deg", psi_deg},
        {"hub", {{"fx_n", h.hub_fx_n}, {"fy_n", h.hub_fy_n}, {"torque_n_m", h.hub_torque_n_m},
                 {"ctx", h.ctx}, {"cty", h.cty}, {"cq", h.cq}}},
        {"blade", {{"theta_deg", theta_deg}, {"pitch_rate_rad_s", h.dtheta_rad_s}, {"alpha_deg", alpha_deg},
                   {"alpha_effective_deg", alpha_e_deg}, {"cl", h.cl}, {"cd", h.cd}, {"speed_m_s", h.speed_m_s},
                   {"fx_n", h.blade_fx_n}, {"fy_n", h.blade_fy_n}}}};
    // The table models' channels (cyclo/rotor/aerodynamics.h), angles in degrees.
    json& blade = out["time_history"]["blade"];
    for (const auto& ch : h.channels) {
      if (ch.name == "alpha_table") {
        std::vector<double> deg(ch.values.size());
        for (std::size_t j = 0; j < deg.size(); ++j) deg[j] = ch.values[j] * kDegPerRad;
        blade["alpha_table_deg"] = deg;
      } else if (ch.name == "f" || ch.name == "cl_circulatory" || ch.name == "cl_separated" || ch.name == "cl_vortex" ||
                 ch.name == "cl_apparent_mass" || ch.name == "reynolds" || ch.name == "cm" || ch.name == "lesp" ||
                 ch.name == "lev") {
        blade[ch.name] = ch.values;
      }
    }
    out["time_history"]["inflow"] = {{"x_m_s", h.inflow_x_m_s}, {"y_m_s", h.inflow_y_m_s}};
  }
  return out;
}

void require_finite(const json& result) {
  std::vector<std::pair<const json*, std::string>> todo = {{&result, ""}};
  while (!todo.empty()) {
    const auto [v, ptr] = todo.back();
    todo.pop_back();
    if (v->is_number_float() && !std::isfinite(v->get<double>())) {
      throw FieldError(code::kInfeasible, "", "an input at which every result is a finite number",
                       "a result that is not a number at " + ptr,
                       "the model gives no finite value for " + ptr + " at these inputs");
    }
    if (v->is_object())
      for (auto it = v->begin(); it != v->end(); ++it) todo.emplace_back(&*it, pointer_child(ptr, it.key()));
    else if (v->is_array())
      for (std::size_t i = 0; i < v->size(); ++i) todo.emplace_back(&(*v)[i], pointer_index(ptr, i));
  }
}

void charge(const Limits& limits) {
  if (limits.budget) limits.budget->charge();
}

double estimated_evaluation_cpu_s(const rotor::PerformanceCase& c) {
  if (c.model.aerodynamics != "vortex") return 0.0;
  constexpr double kDefaultCpuS = 11.6, kDefaultSteps = 180.0 * 12.0;  // README: the default case's evaluation
  const double steps = double(c.model.vortex.steps_per_revolution) * double(c.model.vortex.max_revolutions);
  return kDefaultCpuS * (steps / kDefaultSteps) * (steps / kDefaultSteps) * (c.rotor.blade_count / 4.0);
}

MarchWatch::MarchWatch(const Limits& limits, std::function<void(double)> progress, long evaluations)
    : state_(std::make_shared<State>(State{limits.budget, std::move(progress), std::max(1L, evaluations), 0, 0.0})),
      scope_([s = state_](int done, int most) {
        if (s->budget) s->budget->check();
        if (done == 0) ++s->marches;
        if (!s->progress) return;
        const double f = (double(s->marches - 1) + double(done) / double(std::max(1, most))) / double(s->evaluations);
        s->last = std::max(s->last, std::clamp(f, 0.0, 1.0));
        s->progress(s->last);
      }) {}

PerformanceAnswer run_performance(const PerformanceRequest& request, const Limits& limits,
                                  const std::function<void(double)>& progress) {
  const rotor::RotorModel model(request.rotor_case);
  const MarchWatch watch(limits, progress, 1);
  charge(limits);
  return {request, model.evaluate()};
}

json encode_performance_answer(const PerformanceAnswer& a) {
  json out = encode_performance(a.result, a.request);
  require_finite(out);
  return out;
}

json run_performance(const json& body, const Limits& limits) {
  return encode_performance_answer(run_performance(decode_performance_request(body, limits), limits));
}

}  // namespace cyclo::api
