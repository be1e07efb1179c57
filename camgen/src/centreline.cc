#include "cyclo/camgen/centreline.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace cyclo::camgen {
namespace {

using rotor::kPi;

double cross(const Vec2& a, const Vec2& b) { return a.x * b.y - a.y * b.x; }
double dot(const Vec2& a, const Vec2& b) { return a.x * b.x + a.y * b.y; }
Vec2 sub(const Vec2& a, const Vec2& b) { return {a.x - b.x, a.y - b.y}; }

double wrap_2pi(double x) {
  double r = std::fmod(x, 2.0 * kPi);
  if (r < 0.0) r += 2.0 * kPi;
  if (r >= 2.0 * kPi) r = 0.0;
  return r;
}

/// Distance of m from the chord through a and b.
double chord_deviation(const Vec2& a, const Vec2& b, const Vec2& m) {
  const Vec2 ab = sub(b, a);
  const double len = std::hypot(ab.x, ab.y);
  if (len == 0.0) return std::hypot(m.x - a.x, m.y - a.y);
  return std::abs(cross(ab, sub(m, a))) / len;
}

/// Sagitta of a circular arc of radius rho over a chord of length c (rho = inf: 0).
double sagitta(double curvature, double chord) {
  const double k = std::abs(curvature);
  if (k == 0.0) return 0.0;
  const double rho = 1.0 / k;
  const double half = 0.5 * chord;
  if (half >= rho) return rho;  // more than a half circle in one chord: certainly too coarse
  return rho - std::sqrt(rho * rho - half * half);
}

/// Curvature of the offset curve P + d N: kappa / (1 - d kappa) (signed, same convention).
double offset_curvature(double kappa, double d) {
  const double den = 1.0 - d * kappa;
  return den == 0.0 ? 1e300 : kappa / den;
}

struct Refiner {
  const rotor::PitchSchedule& s;
  const SamplingOptions& o;
  std::vector<CentrelinePoint>& out;

  bool fine(const CentrelinePoint& a, const CentrelinePoint& m, const CentrelinePoint& b) const {
    const double tol = o.chord_tolerance_m;
    const double offsets[3] = {0.0, o.offset_m, -o.offset_m};
    const int n = o.offset_m > 0.0 ? 3 : 1;
    for (int i = 0; i < n; ++i) {
      const double d = offsets[i];
      const Vec2 pa = offset_point(a, d), pb = offset_point(b, d), pm = offset_point(m, d);
      const double chord = std::hypot(pb.x - pa.x, pb.y - pa.y);
      const double kmax = std::max({std::abs(offset_curvature(a.curvature_per_m, d)),
                                    std::abs(offset_curvature(m.curvature_per_m, d)),
                                    std::abs(offset_curvature(b.curvature_per_m, d))});
      if (sagitta(kmax, chord) > tol) return false;
      if (chord_deviation(pa, pb, pm) > tol) return false;
    }
    return true;
  }

  // Appends a and every sample strictly inside (a, b); b starts the next interval.
  void refine(const CentrelinePoint& a, const CentrelinePoint& b, int depth) {
    const CentrelinePoint m = centreline_point(s, 0.5 * (a.psi_rad + b.psi_rad));
    if (depth >= 40 || static_cast<int>(out.size()) >= o.max_points || fine(a, m, b)) {
      out.push_back(a);
      return;
    }
    refine(a, m, depth + 1);
    refine(m, b, depth + 1);
  }
};

}  // namespace

CentrelinePoint centreline_point(const rotor::PitchSchedule& schedule, double psi) {
  const auto& lk = schedule.linkage();
  const double R = lk.radius_m(), t = lk.pin_offset_m();
  const rotor::PitchState<double> st = schedule(psi);
  const double cp = std::cos(psi), sp = std::sin(psi);
  const double ct = std::cos(st.theta), stt = std::sin(st.theta);
  const Vec2 r{cp, sp}, th{-sp, cp};
  const Vec2 c{ct * th.x + stt * r.x, ct * th.y + stt * r.y};
  const Vec2 n{-stt * th.x + ct * r.x, -stt * th.y + ct * r.y};
  const double w = 1.0 - st.dtheta_dpsi;
  CentrelinePoint out;
  out.psi_rad = psi;
  out.pitch = st;
  out.position_m = {R * r.x - t * c.x, R * r.y - t * c.y};
  out.tangent_m = {R * th.x + t * w * n.x, R * th.y + t * w * n.y};
  out.second_m = {-R * r.x - t * st.d2theta_dpsi2 * n.x + t * w * w * c.x,
                  -R * r.y - t * st.d2theta_dpsi2 * n.y + t * w * w * c.y};
  const double speed = std::hypot(out.tangent_m.x, out.tangent_m.y);
  out.normal = {-out.tangent_m.y / speed, out.tangent_m.x / speed};
  out.chord_normal = n;
  out.curvature_per_m = cross(out.tangent_m, out.second_m) / (speed * speed * speed);
  return out;
}

