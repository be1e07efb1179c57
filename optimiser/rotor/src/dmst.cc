#include "cyclo/rotor/dmst.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include "format.h"

namespace cyclo::rotor {
namespace {

using std::abs;
using std::atan2;
using std::cos;
using std::sin;
using std::sqrt;

constexpr double kPiD = std::numbers::pi;

using detail::fmt;

template <typename T>
const T& vmin(const T& a, const T& b) { return value(b) < value(a) ? b : a; }
template <typename T>
const T& vmax(const T& a, const T& b) { return value(a) < value(b) ? b : a; }

template <typename T>
struct WindowShare {
  int window = 0;
  T weight = 0.0;
};

// The windows the arc psi +- h/2 overlaps for tube axis psi_T, with the overlap fractions (summing to 1).
// Window w spans u in [w, w + 1) with u = (psi - psi_T + pi/2) / Delta taken modulo 2n.
template <typename T>
void sample_windows(double psi, double h, const T& psi_t, double delta, int windows, WindowShare<T>* out, int* count,
                    int capacity) {
  T u = (psi - psi_t + 0.5 * kPiD) / delta;
  const double shift = std::floor(value(u) / windows) * windows;
  u = u - shift;
  const double half = 0.5 * h / delta;
  const T lo = u - half, hi = u + half;
  const int i0 = static_cast<int>(std::floor(value(lo)));
  const int i1 = static_cast<int>(std::floor(value(hi)));
  int c = 0;
  for (int i = i0; i <= i1 && c < capacity; ++i) {
    const T a = vmax(lo, T(double(i)));
    const T b = vmin(hi, T(double(i + 1)));
    const T w = (b - a) / (2.0 * half);
    if (!(value(w) > 0.0)) continue;
    out[c].window = ((i % windows) + windows) % windows;
    out[c].weight = w;
    ++c;
  }
  *count = c;
}

// A blade sample's arc is never wider than the whole orbit, so it meets at most 2n + 1 windows.
int share_capacity(int tube_pairs) { return 2 * tube_pairs + 2; }

template <typename T>
T wrap_pi(const T& a) {
  const double k = std::round(value(a) / (2.0 * kPiD));
  return a - k * 2.0 * kPiD;
}

// One tube's velocities from its two half loads (N along e_T): the tube rule of dmst.h. The tube's own momentum sets
// the flow, T_k = T_u + T_d = 2 rho A s^2 (none for T_k <= 0); the upstream half sees V_u = sqrt(T_u / (2 rho A))
// (Paraschivoiu's upstream actuator; 0 when it loads against the flow, capped at s when the downstream half does),
// the downstream V_d = V_u + s (its actuator in the upstream wake: T'_d = 2 rho A V_d (V_d - 2 V_u)). t_up and
// t_down are the half loads these velocities balance: T_u and T_d themselves where both halves load the flow.
template <typename T>
struct TubeVelocities {
  T vu = 0.0, vd = 0.0;          ///< along -e_T at the upstream and downstream halves
  T t_up = 0.0, t_down = 0.0;    ///< the loads (N, along e_T) the velocities balance
  bool upstream_opposes = false; ///< the upstream half loads against the flow, or the tube has none
  bool capped = false;           ///< V_u capped at s (the downstream half loads against the flow)
};

template <typename T>
T root_or_zero(const T& a) {  // sqrt for a > 0, else 0 (no infinite derivative at 0)
  return value(a) > 0.0 ? T(sqrt(a)) : T(0.0);
}

template <typename T>
TubeVelocities<T> tube_velocities(const T& tu, const T& td, double two_rho_a) {
  TubeVelocities<T> v;
  const T tk = tu + td;
  if (!(value(tk) > 0.0)) {  // the tube's net load does not push the air along the mean flow: no flow
    v.upstream_opposes = true;
    return v;
  }
  const T s = sqrt(tk / two_rho_a);
  T wu = root_or_zero<T>(tu / two_rho_a);
  v.upstream_opposes = !(value(tu) > 0.0);
  if (value(wu) > value(s)) wu = s, v.capped = true;
  v.vu = wu;
  v.vd = wu + s;
  v.t_up = two_rho_a * wu * wu;
  v.t_down = tk - v.t_up;
  return v;
}

}  // namespace

const char* to_string(TubeHalf h) { return h == TubeHalf::kUpstream ? "upstream" : "downstream"; }

bool DmstGeometry::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) { if (why) *why = m; return false; };
  if (tube_pairs < 1 || tube_pairs > 1000) return fail(fmt("tube_pairs must lie in [1, 1000] (got %g)", tube_pairs));
  if (!(std::isfinite(radius_m) && radius_m > 0.0)) return fail(fmt("radius must be > 0 m (got %g)", radius_m));
  if (!(std::isfinite(span_m) && span_m > 0.0)) return fail(fmt("span must be > 0 m (got %g)", span_m));
  if (!(std::isfinite(density_kg_m3) && density_kg_m3 > 0.0))
    return fail(fmt("density must be > 0 kg/m^3 (got %g)", density_kg_m3));
  if (!(std::isfinite(inflow_factor) && inflow_factor >= 0.0))
    return fail(fmt("inflow factor must be >= 0 (got %g)", inflow_factor));
  if (!(std::isfinite(zero_thrust_n) && zero_thrust_n >= 0.0))
    return fail(fmt("zero-thrust threshold must be >= 0 N (got %g)", zero_thrust_n));
  return true;
}

