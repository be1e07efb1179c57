// Double-multiple-stream-tube inflow for a hovering cycloidal rotor (MODEL.md 11.5), as a set of functions an
// inflow stage can call: the state is the tube inductions and the tube axis, the update g(x) is generic in the
// scalar (exact derivatives through the fixed point by the implicit function theorem), the residual states each
// tube's momentum balance.
//
//   DmstInflow dmst({.tube_pairs = 36, .radius_m = R, .span_m = S, .density_kg_m3 = rho});
//   std::vector<double> x = dmst.uniform_start(thrust_n, thrust_direction_rad);
//   for (...) {
//     dmst.induced_velocity<double>(x, psi, vx, vy);            // (a) per blade sample
//     ... blade element with (vx, vy) -> forces fx, fy per sample ...
//     DmstForces<double> f{psi, fx, fy, Nb};                     // one series standing for Nb identical blades
//     dmst.update<double>(x, {&f, 1}, g);                        // (b) x <- x + lambda (g - x), or Newton
//   }
//   dmst.residual<double>(x, {&f, 1}, r);                        // (c) N per tube half, rad for the axis
//
// Sources. Paraschivoiu's double-multiple streamtube model of the Darrieus turbine (I. Paraschivoiu, "Double-
// multiple streamtube model for Darrieus wind turbines", NASA CP-2185, 1981; Wind Turbine Design with Emphasis on
// Darrieus Concept, Polytechnic International Press, 2002) divides the swept cylinder into stream tubes
// parallel to the flow, each crossing the blade path twice, with one actuator per crossing: the upstream one sees
// the free stream, the downstream one the upstream one's fully developed wake V_e; in each, blade-element and
// momentum thrust are equated with the blade loads time-averaged over the tube's azimuth window (upstream
// induction u: V = u V_inf, wake V_e = (2u - 1) V_inf, downstream V' = u' V_e, C_T = 4 u (1 - u) in each half).
// Benedict et al. use a double-multiple-streamtube inflow for the cycloidal rotor beside uniform inflow
// (M. Benedict, M. Mattaboni, I. Chopra, P. Masarati, "Aeroelastic analysis of a micro-air-vehicle-scale
// cycloidal rotor", AIAA Journal 49(11), 2011). In hover there is no free stream: the tubes lie along the
// resultant thrust, the flow they carry is the rotor's own, and each half's balance is written with its
// inductions instead of induction factors of a free stream. What follows
// is that model written out for this code's conventions; the choices are marked.
//
// Tubes. e_T = (cos psi_T, sin psi_T) is the tube axis, the direction of the mean hub force (the thrust); the
// induced flow moves along -e_T. A blade at azimuth psi sits at beta = psi - psi_T from the axis; it is in the
// upstream half (the flow meets it first) when cos(beta) > 0. With n tube pairs and Delta = pi / n (equal azimuth
// windows, as Paraschivoiu; choice), window w = 0..2n-1 covers beta in [-pi/2 + w Delta, -pi/2 + (w+1) Delta):
// windows 0..n-1 are the upstream halves of tubes k = w, windows n..2n-1 the downstream halves of
// k = 2n - 1 - w (the same lateral band: beta' = pi - beta). Tube k's cross-section normal to the flow is
//
//   A_k = S R (cos(k Delta) - cos((k+1) Delta)),   sum_k A_k = 2 R S = A_R.
//
// A blade sample stands for the arc psi_j +- pi / N of its revolution (N samples); it is shared between the
// windows that arc overlaps in proportion to the overlap (choice: membership then moves continuously with psi_T,
// so the fixed point does not chatter when a sample crosses a window edge). Weights a_jw, sum_w a_jw = 1.
//
// State x (size 2n + 1): w_u,k (n upstream inductions, m/s), w_d,k (n downstream increments, m/s), psi_T (rad).
// Velocity at the actuators: upstream V_u,k = w_u,k; between the halves the upstream wake V_e,k = 2 w_u,k;
// downstream V_d,k = V_e,k + w_d,k = 2 w_u,k + w_d,k. At a blade sample (a):
//
//   v_i(psi_j) = -kappa e_T sum_w a_jw V_w                                    (kappa: MODEL 5's factor, default 1)
//
// kappa scales the velocity the blades see, not the tube states, so the momentum balances below hold exactly.
// Loads. The time-averaged force of the blades in window w along the tube axis, from series s of N_s samples
// standing for m_s identical blades (F: force of the air on the blade):
//
//   T_w = sum_s (m_s / N_s) sum_j a_jw (F_sj . e_T),      mean hub force  F_bar = sum_s (m_s / N_s) sum_j F_sj.
//
// Momentum (actuator disc: mass flow rho A |V_actuator|, velocity change twice the induction), per tube (c):
//
//   upstream    T_u,k = 2 rho A_k |w_u,k| w_u,k
//   downstream  T_d,k = 2 rho A_k |2 w_u,k + w_d,k| w_d,k
//   axis        psi_T = atan2(F_bar)
//
// Update g(x) (b), solving each tube's relations for its velocities at the loads T_w(x) (the tube rule):
//
//   T_k = T_u,k + T_d,k > 0:  s = sqrt(T_k / (2 rho A_k))                     (the tube's own momentum, exact)
//                            V_u = min(sqrt(T_u,k / (2 rho A_k)), s)  for T_u,k > 0, else 0
//                            V_d = V_u + s                              (so g_u = V_u, g_d = V_d - 2 V_u = s - V_u)
//   T_k <= 0:                V_u = V_d = 0
//
// Where both halves load the flow (T_u, T_d >= 0) this is Paraschivoiu's pair exactly: g_u = sqrt(T_u / (2 rho A))
// and g_d the root of the downstream balance continuous with g_d = 0 at T_d = 0. A downstream half loaded against
// the flow (T_d < 0 < T_k) keeps the same algebra (it slows the upstream wake: g_d < 0) until V_u would exceed s,
// where V_u is capped at s.
//
// Tube rule (choice; it replaces an earlier "unloaded halves" rule). Near the tube edges, and everywhere at low
// pitch, the blades' force along e_T is dominated by the virtual-camber radial lift and the drag-like tangential
// force, which change sign between the halves: |T_u|, |T_d| >> |T_u + T_d|. In hover there is no free stream to
// carry a tube through a half that pushes the air against the flow. The earlier rule let such a half induce
// nothing and balanced the other half alone, T_d = 2 rho A V_d^2: that drops the opposing half's momentum, so a
// tube of two nearly equal and opposite halves carried the larger half's flow although its net load is nearly
// zero. At low pitch those fabricated flows are larger than the thrust supports and turn the mean force away
// from the tube axis: with one tube pair at 5 deg, for every axis psi_T held fixed, the converged tubes gave a
// mean force 105 to 180 deg from the axis, so no axis was self-consistent (the field had no fixed point below
// about 8 deg for any tube count). The tube rule keeps each tube's momentum T_u + T_d = 2 rho A_k (w_u + w_d)^2
// always (the sum relation below), splits it between the halves as DMST does where both load the flow, and lets
// the flow vanish with the tube's net load: velocities lie in [0, 2 s]. A tube whose net load pushes the air
// against the mean flow induces nothing (as blade-element momentum theory treats a hovering rotor's negatively
// loaded annuli; reversing such a tube's flow diverged at 40 deg with 18 and 36 tubes, the edge tubes' tiny
// cross-sections giving velocities without bound). Its loads still count in the mean thrust and the axis.
// Paraschivoiu's Glauert-type correction for high induction (a > 0.4, the turbulent-wake state of a windmill)
// is written for an induction factor of a free stream; in hover there is none, so it does not apply here.
//   g_psi = psi_T + wrap(atan2(F_bar) - psi_T)
//
// A mean thrust at or below zero_thrust_n gives zero inductions (MODEL 5: zero thrust, zero inflow).
//
// Reduction to the uniform model. Adding each tube's two balances (w_u, w_d >= 0),
//
//   T_u,k + T_d,k = 2 rho A_k (w_u^2 + (2 w_u + w_d) w_d) = 2 rho A_k (w_u,k + w_d,k)^2,
//
// whatever the split between the halves. With one tube pair (A_1 = A_R, T_u + T_d = e_T . F_bar = T at the
// converged axis) this is exactly MODEL 5: w_u + w_d = sqrt(T / (2 rho A_R)) = V_i / kappa, i.e. the uniform
// model's V_i is half the far-wake velocity 2 (w_u + w_d). With uniform loading (T_u = T_d = T/2) moreover
// w_u = V_i / (kappa sqrt 2), V_d = (1 + sqrt 2) V_i / (kappa sqrt 2), w_d = (sqrt 2 - 1) w_u; the blades see
// kappa w_u for half the revolution and kappa V_d for the other half, on average (1/2 + 1/sqrt 2) V_i = 1.207 V_i.
//
// Induced power. P_i = sum over samples of (m_s / N_s) (F . e_T) kappa V(psi) = kappa sum_w T_w V_w. Per tube,
// with s_k = w_u,k + w_d,k: T_u w_u + T_d V_d = T_k s_k + 2 rho A_k s_k w_u w_d, and by the power-mean inequality
// sum_k 2 rho A_k s_k^3 >= (sum_k 2 rho A_k s_k^2)^(3/2) / (2 rho A_R)^(1/2) = T V_i: with every half's thrust
// non-negative (w >= 0), DMST's induced power is at least uniform inflow's T V_i (kappa = 1) at the same thrust,
// momentum theory's minimum (MODEL 11.6, invariant 13), and exceeds it by at least sum 2 rho A_k s_k w_u w_d.
//
// Edge tubes. Near beta = +-pi/2 a window's cross-section shrinks like Delta^2 while the blades' force along the
// axis there (their drag-like tangential force) does not vanish, so the outermost tubes carry the largest
// inductions and refine slowly with n: a known property of the streamtube models, not of this implementation.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "cyclo/rotor/jet.h"