std::vector<CentrelinePoint> sample_centreline(const rotor::PitchSchedule& schedule, const SamplingOptions& o) {
  std::vector<CentrelinePoint> out;
  const int n0 = std::max(o.initial_segments, 8);
  out.reserve(4 * n0);
  Refiner r{schedule, o, out};
  CentrelinePoint a = centreline_point(schedule, 0.0);
  for (int i = 1; i <= n0; ++i) {
    const CentrelinePoint b = centreline_point(schedule, 2.0 * kPi * i / n0);
    r.refine(a, b, 0);
    a = b;
  }
  return out;
}

RecoveredPitch pitch_from_pin(const rotor::EccentricLinkage& lk, const Vec2& P) {
  const double R = lk.radius_m(), t = lk.pin_offset_m();
  const double rp = std::hypot(P.x, P.y);
  RecoveredPitch out;
  if (!(rp > 0.0)) return out;
  const double k = (rp * rp + R * R - t * t) / (2.0 * R * rp);
  if (!(std::abs(k) <= 1.0)) return out;
  const double psi = std::atan2(P.y, P.x) + std::acos(k);
  const double cp = std::cos(psi), sp = std::sin(psi);
  const Vec2 c{(R * cp - P.x) / t, (R * sp - P.y) / t};
  out.psi_rad = wrap_2pi(psi);
  out.theta_rad = std::atan2(dot(c, {cp, sp}), dot(c, {-sp, cp}));
  out.reachable = true;
  return out;
}

RecoveredSchedule schedule_from_centreline(const rotor::EccentricLinkage& lk, std::span<const Vec2> pts) {
  RecoveredSchedule s;
  std::vector<std::pair<double, double>> v;
  v.reserve(pts.size());
  for (const auto& p : pts) {
    const RecoveredPitch r = pitch_from_pin(lk, p);
    if (!r.reachable) {
      s.complete = false;
      continue;
    }
    v.emplace_back(r.psi_rad, r.theta_rad);
  }
  std::sort(v.begin(), v.end());
  for (const auto& [psi, th] : v) {
    s.psi_rad.push_back(psi);
    s.theta_rad.push_back(th);
  }
  return s;
}

double RecoveredSchedule::operator()(double psi) const {
  const std::size_t n = psi_rad.size();
  if (n == 0) return 0.0;
  if (n == 1) return theta_rad[0];
  psi = wrap_2pi(psi);
  auto it = std::upper_bound(psi_rad.begin(), psi_rad.end(), psi);
  const std::size_t hi = it == psi_rad.end() ? 0 : static_cast<std::size_t>(it - psi_rad.begin());
  const std::size_t lo = hi == 0 ? n - 1 : hi - 1;
  double a = psi_rad[lo], b = psi_rad[hi], x = psi;
  if (b <= a) {  // the interval wraps through 2 pi
    b += 2.0 * kPi;
    if (x < a) x += 2.0 * kPi;
  }
  const double f = b > a ? (x - a) / (b - a) : 0.0;
  return theta_rad[lo] + f * (theta_rad[hi] - theta_rad[lo]);
}

double centreline_length_m(const rotor::PitchSchedule& schedule) {
  // 5-point Gauss-Legendre on 512 panels: the integrand is smooth and periodic.
  static constexpr double x[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                                  0.9061798459386640};
  static constexpr double w[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                                  0.2369268850561891, 0.2369268850561891};
  constexpr int kPanels = 512;
  const double h = 2.0 * kPi / kPanels;
  double sum = 0.0;
  for (int i = 0; i < kPanels; ++i) {
    const double mid = (i + 0.5) * h;
    for (int j = 0; j < 5; ++j) {
      const Vec2 d = centreline_point(schedule, mid + 0.5 * h * x[j]).tangent_m;
      sum += w[j] * 0.5 * h * std::hypot(d.x, d.y);
    }
  }
  return sum;
}

}  // namespace cyclo::camgen
