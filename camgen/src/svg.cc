#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "cyclo/camgen/export.h"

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

}  // namespace cyclo::camgen
