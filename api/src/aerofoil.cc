#include "cyclo/api/aerofoil.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "cyclo/rotor/aerofoil_io.h"

namespace cyclo::api {
namespace {

std::string where_of(const rotor::AerofoilError& e) {
  return e.line() > 0 ? "line " + std::to_string(e.line()) : "the table";
}

// One JSON table: {"reynolds", "alpha_deg": [], "cl": [], "cd": [], "cm"?: []}; a 0..180 deg table is mirrored
// as the text readers mirror one. Row errors point at /tables/i/alpha_deg/j (the readers' line is the row).
rotor::AerofoilPolar decode_json_table(Reader t, const std::string& name) {
  rotor::AerofoilPolar p;
  p.reynolds = t.required_number("reynolds", {.min = 1, .max = 1e9});
  const auto column = [&](const char* member, bool required) {
    std::vector<double> v;
    if (!t.has(member)) {
      if (required) throw FieldError(code::kMissingField, t.pointer_of(member), "an array of numbers", "absent");
      return v;
    }
    const json& a = t.array(member, 100000);
    for (std::size_t i = 0; i < a.size(); ++i) v.push_back(Reader::check_number(a[i], pointer_index(t.pointer_of(member), i), {}));
    return v;
  };
  p.alpha_deg = column("alpha_deg", true);
  p.cl = column("cl", true);
  p.cd = column("cd", true);
  p.cm = column("cm", false);
  t.finish();
  p.has_cm = !p.cm.empty();
  for (const char* m : {"cl", "cd", "cm"}) {
    const auto& v = std::string(m) == "cl" ? p.cl : std::string(m) == "cd" ? p.cd : p.cm;
    if (std::string(m) == "cm" && !p.has_cm) continue;
    if (v.size() != p.alpha_deg.size())
      throw FieldError(code::kInvalidValue, t.pointer_of(m), "one value per angle (" + std::to_string(p.alpha_deg.size()) + ")",
                       std::to_string(v.size()) + " values");
  }
  if (!p.has_cm) p.cm.assign(p.alpha_deg.size(), 0.0);
  for (std::size_t i = 0; i < p.alpha_deg.size(); ++i) p.row_line.push_back(static_cast<int>(i) + 1);
  if (rotor::is_half_polar(p)) p = rotor::mirror_half_polar(p, name);
  return p;
}

}  // namespace

bool valid_aerofoil_name(const std::string& name) {
  if (name.empty() || name.size() > 64 || !std::isalnum(static_cast<unsigned char>(name[0]))) return false;
  for (char ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '.' && ch != '_' && ch != '-') return false;
  return true;
}

AerofoilDefinition decode_aerofoil_definition(const json& body) {
  Reader root(body);
  AerofoilDefinition d;
  const json* name = root.raw("name");
  if (!name) throw FieldError(code::kMissingField, "/name", "a name (1-64 of A-Z a-z 0-9 . _ -)", "absent");
  if (!name->is_string() || !valid_aerofoil_name(name->get<std::string>()))
    throw FieldError(code::kInvalidValue, "/name", "a name (1-64 of A-Z a-z 0-9 . _ -, starting with a letter or digit)", brief(*name, 64));
  d.name = name->get<std::string>();
  d.description = root.string("description", "");
  if (d.description.size() > 2000)
    throw FieldError(code::kInvalidValue, "/description", "at most 2000 bytes", std::to_string(d.description.size()) + " bytes");
  const std::string format = root.string("format", "csv", {"csv", "aerodyn", "json"});
  rotor::Aerofoil foil;
  if (format == "json") {
    const json& tables = root.array("tables", 64);
    if (tables.empty()) throw FieldError(code::kMissingField, "/tables", "at least one table {reynolds, alpha_deg, cl, cd, cm?}", "none");
    foil.name = d.name;
    for (std::size_t i = 0; i < tables.size(); ++i) {
      const std::string ptr = pointer_index("/tables", i);
      rotor::AerofoilPolar p = decode_json_table(Reader(tables[i], ptr), d.name);
      try {
        rotor::validate_aerofoil(rotor::Aerofoil{d.name, "", 0.0, {p}});
      } catch (const rotor::AerofoilError& e) {
        const std::string at = e.line() > 0 ? pointer_index(ptr + "/alpha_deg", static_cast<std::size_t>(e.line() - 1)) : ptr;
        const std::string row = e.line() > 0 ? "row " + std::to_string(e.line() - 1) : "the table";
        throw FieldError(code::kInvalidValue, at, "a valid aerofoil table", row + ": " + e.message(),
                         "bad aerofoil table " + std::to_string(i) + " at " + row + ": " + e.message());
      }
      foil.polars.push_back(std::move(p));
    }
    std::sort(foil.polars.begin(), foil.polars.end(), [](const auto& a, const auto& b) { return a.reynolds < b.reynolds; });
    for (std::size_t i = 1; i < foil.polars.size(); ++i)
      if (foil.polars[i].reynolds == foil.polars[i - 1].reynolds)
        throw FieldError(code::kInvalidValue, "/tables", "tables at different Reynolds numbers",
                         "two tables at Re " + format_number(foil.polars[i].reynolds));
  } else {
    const json* text = root.raw("text");
    if (!text) throw FieldError(code::kMissingField, "/text", "the table as a string (" + format + ")", "absent");
    if (!text->is_string()) throw FieldError(code::kWrongType, "/text", "a string", brief(*text, 80));
    const double reynolds = format == "csv" ? root.required_number("reynolds", {.min = 1, .max = 1e9}) : 0.0;
    try {
      const std::string& t = text->get_ref<const std::string&>();
      foil = format == "csv" ? rotor::parse_csv(t, d.name, reynolds) : rotor::parse_aerodyn(t, d.name);
    } catch (const rotor::AerofoilError& e) {
      throw FieldError(code::kInvalidValue, "/text", "a valid " + format + " aerofoil table", where_of(e) + ": " + e.message(),
                       "bad aerofoil table at " + where_of(e) + ": " + e.message());
    }
  }
  root.finish();
  if (foil.description.empty()) foil.description = d.description;
  try {
    rotor::validate_aerofoil(foil);
    d.aerodyn = rotor::write_aerodyn(foil);
    d.summary = encode_aerofoil(stored_aerofoil(d.aerodyn, d.name));
  } catch (const rotor::AerofoilError& e) {
    throw FieldError(code::kInvalidValue, format == "json" ? "/tables" : "/text", "a valid aerofoil table",
                     where_of(e) + ": " + e.message(), "bad aerofoil table at " + where_of(e) + ": " + e.message());
  }
  return d;
}

json encode_aerofoil(const rotor::Aerofoil& a) {
  json tables = json::array();
  for (const auto& p : a.polars) {
    const rotor::PolarProperties q = rotor::polar_properties(p);
    tables.push_back({{"reynolds", p.reynolds},
                      {"rows", p.alpha_deg.size()},
                      {"alpha_min_deg", p.alpha_deg.front()},
                      {"alpha_max_deg", p.alpha_deg.back()},
                      {"has_cm", p.has_cm},
                      {"zero_lift_angle_deg", q.zero_lift_angle_deg},
                      {"lift_slope_per_rad", q.lift_slope_per_rad},
                      {"cl_max", q.cl_max},
                      {"alpha_cl_max_deg", q.alpha_cl_max_deg},
                      {"cl_min", q.cl_min},
                      {"alpha_cl_min_deg", q.alpha_cl_min_deg},
                      {"cd_min", q.cd_min},
                      {"alpha_cd_min_deg", q.alpha_cd_min_deg}});
  }
  return {{"relative_thickness", a.relative_thickness}, {"tables", tables}};
}

rotor::Aerofoil stored_aerofoil(const std::string& aerodyn, const std::string& name) {
  return rotor::parse_aerodyn(aerodyn, name);
}

rotor::Aerofoil resolve_aerofoil_name(const json& value, const std::string& pointer, const StoredAerofoils& stored) {
  const std::string name = value.get<std::string>();
  if (!stored)
    throw FieldError(code::kInvalidValue, pointer,
                     "an inline table {format, text, reynolds?} (stored aerofoils are named in the service only)", value.dump());
  if (!valid_aerofoil_name(name))
    throw FieldError(code::kInvalidValue, pointer, "the name of a stored aerofoil (1-64 of A-Z a-z 0-9 . _ -)", brief(value, 64));
  const std::optional<std::string> text = stored(name);
  if (!text)
    throw FieldError(code::kInvalidValue, pointer, "the name of a stored aerofoil (GET /v1/aerofoils lists them)",
                     value.dump() + " (no aerofoil of that name)");
  return stored_aerofoil(*text, name);
}

namespace {

std::string num(double v, const char* f = "%.4g") {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

// Round limits of a range, on a step of 1, 2 or 5 x 10^k giving about 4 intervals.
void nice_range(double lo, double hi, double* a, double* b, double* step) {
  if (!(hi > lo)) {
    lo -= 0.5;
    hi += 0.5;
  }
  const double raw = (hi - lo) / 4.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / mag;
  *step = (r <= 1 ? 1 : r <= 2 ? 2 : r <= 5 ? 5 : 10) * mag;
  *a = std::floor(lo / *step) * *step;
  *b = std::ceil(hi / *step) * *step;
}

}  // namespace

std::string polar_svg(const rotor::Aerofoil& a) {
  static const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  const double width = 720, panel_h = 200, left = 70, right = 20, top = 40, gap = 50;
  const double plot_w = width - left - right;
  const double height = top + 3 * panel_h + 2 * gap + 60 + 22.0 * ((a.polars.size() + 3) / 4);
  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(width) + "\" height=\"" + num(height) +
                  "\" viewBox=\"0 0 " + num(width) + " " + num(height) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  s += "<title>" + xml_escape("Aerofoil " + a.name + ": C_L, C_D and C_M against the angle of attack") + "</title>\n";
  s += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s += "<text x=\"" + num(left) + "\" y=\"22\" font-size=\"14\">" + xml_escape("Aerofoil " + a.name) + "</text>\n";
  struct Panel {
    const char* label;
    int which;
  };
  const Panel panels[] = {{"C_L (-)", 0}, {"C_D (-)", 1}, {"C_M, quarter chord, nose up (-)", 2}};
  const auto column = [](const rotor::AerofoilPolar& p, int which) -> const std::vector<double>& {
    return which == 0 ? p.cl : which == 1 ? p.cd : p.cm;
  };
  for (int k = 0; k < 3; ++k) {
    const double y0 = top + k * (panel_h + gap);
    double lo = 1e300, hi = -1e300;
    for (const auto& p : a.polars)
      for (double v : column(p, panels[k].which)) lo = std::min(lo, v), hi = std::max(hi, v);
    double ya, yb, ystep;
    nice_range(lo, hi, &ya, &yb, &ystep);
    const auto X = [&](double alpha) { return left + (alpha + 180.0) / 360.0 * plot_w; };
    const auto Y = [&](double v) { return y0 + panel_h - (v - ya) / (yb - ya) * panel_h; };
    s += "<g class=\"panel\" data-quantity=\"" + std::string(k == 0 ? "cl" : k == 1 ? "cd" : "cm") + "\">\n";
    s += "<rect x=\"" + num(left) + "\" y=\"" + num(y0) + "\" width=\"" + num(plot_w) + "\" height=\"" + num(panel_h) +
         "\" fill=\"none\" stroke=\"#444\"/>\n";
    for (double x = -180; x <= 180; x += 45) {
      s += "<line x1=\"" + num(X(x)) + "\" y1=\"" + num(y0) + "\" x2=\"" + num(X(x)) + "\" y2=\"" + num(y0 + panel_h) +
           "\" stroke=\"#ddd\"/>\n";
      s += "<text x=\"" + num(X(x)) + "\" y=\"" + num(y0 + panel_h + 15) + "\" text-anchor=\"middle\">" + num(x, "%.0f") + "</text>\n";
    }
    for (double v = ya; v <= yb + 1e-9 * ystep; v += ystep) {
      s += "<line x1=\"" + num(left) + "\" y1=\"" + num(Y(v)) + "\" x2=\"" + num(left + plot_w) + "\" y2=\"" + num(Y(v)) +
           "\" stroke=\"#ddd\"/>\n";
      s += "<text x=\"" + num(left - 6) + "\" y=\"" + num(Y(v) + 4) + "\" text-anchor=\"end\">" + num(std::abs(v) < 1e-12 * ystep ? 0.0 : v, "%g") + "</text>\n";
    }
    s += "<text class=\"axis-label\" transform=\"translate(" + num(18) + " " + num(y0 + panel_h / 2) +
         ") rotate(-90)\" text-anchor=\"middle\">" + xml_escape(panels[k].label) + "</text>\n";
    s += "<text class=\"axis-label\" x=\"" + num(left + plot_w / 2) + "\" y=\"" + num(y0 + panel_h + 32) +
         "\" text-anchor=\"middle\">angle of attack alpha (deg)</text>\n";
    for (std::size_t i = 0; i < a.polars.size(); ++i) {
      const auto& p = a.polars[i];
      if (k == 2 && !p.has_cm) continue;
      const auto& v = column(p, panels[k].which);
      std::string pts;
      for (std::size_t j = 0; j < p.alpha_deg.size(); ++j) pts += (j ? " " : "") + num(X(p.alpha_deg[j]), "%.2f") + "," + num(Y(v[j]), "%.2f");
      s += "<polyline class=\"curve\" data-reynolds=\"" + num(p.reynolds, "%.0f") + "\" fill=\"none\" stroke=\"" +
           kColours[i % 8] + "\" stroke-width=\"1.5\" points=\"" + pts + "\"/>\n";
    }
    s += "</g>\n";
  }
  const double ly = top + 3 * panel_h + 2 * gap + 30;
  for (std::size_t i = 0; i < a.polars.size(); ++i) {
    const double x = left + (i % 4) * 160.0, y = ly + 22.0 * (i / 4);
    s += "<line x1=\"" + num(x) + "\" y1=\"" + num(y) + "\" x2=\"" + num(x + 24) + "\" y2=\"" + num(y) + "\" stroke=\"" +
         kColours[i % 8] + "\" stroke-width=\"2\"/>\n";
    s += "<text class=\"legend\" x=\"" + num(x + 30) + "\" y=\"" + num(y + 4) + "\">Re = " + num(a.polars[i].reynolds, "%.0f") +
         (a.polars[i].has_cm ? "" : " (no C_M)") + "</text>\n";
  }
  s += "</svg>\n";
  return s;
}

}  // namespace cyclo::api