namespace cyclo::rotor {

struct DmstGeometry {
  int tube_pairs = 18;          ///< n: tube pairs (windows of pi / n each side)
  double radius_m = 0.100;      ///< R, pitch-axis circle
  double span_m = 0.230;        ///< S
  double density_kg_m3 = 1.225;
  double inflow_factor = 1.0;   ///< kappa, scales the velocity the blades see (MODEL 5)
  double zero_thrust_n = 0.0;   ///< a mean thrust at or below this is zero (the uniform model: 1e-12 rho A_R (omega R)^2)
  bool IsValid(std::string* why) const;
};

enum class TubeHalf { kUpstream, kDownstream };
const char* to_string(TubeHalf h);

/// Where an azimuth lies for a given tube axis: the window containing it, and that window's tube and half.
struct TubeLocation {
  int window = 0;  ///< 0..2n-1 around the orbit from beta = -pi/2
  int tube = 0;    ///< 0..n-1, lateral order from beta = -pi/2 (upstream) side
  TubeHalf half = TubeHalf::kUpstream;
};

/// One blade force series: N samples at the blade's own azimuths over a revolution, forces of the air on the
/// blade (N, inertial frame), standing for `multiplicity` identical blades (Nb when blades 2..Nb repeat blade 1
/// shifted; 1 each when every blade has its own series).
template <typename T>
struct DmstForces {
  std::span<const double> psi_rad;
  std::span<const T> fx_n, fy_n;
  double multiplicity = 1.0;
};

/// Tube loads at a state: T_u,k and T_d,k (N, along e_T of the state's axis) and the mean hub force.
template <typename T>
struct DmstTubeLoads {
  std::vector<T> upstream_n, downstream_n;
  T mean_fx_n = 0.0, mean_fy_n = 0.0;
};

/// What an update met: tubes outside momentum theory's range, or zero thrust.
struct DmstUpdateInfo {
  bool zero_thrust = false;
  int unloaded_upstream_halves = 0;  ///< tubes whose upstream half loads against the flow, or with no flow (header)
  int unsolvable_tubes = 0; ///< tubes whose upstream velocity was capped at the tube's s (downstream half opposing)
};

class DmstInflow {
 public:
  /// Throws std::invalid_argument when !geometry.IsValid().
  explicit DmstInflow(const DmstGeometry& geometry);

