#include "cyclo/api/cam.h"
#include "cyclo/api/issues.h"

#include <openssl/evp.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <map>

#include "cyclo/camgen/export.h"

// A cam request may carry an "optimisation" member; the optimum it finds is what gets cut.
#include "cyclo/api/hhc.h"

namespace cyclo::api {
namespace {

using rotor::kDegPerRad;
using rotor::kRadPerDeg;
using rotor::kPi;


std::string fmt(const char* f, double a = 0, double b = 0, double c = 0, double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

std::string utc_now_rfc3339() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json optional_number(const std::optional<double>& v) { return v ? finite_or_null(*v) : json(nullptr); }

// Pin and groove loads (MODEL 11.4): the bearing's ring width, the wall's allowable contact pressure, the bearing's
// rating (checked when given) and the pin-groove friction coefficient.
void decode_cam_loads(Reader& cam, camgen::CamLoadOptions& l) {
  l.bearing_width_mm = cam.number("bearing_width_mm", l.bearing_width_mm, {.min = 0, .max = 100, .min_exclusive = true});
  l.allowable_contact_pressure_mpa = cam.number("allowable_contact_pressure_mpa", l.allowable_contact_pressure_mpa,
                                                {.min = 0, .max = 10000, .min_exclusive = true});
  if (auto v = cam.optional_number("bearing_load_rating_n", {.min = 0, .max = 1e7, .min_exclusive = true})) l.bearing_load_rating_n = *v;
  l.friction_coefficient = cam.number("friction_coefficient", l.friction_coefficient, {.min = 0, .max = 1});
}

json material(const camgen::ElasticMaterial& m) {
  return {{"name", m.name}, {"youngs_modulus_pa", m.youngs_modulus_pa}, {"poisson_ratio", m.poisson_ratio}};
}

json encode_cam_loads(const camgen::CamLoads& l, const camgen::CamLoadOptions& o, const rotor::RotorGeometry& g) {
  json psi = json::array(), m_pin = json::array(), m_in = json::array(), m_aero = json::array(), force = json::array(),
       wall = json::array(), pivot = json::array(), pressure = json::array();
  for (std::size_t j = 0; j < l.pin.samples.size(); ++j) {
    const auto& s = l.pin.samples[j];
    psi.push_back(s.psi_rad * kDegPerRad);
    m_pin.push_back(s.m_pin_n_m), m_in.push_back(s.m_pin_inertial_n_m), m_aero.push_back(s.m_pin_aero_n_m);
    force.push_back(s.contact_force_magnitude_n);
    wall.push_back(rotor::to_string(s.wall));
    pivot.push_back(s.pivot_force_magnitude_n);
    pressure.push_back(j < l.contact.samples.size() ? l.contact.samples[j].contact.max_pressure_pa * 1e-6 : 0.0);
  }
  json changes = json::array();
  for (const auto& w : l.pin.wall_changes)
    changes.push_back({{"azimuth_deg", w.psi_rad * kDegPerRad}, {"from", rotor::to_string(w.from)}, {"to", rotor::to_string(w.to)}});
  const auto& pk = l.contact.peak;
  return {{"blade", {{"blade_mass_kg", g.blade_mass_kg}, {"cg_behind_pitch_axis_m", g.cg_behind_pitch_axis_m},
                     {"pitch_inertia_kg_m2", g.pitch_inertia_kg_m2}}},
          {"options", {{"bearing_width_mm", o.bearing_width_mm},
                       {"allowable_contact_pressure_mpa", o.allowable_contact_pressure_mpa},
                       {"bearing_load_rating_n", optional_number(o.bearing_load_rating_n)},
                       {"friction_coefficient", o.friction_coefficient},
                       {"wall", material(camgen::pa12_sls())},
                       {"ring", material(camgen::bearing_steel())}}},
          {"peak", {{"m_pin_n_m", l.pin.peak_m_pin.value}, {"m_pin_azimuth_deg", l.pin.peak_m_pin.psi_rad * kDegPerRad},
                    {"contact_force_n", l.pin.peak_contact_force.value},
                    {"contact_force_azimuth_deg", l.pin.peak_contact_force.psi_rad * kDegPerRad},
                    {"pivot_force_n", l.pin.peak_pivot_force.value},
                    {"pivot_force_azimuth_deg", l.pin.peak_pivot_force.psi_rad * kDegPerRad},
                    {"contact_pressure_mpa", pk.contact.max_pressure_pa * 1e-6},
                    {"contact_pressure_azimuth_deg", pk.psi_rad * kDegPerRad},
                    {"contact_pressure_wall", rotor::to_string(pk.wall)},
                    {"bearing_load_n", l.contact.max_bearing_load_n},
                    {"bearing_load_azimuth_deg", l.contact.max_bearing_load_psi_rad * kDegPerRad}}},
          {"wall_changes", changes},
          {"mean_absorbed_power_w", l.mean_absorbed_power_w},
          {"mean_pitch_power_w", l.pin.mean_pitch_power_w},
          {"per_azimuth", {{"azimuth_deg", psi}, {"m_pin_n_m", m_pin}, {"m_pin_inertial_n_m", m_in},
                           {"m_pin_aero_n_m", m_aero}, {"contact_force_n", force}, {"wall", wall},
                           {"pivot_force_n", pivot}, {"contact_pressure_mpa", pressure}}}};
}

void decode_cam(Reader cam, camgen::CamOptions& o, bool* draft, camgen::CamLoadOptions* loads) {
  // The contract's upper limits here; positive sizes, the groove within the plate, the bore within the outer
  // diameter and the chord-tolerance and pressure-angle ranges are CamOptions::validate's.
  o.bearing_od_mm = cam.number("bearing_od_mm", o.bearing_od_mm, {.max = 100});
  o.clearance_mm = cam.number("clearance_mm", o.clearance_mm, {.max = 5});
  o.groove_depth_mm = cam.number("groove_depth_mm", o.groove_depth_mm, {.max = 200});
  o.plate_thickness_mm = cam.number("plate_thickness_mm", o.plate_thickness_mm, {.max = 200});
  if (auto v = cam.optional_number("outer_diameter_mm", {.max = 5000})) o.outer_diameter_mm = *v;
  if (auto v = cam.optional_number("bore_diameter_mm", {.max = 5000})) o.bore_diameter_mm = *v;
  if (auto b = cam.optional_object("bolts")) {
    o.bolts.count = b->integer("count", o.bolts.count, {.min = 0, .max = 64});
    o.bolts.diameter_mm = b->number("diameter_mm", o.bolts.diameter_mm, {.min = 0, .max = 100, .min_exclusive = true});
    if (auto v = b->optional_number("pitch_circle_mm", {.max = 5000})) {
      o.bolts.pitch_circle_mm = *v;
    }
    b->finish();
  }
  o.min_wall_mm = cam.number("min_wall_mm", o.min_wall_mm, {.max = 100});
  o.chord_tolerance_mm = cam.number("chord_tolerance_mm", o.chord_tolerance_mm);
  o.pressure_angle_limit_deg = cam.number("pressure_angle_limit_deg", o.pressure_angle_limit_deg);
  o.pressure_angle_warning_deg = std::min(o.pressure_angle_warning_deg, o.pressure_angle_limit_deg);
  *draft = cam.boolean("draft", false);
  decode_cam_loads(cam, *loads);
  cam.finish();
  require_valid(o.validate(), cam.pointer());
}

json encode_options(const camgen::CamOptions& o, bool draft) {
  return {{"bearing_od_mm", o.bearing_od_mm},
          {"clearance_mm", o.clearance_mm},
          {"groove_depth_mm", o.groove_depth_mm},
          {"plate_thickness_mm", o.plate_thickness_mm},
          {"outer_diameter_mm", optional_number(o.outer_diameter_mm)},
          {"bore_diameter_mm", optional_number(o.bore_diameter_mm)},
          {"bolts", {{"count", o.bolts.count}, {"diameter_mm", o.bolts.diameter_mm},
                     {"pitch_circle_mm", optional_number(o.bolts.pitch_circle_mm)}}},
          {"min_wall_mm", o.min_wall_mm},
          {"chord_tolerance_mm", o.chord_tolerance_mm},
          {"pressure_angle_limit_deg", o.pressure_angle_limit_deg},
          {"pressure_angle_warning_deg", o.pressure_angle_warning_deg},
          {"notch_width_mm", o.notch_width_mm},
          {"notch_depth_mm", o.notch_depth_mm},
          {"draft", draft}};
}

json encode_geometry(const camgen::CamResult& r) {
  const auto& g = r.geometry;
  double dmax = 0.0;
  for (double d : g.departure_mm) dmax = std::max(dmax, std::abs(d));
  const auto& m = r.mesh_report;
  return {{"outer_diameter_mm", g.outer_diameter_mm},
          {"bore_diameter_mm", g.bore_diameter_mm},
          {"groove_width_mm", 2.0 * g.groove_half_width_mm},
          {"groove_depth_mm", g.groove_depth_mm},
          {"plate_thickness_mm", g.plate_thickness_mm},
          {"bolts", {{"count", g.bolt_count}, {"diameter_mm", g.bolt_diameter_mm},
                     {"pitch_circle_mm", g.bolt_pitch_circle_mm}}},
          {"notch", {{"width_mm", g.notch_width_mm}, {"depth_mm", g.notch_depth_mm}, {"azimuth_deg", 0.0}}},
          {"baseline_circle", {{"centre_x_mm", g.eccentric_mm.x}, {"centre_y_mm", g.eccentric_mm.y},
                               {"radius_mm", g.link_length_mm}}},
          {"centreline_length_mm", g.centreline_length_mm},
          {"centreline_points", g.centreline.points.size()},
          {"max_departure_mm", dmax},
          {"chord_tolerance_mm", g.chord_tolerance_mm},
          {"frame", "XY of MODEL.md 1 seen from +Z; grooved face at z = plate thickness, rotor on its +Z side; "
                    "index notch on +X (psi = 0)"},
          {"mesh", {{"triangles", m.triangle_count}, {"vertices", m.vertex_count}, {"two_manifold", m.two_manifold},
                    {"closed", m.closed}, {"outward_oriented", m.outward_oriented},
                    {"self_intersecting", m.self_intersecting}, {"volume_mm3", m.volume_mm3},
                    {"analytic_volume_mm3", m.analytic_volume_mm3}, {"message", m.message}}}};
}

std::vector<std::string> text_lines(const CamRequest& req, const camgen::CamResult& r) {
  const auto& c = req.performance.rotor_case;
  const auto& f = r.figures;
  std::vector<std::string> t;
  t.push_back("cyclo face cam (mm; seen from +Z, rotor side; notch = psi 0)");
  t.push_back(fmt("rotor R = %.2f mm, pin offset t = %.2f mm, link L = %.3f mm, %.0f blades", c.rotor.radius_m * 1e3,
                  c.rotor.pin_offset_m() * 1e3, c.rotor.link_length_m() * 1e3, double(c.rotor.blade_count)));
  t.push_back(fmt("eccentricity %.4f mm, rotation %.3f deg, nominal amplitude %.3f deg", c.eccentricity_m * 1e3,
                  c.eccentric_rotation_rad * kDegPerRad, req.performance.nominal_amplitude_deg));
  for (const auto& h : c.harmonics) {
    const auto p = rotor::harmonic_to_polar(h);
    t.push_back(fmt("HHC %.0f/rev: amplitude %.4f deg, phase %.3f deg", double(h.harmonic), p.amplitude_rad * kDegPerRad,
                    p.phase_rad * kDegPerRad) +
                fmt(" (sine %.4f, cosine %.4f deg)", h.sine_rad * kDegPerRad, h.cosine_rad * kDegPerRad));
  }
  if (c.harmonics.empty()) t.push_back("no HHC input (baseline four-bar circle)");
  t.push_back(fmt("pitch peak %+.3f deg at psi %.2f, trough %+.3f deg at psi %.2f", f.peak_deg, f.peak_azimuth_deg,
                  f.trough_deg, f.trough_azimuth_deg));
  t.push_back(fmt("bearing OD %.2f, clearance %.2f, groove width %.2f, depth %.2f", req.cam.bearing_od_mm,
                  req.cam.clearance_mm, 2 * r.geometry.groove_half_width_mm, r.geometry.groove_depth_mm));
  t.push_back(fmt("plate OD %.1f, bore %.1f, thickness %.1f, max pressure angle %.2f deg", r.geometry.outer_diameter_mm,
                  r.geometry.bore_diameter_mm, r.geometry.plate_thickness_mm, f.max_pressure_angle_deg));
  if (req.draft && !r.passed()) t.push_back("DRAFT: fails manufacturability checks");
  return t;
}

std::string caption(const CamRequest& req, const camgen::CamResult& r) {
  const auto& c = req.performance.rotor_case;
  std::string s = fmt("e = %.3f mm (peak %+.2f deg)", c.eccentricity_m * 1e3, r.figures.peak_deg);
  for (const auto& h : c.harmonics) {
    const auto p = rotor::harmonic_to_polar(h);
    s += fmt(", %.0f/rev %.2f deg @ %.1f deg", double(h.harmonic), p.amplitude_rad * kDegPerRad, p.phase_rad * kDegPerRad);
  }
  if (c.harmonics.empty()) s += ", no HHC";
  return s;
}

}  // namespace

CamCheckFailed::CamCheckFailed(std::string got, std::string detail, json r)
    : FieldError(code::kInfeasible, "/cam", "a cam that passes every manufacturability check (or \"draft\": true)",
                 std::move(got), std::move(detail)),
      report(std::move(r)) {}

CamRequest decode_cam_request(const json& body, const Limits& limits) {
  Reader root(body);
  CamRequest req;
  req.performance = decode_case(root, limits);
  decode_cam(root.object("cam"), req.cam, &req.draft, &req.loads);
  root.finish();
  return req;
}

json encode_cam_checks(const std::vector<camgen::Check>& checks) {
  json a = json::array();
  for (const auto& c : checks) {
    a.push_back({{"name", c.name},
                 {"value", finite_or_null(c.value)},
                 {"limit", optional_number(c.limit)},
                 {"margin", c.limit ? finite_or_null(c.margin) : json(nullptr)},
                 {"unit", c.unit},
                 {"passed", c.passed},
                 {"severity", camgen::to_string(c.severity)},
                 {"where", c.where},
                 {"azimuth_deg", optional_number(c.azimuth_deg)},
                 {"advice", c.advice}});
  }
  return a;
}

namespace {

// The 3MF package's deflated XML: 13.8 bytes per triangle for the default cam (4 976 triangles, 68 613 bytes) and
// 14.7 for the 3/Rev cam at 0.001 mm (16 144 triangles, 237 175 bytes); 15 errs high.
constexpr long kThreeMfBytesPerTriangle = 15;

// Vertices of camgen's polygon for a circle of radius r at chord tolerance tol (its step 2 acos(1 - tol/r)).
long circle_vertices(double r_mm, double tol_mm) {
  if (!(r_mm > tol_mm)) return 8;
  return static_cast<long>(std::ceil(kPi / std::acos(1.0 - tol_mm / r_mm)));
}

void check_cam_size(long triangles, std::size_t bytes, const CamRequest& req, const Limits& limits, bool estimated) {
  if (triangles <= limits.max_cam_triangles && bytes <= limits.max_cam_bytes) return;
  const std::string size = std::string(estimated ? "about " : "") + std::to_string(triangles) + " triangles, " +
                           format_number(static_cast<double>(bytes) / (1 << 20)) + " MiB of files";
  throw FieldError(code::kOutputTooLarge, "/cam/chord_tolerance_mm",
                   "a cam of at most " + std::to_string(limits.max_cam_triangles) + " triangles and " +
                       format_number(static_cast<double>(limits.max_cam_bytes) / (1 << 20)) + " MiB of files",
                   size + " at a chord tolerance of " + format_number(req.cam.chord_tolerance_mm) + " mm",
                   "this cam would be " + size + " at a chord tolerance of " + format_number(req.cam.chord_tolerance_mm) +
                       " mm; the limit is " + std::to_string(limits.max_cam_triangles) + " triangles and " +
                       format_number(static_cast<double>(limits.max_cam_bytes) / (1 << 20)) +
                       " MiB: raise chord_tolerance_mm (a print resolves about 0.05 mm) or make the plate smaller");
}

}  // namespace

CamSizeEstimate estimate_cam_size(const CamRequest& req) {
  const auto& c = req.performance.rotor_case;
  const camgen::CamOptions& o = req.cam;
  const rotor::EccentricLinkage linkage(c.rotor);
  const double tol = o.chord_tolerance_mm;
  const double link = linkage.link_length_m() * 1e3;
  const rotor::Vec2 ecc = linkage.eccentric_point(c.eccentricity_m, c.eccentric_rotation_rad);
  const double e = std::hypot(ecc.x, ecc.y) * 1e3;
  const double w = 0.5 * o.bearing_od_mm + o.clearance_mm;
  const double land = std::max(o.min_wall_mm, 0.5 * o.bolts.diameter_mm);
  const double r_out = link + e + w, r_in = std::max(0.5, link - e - w - o.min_wall_mm);
  const double ro = o.outer_diameter_mm ? 0.5 * *o.outer_diameter_mm
                                        : r_out + o.min_wall_mm + o.notch_depth_mm + (o.bolts.count > 0 ? 2 * land + o.bolts.diameter_mm : 0);
  const double rb = o.bore_diameter_mm ? 0.5 * *o.bore_diameter_mm : r_in;
  const long groove = 2 * static_cast<long>(std::ceil(kPi * std::sqrt(link / (2.0 * tol))));
  CamSizeEstimate s;
  s.vertices = circle_vertices(ro, tol) + circle_vertices(rb, tol) +
               static_cast<long>(o.bolts.count) * circle_vertices(0.5 * o.bolts.diameter_mm, tol) + 2 * groove;
  s.triangles = 4 * s.vertices;
  s.bytes = static_cast<std::size_t>(84 + (50 + kThreeMfBytesPerTriangle) * s.triangles + 80 * s.vertices);
  return s;
}

std::string request_sha256(const json& body) {
  // api::json keeps members in the order given; nlohmann::json (std::map) sorts them: the canonical text.
  const std::string text = nlohmann::json::parse(json_text(body)).dump();
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  if (EVP_Digest(text.data(), text.size(), digest, &n, EVP_sha256(), nullptr) != 1 || n != 32)
    throw std::runtime_error("SHA-256 of the request failed (OpenSSL EVP_Digest)");
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < n; ++i) {
    hex.push_back(kHex[digest[i] >> 4]);
    hex.push_back(kHex[digest[i] & 15]);
  }
  return hex;
}

namespace {

// Checks one label or notes member: a string of valid UTF-8, at most max_chars code points, no control
// characters but newline and tab (C0, DEL and C1 refused: a label is shown in a list, notes in a text box).
std::string check_label_text(const json& v, const std::string& pointer, std::size_t max_chars) {
  const std::string expected = "text of at most " + std::to_string(max_chars) +
                               " characters, without control characters other than newline and tab";
  if (!v.is_string()) throw FieldError(code::kWrongType, pointer, "a string: " + expected, brief(v));
  const std::string& s = v.get_ref<const std::string&>();
  std::size_t chars = 0;
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    const std::size_t len = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : (b >> 3) == 0x1E ? 4 : 0;
    std::uint32_t cp = len == 1 ? b : len == 2 ? (b & 0x1F) : len == 3 ? (b & 0x0F) : (b & 0x07);
    bool ok = len != 0 && i + len <= s.size();
    for (std::size_t k = 1; ok && k < len; ++k) {
      const auto c = static_cast<unsigned char>(s[i + k]);
      ok = (c >> 6) == 0x2;
      cp = (cp << 6) | (c & 0x3F);
    }
    static constexpr std::uint32_t kMinOfLength[] = {0, 0, 0x80, 0x800, 0x10000};
    if (ok) ok = cp >= kMinOfLength[len] && cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF);
    if (!ok) throw FieldError(code::kInvalidValue, pointer, expected, "bytes that are not UTF-8 at byte " + std::to_string(i));
    if ((cp < 0x20 && cp != '\n' && cp != '\t') || (cp >= 0x7F && cp <= 0x9F)) {
      char buf[16];
      std::snprintf(buf, sizeof buf, "U+%04X", static_cast<unsigned>(cp));
      throw FieldError(code::kInvalidValue, pointer, expected,
                       "the control character " + std::string(buf) + " at character " + std::to_string(chars + 1));
    }
    ++chars;
    i += len;
  }
  if (chars > max_chars) {
    throw FieldError(code::kInvalidValue, pointer, expected, std::to_string(chars) + " characters");
  }
  return s;
}

