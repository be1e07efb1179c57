#include "cyclo/api/aerofoil_response.h"
#include "cyclo/api/issues.h"
#include "cyclo/api/stall_parameters.h"

#include <cmath>
#include <memory>
#include <sstream>

#include "cyclo/api/aerofoil.h"
#include "cyclo/hhc/response.h"
#include "cyclo/rotor/aerofoil_io.h"
#include "cyclo/rotor/dynamic_stall.h"

namespace cyclo::api {
namespace {

using rotor::kDegPerRad;
using rotor::kRadPerDeg;

constexpr std::size_t kMaxSamples = 1000000;

rotor::Aerofoil decode_aerofoil_member(Reader& root, const Limits& limits) {
  const json* a = root.raw("aerofoil");
  if (!a) return rotor::default_aerofoil();
  if (a->is_string()) return resolve_aerofoil_name(*a, "/aerofoil", limits.aerofoils);
  if (!a->is_object()) throw FieldError(code::kWrongType, "/aerofoil", "an inline table {format, text, reynolds?} or a stored name", brief(*a));
  Reader r(*a, "/aerofoil");
  const std::string format = r.string("format", "csv", {"csv", "aerodyn"});
  const std::string name = r.string("name", "aerofoil");
  const json* text = r.raw("text");
  if (!text) throw FieldError(code::kMissingField, "/aerofoil/text", "the table as a string (" + format + ")", "absent");
  if (!text->is_string()) throw FieldError(code::kWrongType, "/aerofoil/text", "a string", brief(*text));
  const double reynolds = format == "csv" ? r.required_number("reynolds", {.min = 1, .max = 1e9}) : 0.0;
  r.finish();
  try {
    const std::string& t = text->get_ref<const std::string&>();
    return format == "csv" ? rotor::parse_csv(t, name, reynolds) : rotor::parse_aerodyn(t, name);
  } catch (const rotor::AerofoilError& e) {
    const std::string where = e.line() > 0 ? "line " + std::to_string(e.line()) : "the table";
    throw FieldError(code::kInvalidValue, "/aerofoil/text", "a valid " + format + " aerofoil table", where + ": " + e.message(),
                     "bad aerofoil table at " + where + ": " + e.message());
  }
}

std::vector<double> number_column(const json& a, const std::string& ptr, Range range) {
  if (!a.is_array()) throw FieldError(code::kWrongType, ptr, "an array of numbers", brief(a));
  if (a.size() > kMaxSamples) throw FieldError(code::kOutOfRange, ptr, "at most " + std::to_string(kMaxSamples) + " samples", std::to_string(a.size()));
  std::vector<double> v;
  v.reserve(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) v.push_back(Reader::check_number(a[i], pointer_index(ptr, i), range));
  return v;
}

// The CSV form: a header naming time_s, alpha_deg, speed_m_s, pitch_rate_deg_s (and optionally alpha_ac_deg,
// reynolds) in any order, then one row per sample; '#' starts a comment.
json csv_columns(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::vector<std::string> names;
  json cols = json::object();
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (auto h = line.find('#'); h != std::string::npos) line.erase(h);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      const auto b = cell.find_first_not_of(" \t"), e = cell.find_last_not_of(" \t");
      cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
    }
    if (names.empty()) {
      for (const auto& c : cells) {
        if (c != "time_s" && c != "alpha_deg" && c != "speed_m_s" && c != "pitch_rate_deg_s" && c != "alpha_ac_deg" && c != "reynolds")
          throw FieldError(code::kInvalidValue, "/time_series/csv",
                           "a header naming time_s, alpha_deg, speed_m_s, pitch_rate_deg_s[, alpha_ac_deg, reynolds]",
                           "line " + std::to_string(n) + ": column '" + message_text(c, 40) + "'");
        names.push_back(c);
        cols[c] = json::array();
      }
      continue;
    }
    if (cells.size() != names.size())
      throw FieldError(code::kInvalidValue, "/time_series/csv", std::to_string(names.size()) + " values per row",
                       "line " + std::to_string(n) + ": " + std::to_string(cells.size()) + " values");
    for (std::size_t k = 0; k < cells.size(); ++k) {
      char* end = nullptr;
      const double v = std::strtod(cells[k].c_str(), &end);
      if (cells[k].empty() || *end != '\0' || !std::isfinite(v))
        throw FieldError(code::kInvalidValue, "/time_series/csv", "a finite number in column " + names[k],
                         "line " + std::to_string(n) + ": '" + message_text(cells[k], 40) + "'");
      cols[names[k]].push_back(v);
    }
  }
  if (names.empty()) throw FieldError(code::kInvalidValue, "/time_series/csv", "a header and at least one row", "no lines");
  return cols;
}