  const DmstGeometry& geometry() const { return g_; }
  int tube_pairs() const { return g_.tube_pairs; }
  int state_size() const { return 2 * g_.tube_pairs + 1; }
  int upstream_index(int tube) const { return tube; }
  int downstream_index(int tube) const { return g_.tube_pairs + tube; }
  int direction_index() const { return 2 * g_.tube_pairs; }
  double window_width_rad() const { return delta_; }
  double tube_area_m2(int tube) const { return area_[tube]; }

  /// Window, tube and half of an azimuth for a tube axis psi_T (both rad).
  TubeLocation locate(double psi_rad, double thrust_direction_rad) const;

  /// The state that loading uniform per unit cross-section gives at thrust T along psi_T: every tube
  /// w_u = sqrt(T / (4 rho A_R)), w_d = (sqrt 2 - 1) w_u (a warm start, e.g. from the uniform model).
  std::vector<double> uniform_start(double thrust_n, double thrust_direction_rad) const;

  /// (a) Induced velocity (m/s, inertial) at blade samples of a revolution of N = psi.size() samples.
  template <typename T>
  void induced_velocity(std::span<const T> x, std::span<const double> psi_rad, std::span<T> vx, std::span<T> vy) const;

  /// Speed kappa sum_w a_jw V_w along -e_T at each sample (m/s), the inflow along the orbit.
  template <typename T>
  void inflow_speed(std::span<const T> x, std::span<const double> psi_rad, std::span<T> speed) const;

