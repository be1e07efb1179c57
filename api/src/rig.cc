#include "cyclo/api/rig.h"

#include "cyclo/api/harmonics.h"
#include "cyclo/api/issues.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "cyclo/hhc/optimise.h"
#include "cyclo/hhc/response.h"
#include "cyclo/hhc/sensitivity.h"
#include "cyclo/rotor/vibration.h"

namespace cyclo::api {
namespace {

using rotor::kDegPerRad;
using rotor::kRadPerDeg;

// Unit -> factor to SI. Units are required: a record whose units are not stated is not reduced.
const std::map<std::string, double> kTimeUnits = {{"s", 1.0}, {"ms", 1e-3}};
const std::map<std::string, double> kForceUnits = {{"N", 1.0}, {"kN", 1e3}, {"lbf", 4.4482216152605}, {"kgf", 9.80665}};
const std::map<std::string, double> kTorqueUnits = {{"N m", 1.0}, {"N mm", 1e-3}, {"lbf in", 0.112984829027617}};
const std::map<std::string, double> kAngleUnits = {{"rad", 1.0}, {"deg", kRadPerDeg}};

std::vector<std::string> keys(const std::map<std::string, double>& m) {
  std::vector<std::string> k;
  for (const auto& [a, b] : m) k.push_back(a);
  return k;
}

double unit(Reader& u, const char* member, const std::map<std::string, double>& table, bool required) {
  const std::string v = u.string(member, "", keys(table));
  if (v.empty()) {
    if (required)
      throw FieldError(code::kMissingField, u.pointer_of(member), "the unit of this channel (stated, not assumed)", "absent");
    return 1.0;
  }
  return table.at(v);
}

std::vector<double> numbers(const json& a, const std::string& ptr, double scale) {
  std::vector<double> out;
  out.reserve(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const json& v = a[i];
    if (!v.is_number())
      throw FieldError(v.is_null() ? code::kOutOfRange : code::kWrongType, pointer_index(ptr, i),
                       "a finite number", brief(v));
    out.push_back(v.get<double>() * scale);
  }
  return out;
}

// CSV with a header line naming columns; '#' lines are comments.
std::map<std::string, std::vector<double>> parse_csv(const std::string& text, const std::string& ptr) {
  std::istringstream in(text);
  std::string line;
  std::vector<std::string> header;
  std::map<std::string, std::vector<double>> cols;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, ',')) {
      const auto b = cell.find_first_not_of(" \t"), e = cell.find_last_not_of(" \t");
      cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
    }
    if (header.empty()) {
      header = cells;
      for (const auto& h : header) {
        if (h != "time" && h != "fx" && h != "fy" && h != "mz" && h != "pulse" && h != "angle")
          throw FieldError(code::kInvalidValue, ptr, "CSV columns among time, fx, fy, mz, pulse, angle",
                           "column \"" + message_text(h, 40) + "\" (line " + std::to_string(lineno) + ")");
        if (cols.count(h)) throw FieldError(code::kInvalidValue, ptr, "each column once", "\"" + message_text(h, 40) + "\" twice");
        cols[h];
      }
      continue;
    }
    if (cells.size() != header.size())
      throw FieldError(code::kInvalidValue, ptr, std::to_string(header.size()) + " values per line",
                       std::to_string(cells.size()) + " on line " + std::to_string(lineno));
    for (std::size_t c = 0; c < cells.size(); ++c) {
      char* end = nullptr;
      const double v = std::strtod(cells[c].c_str(), &end);
      if (cells[c].empty() || end != cells[c].c_str() + cells[c].size() || !std::isfinite(v))
        throw FieldError(code::kWrongType, ptr, "a finite number in column " + header[c],
                         "\"" + message_text(cells[c], 40) + "\" on line " + std::to_string(lineno));
      cols[header[c]].push_back(v);
    }
  }
  if (header.empty()) throw FieldError(code::kInvalidValue, ptr, "a header line and samples", "empty text");
  return cols;
}

// A field of the record ("time_s/17", "pulse") -> its JSON pointer in the request.
std::string record_pointer(const std::string& record_ptr, const std::string& field, bool csv) {
  if (csv) return pointer_child(record_ptr, "csv");
  static const std::map<std::string, std::string> names = {{"time_s", "time"}, {"fx_n", "fx"}, {"fy_n", "fy"},
                                                           {"mz_n_m", "mz"}, {"pulse", "pulse"}, {"angle_rad", "angle"}};
  const auto slash = field.find('/');
  const std::string head = field.substr(0, slash);
  const auto it = names.find(head);
  std::string p = pointer_child(record_ptr, it == names.end() ? head : it->second);
  if (slash != std::string::npos) p += field.substr(slash);
  return p;
}

