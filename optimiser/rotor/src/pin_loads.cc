#include "cyclo/rotor/pin_loads.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include "format.h"

namespace cyclo::rotor {
namespace {

using detail::fmt;

double cross(const Vec2& a, const Vec2& b) { return a.x * b.y - a.y * b.x; }
double dot(const Vec2& a, const Vec2& b) { return a.x * b.x + a.y * b.y; }

}  // namespace

const char* to_string(GrooveWall w) {
  switch (w) {
    case GrooveWall::kInner: return "inner";
    case GrooveWall::kOuter: return "outer";
    case GrooveWall::kNone: break;
  }
  return "none";
}

bool PinFrame::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) { if (why) *why = m; return false; };
  if (!(std::isfinite(radius_m) && radius_m > 0.0)) return fail(fmt("radius must be > 0 m (got %g)", radius_m));
  if (!(std::isfinite(pin_offset_m) && pin_offset_m > 0.0 && pin_offset_m < radius_m))
    return fail(fmt("pin offset must lie in (0, R = %g) m (got %g)", radius_m, pin_offset_m));
  if (!(std::isfinite(omega_rad_s) && omega_rad_s > 0.0)) return fail(fmt("omega must be > 0 rad/s (got %g)", omega_rad_s));
  if (blade_count < 1) return fail(fmt("blade count must be >= 1 (got %g)", blade_count));
  return true;
}

bool PinLoadOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(friction_coefficient) && friction_coefficient >= 0.0)) {
    if (why) *why = fmt("friction_coefficient must be a finite number >= 0 (got %g)", friction_coefficient);
    return false;
  }
  return true;
}

PinKinematics pin_kinematics(const PinFrame& f, double psi, const PitchSample<double>& s) {
  const double w = f.omega_rad_s, R = f.radius_m, t = f.pin_offset_m;
  const double cp = std::cos(psi), sp = std::sin(psi);
  const double st = s.sin_theta, ct = s.cos_theta;
  PinKinematics k;
  k.chord = {ct * -sp + st * cp, ct * cp + st * sp};
  k.chord_normal = {-st * -sp + ct * cp, -st * cp + ct * sp};
  const Vec2& c = k.chord;
  const Vec2& n = k.chord_normal;
  const double rel = s.dtheta_rad_s - w;
  k.position_m = {R * cp - t * c.x, R * sp - t * c.y};
  k.velocity_m_s = {-w * R * sp - t * rel * n.x, w * R * cp - t * rel * n.y};
  k.acceleration_m_s2 = {-R * w * w * cp - t * (s.d2theta_rad_s2 * n.x - rel * rel * c.x),
                         -R * w * w * sp - t * (s.d2theta_rad_s2 * n.y - rel * rel * c.y)};
  k.speed_m_s = std::hypot(k.velocity_m_s.x, k.velocity_m_s.y);
  if (k.speed_m_s > 0.0) {
    k.inward_normal = {-k.velocity_m_s.y / k.speed_m_s, k.velocity_m_s.x / k.speed_m_s};
    k.curvature_per_m = cross(k.velocity_m_s, k.acceleration_m_s2) / std::pow(k.speed_m_s, 3);
  }
  return k;
}

std::vector<PitchSample<double>> pitch_samples(const PitchSchedule& schedule, double w, std::span<const double> psi) {
  std::vector<PitchSample<double>> out;
  out.reserve(psi.size());
  for (double p : psi) {
    const PitchState<double> s = schedule(p);
    out.push_back({std::sin(s.theta), std::cos(s.theta), s.dtheta_dpsi * w, s.d2theta_dpsi2 * w * w});
  }
  return out;
}