rotor::AerofoilTimeSeries decode_time_series(Reader t, double chord, double nu, std::optional<double> re_fixed) {
  json cols;
  std::string base = t.pointer();
  if (t.has("csv")) {
    const json* csv = t.raw("csv");
    if (!csv->is_string()) throw FieldError(code::kWrongType, t.pointer_of("csv"), "CSV text", brief(*csv));
    cols = csv_columns(csv->get<std::string>());
    t.finish();
  } else {
    cols = json::object();
    for (const char* m : {"time_s", "alpha_deg", "speed_m_s", "pitch_rate_deg_s", "alpha_ac_deg", "reynolds"})
      if (const json* v = t.raw(m)) cols[m] = *v;
    t.finish();
  }
  const auto col = [&](const char* m, Range r, bool required) -> std::vector<double> {
    const std::string ptr = pointer_child(base, m);
    if (!cols.contains(m)) {
      if (required) throw FieldError(code::kMissingField, ptr, "an array of numbers, one per sample", "absent");
      return {};
    }
    return number_column(cols[m], ptr, r);
  };
  const auto time = col("time_s", {}, true);
  const auto alpha = col("alpha_deg", {.min = -180, .max = 180}, true);
  const auto speed = col("speed_m_s", {.min = 0, .max = 1000, .min_exclusive = true}, true);
  const auto rate = col("pitch_rate_deg_s", {.min = -1e6, .max = 1e6}, true);
  const auto alpha_ac = col("alpha_ac_deg", {.min = -180, .max = 180}, false);
  const auto re = col("reynolds", {.min = 1, .max = 1e9}, false);
  const std::size_t n = time.size();
  if (n < 2) throw FieldError(code::kInvalidValue, pointer_child(base, "time_s"), "at least 2 samples", std::to_string(n));
  for (const auto& [m, v] : {std::pair{"alpha_deg", &alpha}, {"speed_m_s", &speed}, {"pitch_rate_deg_s", &rate}})
    if (v->size() != n)
      throw FieldError(code::kInvalidValue, pointer_child(base, m), std::to_string(n) + " values (one per time_s)", std::to_string(v->size()));
  for (const auto& [m, v] : {std::pair{"alpha_ac_deg", &alpha_ac}, {"reynolds", &re}})
    if (!v->empty() && v->size() != n)
      throw FieldError(code::kInvalidValue, pointer_child(base, m), std::to_string(n) + " values (one per time_s)", std::to_string(v->size()));
  for (std::size_t i = 1; i < n; ++i)
    if (!(time[i] > time[i - 1]))
      throw FieldError(code::kInvalidValue, pointer_index(pointer_child(base, "time_s"), i),
                       "times strictly increasing (after " + format_number(time[i - 1]) + " s)", format_number(time[i]));
  rotor::AerofoilTimeSeries s;
  for (std::size_t i = 0; i < n; ++i) {
    const double a34 = alpha[i] * kRadPerDeg, om = rate[i] * kRadPerDeg;
    s.time_s.push_back(time[i]);
    s.alpha_34_rad.push_back(a34);
    s.speed_m_s.push_back(speed[i]);
    s.pitch_rate_rad_s.push_back(om);
    s.alpha_ac_rad.push_back(alpha_ac.empty() ? a34 - om * chord / (2.0 * speed[i]) : alpha_ac[i] * kRadPerDeg);
    s.reynolds.push_back(!re.empty() ? re[i] : re_fixed ? *re_fixed : speed[i] * chord / nu);
  }
  return s;
}

}  // namespace