json encode_harmonic(const rig::HarmonicEstimate& h) {
  return {{"n", h.n},           {"sine", h.sine},         {"cosine", h.cosine},
          {"amplitude", h.amplitude}, {"phase_deg", h.phase_rad * kDegPerRad}, {"sine_ci95", h.sine_ci95},
          {"cosine_ci95", h.cosine_ci95}, {"amplitude_ci95", h.amplitude_ci95}};
}

DecodedRecord decode_record_doc(Reader r, bool with_rotation) {
  DecodedRecord d;
  d.pointer = r.pointer();
  Reader u = r.object("units");
  const double ts = unit(u, "time", kTimeUnits, true);
  const double fs = unit(u, "force", kForceUnits, true);
  const double qs = unit(u, "torque", kTorqueUnits, true);
  const double as = with_rotation ? unit(u, "angle", kAngleUnits, false) : 1.0;
  u.finish();
  rig::Record& rec = d.record;
  if (r.has("csv")) {
    d.csv = true;
    const std::string text = r.string("csv", "");
    for (const char* m : {"time", "fx", "fy", "mz", "pulse", "angle"})
      if (r.has(m)) throw FieldError(code::kConflict, r.pointer_of(m), "either csv or arrays, not both", "both");
    auto cols = parse_csv(text, r.pointer_of("csv"));
    auto take = [&](const char* c, double scale, bool need) {
      if (!cols.count(c)) {
        if (need) throw FieldError(code::kMissingField, r.pointer_of("csv"), std::string("a column ") + c, "absent");
        return std::vector<double>{};
      }
      auto v = cols[c];
      for (auto& x : v) x *= scale;
      return v;
    };
    rec.time_s = take("time", ts, true);
    rec.fx_n = take("fx", fs, true);
    rec.fy_n = take("fy", fs, true);
    rec.mz_n_m = take("mz", qs, true);
    if (with_rotation) rec.pulse = take("pulse", 1.0, false), rec.angle_rad = take("angle", as, false);
  } else {
    auto arr = [&](const char* m, double scale, bool need) {
      if (need && !r.has(m)) throw FieldError(code::kMissingField, r.pointer_of(m), "an array of samples", "absent");
      return numbers(r.array(m, 5000000), r.pointer_of(m), scale);
    };
    rec.time_s = arr("time", ts, true);
    rec.fx_n = arr("fx", fs, true);
    rec.fy_n = arr("fy", fs, true);
    rec.mz_n_m = arr("mz", qs, true);
    if (with_rotation) rec.pulse = arr("pulse", 1.0, false), rec.angle_rad = arr("angle", as, false);
  }
  if (with_rotation) rec.pulse_azimuth_rad = r.number("pulse_azimuth_deg", 0.0, {.min = -360, .max = 360}) * kRadPerDeg;
  r.finish();
  return d;
}

template <typename F>
auto with_record_pointers(const DecodedRecord& d, F&& f) {
  try {
    return f();
  } catch (const rig::RecordError& e) {
    throw FieldError(code::kInvalidValue, record_pointer(d.pointer, e.field, d.csv), e.expected, e.got);
  }
}

}  // namespace

rig::Record decode_record(Reader r, bool with_rotation) { return decode_record_doc(std::move(r), with_rotation).record; }