  /// Window loads at the state's axis.
  template <typename T>
  DmstTubeLoads<T> tube_loads(std::span<const T> x, std::span<const DmstForces<T>> blades) const;

  /// (b) g(x) for the blade forces computed at x. Throws std::invalid_argument for sizes that do not match.
  template <typename T>
  DmstUpdateInfo update(std::span<const T> x, std::span<const DmstForces<T>> blades, std::span<T> g) const;

  /// (b') The tube rule solved with each window's load linearised in that window's own velocity (double only):
  /// T_w(V) = T_w + a_w (V - V_w), V_w the window's velocity at x (V_u,k upstream, V_d,k downstream) and a_w <= 0
  /// the load's slope (N per m/s; `slope` in window order 0..2n-1 as locate(); a positive slope is limited to a
  /// quarter of the momentum's, c V_u upstream and c (V_d - V_u) downstream). Each tube's two velocities are the
  /// tube rule's for those loads, in closed form (the largest root of c V^2 - a V - b per half, c = 2 rho A_k, 0 when
  /// none is positive): with every a_w = 0 this is update(); with the loads' true slopes it is a Newton step
  /// per window that stays well conditioned where a half's load changes sign (dV/dT_w is 1 / (2 c V - a_w), finite
  /// at V = 0, where update()'s square root has an infinite slope). Same fixed point as update(): at V = V(x) the
  /// linearised loads are the loads. The axis entry is update()'s.
  DmstUpdateInfo linearised_update(std::span<const double> x, const DmstTubeLoads<double>& loads,
                                   std::span<const double> slope, std::span<double> g) const;

  /// update() from tube loads already computed at x (tube_loads()), double only.
  DmstUpdateInfo update_from_loads(std::span<const double> x, const DmstTubeLoads<double>& loads, std::span<double> g) const;

  /// (c) Momentum residuals: r[k] = T'_u,k - 2 rho A_k |w_u| w_u, r[n + k] = T'_d,k - 2 rho A_k |V_d| w_d (N), T' the
  /// half loads the tube rule balances (the loads themselves where both halves load the flow; 2 rho A V_u^2 and
  /// T_k - 2 rho A V_u^2 otherwise, 0 for a tube without flow), r[2n] = wrap(atan2(F_bar) - psi_T) (rad; 0 at zero
  /// thrust). Its root is g's fixed point.
  template <typename T>
  void residual(std::span<const T> x, std::span<const DmstForces<T>> blades, std::span<T> r) const;

  /// Induced power kappa sum_w T_w V_w (W).
  template <typename T>
  T induced_power(std::span<const T> x, std::span<const DmstForces<T>> blades) const;

 private:
  template <typename T>
  void check_state(std::span<const T> x) const;
  DmstGeometry g_;
  double delta_ = 0.0;
  std::vector<double> area_;
};

}  // namespace cyclo::rotor