AerofoilResponseRequest decode_aerofoil_response_request(const json& body, const Limits& limits) {
  Reader root(body);
  AerofoilResponseRequest q;
  q.dynamic = root.string("aerodynamics", "dynamic_stall", {"dynamic_stall", "quasi_steady_table"}) == "dynamic_stall";
  if (auto d = root.optional_object("dynamic_stall")) {
    if (!q.dynamic)
      throw FieldError(code::kConflict, "/dynamic_stall", "no dynamic_stall settings with \"aerodynamics\": \"quasi_steady_table\"", "given");
    const std::string form = d->string("formulation", "hgm", {"hgm", "hgm_vortex", "oye"});
    q.options.formulation = form == "hgm" ? rotor::DynamicStallFormulation::hgm
                            : form == "hgm_vortex" ? rotor::DynamicStallFormulation::hgm_vortex
                                                   : rotor::DynamicStallFormulation::oye;
    q.options.construction = d->string("f_st", "monotone", {"monotone", "openfast"}) == "monotone"
                                 ? rotor::SeparationConstruction::monotone : rotor::SeparationConstruction::openfast;
    q.options.integrator = d->string("integrator", "indicial", {"indicial", "abm4"}) == "indicial"
                               ? rotor::DynamicStallIntegrator::indicial : rotor::DynamicStallIntegrator::abm4;
    const Range tc{.max = 1000};  // > 0: DynamicStallOptions::validate, answered below at the field
    q.options.T_f0 = d->number("T_f0", q.options.T_f0, tc);
    q.options.T_p = d->number("T_p", q.options.T_p, tc);
    q.options.T_V0 = d->number("T_V0", q.options.T_V0, tc);
    q.options.T_VL = d->number("T_VL", q.options.T_VL, tc);
    q.options.openfast_tu_limits = d->boolean("openfast_tu_limits", false);
    d->finish();
  }
  q.aerofoil = decode_aerofoil_member(root, limits);
  q.chord_m = root.number("chord_m", q.chord_m, {.min = 0.001, .max = 2.0});
  q.substeps = root.integer("substeps", 1, {.min = 1, .max = 100});
  const double nu = root.number("kinematic_viscosity_m2_s", 1.5e-5, {.min = 1e-7, .max = 1e-2});
  const std::optional<double> re = root.optional_number("reynolds", {.min = 1, .max = 1e9});
  const bool has_series = root.has("time_series"), has_sine = root.has("sinusoidal");
  if (has_series == has_sine)
    throw FieldError(has_series ? code::kConflict : code::kMissingField, has_series ? "/sinusoidal" : "/time_series",
                     "exactly one of time_series and sinusoidal", has_series ? "both" : "neither");
  if (has_series) {
    q.series = decode_time_series(root.object("time_series"), q.chord_m, nu, re);
  } else {
    Reader s = root.object("sinusoidal");
    rotor::SinusoidalPitching p;
    p.mean_deg = s.number("mean_deg", p.mean_deg, {.min = -90, .max = 90});
    p.amplitude_deg = s.number("amplitude_deg", p.amplitude_deg, {.min = 0, .max = 90});
    p.reduced_frequency = s.number("reduced_frequency", p.reduced_frequency, {.min = 0, .max = 10, .min_exclusive = true});
    p.cycles = s.number("cycles", p.cycles, {.min = 0, .max = 1000, .min_exclusive = true});
    p.steps_per_cycle = s.integer("steps_per_cycle", p.steps_per_cycle, {.min = 8, .max = 100000});
    p.speed_m_s = s.number("speed_m_s", p.speed_m_s, {.min = 0, .max = 1000, .min_exclusive = true});
    p.kinematic_viscosity_m2_s = nu;
    s.finish();
    if (p.cycles * p.steps_per_cycle > static_cast<double>(kMaxSamples))
      throw FieldError(code::kOutOfRange, "/sinusoidal/cycles", "at most " + std::to_string(kMaxSamples) + " samples (cycles x steps_per_cycle)",
                       format_number(p.cycles * p.steps_per_cycle));
    q.series = rotor::sinusoidal_pitching(p, q.chord_m);
    if (re) q.series.reynolds.assign(q.series.reynolds.size(), *re);
  }
  root.finish();
  require_valid(q.options.validate(), "/dynamic_stall");
  if (q.series.time_s.size() * static_cast<std::size_t>(q.substeps) > 4 * kMaxSamples)
    throw FieldError(code::kOutOfRange, "/substeps", "at most " + std::to_string(4 * kMaxSamples) + " steps in all",
                     std::to_string(q.series.time_s.size() * q.substeps));
  return q;
}

namespace {

json column(const std::vector<double>& v, double scale = 1.0) {
  json a = json::array();
  for (double x : v) a.push_back(x * scale);
  return a;
}

}  // namespace

void validate_aerofoil_response(const json& body, const Limits& limits) { (void)decode_aerofoil_response_request(body, limits); }

AerofoilResponseResult run_aerofoil_response(const AerofoilResponseRequest& q, const Limits& limits) {
  AerofoilResponseResult r{q, {}, {}, {}, 0, {}};
  const auto& s = q.series;
  const std::size_t n = s.time_s.size();
  charge(limits);
  if (!q.dynamic) {
    r.cl.resize(n), r.cd.resize(n), r.cm.resize(n);
    const rotor::AerofoilLookup table(q.aerofoil);
    for (std::size_t i = 0; i < n; ++i) {
      const auto c = table.lookup(s.alpha_34_rad[i], s.reynolds[i]);
      r.cl[i] = c.cl, r.cd[i] = c.cd, r.cm[i] = c.cm;
      r.reynolds_clamped_samples += c.reynolds_clamped != 0;
    }
    return r;
  }
  std::unique_ptr<rotor::DynamicStallModel> model;
  try {
    model = std::make_unique<rotor::DynamicStallModel>(q.aerofoil, q.chord_m, q.options);
  } catch (const std::invalid_argument& e) {
    throw FieldError(code::kInvalidValue, "/aerofoil", "an aerofoil with a table usable for dynamic stall", e.what());
  }
  try {
    r.samples = rotor::run_time_series(*model, s, q.substeps);
  } catch (const std::invalid_argument& e) {
    throw FieldError(code::kInvalidValue, "/time_series", "a valid time series", e.what());
  }
  return r;
}