rig::TransferFunction decode_transfer_function(Reader r) {
  const bool points = r.has("points"), shaker = r.has("shaker");
  if (points == shaker)
    throw FieldError(points ? code::kConflict : code::kMissingField, r.pointer_of(points ? "shaker" : "points"),
                     "exactly one of points or shaker", points ? "both" : "neither");
  try {
    if (points) {
      // A resolved table's results (see run_calibration) are recomputed from its points.
      if (r.has("source")) (void)r.string("source", "", {"table", "shaker"});
      (void)r.optional_number("min_hz");
      (void)r.optional_number("max_hz");
      (void)r.raw("near_resonance_hz");
      const std::string ptr = r.pointer_of("points");
      const json& a = r.array("points", 10000);
      std::vector<rig::TransferPoint> pts;
      for (std::size_t i = 0; i < a.size(); ++i) {
        Reader p(a[i], pointer_index(ptr, i));
        rig::TransferPoint t;
        t.frequency_hz = p.required_number("frequency_hz", {.min = 0});
        t.magnitude = p.required_number("magnitude", {.min = 0, .min_exclusive = true});
        t.phase_rad = p.required_number("phase_deg", {.min = -3600, .max = 3600}) * kRadPerDeg;
        p.finish();
        pts.push_back(t);
      }
      r.finish();
      return rig::TransferFunction(std::move(pts));
    }
    const std::string ptr = r.pointer_of("shaker");
    const json& a = r.array("shaker", 1000);
    std::vector<rig::ShakerRecord> recs;
    for (std::size_t i = 0; i < a.size(); ++i) {
      Reader p(a[i], pointer_index(ptr, i));
      rig::ShakerRecord s;
      s.frequency_hz = p.required_number("frequency_hz", {.min = 0, .min_exclusive = true});
      Reader u = p.object("units");
      const double ts = unit(u, "time", kTimeUnits, true), fs = unit(u, "force", kForceUnits, true);
      u.finish();
      s.time_s = numbers(p.array("time", 5000000), p.pointer_of("time"), ts);
      s.input_n = numbers(p.array("input", 5000000), p.pointer_of("input"), fs);
      s.output_n = numbers(p.array("output", 5000000), p.pointer_of("output"), fs);
      p.finish();
      recs.push_back(std::move(s));
    }
    r.finish();
    return rig::TransferFunction::from_shaker(recs);
  } catch (const rig::RecordError& e) {
    // Fields are relative to the transfer function ("points/3/magnitude", "records/2/input_n/7").
    std::string f = e.field;
    if (f.rfind("records/", 0) == 0) f = "shaker/" + f.substr(8);
    for (const auto& [from, to] : std::map<std::string, std::string>{{"input_n", "input"}, {"output_n", "output"}, {"time_s", "time"}}) {
      const auto at = f.find(from);
      if (at != std::string::npos) f.replace(at, from.size(), to);
    }
    throw FieldError(code::kInvalidValue, r.pointer() + "/" + f, e.expected, e.got);
  }
}

bool valid_calibration_name(const std::string& name) {
  if (name.empty() || name.size() > 64 || !std::isalnum(static_cast<unsigned char>(name[0]))) return false;
  for (char ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '.' && ch != '_' && ch != '-') return false;
  return true;
}

namespace {

constexpr const char* kAxes[3] = {"fx", "fy", "mz"};

json encode_table(const rig::TransferFunction& h, const char* source) {
  json pts = json::array(), flagged = json::array();
  for (const auto& p : h.points()) {
    pts.push_back({{"frequency_hz", p.frequency_hz}, {"magnitude", p.magnitude}, {"phase_deg", p.phase_rad * kDegPerRad}});
    if (h.near_resonance(p.frequency_hz)) flagged.push_back(p.frequency_hz);
  }
  return {{"source", source}, {"min_hz", h.min_hz()}, {"max_hz", h.max_hz()}, {"near_resonance_hz", flagged}, {"points", pts}};
}

ReductionCalibration decode_calibration(Reader& root, const CalibrationLookup& lookup) {
  ReductionCalibration cal;
  const json* c = root.raw("calibration");
  if (!c) return cal;
  const std::string ptr = root.pointer_of("calibration");
  if (c->is_string()) {
    const std::string name = c->get<std::string>();
    if (!lookup)
      throw FieldError(code::kInvalidValue, ptr, "an inline calibration {fx, fy, mz} (stored calibrations are named in the service only; "
                       "`cyclo calibrate` prints one to inline)", c->dump());
    if (!valid_calibration_name(name))
      throw FieldError(code::kInvalidValue, ptr, "the name of a stored calibration (1-64 of A-Z a-z 0-9 . _ -)", c->dump());
    const std::optional<json> axes = lookup(name);
    if (!axes) throw FieldError(code::kInvalidValue, ptr, "the name of a stored calibration (GET /v1/calibrations lists them)",
                                c->dump() + " (no calibration of that name)");
    for (int k = 0; k < 3; ++k)
      if (axes->contains(kAxes[k])) cal.axis[k] = decode_transfer_function(Reader(axes->at(kAxes[k]), ptr));
    cal.name = name;
    return cal;
  }
  if (!c->is_object())
    throw FieldError(code::kWrongType, ptr, "a calibration object {fx, fy, mz} or the name of a stored calibration",
                     brief(*c, 64));
  Reader r(*c, ptr);
  for (int k = 0; k < 3; ++k)
    if (auto t = r.optional_object(kAxes[k])) cal.axis[k] = decode_transfer_function(*t);
  r.finish();
  if (!cal.axis[0] && !cal.axis[1] && !cal.axis[2])
    throw FieldError(code::kMissingField, pointer_child(ptr, "fx"), "a transfer function for at least one axis (fx, fy, mz)", "none");
  return cal;
}

}  // namespace