PinLoads pin_loads(const PinFrame& f, const PinLoadInput& in, const PinLoadOptions& o) {
  std::string why;
  if (!f.IsValid(&why)) throw std::invalid_argument("pin loads: " + why);
  if (!o.IsValid(&why)) throw std::invalid_argument("pin loads: " + why);
  const std::size_t n = in.psi_rad.size();
  if (n < 3) throw std::invalid_argument(fmt("pin loads: need at least 3 samples (got %g)", double(n)));
  auto check = [&](std::span<const double> s, const char* name, bool optional) {
    if (s.size() == n || (optional && s.empty())) return;
    throw std::invalid_argument(std::string("pin loads: ") + name + fmt(" has %g samples, psi has %g", double(s.size()), double(n)));
  };
  if (in.pitch.size() != n) throw std::invalid_argument(fmt("pin loads: pitch has %g samples, psi has %g", double(in.pitch.size()), double(n)));
  check(in.m_pin_inertial_n_m, "m_pin_inertial", false);
  check(in.m_pin_aero_n_m, "m_pin_aero", true);
  check(in.aero_fx_n, "aero_fx", true);
  check(in.aero_fy_n, "aero_fy", true);
  check(in.inertial_fx_n, "inertial_fx", true);
  check(in.inertial_fy_n, "inertial_fy", true);
  if (in.aero_fx_n.size() != in.aero_fy_n.size() || in.inertial_fx_n.size() != in.inertial_fy_n.size()) {
    throw std::invalid_argument("pin loads: give both force components or neither");
  }
  auto at = [](std::span<const double> s, std::size_t j) { return s.empty() ? 0.0 : s[j]; };

  const double t = f.pin_offset_m, mu = o.friction_coefficient;
  PinLoads out;
  out.samples.resize(n);
  double n_max = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    PinLoadSample& s = out.samples[j];
    s.psi_rad = in.psi_rad[j];
    s.pin = pin_kinematics(f, s.psi_rad, in.pitch[j]);
    s.m_pin_inertial_n_m = in.m_pin_inertial_n_m[j];
    s.m_pin_aero_n_m = at(in.m_pin_aero_n_m, j);
    s.m_pin_n_m = s.m_pin_inertial_n_m + s.m_pin_aero_n_m;
    const PinKinematics& k = s.pin;
    const Vec2 tangent{k.velocity_m_s.x / k.speed_m_s, k.velocity_m_s.y / k.speed_m_s};
    const double a = cross(k.chord, k.inward_normal);  // c . v_P / |v_P|
    const double b = cross(k.chord, tangent);
    s.pressure_angle_rad = std::acos(std::min(1.0, std::abs(dot(k.inward_normal, k.chord_normal))));
    // The branch consistent with the sign of N; frictionless both coincide.
    double normal = 0.0;
    if (s.m_pin_n_m != 0.0) {
      const double pos = s.m_pin_n_m / (t * (a - mu * b));
      const double neg = s.m_pin_n_m / (t * (a + mu * b));
      const bool pos_ok = std::isfinite(pos) && pos >= 0.0;
      const bool neg_ok = std::isfinite(neg) && neg <= 0.0;
      if (pos_ok != neg_ok) {
        normal = pos_ok ? pos : neg;
      } else {
        s.self_locking = true;
        ++out.self_locking_samples;
        normal = s.m_pin_n_m / (t * a);  // the frictionless value, for display only
      }
    }
    s.normal_force_n = normal;
    s.friction_force_n = mu * std::abs(normal);
    s.contact_force_n = {normal * k.inward_normal.x - s.friction_force_n * tangent.x,
                         normal * k.inward_normal.y - s.friction_force_n * tangent.y};
    s.contact_force_magnitude_n = std::hypot(s.contact_force_n.x, s.contact_force_n.y);
    s.pivot_force_n = {at(in.aero_fx_n, j) + at(in.inertial_fx_n, j) + s.contact_force_n.x,
                       at(in.aero_fy_n, j) + at(in.inertial_fy_n, j) + s.contact_force_n.y};
    s.pivot_force_magnitude_n = std::hypot(s.pivot_force_n.x, s.pivot_force_n.y);
    s.friction_power_w = s.friction_force_n * k.speed_m_s;
    s.pitch_power_w = s.m_pin_n_m * in.pitch[j].dtheta_rad_s;
    n_max = std::max(n_max, std::abs(normal));
  }
  // Walls: a normal force at round-off of the largest carries no wall.
  const double zero = 1e-12 * n_max;
  double friction = 0.0, pitch = 0.0;
  for (PinLoadSample& s : out.samples) {
    if (std::abs(s.normal_force_n) > zero) s.wall = s.normal_force_n > 0.0 ? GrooveWall::kOuter : GrooveWall::kInner;
    friction += s.friction_power_w;
    pitch += s.pitch_power_w;
    auto peak = [&](LoadPeak* p, double v) {
      if (std::abs(v) > p->value) p->value = std::abs(v), p->psi_rad = s.psi_rad;
    };
    peak(&out.peak_m_pin, s.m_pin_n_m);
    peak(&out.peak_contact_force, s.contact_force_magnitude_n);
    peak(&out.peak_pivot_force, s.pivot_force_magnitude_n);
  }
  out.mean_friction_power_w = f.blade_count * friction / double(n);
  out.mean_pitch_power_w = f.blade_count * pitch / double(n);
  // Wall changes around the closed revolution: between consecutive loaded samples on different walls.
  std::size_t first = n;
  for (std::size_t j = 0; j < n; ++j) {
    if (out.samples[j].wall != GrooveWall::kNone) { first = j; break; }
  }
  if (first < n) {
    const double period = 2.0 * kPi;
    std::size_t prev = first;
    for (std::size_t step = 1; step <= n; ++step) {
      const std::size_t j = (first + step) % n;
      const PinLoadSample& s = out.samples[j];
      if (s.wall == GrooveWall::kNone) continue;
      const PinLoadSample& p = out.samples[prev];
      if (s.wall != p.wall) {
        double psi0 = p.psi_rad, psi1 = s.psi_rad;
        if (psi1 <= psi0) psi1 += period;  // across the end of the revolution
        const double frac = p.normal_force_n / (p.normal_force_n - s.normal_force_n);
        double psi = psi0 + frac * (psi1 - psi0);
        psi = std::fmod(psi, period);
        if (psi < 0.0) psi += period;
        out.wall_changes.push_back({psi, p.wall, s.wall});
      }
      prev = j;
    }
    std::sort(out.wall_changes.begin(), out.wall_changes.end(),
              [](const WallChange& a, const WallChange& b) { return a.psi_rad < b.psi_rad; });
  }
  return out;
}

}  // namespace cyclo::rotor
