#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "cyclo/camgen/export.h"
#include "cyclo/camgen/loads.h"

namespace cyclo::camgen {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string f(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

std::string escape(std::string_view s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else o += c;
  }
  return o;
}

/// SVG path data of closed loops in plan coordinates (y flipped by the caller's transform).
std::string loop_path(const Polyline& l) {
  std::string d;
  for (std::size_t i = 0; i < l.points.size(); ++i) {
    d += i == 0 ? 'M' : 'L';
    d += f(l.points[i].x);
    d += ',';
    d += f(l.points[i].y);
    d += ' ';
  }
  return d + "Z ";
}

/// 1, 2 or 5 times a power of ten, at least x.
double nice_ceil(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= x * (1 - 1e-12)) return m * p;
  return 10 * p;
}

double max_abs_departure(const CamGeometry& g) {
  double m = 0.0;
  for (double d : g.departure_mm) m = std::max(m, std::abs(d));
  return m;
}

}  // namespace

std::string preview_svg(const CamGeometry& g, std::string_view caption) {
  const double r = 0.5 * g.outer_diameter_mm, pad = 8.0, cap_h = 16.0;
  const double size = 2 * (r + pad);
  std::string s;
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + f(size * 3) + "\" height=\"" + f((size + cap_h) * 3) +
       "\" viewBox=\"" + f(-r - pad) + " " + f(-r - pad) + " " + f(size) + " " + f(size + cap_h) + "\">\n";
  s += "<title>" + escape(caption) + "</title>\n";
  s += "<rect x=\"" + f(-r - pad) + "\" y=\"" + f(-r - pad) + "\" width=\"" + f(size) + "\" height=\"" +
       f(size + cap_h) + "\" fill=\"white\"/>\n";
  s += "<g transform=\"scale(1,-1)\" stroke-linejoin=\"round\">\n";
  // Plate with bore and holes; the groove pocket darker on top.
  std::string plate = loop_path(g.outline) + loop_path(g.bore);
  for (const auto& h : g.holes) plate += loop_path(h);
  s += "<path d=\"" + plate + "\" fill=\"#d9d4c7\" fill-rule=\"evenodd\" stroke=\"#333\" stroke-width=\"0.3\"/>\n";
  s += "<path d=\"" + loop_path(g.outer_wall) + loop_path(g.inner_wall) +
       "\" fill=\"#8c8470\" fill-rule=\"evenodd\" stroke=\"#222\" stroke-width=\"0.2\"/>\n";
  // Baseline four-bar circle (radius L about E), dashed, and the groove centreline.
  s += "<circle cx=\"" + f(g.eccentric_mm.x) + "\" cy=\"" + f(g.eccentric_mm.y) + "\" r=\"" + f(g.link_length_mm) +
       "\" fill=\"none\" stroke=\"#c0392b\" stroke-width=\"0.35\" stroke-dasharray=\"2.5,1.5\"/>\n";
  s += "<path d=\"" + loop_path(g.centreline) + "\" fill=\"none\" stroke=\"#1f4e9c\" stroke-width=\"0.3\"/>\n";
  // The departure is well under a millimetre: draw it magnified about the baseline circle as well.
  const double dmax = max_abs_departure(g);
  double mag = 0.0;
  if (dmax > 1e-6) {
    mag = nice_ceil(6.0 / dmax) / 2;  // about 3 to 6 mm of drawn departure
    Polyline m;
    for (std::size_t i = 0; i < g.centreline.points.size(); ++i) {
      const Point2& p = g.centreline.points[i];
      const double dx = p.x - g.eccentric_mm.x, dy = p.y - g.eccentric_mm.y, l = std::hypot(dx, dy);
      const double rr = g.link_length_mm + mag * g.departure_mm[i];
      m.points.push_back({g.eccentric_mm.x + rr * dx / l, g.eccentric_mm.y + rr * dy / l});
    }
    s += "<path d=\"" + loop_path(m) + "\" fill=\"none\" stroke=\"#27ae60\" stroke-width=\"0.35\"/>\n";
  }
  // Axes through the rotor centre, the eccentric point, and the psi = 0 datum.
  s += "<line x1=\"" + f(-r) + "\" y1=\"0\" x2=\"" + f(r) + "\" y2=\"0\" stroke=\"#777\" stroke-width=\"0.15\"/>\n";
  s += "<line x1=\"0\" y1=\"" + f(-r) + "\" x2=\"0\" y2=\"" + f(r) + "\" stroke=\"#777\" stroke-width=\"0.15\"/>\n";
  s += "<circle cx=\"" + f(g.eccentric_mm.x) + "\" cy=\"" + f(g.eccentric_mm.y) + "\" r=\"0.8\" fill=\"#c0392b\"/>\n";
  s += "</g>\n";
  // Text (not flipped).
  const double fs = 3.2;
  double y = -r - pad + 4.5;
  auto text = [&](double x, double yy, const std::string& t, const char* colour, const char* anchor = "start") {
    s += "<text x=\"" + f(x) + "\" y=\"" + f(yy) + "\" font-family=\"sans-serif\" font-size=\"" + f(fs) +
         "\" fill=\"" + colour + "\" text-anchor=\"" + anchor + "\">" + escape(t) + "</text>\n";
  };
  text(-r - pad + 2, y, "groove centreline", "#1f4e9c");
  text(-r - pad + 2, y + 4, "baseline circle (L about E), dashed", "#c0392b");
  if (mag > 0) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "radial departure x%g (max %.3f mm)", mag, dmax);
    text(-r - pad + 2, y + 8, buf, "#27ae60");
  }
  text(r + pad - 2, y, "seen from +Z (rotor side)", "#333", "end");
  text(r + pad - 2, y + 4, "X right, Y up, mm", "#333", "end");
  text(r - 1, -2.0, "psi = 0", "#333", "end");
  text(0, r + pad + cap_h * 0.6, std::string(caption), "#000", "middle");
  s += "</svg>\n";
  return s;
}