CalibrationRequest decode_calibration_request(const json& body, const Limits&, bool name_required) {
  Reader root(body);
  CalibrationRequest q;
  if (name_required && !root.has("name"))
    throw FieldError(code::kMissingField, "/name", "the calibration's name (1-64 of A-Z a-z 0-9 . _ -)", "absent");
  if (root.has("name")) {
    const std::string name = root.string("name", "");
    if (!valid_calibration_name(name))
      throw FieldError(code::kInvalidValue, "/name", "1 to 64 of A-Z a-z 0-9 . _ -, starting with a letter or digit", json(name).dump());
    q.name = name;
  }
  q.description = root.string("description", "");
  if (q.description.size() > 2000)
    throw FieldError(code::kOutOfRange, "/description", "at most 2000 characters", std::to_string(q.description.size()) + " characters");
  for (const char* axis : kAxes) {
    if (auto t = root.optional_object(axis)) {
      const char* source = t->has("shaker") ? "shaker" : "table";
      q.axes.push_back({axis, source, decode_transfer_function(*t)});
    }
  }
  root.finish();
  if (q.axes.empty())
    throw FieldError(code::kMissingField, "/fx", "a transfer function for at least one axis (fx, fy, mz)", "none");
  return q;
}

json encode_calibration(const CalibrationRequest& q) {
  json out;
  out["name"] = q.name ? json(*q.name) : json(nullptr);
  out["description"] = q.description;
  json axes = json::object();
  for (const auto& a : q.axes) axes[a.axis] = encode_table(a.transfer_function, a.source.c_str());
  out["axes"] = axes;
  require_finite(out);
  return out;
}

json run_calibration(const json& body, const Limits& limits, bool name_required) {
  return encode_calibration(decode_calibration_request(body, limits, name_required));
}

ReductionRequest decode_reduction_request(const json& body, const Limits& limits, const CalibrationLookup& lookup,
                                          const std::string& base) {
  ReductionRequest q;
  Reader root(body, base);
  rotor::RotorGeometry& g = q.rotor;
  decode_rotor(root.object("rotor"), g, limits);  // a stored aerofoil's name resolves here too
  q.air_given = root.has("air");
  decode_air(root.object("air"), q.air);
  rig::ReductionOptions& opt = q.options;
  int& vibration_k = q.vibration_harmonics;
  {
    Reader o = root.object("reduction");
    const std::string harmonics_ptr = o.pointer_of("harmonics");
    // The contract's own limits here (36 to 7200 bins, up to 64 harmonics); harmonics >= 1 below bins / 2 and
    // at least one revolution are ReductionOptions::validate's.
    opt.bins = o.integer("bins", opt.bins, {.min = 36, .max = 7200});
    opt.harmonics = o.integer("harmonics", opt.harmonics, {.max = 64});
    opt.min_revolutions = o.integer("min_revolutions", opt.min_revolutions, {.max = 100000});
    opt.max_period_deviation = o.number("max_period_deviation", opt.max_period_deviation, {.min = 0.01, .max = 1});
    vibration_k = o.integer("vibration_harmonics", vibration_k, {.min = 1, .max = 8});
    o.finish();
    require_valid(opt.validate(), o.pointer());
    if (vibration_k * g.blade_count > opt.harmonics)
      throw FieldError(code::kOutOfRange, harmonics_ptr,
                       "at least vibration_harmonics x blade_count = " + std::to_string(vibration_k * g.blade_count),
                       std::to_string(opt.harmonics));
  }
  if (!root.has("record")) throw FieldError(code::kMissingField, root.pointer_of("record"), "a record object", "absent");
  q.record = decode_record_doc(root.object("record"), true);
  if (auto t = root.optional_object("tare_before")) q.tare_before = decode_record_doc(*t, false);
  if (auto t = root.optional_object("tare_after")) q.tare_after = decode_record_doc(*t, false);
  q.calibration = decode_calibration(root, lookup);
  q.calibration_pointer = root.pointer_of("calibration");
  root.finish();
  return q;
}