std::optional<std::string> label_member(const json& body, const char* member, std::size_t max_chars, bool null_clears) {
  const auto it = body.find(member);
  if (it == body.end()) return std::nullopt;
  if (it->is_null() && null_clears) return std::string();
  return check_label_text(*it, pointer_child("", member), max_chars);
}

}  // namespace

CamLabel take_cam_label(json& body) {
  CamLabel out;
  if (!body.is_object()) return out;  // decode_cam_request says what a request must be
  out.label = label_member(body, "label", kMaxCamLabelChars, false);
  out.notes = label_member(body, "notes", kMaxCamNotesChars, false);
  body.erase("label");
  body.erase("notes");
  return out;
}

CamLabel decode_cam_label_edit(const json& body) {
  if (!body.is_object()) throw FieldError(code::kWrongType, "", "an object with \"label\" and/or \"notes\"", brief(body));
  for (const auto& [k, v] : body.items()) {
    if (k != "label" && k != "notes")
      throw FieldError(code::kUnknownField, pointer_child("", k), "only \"label\" and \"notes\" (a cam's files never change)", brief(v));
  }
  CamLabel out;
  out.label = label_member(body, "label", kMaxCamLabelChars, true);
  out.notes = label_member(body, "notes", kMaxCamNotesChars, true);
  if (!out.label && !out.notes) throw FieldError(code::kMissingField, "/label", "\"label\" and/or \"notes\"", "absent");
  return out;
}