std::string departure_svg(const CamGeometry& g, std::string_view caption) {
  const double W = 760, H = 380, left = 90, right = 20, top = 40, bottom = 60;
  const double pw = W - left - right, ph = H - top - bottom;
  const double dmax = max_abs_departure(g);
  const double ymax = nice_ceil(std::max(dmax * 1.05, 1e-3));
  auto X = [&](double psi_deg) { return left + pw * psi_deg / 360.0; };
  auto Y = [&](double d) { return top + ph * (0.5 - 0.5 * d / ymax); };
  std::string s;
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + f(W) + "\" height=\"" + f(H) + "\" viewBox=\"0 0 " +
       f(W) + " " + f(H) + "\" font-family=\"sans-serif\">\n";
  s += "<title>" + escape(caption) + "</title>\n";
  s += "<rect width=\"" + f(W) + "\" height=\"" + f(H) + "\" fill=\"white\"/>\n";
  // Grid and ticks.
  for (int k = 0; k <= 8; ++k) {
    const double x = X(45.0 * k);
    s += "<line x1=\"" + f(x) + "\" y1=\"" + f(top) + "\" x2=\"" + f(x) + "\" y2=\"" + f(top + ph) +
         "\" stroke=\"#ddd\" stroke-width=\"1\"/>\n";
    s += "<text x=\"" + f(x) + "\" y=\"" + f(top + ph + 18) + "\" font-size=\"12\" text-anchor=\"middle\">" +
         std::to_string(45 * k) + "</text>\n";
  }
  for (int k = -4; k <= 4; ++k) {
    const double v = ymax * k / 4.0, y = Y(v);
    s += "<line x1=\"" + f(left) + "\" y1=\"" + f(y) + "\" x2=\"" + f(left + pw) + "\" y2=\"" + f(y) + "\" stroke=\"" +
         (k == 0 ? "#888" : "#ddd") + "\" stroke-width=\"1\"/>\n";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    s += "<text x=\"" + f(left - 6) + "\" y=\"" + f(y + 4) + "\" font-size=\"12\" text-anchor=\"end\">" + buf +
         "</text>\n";
  }
  s += "<rect x=\"" + f(left) + "\" y=\"" + f(top) + "\" width=\"" + f(pw) + "\" height=\"" + f(ph) +
       "\" fill=\"none\" stroke=\"#333\"/>\n";
  // The curve (vertices are in increasing azimuth).
  std::string d;
  for (std::size_t i = 0; i < g.departure_mm.size(); ++i) {
    d += i == 0 ? 'M' : 'L';
    d += f(X(g.psi_rad[i] * 180.0 / kPi));
    d += ',';
    d += f(Y(g.departure_mm[i]));
    d += ' ';
  }
  if (!g.departure_mm.empty()) d += "L" + f(X(360.0)) + "," + f(Y(g.departure_mm.front()));
  s += "<path d=\"" + d + "\" fill=\"none\" stroke=\"#1f4e9c\" stroke-width=\"1.6\"/>\n";
  s += "<text x=\"" + f(left + pw / 2) + "\" y=\"" + f(H - 14) +
       "\" font-size=\"13\" text-anchor=\"middle\">rotor azimuth psi (deg)</text>\n";
  s += "<text transform=\"translate(22," + f(top + ph / 2) +
       ") rotate(-90)\" font-size=\"13\" text-anchor=\"middle\">radial departure |P - E| - L (mm)</text>\n";
  char buf[160];
  std::snprintf(buf, sizeof buf, "max |departure| %.4f mm (vertical scale magnified; groove half-width %.2f mm)", dmax,
                g.groove_half_width_mm);
  // Centred on the figure, not the plot area, so a long caption uses the left margin too.
  s += "<text x=\"" + f(W / 2) + "\" y=\"" + f(top - 22) + "\" font-size=\"13\" text-anchor=\"middle\">" +
       escape(caption) + "</text>\n";
  s += "<text x=\"" + f(left + pw / 2) + "\" y=\"" + f(top - 7) + "\" font-size=\"12\" text-anchor=\"middle\" fill=\"#555\">" +
       buf + "</text>\n";
  s += "</svg>\n";
  return s;
}