ReductionResult run_reduction(const ReductionRequest& q) {
  const rotor::RotorGeometry& g = q.rotor;
  const rig::ReductionOptions& opt = q.options;
  const int vibration_k = q.vibration_harmonics;
  const DecodedRecord& rec = q.record;
  const std::optional<DecodedRecord>& before = q.tare_before;
  const std::optional<DecodedRecord>& after = q.tare_after;

  auto tare = [](const std::optional<DecodedRecord>& d, rig::TareRecord* out) -> const rig::TareRecord* {
    if (!d) return nullptr;
    *out = {d->record.time_s, d->record.fx_n, d->record.fy_n, d->record.mz_n_m};
    return out;
  };
  rig::TareRecord tb, ta;
  const rig::TareRecord* pb = tare(before, &tb);
  const rig::TareRecord* pa = tare(after, &ta);
  const rig::Reduction red = [&] {
    try {
      return rig::reduce(rec.record, opt, pb, pa);
    } catch (const rig::RecordError& e) {
      std::string f = e.field;
      if (f.rfind("tare_before/", 0) == 0 && before) throw FieldError(code::kInvalidValue, record_pointer(before->pointer, f.substr(12), before->csv), e.expected, e.got);
      if (f.rfind("tare_after/", 0) == 0 && after) throw FieldError(code::kInvalidValue, record_pointer(after->pointer, f.substr(11), after->csv), e.expected, e.got);
      throw FieldError(code::kInvalidValue, record_pointer(rec.pointer, f, rec.csv), e.expected, e.got);
    }
  }();

  // The sample rate: at least kMinSamplesPerPeriod samples per period of the highest harmonic in z
  // (vibration_harmonics x blade count: 16/Rev by default), at the measured speed.
  {
    const auto& t = rec.record.time_s;
    const int top = vibration_k * g.blade_count;
    const double rate_hz = t.size() > 1 && t.back() > t.front() ? double(t.size() - 1) / (t.back() - t.front()) : 0.0;
    const double top_hz = top * red.rpm_mean / 60.0;
    if (rate_hz < kMinSamplesPerPeriod * top_hz)
      throw FieldError(code::kOutOfRange, record_pointer(rec.pointer, "time_s", rec.csv),
                       "at least " + std::to_string(kMinSamplesPerPeriod) + " samples per " + std::to_string(top) +
                           "/Rev period: a sample rate of at least " + format_number(kMinSamplesPerPeriod * top_hz) + " Hz at " +
                           format_number(red.rpm_mean) + " rpm",
                       format_number(rate_hz) + " Hz (" + format_number(rate_hz / top_hz) + " samples per period)",
                       "the record is sampled at " + format_number(rate_hz) + " Hz, " + format_number(rate_hz / top_hz) +
                           " samples per period of the " + std::to_string(top) + "/Rev harmonic at " + format_number(red.rpm_mean) +
                           " rpm; at least " + std::to_string(kMinSamplesPerPeriod) + " are needed (a sample rate of " +
                           format_number(kMinSamplesPerPeriod * top_hz) + " Hz or more)");
  }

  ReductionResult out{q, red, {}};
  // The calibration's corrections, per channel given one.
  const rig::ChannelReduction* ch[3] = {&red.fx, &red.fy, &red.mz};
  const char* names[3] = {"fx", "fy", "mz"};
  for (int k = 0; k < 3; ++k) {
    if (!q.calibration.axis[k]) continue;
    try {
      out.corrected[k] = rig::correct(ch[k]->harmonics, red.rpm_mean / 60.0, *q.calibration.axis[k]);
    } catch (const std::domain_error& e) {
      const std::string& cal_ptr = q.calibration_pointer;
      throw FieldError(code::kInfeasible, q.calibration.name.is_null() ? pointer_child(cal_ptr, names[k]) : cal_ptr,
                       std::string("a ") + names[k] + " transfer function covering n f_rev for n = 1.." + std::to_string(opt.harmonics),
                       e.what());
    }
  }
  return out;
}

