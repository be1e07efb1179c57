#include "cyclo/rotor/inertial_loads.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include "format.h"

namespace cyclo::rotor {
namespace {

using detail::fmt;

}  // namespace

bool RotorFrame::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) { if (why) *why = m; return false; };
  if (!(std::isfinite(omega_rad_s) && omega_rad_s > 0.0)) return fail(fmt("omega must be > 0 rad/s (got %g)", omega_rad_s));
  if (!(std::isfinite(radius_m) && radius_m > 0.0)) return fail(fmt("radius must be > 0 m (got %g)", radius_m));
  if (blade_count < 1) return fail(fmt("blade count must be >= 1 (got %g)", blade_count));
  return true;
}

namespace {

// The per-unit loads at an azimuth given by its cosine and sine.
template <typename T>
InertialUnitSample<T> unit_sample(const RotorFrame& f, double cp, double sp, const PitchSample<T>& s) {
  const double w = f.omega_rad_s, R = f.radius_m;
  const T& st = s.sin_theta;
  const T& ct = s.cos_theta;
  const T& thd = s.dtheta_rad_s;
  const T& thdd = s.d2theta_rad_s2;
  // c = cos(theta) t + sin(theta) r, n = -sin(theta) t + cos(theta) r, inertial components.
  const T cx = ct * -sp + st * cp, cy = ct * cp + st * sp;
  const T nx = -st * -sp + ct * cp, ny = -st * cp + ct * sp;
  const T rel = thd - w;
  const T rel2 = rel * rel;
  InertialUnitSample<T> u;
  u.fx_per_kg = R * w * w * cp;
  u.fy_per_kg = R * w * w * sp;
  u.fx_per_kg_m = thdd * nx - rel2 * cx;
  u.fy_per_kg_m = thdd * ny - rel2 * cy;
  u.qz_per_kg_m = -R * (thdd * st + (thd * thd - 2.0 * w * thd) * ct);
  u.mpin_per_kg_m = (R * w * w) * ct;
  u.qz_per_kg_m2 = thdd;
  u.mpin_per_kg_m2 = thdd;
  return u;
}

}  // namespace

template <typename T>
InertialUnitSample<T> inertial_unit_sample(const RotorFrame& f, double psi, const PitchSample<T>& s) {
  return unit_sample<T>(f, std::cos(psi), std::sin(psi), s);
}

template <typename T>
BladeInertialSample<T> blade_inertial_sample(const BladeMassProperties& mass, const RotorFrame& f, double psi,
                                             const PitchSample<T>& s) {
  return blade_inertial_sample<T>(mass, f, std::cos(psi), std::sin(psi), s);
}

template <typename T>
BladeInertialLoad<T> blade_inertial_load(const BladeMassProperties& mass, const RotorFrame& f, double cp, double sp,
                                         const PitchSample<T>& s) {
  const double w = f.omega_rad_s, R = f.radius_m;
  const double m = mass.blade_mass_kg, xg = mass.cg_behind_pitch_axis_m, ip = mass.pitch_inertia_kg_m2;
  const T& st = s.sin_theta;
  const T& ct = s.cos_theta;
  const T& thd = s.dtheta_rad_s;
  const T& thdd = s.d2theta_rad_s2;
  const T cx = ct * -sp + st * cp, cy = ct * cp + st * sp;
  const T nx = -st * -sp + ct * cp, ny = -st * cp + ct * sp;
  const T rel = thd - w;
  BladeInertialLoad<T> b;
  b.ag_x = -R * w * w * cp - xg * (thdd * nx - rel * rel * cx);
  b.ag_y = -R * w * w * sp - xg * (thdd * ny - rel * rel * cy);
  b.fx = -m * b.ag_x;
  b.fy = -m * b.ag_y;
  // unit_sample's qz_per_kg_m and qz_per_kg_m2 (the same expressions).
  const T qz_per_kg_m = -R * (thdd * st + (thd * thd - 2.0 * w * thd) * ct);
  b.qz = (m * xg) * qz_per_kg_m + ip * thdd;
  return b;
}