CamArtifacts run_cam(const json& body, const Limits& limits, const CamStamp& stamp) {
  // An optimisation request: run it, then cut its optimised inputs as the request's "hhc".
  json cut = body;
  json optimisation;
  if (body.is_object() && body.contains("optimisation")) {
    json opt_request = body;
    opt_request.erase("cam");
    optimisation = run_optimisation(opt_request, limits);
    // The optimiser adds its inputs on top of the request's own "hhc" (which stays in its baseline), so
    // the schedule to cut is their sum, harmonic by harmonic.
    json base = opt_request;
    base.erase("optimisation");
    std::map<int, std::pair<double, double>> sum_deg;
    for (const auto& h : decode_performance_request(base, limits).rotor_case.harmonics) {
      sum_deg[h.harmonic].first += h.sine_rad * kDegPerRad;
      sum_deg[h.harmonic].second += h.cosine_rad * kDegPerRad;
    }
    for (const auto& in : optimisation.at("inputs")) {
      auto& acc = sum_deg[in.at("harmonic").get<int>()];
      acc.first += in.at("sine_deg").get<double>();
      acc.second += in.at("cosine_deg").get<double>();
    }
    json hhc = json::array();
    for (const auto& [n, sc] : sum_deg) hhc.push_back({{"harmonic", n}, {"sine_deg", sc.first}, {"cosine_deg", sc.second}});
    cut.erase("optimisation");
    cut["hhc"] = hhc;
  }
  const CamRequest req = decode_cam_request(cut, limits);
  {
    const CamSizeEstimate est = estimate_cam_size(req);
    check_cam_size(est.triangles, est.bytes, req, limits, true);
  }
  const auto& c = req.performance.rotor_case;
  const rotor::EccentricLinkage linkage(c.rotor);
  const rotor::PitchSchedule schedule(linkage, c.eccentricity_m, c.eccentric_rotation_rad, c.harmonics);
  camgen::CamResult cam = camgen::generate_cam(schedule, req.cam, c.rpm);
  // The pin and groove loads (MODEL 11.4) need the model's revolution of blade 1: evaluated before the checks.
  rotor::PerformanceCase with_history = c;
  with_history.model.time_history = true;
  const rotor::RotorModel model(with_history);
  charge(limits);
  const rotor::PerformanceResult perf = model.evaluate();
  const auto& hist = perf.history;
  const camgen::CamLoads loads = camgen::cam_loads(
      schedule, c.rotor, c.rpm, {hist.psi_rad, hist.blade_moment_n_m, hist.blade_fx_n, hist.blade_fy_n}, req.cam, req.loads);
  for (const camgen::Check& k : loads.contact.checks) cam.checks.push_back(k);

  json failed = json::array();
  std::string failed_text;
  for (const camgen::Check* f : cam.failures()) {
    failed.push_back(f->name);
    failed_text += (failed_text.empty() ? "" : ", ") + f->name;
  }
  const json checks = encode_cam_checks(cam.checks);
  if (!cam.passed() && !req.draft) {
    std::string detail = "the cam fails " + failed_text + ":";
    for (const camgen::Check* f : cam.failures()) detail += " " + f->name + " " + format_number(f->value) + " " + f->unit +
                                                             " (limit " + format_number(f->limit.value_or(0)) + "): " + f->advice + ";";
    detail += " set \"cam\": {\"draft\": true} to cut it anyway";
    throw CamCheckFailed("failed checks: " + failed_text, detail,
                         {{"passed", false}, {"failed", failed}, {"checks", checks}});
  }


  CamArtifacts out;
  json& m = out.manifest;
  m["format"] = "cyclo-cam/1";
  m["units"] = {{"length", "mm"}, {"angle", "deg"}, {"rate", "deg/s"}};
  m["passed"] = cam.passed();
  m["draft"] = req.draft;
  m["failed"] = failed;
  m["inputs"] = {{"request", body},
                 {"resolved", {{"rotor", {{"radius_m", c.rotor.radius_m},
                                          {"pin_offset_m", c.rotor.pin_offset_m()},
                                          {"link_length_m", c.rotor.link_length_m()},
                                          {"blade_count", c.rotor.blade_count}}},
                               {"rpm", c.rpm},
                               {"cam", encode_options(req.cam, req.draft)}}}};
  if (!optimisation.is_null()) {
    m["optimisation"] = {{"method", optimisation.value("method", json())},
                         {"status", optimisation.value("status", json())},
                         {"message", optimisation.value("message", json())},
                         {"inputs", optimisation.value("inputs", json())},
                         {"reduction", optimisation.value("reduction", json())}};
  }
  m["pitch"] = encode_pitch(perf, c, req.performance.nominal_amplitude_deg, c.harmonics);
  const auto& f = cam.figures;
  m["kinematics"] = {{"max_pitch_rate_deg_per_deg", f.max_rate_deg_per_deg},
                     {"max_pitch_rate_azimuth_deg", f.max_rate_azimuth_deg},
                     {"max_pitch_rate_deg_s", f.max_rate_deg_s},
                     {"max_pressure_angle_deg", f.max_pressure_angle_deg},
                     {"max_pressure_angle_azimuth_deg", f.max_pressure_angle_azimuth_deg},
                     {"pin_load_factor", f.pin_load_factor},
                     {"min_radius_of_curvature_mm", f.min_radius_of_curvature_mm},
                     {"min_radius_of_curvature_azimuth_deg", f.min_radius_azimuth_deg}};
  m["checks"] = checks;
  m["geometry"] = encode_geometry(cam);
  m["performance"] = {{"mean", encode_mean(perf)},
                      {"vibration", encode_vibration(perf.vibration)},
                      {"converged", perf.inflow.converged},
                      {"inflow_iterations", perf.inflow.iterations}};
  m["loads"] = encode_cam_loads(loads, req.loads, c.rotor);
  m["files"] = {{"stl", "cam.stl"}, {"dxf", "cam.dxf"}, {"svg", "preview.svg"}, {"departure_svg", "departure.svg"},
                {"loads_svg", "loads.svg"}, {"manifest", "manifest.json"}};
  require_finite(m);  // before anything is written: a cam is never stored with a manifest of nulls

  const std::string cap = caption(req, cam);
  out.stl = camgen::stl_binary(cam.mesh, "cyclo cam, mm: " + cap);
  out.dxf = camgen::dxf_r2000(cam.geometry, text_lines(req, cam));
  out.svg = camgen::preview_svg(cam.geometry, cap);
  out.departure_svg = camgen::departure_svg(cam.geometry, "Groove departure from the baseline circle: " + cap);
  out.loads_svg = camgen::loads_svg(loads, "Pitch-pin and groove loads over the revolution: " + cap);
  camgen::ThreeMfInfo info;
  info.name = "cyclo face cam: " + cap;
  info.request_id = stamp.request_id;
  info.request_sha256 = request_sha256(body);
  info.part_number = stamp.request_id.empty() ? "sha256:" + info.request_sha256.substr(0, 16) : stamp.request_id;
  info.created_at = stamp.created_at.empty() ? utc_now_rfc3339() : stamp.created_at;
  info.description = "cyclo face cam, SLS PA12 (mm; seen from +Z, rotor side; notch = psi 0)";
  if (req.draft && !cam.passed()) info.description += "\nDRAFT: fails manufacturability checks: " + failed_text;
  if (!cam.mesh.triangles.empty()) out.threemf = camgen::threemf(cam.mesh, info);  // a draft whose outlines cross has none
  check_cam_size(static_cast<long>(cam.mesh.triangles.size()),
                 out.stl.size() + out.dxf.size() + out.svg.size() + out.departure_svg.size() + out.threemf.size(), req,
                 limits, false);
  if (!out.threemf.empty()) m["files"]["3mf"] = "cam.3mf";
  return out;
}