json encode_reduction_result(const ReductionResult& result) {
  const ReductionRequest& q = result.request;
  const rig::Reduction& red = result.reduction;
  const rotor::RotorGeometry& g = q.rotor;
  const rotor::AirProperties& air = q.air;
  const bool air_given = q.air_given;
  const int vibration_k = q.vibration_harmonics;
  const auto& cal = q.calibration.axis;
  const auto& calibration = q.calibration;
  const double rho = air.density_kg_m3();
  const double omega = 2 * rotor::kPi * red.rpm_mean / 60.0;
  const double fref = rotor::force_reference_n(rho, g, omega);
  json out;
  out["revolutions"] = red.revolutions;
  out["speed"] = {{"rpm_mean", red.rpm_mean}, {"rpm_std", red.rpm_std}, {"rpm_min", red.rpm_min}, {"rpm_max", red.rpm_max}};
  out["air"] = {{"density_kg_m3", rho}, {"source", air_given ? "measured" : "default"}};
  out["tare"] = {{"applied", red.tare.applied}, {"fx_n", red.tare.fx_n}, {"fy_n", red.tare.fy_n}, {"mz_n_m", red.tare.mz_n_m},
                 {"drift_fx_n", red.tare.drift_fx_n}, {"drift_fy_n", red.tare.drift_fy_n}, {"drift_mz_n_m", red.tare.drift_mz_n_m}};
  out["mean"] = {{"fx_n", red.fx.overall_mean},
                 {"fy_n", red.fy.overall_mean},
                 {"mz_n_m", red.mz.overall_mean},
                 {"thrust_n", red.thrust_n},
                 {"thrust_direction_deg", std::atan2(red.fy.overall_mean, red.fx.overall_mean) * kDegPerRad},
                 {"power_w", red.power_w},
                 {"ct", red.thrust_n / fref},
                 {"cp", red.power_w / (fref * omega * g.radius_m)},
                 {"power_loading_n_per_w", red.power_w > 0 ? red.thrust_n / red.power_w : 0.0}};
  std::vector<double> azimuth_deg;
  for (double p : red.psi_rad) azimuth_deg.push_back(p * kDegPerRad);
  const rig::ChannelReduction* ch[3] = {&red.fx, &red.fy, &red.mz};
  const char* names[3] = {"fx", "fy", "mz"};
  const char* units[3] = {"N", "N", "N m"};
  json channels;
  json corrected;
  std::vector<std::vector<double>> sine(3), cosine(3);  // per channel, index n-1, SI
  for (int k = 0; k < 3; ++k) {
    json hs = json::array();
    for (const auto& h : ch[k]->harmonics) {
      hs.push_back(encode_harmonic(h));
      sine[k].push_back(h.sine), cosine[k].push_back(h.cosine);
    }
    channels[names[k]] = {{"unit", units[k]}, {"harmonics", hs},
                          {"phase_average", {{"azimuth_deg", azimuth_deg}, {"mean", ch[k]->mean}, {"scatter", ch[k]->scatter}}}};
    if (cal[k]) {
      const std::vector<rig::CorrectedHarmonic>& c = *result.corrected[k];
      json cs = json::array();
      for (std::size_t i = 0; i < c.size(); ++i) {
        const auto& h = c[i];
        cs.push_back({{"n", h.n}, {"frequency_hz", h.frequency_hz}, {"sine", h.sine}, {"cosine", h.cosine},
                      {"amplitude", h.amplitude}, {"phase_deg", h.phase_rad * kDegPerRad}, {"amplitude_ci95", h.amplitude_ci95},
                      {"h_magnitude", std::abs(h.h)}, {"h_phase_deg", std::arg(h.h) * kDegPerRad}, {"near_resonance", h.near_resonance}});
        sine[k][i] = h.sine, cosine[k][i] = h.cosine;
      }
      corrected[names[k]] = cs;
    }
  }
  out["channels"] = channels;
  if (!corrected.is_null()) {
    out["corrected"] = corrected;
    json axes = json::array();
    for (int k = 0; k < 3; ++k)
      if (cal[k]) axes.push_back(names[k]);
    out["calibration"] = {{"name", calibration.name}, {"axes", axes}};
  }
  // z as the model's (rotor/vibration.h): sine and cosine of C_Tx and C_Ty at k Nb, corrected where a
  // calibration was given.
  const std::vector<std::string> labels = rotor::vibration_labels(g.blade_count, vibration_k);
  const std::vector<double> z =
      rotor::vibration_from_harmonics(sine[0], cosine[0], sine[1], cosine[1], g.blade_count, vibration_k, fref);
  double j = 0;
  for (double v : z) j += v * v;
  out["vibration"] = {{"labels", labels}, {"z", z}, {"j", j}, {"v", std::sqrt(j)},
                      {"source", (cal[0] && cal[1]) ? "corrected" : "measured"}};
  require_finite(out);
  return out;
}

json run_reduction(const json& body, const Limits& limits, const CalibrationLookup& lookup, const std::string& base) {
  return encode_reduction_result(run_reduction(decode_reduction_request(body, limits, lookup, base)));
}