template <typename T>
BladeInertialSample<T> blade_inertial_sample(const BladeMassProperties& mass, const RotorFrame& f, double cp,
                                             double sp, const PitchSample<T>& s) {
  const double w = f.omega_rad_s, R = f.radius_m;
  const double m = mass.blade_mass_kg, xg = mass.cg_behind_pitch_axis_m, ip = mass.pitch_inertia_kg_m2;
  const T& st = s.sin_theta;
  const T& ct = s.cos_theta;
  const T cx = ct * -sp + st * cp, cy = ct * cp + st * sp;
  const T nx = -st * -sp + ct * cp, ny = -st * cp + ct * sp;
  const T rel = s.dtheta_rad_s - w;
  const BladeInertialLoad<T> l = blade_inertial_load<T>(mass, f, cp, sp, s);
  BladeInertialSample<T> b;
  b.rg_x = R * cp - xg * cx;
  b.rg_y = R * sp - xg * cy;
  b.vg_x = -w * R * sp - xg * rel * nx;
  b.vg_y = w * R * cp - xg * rel * ny;
  b.ag_x = l.ag_x, b.ag_y = l.ag_y;
  b.fx = l.fx, b.fy = l.fy, b.qz = l.qz;
  const InertialUnitSample<T> u = unit_sample<T>(f, cp, sp, s);
  b.m_pin = (m * xg) * u.mpin_per_kg_m + ip * u.mpin_per_kg_m2;
  return b;
}

template <typename T>
InertialHubBasis<T> inertial_hub_basis(const RotorFrame& f, std::span<const std::vector<PitchSample<T>>> grids) {
  std::string why;
  if (!f.IsValid(&why)) throw std::invalid_argument("inertial loads: " + why);
  const int nb = f.blade_count;
  if (static_cast<int>(grids.size()) != nb) {
    throw std::invalid_argument(fmt("inertial loads: %g blade grids given for %g blades", double(grids.size()), nb));
  }
  const std::size_t n = grids[0].size();
  if (n < 3) throw std::invalid_argument(fmt("inertial loads: blade 1 needs at least 3 samples (got %g)", double(n)));
  InertialHubBasis<T> h;
  h.fx_per_kg.assign(n, 0.0), h.fy_per_kg.assign(n, 0.0);
  h.fx_per_kg_m.assign(n, T(0.0)), h.fy_per_kg_m.assign(n, T(0.0));
  h.qz_per_kg_m.assign(n, T(0.0)), h.qz_per_kg_m2.assign(n, T(0.0));
  std::vector<InertialUnitSample<T>> first(n);
  // psi_j = 2 pi j / N exactly; blade q's azimuth by rotating through its offset. The table is the costly part
  // (2 N sin/cos) and the same for every call at this N, so each thread keeps the last one.
  thread_local TrigTable trig(1);
  if (trig.sin.size() != n) trig = TrigTable(n);
  auto add = [&](std::size_t j, const InertialUnitSample<T>& u) {
    h.fx_per_kg[j] += u.fx_per_kg, h.fy_per_kg[j] += u.fy_per_kg;
    h.fx_per_kg_m[j] += u.fx_per_kg_m, h.fy_per_kg_m[j] += u.fy_per_kg_m;
    h.qz_per_kg_m[j] += u.qz_per_kg_m, h.qz_per_kg_m2[j] += u.qz_per_kg_m2;
  };
  for (int q = 0; q < nb; ++q) {
    const auto& g = grids[q];
    const double offset = 2.0 * kPi * q / nb;
    if (q > 0 && g.empty()) {
      if ((static_cast<long>(n) * q) % nb != 0) {
        throw std::invalid_argument(fmt("inertial loads: blade %g has no grid, but N q / Nb = %g is not whole", q + 1,
                                        double(n) * q / nb));
      }
      const std::size_t shift = static_cast<std::size_t>(static_cast<long>(n) * q / nb);
      for (std::size_t j = 0; j < n; ++j) add(j, first[(j + shift) % n]);
      continue;
    }
    if (g.size() != n) {
      throw std::invalid_argument(fmt("inertial loads: blade %g has %g samples", q + 1, double(g.size())) +
                                  fmt(", blade 1 has %g", double(n)));
    }
    const double co = std::cos(offset), so = std::sin(offset);
    for (std::size_t j = 0; j < n; ++j) {
      const double cp = trig.cos[j] * co - trig.sin[j] * so, sp = trig.sin[j] * co + trig.cos[j] * so;
      const InertialUnitSample<T> u = unit_sample<T>(f, cp, sp, g[j]);
      if (q == 0) first[j] = u;
      add(j, u);
    }
  }
  return h;
}