namespace {

// caption() from a manifest's "pitch" (its eccentricity, peak and resolved inputs): the same text.
std::string caption_of_manifest(const json& pitch) {
  std::string s = fmt("e = %.3f mm (peak %+.2f deg)", pitch.at("eccentricity_mm").get<double>(), pitch.at("peak_deg").get<double>());
  const json& hhc = pitch.at("hhc");
  for (const auto& h : hhc)
    s += fmt(", %.0f/rev %.2f deg @ %.1f deg", h.at("harmonic").get<double>(), h.at("amplitude_deg").get<double>(),
             h.at("phase_deg").get<double>());
  if (hhc.empty()) s += ", no HHC";
  return s;
}

rotor::GrooveWall wall_of(const std::string& name) {
  for (rotor::GrooveWall w : {rotor::GrooveWall::kNone, rotor::GrooveWall::kInner, rotor::GrooveWall::kOuter})
    if (name == rotor::to_string(w)) return w;
  throw std::invalid_argument("a manifest's loads name an unknown groove wall: " + name);
}

}  // namespace

std::optional<std::string> loads_svg_from_manifest(const json& manifest) {
  if (!manifest.is_object() || !manifest.contains("loads") || !manifest.contains("pitch")) return std::nullopt;
  const json& l = manifest.at("loads");
  const json& a = l.at("per_azimuth");
  // What camgen::loads_svg draws, as encode_cam_loads wrote it (degrees back to radians, MPa back to Pa).
  camgen::CamLoads loads;
  const std::size_t n = a.at("azimuth_deg").size();
  for (std::size_t j = 0; j < n; ++j) {
    rotor::PinLoadSample p;
    p.psi_rad = a.at("azimuth_deg")[j].get<double>() * kRadPerDeg;
    p.m_pin_n_m = a.at("m_pin_n_m")[j].get<double>();
    p.contact_force_magnitude_n = a.at("contact_force_n")[j].get<double>();
    p.wall = wall_of(a.at("wall")[j].get<std::string>());
    loads.pin.samples.push_back(p);
    camgen::GrooveContactSample c;
    c.psi_rad = p.psi_rad;
    c.wall = p.wall;
    c.contact.max_pressure_pa = a.at("contact_pressure_mpa")[j].get<double>() * 1e6;
    loads.contact.samples.push_back(c);
  }
  for (const auto& w : l.at("wall_changes"))
    loads.pin.wall_changes.push_back({w.at("azimuth_deg").get<double>() * kRadPerDeg, wall_of(w.at("from").get<std::string>()),
                                      wall_of(w.at("to").get<std::string>())});
  camgen::Check allowable;
  allowable.name = "contact_pressure";
  allowable.limit = l.at("options").at("allowable_contact_pressure_mpa").get<double>();
  loads.contact.checks.push_back(allowable);
  return camgen::loads_svg(loads, "Pitch-pin and groove loads over the revolution: " + caption_of_manifest(manifest.at("pitch")));
}

CamArtifacts run_cam_preview(const json& body, const Limits& limits) {
  json draft = body;
  if (draft.is_object()) {
    json& cam = draft["cam"];
    if (cam.is_null()) cam = json::object();
    if (cam.is_object()) cam["draft"] = true;
  }
  return run_cam(draft, limits);
}

}  // namespace cyclo::api