namespace {

// A measured z in the model's labels: exactly m entries; a reduction's vibration object passes as it is.
Eigen::VectorXd read_z(Reader r, const std::vector<std::string>& labels) {
  const int m = int(labels.size());
  const std::string ptr = r.pointer_of("z");
  if (!r.has("z")) throw FieldError(code::kMissingField, ptr, "the measured vibration vector z", "absent");
  const json& a = r.array("z", 64);
  if (int(a.size()) != m)
    throw FieldError(code::kOutOfRange, ptr, std::to_string(m) + " entries (" + labels.front() + " .. " + labels.back() + ")",
                     std::to_string(a.size()) + " entries");
  Eigen::VectorXd z(m);
  for (int i = 0; i < m; ++i) z(i) = Reader::check_number(a[i], pointer_index(ptr, i), {});
  if (const json* l = r.raw("labels")) {
    if (*l != json(labels)) throw FieldError(code::kInvalidValue, r.pointer_of("labels"), json(labels).dump(), l->dump());
  }
  for (const char* extra : {"j", "v", "source"}) r.raw(extra);
  r.finish();
  return z;
}

}  // namespace

rig::IdentificationRun read_identification_run(Reader run, const std::vector<int>& harmonics,
                                               const std::vector<std::string>& labels) {
  rig::IdentificationRun r;
  r.u = Eigen::VectorXd::Zero(2 * Eigen::Index(harmonics.size()));
  const std::string hp = run.pointer_of("hhc");
  const json& hh = run.array("hhc", 16);
  for (std::size_t k = 0; k < hh.size(); ++k) {
    Reader h(hh[k], pointer_index(hp, k));
    const int n = Reader::check_integer(h.raw("harmonic") ? *h.raw("harmonic") : json(nullptr), h.pointer_of("harmonic"), {.min = 1});
    int col = -1;
    for (std::size_t q = 0; q < harmonics.size(); ++q)
      if (harmonics[q] == n) col = int(2 * q);
    if (col < 0) throw FieldError(code::kInvalidValue, h.pointer_of("harmonic"), "one of the identified harmonics " + json(harmonics).dump(), std::to_string(n));
    double s, c;
    if (h.has("amplitude_deg")) {
      const auto hi = rotor::harmonic_from_polar(n, h.required_number("amplitude_deg", {.min = 0, .max = 30}) * kRadPerDeg,
                                                 h.number("phase_deg", 0.0, {.min = -3600, .max = 3600}) * kRadPerDeg);
      s = hi.sine_rad, c = hi.cosine_rad;
    } else {
      s = h.number("sine_deg", 0.0, {.min = -30, .max = 30}) * kRadPerDeg;
      c = h.number("cosine_deg", 0.0, {.min = -30, .max = 30}) * kRadPerDeg;
    }
    h.finish();
    r.u(col) = s, r.u(col + 1) = c;
  }
  r.z = read_z(std::move(run), labels);  // finishes the run object
  return r;
}

Eigen::VectorXd read_baseline_z(Reader r, const std::vector<std::string>& labels) { return read_z(std::move(r), labels); }

Eigen::VectorXd read_reference_z(Reader& r, const std::vector<std::string>& labels) {
  const int m = int(labels.size());
  Eigen::VectorXd zref = Eigen::VectorXd::Zero(m);
  if (!r.has("reference_z")) {
    r.raw("reference_z");
    return zref;
  }
  const std::string ptr = r.pointer_of("reference_z");
  const json& a = r.array("reference_z", 64);
  if (int(a.size()) != m) throw FieldError(code::kOutOfRange, ptr, std::to_string(m) + " entries", std::to_string(a.size()));
  for (int i = 0; i < m; ++i) zref(i) = Reader::check_number(a[i], pointer_index(ptr, i), {});
  return zref;
}

IdentificationRequest decode_identification_request(const json& body, const Limits& limits) {
  Reader root(body);
  IdentificationRequest req;
  req.performance = decode_case(root, limits);
  Reader id = root.object("identification");
  req.harmonics = decode_harmonic_list(
      id, "harmonics", {.fallback = {3}, .max_items = 16, .top = limits.max_harmonic, .empty_is_fallback = true});
  const auto labels = rotor::RotorModel(req.performance.rotor_case).vibration_labels();
  if (!id.has("baseline")) throw FieldError(code::kMissingField, id.pointer_of("baseline"), "the baseline run {\"z\": [...]}", "absent");
  req.baseline_z = read_baseline_z(id.object("baseline"), labels);
  {
    const std::string ptr = id.pointer_of("runs");
    const json& a = id.array("runs", 1000);
    for (std::size_t i = 0; i < a.size(); ++i)
      req.runs.push_back(read_identification_run(Reader(a[i], pointer_index(ptr, i)), req.harmonics, labels));
  }
  req.reference_z = read_reference_z(id, labels);
  req.compare_model = id.boolean("compare_model", true);
  id.finish();
  root.finish();
  return req;
}

json run_identification(const json& body, const Limits& limits) {
  return identify(decode_identification_request(body, limits), limits, "/identification/runs");
}