DmstInflow::DmstInflow(const DmstGeometry& g) : g_(g) {
  std::string why;
  if (!g_.IsValid(&why)) throw std::invalid_argument("DMST inflow: " + why);
  const int n = g_.tube_pairs;
  delta_ = kPiD / n;
  area_.resize(n);
  for (int k = 0; k < n; ++k) area_[k] = g_.span_m * g_.radius_m * (std::cos(k * delta_) - std::cos((k + 1) * delta_));
}

TubeLocation DmstInflow::locate(double psi, double psi_t) const {
  const int n = g_.tube_pairs;
  double u = (psi - psi_t + 0.5 * kPiD) / delta_;
  u -= std::floor(u / (2 * n)) * (2 * n);
  int w = static_cast<int>(std::floor(u));
  if (w >= 2 * n) w = 2 * n - 1;  // round-off at the top of the range
  if (w < 0) w = 0;
  TubeLocation l;
  l.window = w;
  if (w < n) {
    l.tube = w, l.half = TubeHalf::kUpstream;
  } else {
    l.tube = 2 * n - 1 - w, l.half = TubeHalf::kDownstream;
  }
  return l;
}

std::vector<double> DmstInflow::uniform_start(double thrust_n, double psi_t) const {
  const int n = g_.tube_pairs;
  std::vector<double> x(state_size(), 0.0);
  const double a_r = 2.0 * g_.radius_m * g_.span_m;
  const double wu = thrust_n > 0.0 ? std::sqrt(thrust_n / (4.0 * g_.density_kg_m3 * a_r)) : 0.0;
  for (int k = 0; k < n; ++k) {
    x[upstream_index(k)] = wu;
    x[downstream_index(k)] = (std::sqrt(2.0) - 1.0) * wu;
  }
  x[direction_index()] = psi_t;
  return x;
}

template <typename T>
void DmstInflow::check_state(std::span<const T> x) const {
  if (static_cast<int>(x.size()) != state_size()) {
    throw std::invalid_argument(fmt("DMST inflow: state has %g entries, expected 2 n + 1 = %g", double(x.size()), state_size()));
  }
}

template <typename T>
void DmstInflow::inflow_speed(std::span<const T> x, std::span<const double> psi, std::span<T> speed) const {
  check_state(x);
  if (speed.size() != psi.size()) throw std::invalid_argument("DMST inflow: speed and psi sizes differ");
  const int n = g_.tube_pairs;
  const T& psi_t = x[direction_index()];
  const double h = 2.0 * kPiD / double(psi.size());
  std::vector<WindowShare<T>> share(share_capacity(n));
  for (std::size_t j = 0; j < psi.size(); ++j) {
    int count = 0;
    sample_windows<T>(psi[j], h, psi_t, delta_, 2 * n, share.data(), &count, static_cast<int>(share.size()));
    T v = 0.0;
    for (int i = 0; i < count; ++i) {
      const int w = share[i].window;
      const T vw = w < n ? x[upstream_index(w)]
                         : T(2.0 * x[upstream_index(2 * n - 1 - w)] + x[downstream_index(2 * n - 1 - w)]);
      v += share[i].weight * vw;
    }
    speed[j] = g_.inflow_factor * v;
  }
}