std::string loads_svg(const CamLoads& loads, std::string_view caption) {
  // Three panels over the revolution: M_pin (N m), the groove force (N, coloured by the wall carrying it) and the
  // Hertz contact pressure (MPa) with the allowable dashed.
  const double W = 760, panel = 190, left = 90, right = 20, top = 50, gap = 34, bottom = 50;
  const double H = top + 3 * panel + 2 * gap + bottom, pw = W - left - right;
  const auto& ps = loads.pin.samples;
  const auto& cs = loads.contact.samples;
  std::string s;
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + f(W) + "\" height=\"" + f(H) + "\" viewBox=\"0 0 " +
       f(W) + " " + f(H) + "\" font-family=\"sans-serif\">\n";
  s += "<title>" + escape(caption) + "</title>\n";
  s += "<rect width=\"" + f(W) + "\" height=\"" + f(H) + "\" fill=\"white\"/>\n";
  s += "<text x=\"" + f(W / 2) + "\" y=\"22\" font-size=\"13\" text-anchor=\"middle\">" + escape(caption) + "</text>\n";
  auto X = [&](double psi_rad) { return left + pw * psi_rad / (2 * kPi); };
  // One panel: values v[j] at psi[j], symmetric or one-sided scale, colour per sample.
  auto draw = [&](int k, const std::string& label, const std::vector<double>& v, bool symmetric,
                  const std::vector<const char*>& colour, std::optional<double> limit) {
    const double y0 = top + k * (panel + gap);
    double vmax = limit.value_or(0.0);
    for (double x : v) vmax = std::max(vmax, std::abs(x));
    vmax = nice_ceil(std::max(vmax * 1.05, 1e-9));
    const double lo = symmetric ? -vmax : 0.0;
    auto Y = [&](double x) { return y0 + panel * (1.0 - (x - lo) / (vmax - lo)); };
    for (int t = 0; t <= 8; ++t) {
      const double x = left + pw * t / 8.0;
      s += "<line x1=\"" + f(x) + "\" y1=\"" + f(y0) + "\" x2=\"" + f(x) + "\" y2=\"" + f(y0 + panel) +
           "\" stroke=\"#ddd\"/>\n";
      if (k == 2)
        s += "<text x=\"" + f(x) + "\" y=\"" + f(y0 + panel + 16) + "\" font-size=\"12\" text-anchor=\"middle\">" +
             std::to_string(45 * t) + "</text>\n";
    }
    for (int t = 0; t <= 4; ++t) {
      const double x = lo + (vmax - lo) * t / 4.0, y = Y(x);
      s += "<line x1=\"" + f(left) + "\" y1=\"" + f(y) + "\" x2=\"" + f(left + pw) + "\" y2=\"" + f(y) + "\" stroke=\"" +
           (x == 0.0 ? "#888" : "#ddd") + "\"/>\n";
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.4g", x);
      s += "<text x=\"" + f(left - 6) + "\" y=\"" + f(y + 4) + "\" font-size=\"11\" text-anchor=\"end\">" + buf + "</text>\n";
    }
    s += "<rect x=\"" + f(left) + "\" y=\"" + f(y0) + "\" width=\"" + f(pw) + "\" height=\"" + f(panel) +
         "\" fill=\"none\" stroke=\"#333\"/>\n";
    for (std::size_t j = 0; j + 1 < v.size(); ++j) {
      s += "<line x1=\"" + f(X(ps[j].psi_rad)) + "\" y1=\"" + f(Y(v[j])) + "\" x2=\"" + f(X(ps[j + 1].psi_rad)) +
           "\" y2=\"" + f(Y(v[j + 1])) + "\" stroke=\"" + colour[j] + "\" stroke-width=\"1.6\"/>\n";
    }
    if (limit) {
      s += "<line x1=\"" + f(left) + "\" y1=\"" + f(Y(*limit)) + "\" x2=\"" + f(left + pw) + "\" y2=\"" + f(Y(*limit)) +
           "\" stroke=\"#c0392b\" stroke-width=\"1.2\" stroke-dasharray=\"6,4\"/>\n";
    }
    for (const rotor::WallChange& w : loads.pin.wall_changes) {
      s += "<line x1=\"" + f(X(w.psi_rad)) + "\" y1=\"" + f(y0) + "\" x2=\"" + f(X(w.psi_rad)) + "\" y2=\"" +
           f(y0 + panel) + "\" stroke=\"#e67e22\" stroke-width=\"1\" stroke-dasharray=\"3,3\"/>\n";
    }
    s += "<text transform=\"translate(24," + f(y0 + panel / 2) + ") rotate(-90)\" font-size=\"12\" text-anchor=\"middle\">" +
         escape(label) + "</text>\n";
  };
  std::vector<double> m, force, pressure;
  std::vector<const char*> plain, by_wall;
  for (std::size_t j = 0; j < ps.size(); ++j) {
    m.push_back(ps[j].m_pin_n_m);
    force.push_back(ps[j].contact_force_magnitude_n);
    pressure.push_back(j < cs.size() ? cs[j].contact.max_pressure_pa * 1e-6 : 0.0);
    plain.push_back("#1f4e9c");
    by_wall.push_back(ps[j].wall == rotor::GrooveWall::kOuter ? "#1f4e9c" : ps[j].wall == rotor::GrooveWall::kInner ? "#27ae60" : "#999");
  }
  // The allowable is the contact_pressure check's limit.
  std::optional<double> allowable;
  for (const Check& c : loads.contact.checks)
    if (c.name == "contact_pressure") allowable = c.limit;
  draw(0, "M_pin (N m)", m, true, plain, std::nullopt);
  draw(1, "groove force (N)", force, false, by_wall, std::nullopt);
  draw(2, "contact pressure (MPa)", pressure, false, by_wall, allowable);
  const double yl = top + 3 * panel + 2 * gap + 36;
  s += "<text x=\"" + f(left) + "\" y=\"" + f(yl) + "\" font-size=\"12\">rotor azimuth psi (deg); " +
       "blue: outer wall, green: inner wall, orange dashed: wall change, red dashed: allowable</text>\n";
  s += "</svg>\n";
  return s;
}

}  // namespace cyclo::camgen