template <typename T>
HubRevolution<T> inertial_hub_loads(const InertialHubBasis<T>& b, const BladeMassProperties& mass) {
  std::string why;
  if (!mass.IsValid(&why)) throw std::invalid_argument("inertial loads: " + why);
  const double m = mass.blade_mass_kg, mxg = mass.mass_moment_kg_m(), ip = mass.pitch_inertia_kg_m2;
  const std::size_t n = b.fx_per_kg_m.size();
  HubRevolution<T> h;
  h.fx.resize(n), h.fy.resize(n), h.qz.resize(n);
  T sx = 0.0, sy = 0.0, sq = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    h.fx[j] = m * b.fx_per_kg[j] + mxg * b.fx_per_kg_m[j];
    h.fy[j] = m * b.fy_per_kg[j] + mxg * b.fy_per_kg_m[j];
    h.qz[j] = mxg * b.qz_per_kg_m[j] + ip * b.qz_per_kg_m2[j];
    sx += h.fx[j], sy += h.fy[j], sq += h.qz[j];
  }
  if (n > 0) h.mean_fx = sx / double(n), h.mean_fy = sy / double(n), h.mean_qz = sq / double(n);
  return h;
}

HubHarmonics hub_harmonics(const HubRevolution<double>& hub, double force_ref, double radius, int count) {
  if (!(force_ref > 0.0) || !(radius > 0.0) || count < 1) {
    throw std::invalid_argument("hub harmonics: force reference and radius must be > 0 and count >= 1");
  }
  const std::size_t n = hub.fx.size();
  if (hub.fy.size() != n || hub.qz.size() != n || 2 * static_cast<std::size_t>(count) >= n) {
    throw std::invalid_argument("hub harmonics: fx, fy, qz must have equal lengths above twice the harmonic count");
  }
  std::vector<double> ctx(n), cty(n), cq(n);
  for (std::size_t j = 0; j < n; ++j) {
    ctx[j] = hub.fx[j] / force_ref;
    cty[j] = hub.fy[j] / force_ref;
    cq[j] = -hub.qz[j] / (force_ref * radius);
  }
  const TrigTable table(n);
  return {fourier(ctx, count, table), fourier(cty, count, table), fourier(cq, count, table)};
}

#define CYCLO_INSTANTIATE_INERTIAL(T)                                                                          \
  template InertialUnitSample<T> inertial_unit_sample<T>(const RotorFrame&, double, const PitchSample<T>&);    \
  template BladeInertialLoad<T> blade_inertial_load<T>(const BladeMassProperties&, const RotorFrame&, double,  \
                                                     double, const PitchSample<T>&);                         \
  template BladeInertialSample<T> blade_inertial_sample<T>(const BladeMassProperties&, const RotorFrame&,      \
                                                           double, const PitchSample<T>&);                     \
  template BladeInertialSample<T> blade_inertial_sample<T>(const BladeMassProperties&, const RotorFrame&,      \
                                                           double, double, const PitchSample<T>&);             \
  template InertialHubBasis<T> inertial_hub_basis<T>(const RotorFrame&,                                        \
                                                     std::span<const std::vector<PitchSample<T>>>);           \
  template HubRevolution<T> inertial_hub_loads<T>(const InertialHubBasis<T>&, const BladeMassProperties&);
CYCLO_INSTANTIATE_INERTIAL(double)
CYCLO_INSTANTIATE_INERTIAL(Jet<2>)
CYCLO_INSTANTIATE_INERTIAL(Jet<4>)
CYCLO_INSTANTIATE_INERTIAL(Jet<8>)
CYCLO_INSTANTIATE_INERTIAL(Jet<16>)
CYCLO_INSTANTIATE_INERTIAL(Jet<34>)
#undef CYCLO_INSTANTIATE_INERTIAL

std::vector<double> inertial_vibration_per_mass_moment(const RotorModel& model, std::span<const HarmonicInput> harmonics) {
  const PerformanceCase& c = model.performance_case();
  const RotorFrame frame{c.omega_rad_s(), c.rotor.radius_m, c.rotor.blade_count};
  const auto kin = model.kinematics<double>(harmonics);
  std::vector<std::vector<PitchSample<double>>> grids(kin.grids.size());
  for (std::size_t q = 0; q < kin.grids.size(); ++q) {
    grids[q].reserve(kin.grids[q].size());
    for (const auto& k : kin.grids[q]) grids[q].push_back({k.sin_theta, k.cos_theta, k.dtheta_rad_s, k.d2theta_rad_s2});
  }
  const InertialHubBasis<double> basis = inertial_hub_basis<double>(frame, grids);
  HubRevolution<double> hub;
  hub.fx = basis.fx_per_kg_m;
  hub.fy = basis.fy_per_kg_m;
  hub.qz = basis.qz_per_kg_m;
  return model.vibration_vector<double>(hub);
}

}  // namespace cyclo::rotor