template <typename T>
void DmstInflow::induced_velocity(std::span<const T> x, std::span<const double> psi, std::span<T> vx,
                                  std::span<T> vy) const {
  if (vx.size() != psi.size() || vy.size() != psi.size()) {
    throw std::invalid_argument("DMST inflow: velocity and psi sizes differ");
  }
  inflow_speed<T>(x, psi, vx);
  const T& psi_t = x[direction_index()];
  const T ex = cos(psi_t), ey = sin(psi_t);
  for (std::size_t j = 0; j < psi.size(); ++j) {
    const T s = vx[j];
    vx[j] = -s * ex;
    vy[j] = -s * ey;
  }
}

template <typename T>
DmstTubeLoads<T> DmstInflow::tube_loads(std::span<const T> x, std::span<const DmstForces<T>> blades) const {
  check_state(x);
  const int n = g_.tube_pairs;
  DmstTubeLoads<T> out;
  out.upstream_n.assign(n, T(0.0));
  out.downstream_n.assign(n, T(0.0));
  const T& psi_t = x[direction_index()];
  const T ex = cos(psi_t), ey = sin(psi_t);
  std::vector<WindowShare<T>> share(share_capacity(n));
  for (const DmstForces<T>& s : blades) {
    const std::size_t ns = s.psi_rad.size();
    if (ns < 1 || s.fx_n.size() != ns || s.fy_n.size() != ns) {
      throw std::invalid_argument(fmt("DMST inflow: a force series has %g azimuths and %g force samples",
                                      double(ns), double(s.fx_n.size())));
    }
    if (!(std::isfinite(s.multiplicity) && s.multiplicity >= 0.0)) {
      throw std::invalid_argument(fmt("DMST inflow: a force series' multiplicity must be >= 0 (got %g)", s.multiplicity));
    }
    const double scale = s.multiplicity / double(ns);  // time average over the revolution
    const double h = 2.0 * kPiD / double(ns);
    T sx = 0.0, sy = 0.0;
    for (std::size_t j = 0; j < ns; ++j) {
      sx += s.fx_n[j], sy += s.fy_n[j];
      const T along = s.fx_n[j] * ex + s.fy_n[j] * ey;
      int count = 0;
      sample_windows<T>(s.psi_rad[j], h, psi_t, delta_, 2 * n, share.data(), &count, static_cast<int>(share.size()));
      for (int i = 0; i < count; ++i) {
        const int w = share[i].window;
        T& slot = w < n ? out.upstream_n[w] : out.downstream_n[2 * n - 1 - w];
        slot += scale * share[i].weight * along;
      }
    }
    out.mean_fx_n += scale * sx;
    out.mean_fy_n += scale * sy;
  }
  return out;
}

template <typename T>
DmstUpdateInfo DmstInflow::update(std::span<const T> x, std::span<const DmstForces<T>> blades, std::span<T> g) const {
  check_state(x);
  if (g.size() != x.size()) throw std::invalid_argument("DMST inflow: g and x sizes differ");
  const int n = g_.tube_pairs;
  const double rho = g_.density_kg_m3;
  const DmstTubeLoads<T> loads = tube_loads<T>(x, blades);
  DmstUpdateInfo info;
  const T& psi_t = x[direction_index()];
  const T thrust = sqrt(loads.mean_fx_n * loads.mean_fx_n + loads.mean_fy_n * loads.mean_fy_n);
  if (value(thrust) <= g_.zero_thrust_n) {
    info.zero_thrust = true;
    for (int i = 0; i < 2 * n; ++i) g[i] = 0.0;
    g[direction_index()] = psi_t;
    return info;
  }
  for (int k = 0; k < n; ++k) {
    const TubeVelocities<T> v = tube_velocities<T>(loads.upstream_n[k], loads.downstream_n[k], 2.0 * rho * area_[k]);
    info.unloaded_upstream_halves += v.upstream_opposes ? 1 : 0;
    info.unsolvable_tubes += v.capped ? 1 : 0;
    g[upstream_index(k)] = v.vu;
    g[downstream_index(k)] = v.vd - 2.0 * v.vu;
  }
  g[direction_index()] = psi_t + wrap_pi<T>(atan2(loads.mean_fy_n, loads.mean_fx_n) - psi_t);
  return info;
}

