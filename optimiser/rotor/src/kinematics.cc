#include "cyclo/rotor/kinematics.h"

#include <algorithm>
#include <cstdio>
#include <limits>

#include "taylor2.h"
#include "format.h"

namespace cyclo::rotor {
namespace {

using detail::fmt;

double wrap_positive(double x, double period) {
  double r = std::fmod(x, period);
  if (r < 0.0) r += period;
  if (r >= period) r = 0.0;
  return r;
}

}  // namespace

HarmonicInput harmonic_from_polar(int n, double amplitude_rad, double phase_rad) {
  // theta_ns = A cos(n phi), theta_nc = A sin(n phi)  =>  theta_n = A sin(n (psi + phi))
  return {n, amplitude_rad * std::cos(n * phase_rad), amplitude_rad * std::sin(n * phase_rad)};
}

HarmonicPolar harmonic_to_polar(const HarmonicInput& h) {
  const double a = std::hypot(h.sine_rad, h.cosine_rad);
  if (a == 0.0) return {0.0, 0.0};
  const double n = h.harmonic;
  return {a, wrap_positive(std::atan2(h.cosine_rad, h.sine_rad) / n, 2.0 * kPi / n)};
}

EccentricLinkage::EccentricLinkage(double radius_m, double pin_offset_m)
    : R_(radius_m), t_(pin_offset_m), L_(std::hypot(radius_m, pin_offset_m)) {
  if (!(R_ > 0.0) || !(t_ > 0.0)) {
    throw std::invalid_argument(fmt("linkage needs radius > 0 and pin offset > 0 (got R = %g m, t = %g m)", R_, t_));
  }
}

Vec2 EccentricLinkage::eccentric_point(double e, double rotation_rad) const {
  const double ang = 1.5 * kPi - epsilon_rad() + rotation_rad;
  return {e * std::cos(ang), e * std::sin(ang)};
}

Vec2 EccentricLinkage::pivot(double psi) const { return {R_ * std::cos(psi), R_ * std::sin(psi)}; }

Vec2 EccentricLinkage::pin(double psi, double theta) const {
  // c = cos(theta) t_hat + sin(theta) r_hat; P = p - t c
  const double cp = std::cos(psi), sp = std::sin(psi);
  const double cx = std::cos(theta) * -sp + std::sin(theta) * cp;
  const double cy = std::cos(theta) * cp + std::sin(theta) * sp;
  return {R_ * cp - t_ * cx, R_ * sp - t_ * cy};
}

PitchState<double> EccentricLinkage::pitch(double psi, const Vec2& E) const {
  using detail::Taylor2;
  const double cp = std::cos(psi), sp = std::sin(psi);
  // E.r_hat and E.t_hat with their azimuth derivatives: d(er) = et, d(et) = -er.
  const double er = E.x * cp + E.y * sp;
  const double et = -E.x * sp + E.y * cp;
  const Taylor2 u{-et, er, et};        // D.t_hat
  const Taylor2 v{R_ - er, -et, er};   // D.r_hat
  const Taylor2 rho2 = u * u + v * v;
  const Taylor2 rho = sqrt(rho2);
  const Taylor2 k = (1.0 / (2.0 * t_)) * ((rho2 + (t_ * t_ - L_ * L_)) / rho);  // K / rho
  if (!(std::abs(k.f) < 1.0)) {
    throw GeometryError(
        fmt("pitch linkage cannot reach at azimuth %.3f deg: eccentricity %.4f mm exceeds the toggle limit "
            "%.4f mm",
            psi * kDegPerRad, std::hypot(E.x, E.y) * 1e3, max_eccentricity_m() * 1e3),
        0.0, max_eccentricity_m());
  }
  const Taylor2 theta = atan2(v, u) - acos(k);
  return {theta.f, theta.d1, theta.d2};
}

double EccentricLinkage::pitch_closed_form(double psi, double e) const {
  const double eps = epsilon_rad();
  const double a = std::sqrt(e * e + R_ * R_ + 2.0 * e * R_ * std::sin(psi + eps));
  return 0.5 * kPi - std::acos((a * a - L_ * L_ + t_ * t_) / (2.0 * a * t_)) - std::asin(e / a * std::cos(psi + eps));
}

PitchSchedule::PitchSchedule(const EccentricLinkage& linkage, double eccentricity_m, double rotation_rad,
                             std::vector<HarmonicInput> harmonics)
    : linkage_(linkage),
      e_(eccentricity_m),
      delta_(rotation_rad),
      E_(linkage.eccentric_point(eccentricity_m, rotation_rad)),
      harmonics_(std::move(harmonics)) {
  if (!(e_ >= 0.0) || !(e_ < linkage_.max_eccentricity_m())) {
    throw GeometryError(fmt("eccentricity %.4f mm is outside the linkage's reachable range [0, %.4f) mm "
                            "(toggle at e_max = t + R - L)",
                            e_ * 1e3, linkage_.max_eccentricity_m() * 1e3),
                        0.0, linkage_.max_eccentricity_m());
  }
  for (const auto& h : harmonics_) {
    if (h.harmonic < 1) throw std::invalid_argument(fmt("harmonic number must be >= 1 (got %g)", h.harmonic));
  }
}

PitchState<double> PitchSchedule::operator()(double psi) const {
  return add_harmonics<double>(baseline(psi), psi, harmonics_);
}

std::pair<Extremum, Extremum> PitchSchedule::extrema() const {
  // One coarse scan for both, then Newton on dtheta/dpsi = 0 from each best sample (analytic second
  // derivative). 720 samples resolve harmonics up to n = 64 with 11 samples per period.
  constexpr int kScan = 720;
  const double h = 2.0 * kPi / kScan;
  double best[2] = {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  double best_psi[2] = {0.0, 0.0};
  for (int i = 0; i < kScan; ++i) {
    const double psi = h * i;
    const double v = (*this)(psi).theta;
    if (v > best[0]) best[0] = v, best_psi[0] = psi;
    if (-v > best[1]) best[1] = -v, best_psi[1] = psi;
  }
  Extremum out[2];
  for (int k = 0; k < 2; ++k) {
    const double sign = k == 0 ? 1.0 : -1.0;
    double psi = best_psi[k];
    for (int it = 0; it < 50; ++it) {
      const auto s = (*this)(psi);
      if (s.d2theta_dpsi2 == 0.0) break;
      const double step = std::clamp(-s.dtheta_dpsi / s.d2theta_dpsi2, -h, h);  // stay in the sampled basin
      psi += step;
      if (std::abs(step) < 1e-13) break;
    }
    if (sign * (*this)(psi).theta < best[k]) psi = best_psi[k];  // Newton wandered: keep the sample
    out[k] = {(*this)(psi).theta, wrap_positive(psi, 2.0 * kPi)};
  }
  return {out[0], out[1]};
}

Extremum PitchSchedule::peak() const { return extrema().first; }
Extremum PitchSchedule::trough() const { return extrema().second; }

double EccentricLinkage::peak_for_eccentricity(double e) const {
  return PitchSchedule(*this, e, 0.0).peak().value_rad;
}

double EccentricLinkage::max_peak_rad() const {
  // The peak grows monotonically towards the toggle; stay a hair inside it.
  return peak_for_eccentricity(max_eccentricity_m() * (1.0 - 1e-9));
}

double EccentricLinkage::eccentricity_for_peak(double theta0) const {
  const double top = max_peak_rad();
  if (!(theta0 > 0.0) || !(theta0 <= top)) {
    throw GeometryError(fmt("no eccentricity gives a peak pitch of %.3f deg: this linkage reaches peaks in "
                            "(0, %.3f] deg (R = %.1f mm)",
                            theta0 * kDegPerRad, top * kDegPerRad, R_ * 1e3),
                        0.0, top);
  }
  double lo = 0.0, hi = max_eccentricity_m() * (1.0 - 1e-9);
  // Bisection with a secant guess (Illinois variant): monotone, bracketed.
  double flo = -theta0, fhi = peak_for_eccentricity(hi) - theta0;
  int side = 0;
  for (int it = 0; it < 200 && (hi - lo) > 1e-15; ++it) {
    double m = (lo * fhi - hi * flo) / (fhi - flo);
    if (!(m > lo && m < hi)) m = 0.5 * (lo + hi);
    const double fm = peak_for_eccentricity(m) - theta0;
    if (std::abs(fm) < 1e-14) return m;
    if ((fm < 0.0) == (flo < 0.0)) {
      lo = m, flo = fm;
      if (side == -1) fhi *= 0.5;
      side = -1;
    } else {
      hi = m, fhi = fm;
      if (side == +1) flo *= 0.5;
      side = +1;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace cyclo::rotor