IdentificationResult run_identification(const IdentificationRequest& req, const Limits& limits,
                                        const std::string& runs_pointer) {
  const PerformanceRequest& perf = req.performance;
  const std::vector<int>& harmonics = req.harmonics;
  const rotor::RotorModel model(perf.rotor_case);
  IdentificationResult r;
  r.request = req;
  r.labels = model.vibration_labels();
  const int m = int(r.labels.size());
  const Eigen::VectorXd& z0 = req.baseline_z;
  r.identification = [&] {
    try {
      return rig::identify(z0, req.runs);
    } catch (const std::invalid_argument& e) {
      throw FieldError(code::kInfeasible, runs_pointer, "independent perturbations, at least one per input", e.what());
    }
  }();
  const Eigen::MatrixXd& T = r.identification.T;
  // Single step on the identified matrix: the core's (hhc::single_step_inputs), unweighted, minimum-norm
  // least squares, rank tolerance 1e-10 of the largest singular value.
  const Eigen::VectorXd u = hhc::single_step_inputs(T, z0, req.reference_z, Eigen::VectorXd::Ones(m),
                                                    Eigen::VectorXd::Zero(T.cols()), 1e-10, &r.rank);
  r.predicted_z = z0 + T * u;
  for (std::size_t q = 0; q < harmonics.size(); ++q) r.inputs.push_back({harmonics[q], u(2 * q), u(2 * q + 1)});
  if (req.compare_model) {
    hhc::SensitivityOptions so;
    so.harmonics = harmonics;
    so.scheme = hhc::Scheme::kExact;
    const hhc::RotorResponse response(model, harmonics, {.budget = limits.budget});
    r.model_sensitivity = hhc::compute_sensitivity(response, so);
    std::vector<rotor::HarmonicInput> all = perf.rotor_case.harmonics;
    all.insert(all.end(), r.inputs.begin(), r.inputs.end());
    charge(limits);
    r.model_at_single_step = model.evaluate(all).vibration;
  }
  return r;
}

json encode_identification(const IdentificationResult& r) {
  const int m = int(r.labels.size());
  const rig::Identification& ident = r.identification;
  const Eigen::VectorXd& z0 = r.request.baseline_z;
  const Eigen::VectorXd& zref = r.request.reference_z;
  const std::vector<std::string> columns = hhc::input_labels(r.request.harmonics);  // 3s, 3c, ... (the core's)
  auto per_degree = [&](const Eigen::MatrixXd& T) {
    json rows = json::array();
    for (int i = 0; i < T.rows(); ++i) {
      json row = json::array();
      for (int k = 0; k < T.cols(); ++k) row.push_back(T(i, k) * kRadPerDeg);
      rows.push_back(row);
    }
    return rows;
  };
  json out;
  out["rows"] = r.labels;
  out["columns"] = columns;
  out["matrix"] = per_degree(ident.T);
  out["fit"] = {{"runs", ident.runs}, {"residual_rms", ident.residual_rms},
                {"residual_norm", std::vector<double>(ident.residual_norm.data(), ident.residual_norm.data() + ident.residual_norm.size())},
                {"condition_number", ident.condition_number}};
  json in = json::array();
  for (const auto& h : r.inputs) in.push_back(encode_hhc_input(h));
  const Eigen::VectorXd& zpred = r.predicted_z;
  const double j0 = (z0 - zref).squaredNorm(), jp = (zpred - zref).squaredNorm();
  out["single_step"] = {{"inputs", in},
                        {"predicted_z", std::vector<double>(zpred.data(), zpred.data() + m)},
                        {"baseline_j", j0}, {"predicted_j", jp},
                        {"reduction", {{"j", j0 > 0 ? 1 - jp / j0 : 0.0}, {"v", j0 > 0 ? 1 - std::sqrt(jp / j0) : 0.0}}},
                        {"rank", r.rank}};
  if (r.model_sensitivity) {
    const hhc::SensitivitySummary& s = *r.model_sensitivity;
    const double rel = s.matrix.norm() > 0 ? (ident.T - s.matrix).norm() / s.matrix.norm() : 0.0;
    out["model"] = {{"matrix", per_degree(s.matrix)},
                    {"relative_difference", rel},
                    {"baseline_z", std::vector<double>(s.baseline.z.data(), s.baseline.z.data() + m)},
                    {"at_single_step", encode_vibration(*r.model_at_single_step)}};
  }
  require_finite(out);
  return out;
}

json identify(const IdentificationRequest& req, const Limits& limits, const std::string& runs_pointer) {
  return encode_identification(run_identification(req, limits, runs_pointer));
}

}  // namespace cyclo::api