namespace {

// The largest root of c v^2 - a v - b = 0 (c > 0), 0 when there is no positive one; for a <= 0 written without
// cancellation, with the finite slope dv/db = 1 / (2 c v - a) at b = 0 when a < 0.
double momentum_root(double c, double a, double b) {
  if (b > 0.0) return a <= 0.0 ? 2.0 * b / (std::sqrt(a * a + 4.0 * c * b) - a) : (a + std::sqrt(a * a + 4.0 * c * b)) / (2.0 * c);
  if (a <= 0.0) return 0.0;
  const double disc = a * a + 4.0 * c * b;
  return disc >= 0.0 ? (a + std::sqrt(disc)) / (2.0 * c) : 0.0;
}

}  // namespace

DmstUpdateInfo DmstInflow::update_from_loads(std::span<const double> x, const DmstTubeLoads<double>& loads,
                                             std::span<double> g) const {
  const std::vector<double> zero(2 * g_.tube_pairs, 0.0);
  return linearised_update(x, loads, zero, g);
}

DmstUpdateInfo DmstInflow::linearised_update(std::span<const double> x, const DmstTubeLoads<double>& loads,
                                             std::span<const double> slope, std::span<double> g) const {
  check_state(x);
  const int n = g_.tube_pairs;
  if (g.size() != x.size()) throw std::invalid_argument("DMST inflow: g and x sizes differ");
  if (static_cast<int>(slope.size()) != 2 * n) {
    throw std::invalid_argument(fmt("DMST inflow: %g load slopes given, expected one per window (2 n = %g)",
                                    double(slope.size()), 2.0 * n));
  }
  if (static_cast<int>(loads.upstream_n.size()) != n || static_cast<int>(loads.downstream_n.size()) != n) {
    throw std::invalid_argument("DMST inflow: tube loads do not match the tube count");
  }
  DmstUpdateInfo info;
  const double psi_t = x[direction_index()];
  const double thrust = std::hypot(loads.mean_fx_n, loads.mean_fy_n);
  if (thrust <= g_.zero_thrust_n) {
    info.zero_thrust = true;
    for (int i = 0; i < 2 * n; ++i) g[i] = 0.0;
    g[direction_index()] = psi_t;
    return info;
  }
  for (int k = 0; k < n; ++k) {
    const double c = 2.0 * g_.density_kg_m3 * area_[k];
    const double vu0 = x[upstream_index(k)], vd0 = 2.0 * x[upstream_index(k)] + x[downstream_index(k)];
    // A load rising with the flow (a > 0, the drag-like force of an edge window) is taken up to a quarter of the
    // momentum's own slope (2 c V_u upstream, 2 c s downstream), so the linearised half keeps one root near V.
    const double a_u = std::min(slope[k], 0.5 * c * std::abs(vu0));
    const double a_d = std::min(slope[2 * n - 1 - k], 0.5 * c * std::abs(vd0 - vu0));
    const double b_u = loads.upstream_n[k] - a_u * vu0;    // each half's linearised load at V = 0
    const double b_d = loads.downstream_n[k] - a_d * vd0;
    double vu = 0.0, vd = 0.0;
    if (b_u + b_d > 0.0) {  // the tube's net load at rest pushes the air along the mean flow (loads fall as V grows)
      vu = momentum_root(c, a_u, b_u);                      // c V_u^2 = T_u(V_u), or 0 when T_u(0) <= 0
      info.unloaded_upstream_halves += b_u > 0.0 ? 0 : 1;
      // s = V_d - V_u from the tube's momentum, c s^2 = T_u(V_u) + T_d(V_u + s)
      const double s = momentum_root(c, a_d, b_u + a_u * vu + b_d + a_d * vu);
      if (vu <= s) {
        vd = vu + s;
      } else {  // the downstream half loads against the flow: V_u capped at s, V_d = 2 s, c s^2 = T_u(s) + T_d(2 s)
        const double sc = momentum_root(c, a_u + 2.0 * a_d, b_u + b_d);
        vu = sc, vd = 2.0 * sc;
        ++info.unsolvable_tubes;
      }
    } else {
      ++info.unloaded_upstream_halves;
    }
    g[upstream_index(k)] = vu;
    g[downstream_index(k)] = vd - 2.0 * vu;
  }
  g[direction_index()] = psi_t + wrap_pi<double>(std::atan2(loads.mean_fy_n, loads.mean_fx_n) - psi_t);
  return info;
}