json encode_aerofoil_response(const AerofoilResponseResult& r) {
  const AerofoilResponseRequest& q = r.request;
  const auto& s = q.series;
  const std::size_t n = s.time_s.size();
  json series = {{"time_s", column(s.time_s)},
                 {"alpha_deg", column(s.alpha_34_rad, kDegPerRad)},
                 {"alpha_ac_deg", column(s.alpha_ac_rad, kDegPerRad)},
                 {"speed_m_s", column(s.speed_m_s)},
                 {"pitch_rate_deg_s", column(s.pitch_rate_rad_s, kDegPerRad)},
                 {"reynolds", column(s.reynolds)}};
  std::vector<double> cl = r.cl, cd = r.cd, cm = r.cm;
  long clamped = r.reynolds_clamped_samples;
  if (q.dynamic) {
    const std::vector<rotor::DriverSample>& out = r.samples;
    cl.assign(n, 0.0), cd.assign(n, 0.0), cm.assign(n, 0.0);
    std::vector<double> cn(n), cc(n), ae(n), f(n), fst(n), w(n), x1(n), x2(n), x3(n), x4(n), x5(n);
    json vortex = json::array();
    for (std::size_t i = 0; i < n; ++i) {
      const auto& y = out[i].output;
      cl[i] = y.cl, cd[i] = y.cd, cm[i] = y.cm, cn[i] = y.cn, cc[i] = y.cc, ae[i] = y.alpha_e_rad * kDegPerRad;
      f[i] = y.f, fst[i] = y.f_st_alpha_e, w[i] = y.ua_weight;
      x1[i] = y.states[0], x2[i] = y.states[1], x3[i] = y.states[2], x4[i] = y.states[3], x5[i] = y.states[4];
      vortex.push_back(y.vortex_on);
      clamped += y.reynolds_clamped != 0;
    }
    series["cn"] = column(cn);
    series["cc"] = column(cc);
    series["alpha_e_deg"] = column(ae);
    series["f"] = column(f);
    series["f_st_alpha_e"] = column(fst);
    series["ua_weight"] = column(w);
    series["vortex_on"] = vortex;
    series["x1_rad"] = column(x1);
    series["x2_rad"] = column(x2);
    series["x3"] = column(x3);
    series["x4_f"] = column(x4);
    series["x5_cn_vortex"] = column(x5);
  }
  series["cl"] = column(cl);
  series["cd"] = column(cd);
  series["cm"] = column(cm);
  json out = {{"aerodynamics", q.dynamic ? "dynamic_stall" : "quasi_steady_table"},
              {"aerofoil", q.aerofoil.name},
              {"chord_m", q.chord_m},
              {"samples", n},
              {"reynolds_clamped_samples", clamped},
              {"units", {{"time", "s"}, {"angle", "deg"}, {"speed", "m/s"}, {"rate", "deg/s"},
                         {"coefficients", "C_L, C_D, C_M about the quarter chord, nose up positive"}}},
              {"series", series}};
  if (q.dynamic) {
    const char* form = q.options.formulation == rotor::DynamicStallFormulation::hgm ? "hgm"
                       : q.options.formulation == rotor::DynamicStallFormulation::hgm_vortex ? "hgm_vortex" : "oye";
    out["dynamic_stall"] = {{"formulation", form},
                            {"f_st", q.options.construction == rotor::SeparationConstruction::monotone ? "monotone" : "openfast"},
                            {"integrator", rotor::to_string(q.options.integrator)},
                            {"T_f0", q.options.T_f0}, {"T_p", q.options.T_p}, {"T_V0", q.options.T_V0}, {"T_VL", q.options.T_VL},
                            {"openfast_tu_limits", q.options.openfast_tu_limits}, {"substeps", q.substeps}};
    out["dynamic_stall_parameters"] = encode_dynamic_stall_parameters(q.aerofoil, q.options);
  }
  require_finite(out);
  return out;
}

json run_aerofoil_response(const json& body, const Limits& limits) {
  return encode_aerofoil_response(run_aerofoil_response(decode_aerofoil_response_request(body, limits), limits));
}

}  // namespace cyclo::api