template <typename T>
void DmstInflow::residual(std::span<const T> x, std::span<const DmstForces<T>> blades, std::span<T> r) const {
  check_state(x);
  if (r.size() != x.size()) throw std::invalid_argument("DMST inflow: r and x sizes differ");
  const int n = g_.tube_pairs;
  const double rho = g_.density_kg_m3;
  const DmstTubeLoads<T> loads = tube_loads<T>(x, blades);
  for (int k = 0; k < n; ++k) {
    const double two_rho_a = 2.0 * rho * area_[k];
    const TubeVelocities<T> v = tube_velocities<T>(loads.upstream_n[k], loads.downstream_n[k], two_rho_a);
    const T& wu = x[upstream_index(k)];
    const T vd = 2.0 * wu + x[downstream_index(k)];
    // Each half's balance with the load the tube rule gives it (tube_velocities): T' = 2 rho A |V_in + w| w, V_in the
    // velocity the flow brings to the half (0 upstream, the upstream wake 2 w_u downstream).
    r[upstream_index(k)] = v.t_up - two_rho_a * abs(wu) * wu;
    r[downstream_index(k)] = v.t_down - two_rho_a * abs(vd) * (vd - 2.0 * wu);
  }
  const T thrust = sqrt(loads.mean_fx_n * loads.mean_fx_n + loads.mean_fy_n * loads.mean_fy_n);
  r[direction_index()] = value(thrust) <= g_.zero_thrust_n
                             ? T(0.0)
                             : wrap_pi<T>(atan2(loads.mean_fy_n, loads.mean_fx_n) - x[direction_index()]);
}

template <typename T>
T DmstInflow::induced_power(std::span<const T> x, std::span<const DmstForces<T>> blades) const {
  const int n = g_.tube_pairs;
  const DmstTubeLoads<T> loads = tube_loads<T>(x, blades);
  T p = 0.0;
  for (int k = 0; k < n; ++k) {
    const T& wu = x[upstream_index(k)];
    const T& wd = x[downstream_index(k)];
    p += loads.upstream_n[k] * wu + loads.downstream_n[k] * (2.0 * wu + wd);
  }
  return g_.inflow_factor * p;
}

#define CYCLO_INSTANTIATE_DMST(T)                                                                                 \
  template void DmstInflow::induced_velocity<T>(std::span<const T>, std::span<const double>, std::span<T>,        \
                                                std::span<T>) const;                                              \
  template void DmstInflow::inflow_speed<T>(std::span<const T>, std::span<const double>, std::span<T>) const;     \
  template DmstTubeLoads<T> DmstInflow::tube_loads<T>(std::span<const T>, std::span<const DmstForces<T>>) const; \
  template DmstUpdateInfo DmstInflow::update<T>(std::span<const T>, std::span<const DmstForces<T>>,               \
                                                std::span<T>) const;                                              \
  template void DmstInflow::residual<T>(std::span<const T>, std::span<const DmstForces<T>>, std::span<T>) const;  \
  template T DmstInflow::induced_power<T>(std::span<const T>, std::span<const DmstForces<T>>) const;
CYCLO_INSTANTIATE_DMST(double)
CYCLO_INSTANTIATE_DMST(Jet<2>)
CYCLO_INSTANTIATE_DMST(Jet<4>)
CYCLO_INSTANTIATE_DMST(Jet<8>)
CYCLO_INSTANTIATE_DMST(Jet<16>)
CYCLO_INSTANTIATE_DMST(Jet<34>)
#undef CYCLO_INSTANTIATE_DMST

}  // namespace cyclo::rotor
