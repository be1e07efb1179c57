// Dynamic stall (MODEL.md 11.2): the OpenFAST UnsteadyAero formulations UAMod 4 (Hansen-Gaunaa-Madsen,
// `hgm`), UAMod 5 (HGM with a vortex-lift state, `hgm_vortex`) and UAMod 6 (Oye, `oye`), one blade section
// at a time, generic in the scalar (double or Jet<N>) so exact derivatives pass through.
//
//   DynamicStallModel model(default_aerofoil(), 0.05);            // chord 0.05 m, hgm, monotone f_st
//   DynamicStallInput<double> u0{alpha_34, speed, omega, alpha_ac, reynolds}, u1{...};
//   auto x = model.steady_state(u0);                               // OpenFAST's initial (steady) state
//   auto y = model.output(x, u0);                                  // C_L, C_D, C_M and trace channels at t0
//   model.advance(x, u0, u1, dt);                                  // states at t0 + dt
//
// Inputs per sample (`DynamicStallInput`): the quasi-steady three-quarter-chord angle alpha_34 (MODEL 4.1;
// it already carries the pitch rate), the relative speed V (Tu = c / (2 V), ds = dt / Tu semichords), the
// pitch rate omega (OpenFAST's u%omega, used in the Tu omega terms), the quarter-chord angle alpha_ac
// (projections onto C_n / C_c, the UAMod 5 drag term, the cutout) and the Reynolds number (table lookup).
//
// States (OpenFAST's x1..x5): x1, x2 shed-wake (Wagner) states [rad]; x3 the lagged circulatory C_L,p (hgm)
// or C_n,p (hgm_vortex); x4 the dynamic separation point f'' in [0, 1]; x5 the vortex C_n (hgm_vortex).
//   alpha_E  = alpha_34 (1 - A1 - A2) + x1 + x2      (oye: alpha_E = alpha_34, no shed wake)
//   dx1/dt = (b1 / Tu)(A1 alpha_34 - x1),  dx2/dt = (b2 / Tu)(A2 alpha_34 - x2)
//   dx3/dt = (C_p - x3) / (T_p Tu),  C_p = C_L,alpha (alpha_E - alpha_0) + pi Tu omega   (hgm)
//                                    C_p = C_n,fa(alpha_E) + pi Tu omega                (hgm_vortex)
//   dx4/dt = (f_st(alpha_F) - x4) / (T_f0 Tu),  alpha_F = x3 / C_L,alpha + alpha_0 (hgm), the inverse of
//            C_n,fa at x3 (hgm_vortex), alpha_34 (oye)
//   dx5/dt = dC_v/dt - x5 / (T_V0 Tu)   (hgm_vortex; dC_v/dt only while a vortex is being shed)
// Outputs (hgm): C_L = x4 C_L,alpha (alpha_E - alpha_0) + (1 - x4) C_L,fs(alpha_E) + pi Tu omega,
//   C_D = C_D(alpha_E) + (alpha_34 - alpha_E) C_L,circ + (C_D(alpha_E) - C_d0) dC_D'' + C_L,circ Tu omega,
//   C_M = C_M(alpha_E) - pi/2 Tu omega; (hgm_vortex) C_n = x4 C_n,fa + (1 - x4) C_n,fs + x5 + pi Tu omega,
//   C_c = C_L(alpha_E) sin(alpha_E) - C_D(alpha_E) cos(alpha_E), C_L = C_n cos(alpha_ac) + C_c sin(alpha_ac),
//   C_D = C_D(alpha_E) + (alpha_ac - alpha_E) C_n + (C_D(alpha_E) - C_d0) dC_D'',
//   C_M = C_M(alpha_E) - (1 - cos(pi tau_v / T_VL)) x5 / 4; (oye) C_L = x4 C_L,alpha (alpha_34 - alpha_0) +
//   (1 - x4) C_L,fs(alpha_34), C_D, C_M static at alpha_34. dC_D'' = (sqrt(f_st(alpha_E)) - sqrt(x4)) / 2 -
//   (f_st(alpha_E) - x4) / 4. All as OpenFAST v4.0.5's UnsteadyAero.f90, including its UACutout blending
//   (outputs and states pulled towards the static values for |alpha_ac| between 40 and 45 deg), its
//   Tu omega clip at +-1.5 and the UAMod 5 vortex switching (on when x3 first exceeds C_n1 or falls below
//   C_n2, off after T_VL semichords or when omega changes sign).
//   Differences from OpenFAST, each documented: a table without a C_M column is taken as C_M = 0 and the
//   dynamic C_M terms are kept (OpenFAST then returns C_M = 0); Tu is limited to [0.001, 50] s only with
//   `openfast_tu_limits` (those limits suit wind-turbine scales, and would break the attached limit here).
//
// Time integration (`DynamicStallIntegrator`):
//  - `indicial` (default): exponential recursions per step, the discretisation of MODEL 4.2, with
//    ds = (V_n + V_{n+1}) dt / c. For each lag state with target u and constant T in semichords,
//        D_{n+1} = D_n exp(-ds / T) + (u_{n+1} - u_n) exp(-ds / (2 T)),   x = u - D;
//    for x1, x2 the deficiencies D are exactly MODEL 4.2's X and Y (u = A1 alpha, T = 1 / b1; A2, b2), and
//    x3 then x4 use the targets of the new step in turn (x3's from the new alpha_E, x4's from the new
//    alpha_F). x5 integrates dC_v over the step at midpoint values. Unconditionally stable.
//  - `abm4`: OpenFAST's integrator (Adams-Bashforth 4 predictor, Adams-Moulton corrector, RK4 for the first
//    two steps from a state, inputs interpolated linearly inside a step). Used to match OpenFAST's driver.
//
// The attached limit (`hold_attached`: f_st and x4 held at 1, the separated part gone): with the indicial
// integrator, the Wagner coefficients of MODEL 4.2 (A1 0.165, b1 0.0455, A2 0.335, b2 0.300) and a table
// whose C_L is linear (C_L,alpha = a, alpha_0 = 0), hgm gives alpha_E equal to indicial.cc's, and
// C_L = a alpha_E + pi c omega / (2 V), i.e. MODEL 4.2's lift when omega is d(alpha_half)/dt; with
// `unsteady_drag` off C_D = C_D,table(alpha_E). For a finite blade pass the lifting-line angle,
// alpha_34 a / a0 (MODEL 11.1), as alpha_34. oye has no shed wake (alpha_E = alpha_34) and hgm_vortex is
// built on C_n, so only hgm contains MODEL 4.2 in that limit.
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "cyclo/rotor/aerofoil.h"
#include "cyclo/rotor/indicial.h"
#include "cyclo/rotor/separation.h"
#include "cyclo/rotor/validation.h"

namespace cyclo::rotor {

enum class DynamicStallIntegrator { indicial, abm4 };
const char* to_string(DynamicStallIntegrator i);

/// OpenFAST UnsteadyAero's default Wagner coefficients (A1 0.3, b1 0.14, A2 0.7, b2 0.53).
inline constexpr WagnerCoefficients kUnsteadyAeroWagner{0.3, 0.14, 0.7, 0.53};
/// R. T. Jones' coefficients of MODEL 4.2 (A1 0.165, b1 0.0455, A2 0.335, b2 0.300).
inline constexpr WagnerCoefficients kJonesWagner{0.165, 0.0455, 0.335, 0.300};

struct DynamicStallOptions {
  DynamicStallFormulation formulation = DynamicStallFormulation::hgm;
  SeparationConstruction construction = SeparationConstruction::monotone;
  DynamicStallIntegrator integrator = DynamicStallIntegrator::indicial;
  /// Time constants in semichords (OpenFAST's defaults).
  double T_f0 = 3.0;   ///< separation-point lag
  double T_p = 1.7;    ///< leading-edge pressure lag
  double T_V0 = 6.0;   ///< vortex decay
  double T_VL = 11.0;  ///< vortex travel over the chord
  WagnerCoefficients wagner = kUnsteadyAeroWagner;
  bool hold_attached = false;  ///< f_st and x4 held at 1 (the attached limit)
  bool unsteady_drag = true;   ///< the formulation's induced and separation drag terms (off: C_D(alpha_E))
  bool ua_cutout = true;       ///< OpenFAST's blend to the static table near |alpha_ac| = UACutout
  bool openfast_tu_limits = false;  ///< Tu limited to [0.001, 50] s as OpenFAST does
  double max_tu_omega = 1.5;        ///< |Tu omega| limit in the Tu omega terms (OpenFAST v4.0.5)

  /// Exactly the settings of OpenFAST v4.0.5's driver runs: its f_st construction and integrator.
  static DynamicStallOptions openfast(DynamicStallFormulation f);
  /// The first setting the model cannot take, by its member name (T_f0, T_p, T_V0, T_VL, wagner.b1, ...);
  /// is_valid gives its sentence.
  Validation validate() const;
  bool is_valid(std::string* why) const;
};

template <typename T>
struct DynamicStallInput {
  T alpha_34_rad = 0.0;      ///< quasi-steady three-quarter-chord angle of attack
  T speed_m_s = 0.0;         ///< relative speed V
  T pitch_rate_rad_s = 0.0;  ///< omega, nose-up positive
  T alpha_ac_rad = 0.0;      ///< quarter-chord angle of attack
  T reynolds = 0.0;          ///< chord Reynolds number (table lookup)
};

template <typename T>
struct DynamicStallState {
  std::array<T, 5> x{};  ///< x1, x2 [rad], x3 [C_L,p or C_n,p], x4 [f''], x5 [C_n vortex]
  double time_s = 0.0;
  // UAMod 5 vortex bookkeeping (discrete; switching is decided on values)
  bool vortex_on = false;
  bool below_threshold = true;
  bool positive_pressure = true;
  double sign_of_omega = 1.0;
  double vortex_begin_s = 0.0;
  // abm4 history: state derivatives at the last four step starts, newest first
  std::array<std::array<T, 5>, 4> xdot{};
  int steps = 0;  ///< steps advanced from the state this one started as
  // indicial: the targets of x3 and x4 (and C_n,fa) at this state, kept for the next step when it starts from
  // the inputs they were computed with (compared by value); cleared when a cutout blend moves the state.
  std::array<T, 3> targets{};
  std::array<double, 5> targets_input{};
  bool targets_valid = false;
};

/// An input with what depends on it alone computed once: the parameters at its Reynolds number, Tu, the
/// limited Tu omega, the cutout weight. `periodic_solution` and `run_time_series` prepare each sample once;
/// a caller that steps the model itself may do the same (`DynamicStallModel::prepare`).
template <typename T>
struct PreparedInput {
  DynamicStallInput<T> u;
  UaParametersAt<T> p;
  T tu = 0.0;      ///< c / (2 V) (limited as the options say)
  T veff = 0.0;    ///< the speed that sets ds (V itself unless a limit applies)
  T tw = 0.0;      ///< Tu omega, limited to +-max_tu_omega
  T weight = 1.0;  ///< cutout weight (1: dynamic stall fully on)
};

/// Coefficients and trace channels at one sample.
template <typename T>
struct DynamicStallOutput {
  T cl = 0.0, cd = 0.0, cm = 0.0;  ///< about the quarter chord, nose-up positive
  T cn = 0.0, cc = 0.0;            ///< projected with alpha_ac
  T alpha_e_rad = 0.0;             ///< effective angle of attack
  T f = 1.0;                       ///< dynamic separation point x4 (clipped to [0, 1])
  T f_st_alpha_e = 1.0;            ///< static separation point at alpha_E
  T c_fs_alpha_e = 0.0;            ///< fully separated C_L (C_n for hgm_vortex) at alpha_E
  T c_fa_alpha_e = 0.0;            ///< fully attached C_L (C_n) at alpha_E
  /// Parts of the circulatory C_L (hgm, oye) or C_n (hgm_vortex): f C_fa, (1 - f) C_fs, the vortex x5,
  /// and the apparent-mass term pi Tu omega; they add up to C_L (hgm) or C_n (hgm_vortex) before the cutout
  /// blend. oye has no apparent-mass term.
  T circulatory = 0.0, separated = 0.0, vortex = 0.0, apparent_mass = 0.0;
  T tu_s = 0.0;               ///< c / (2 V)
  T reduced_frequency = 0.0;  ///< |omega| c / (2 V)
  T ua_weight = 1.0;          ///< 1 = dynamic stall fully on; < 1 blended towards static (cutout)
  std::array<T, 5> states{};  ///< x1..x5 at this sample
  bool vortex_on = false;
  int reynolds_clamped = 0;   ///< -1 / +1 when the Re lay outside the usable tables' range
};

class DynamicStallModel {
 public:
  /// Throws AerofoilError for an invalid aerofoil, std::invalid_argument for bad options, a chord <= 0 or
  /// an aerofoil with no table usable for dynamic stall.
  DynamicStallModel(const Aerofoil& aerofoil, double chord_m, const DynamicStallOptions& options = {});

  const DynamicStallOptions& options() const { return opt_; }
  const DynamicStallTables& tables() const { return tables_; }
  double chord_m() const { return chord_; }

  /// OpenFAST's initial state (HGM_Steady): x1 = A1 alpha_34, x2 = A2 alpha_34, x3 its steady value,
  /// x4 = f_st(alpha_34), x5 = 0, at time t.
  template <typename T>
  DynamicStallState<T> steady_state(const DynamicStallInput<T>& u, double time_s = 0.0) const;
  /// Advances the state from its time t to t + dt; u0 are the inputs at t, u1 at t + dt.
  template <typename T>
  void advance(DynamicStallState<T>& x, const DynamicStallInput<T>& u0, const DynamicStallInput<T>& u1,
               double dt_s) const;
  /// Outputs at the state's time for the inputs at that time.
  template <typename T>
  DynamicStallOutput<T> output(const DynamicStallState<T>& x, const DynamicStallInput<T>& u) const;

  /// The same three operations on prepared inputs (identical results, less work per step).
  template <typename T>
  PreparedInput<T> prepare(const DynamicStallInput<T>& u) const;
  /// The same with the parameters at u.reynolds already known (`tables().parameters(u.reynolds)`).
  template <typename T>
  PreparedInput<T> prepare(const DynamicStallInput<T>& u, const UaParametersAt<T>& p) const;
  template <typename T>
  DynamicStallState<T> steady_state(const PreparedInput<T>& u, double time_s = 0.0) const;
  template <typename T>
  void advance(DynamicStallState<T>& x, const PreparedInput<T>& u0, const PreparedInput<T>& u1, double dt_s) const;
  template <typename T>
  DynamicStallOutput<T> output(const DynamicStallState<T>& x, const PreparedInput<T>& u) const;

  /// The start `periodic_solution` uses: the periodic solution of the indicial recursions at sample 0,
  /// state by state in closed form (each is linear in its own state once the states before it are known:
  /// x1, x2 from alpha; x3 from alpha_E; x4 from alpha_F), x5 = 0. Exactly periodic for hgm and oye with the
  /// indicial integrator while the cutout blend stays off (|alpha_ac| below 40 deg); a start otherwise.
  template <typename T>
  DynamicStallState<T> periodic_start(std::span<const PreparedInput<T>> u, std::span<const double> dt_s) const;
  /// The same closed form at every sample: states[j] = x1..x5 at sample j. Returns true when it is the
  /// periodic solution of the march itself (to round-off): hgm or oye, the indicial integrator, the cutout
  /// weight 1 at every sample (no blend towards the static state) and the angle history closing without a
  /// turn through 2 pi. Each state then follows from the ones before it alone (x1, x2 are linear in alpha;
  /// x3 in its target along alpha_E; x4 in f_st(alpha_F), a convex combination that clip01 leaves alone),
  /// so the march from states[0] reproduces states[j]. hgm_vortex's switched vortex x5 has no closed form.
  template <typename T>
  bool periodic_states(std::span<const PreparedInput<T>> u, std::span<const double> dt_s,
                       std::vector<std::array<T, 5>>* states) const;

 private:
  template <typename T>
  std::array<T, 5> derivative(const std::array<T, 5>& x, const PreparedInput<T>& u, bool vortex_on) const;
  template <typename T>
  T alpha_f(const std::array<T, 5>& x, const T& alpha_34, const T& alpha_e, const UaParametersAt<T>& p) const;
  template <typename T>
  T tu_of(const T& speed) const;
  template <typename T>
  T ua_weight(const DynamicStallInput<T>& u, const UaParametersAt<T>& p) const;
  template <typename T>
  void after_step(DynamicStallState<T>& s, const PreparedInput<T>& u, double t_switch) const;

  DynamicStallOptions opt_;
  DynamicStallTables tables_;
  double chord_;
};

// --- The aerofoil on its own: a time series, as OpenFAST's UnsteadyAero driver runs it. ---

/// Inputs at sample times (SI: s, rad, m/s, rad/s); all vectors the same length.
struct AerofoilTimeSeries {
  std::vector<double> time_s, alpha_34_rad, speed_m_s, pitch_rate_rad_s, alpha_ac_rad, reynolds;
};

struct DriverSample {
  double time_s = 0.0;
  DynamicStallInput<double> input;
  DynamicStallOutput<double> output;  ///< from the state at this sample (before the step to the next)
};

/// Runs a time series: the state starts steady at the first sample, each sample's outputs come from the
/// state at that sample (OpenFAST's timing), and `substeps` equal steps are taken between samples with the
/// inputs interpolated linearly. Throws std::invalid_argument naming the sample for unequal lengths, no
/// samples, non-finite values, times not strictly increasing, a speed or Reynolds number <= 0.
std::vector<DriverSample> run_time_series(const DynamicStallModel& model, const AerofoilTimeSeries& series,
                                          int substeps = 1);

/// Sinusoidal pitching about mid-chord in a straight stream, as OpenFAST's driver SimMod 1 builds it:
/// alpha_ref = mean + amplitude sin(2 pi f t) with k = pi f c / U, omega = d(alpha_ref)/dt, the quarter
/// chord as aerodynamic centre: alpha_ac = atan2(U sin(alpha_ref) - omega c / 4, U cos(alpha_ref)),
/// alpha_34 = atan2(U sin(alpha_ref) + omega c / 4, U cos(alpha_ref)), V = the three-quarter-chord speed,
/// Re = U c / nu (constant, as the driver sets it). Samples at t = n dt, n = 0 .. cycles * steps_per_cycle - 1;
/// the phase is computed from the sample index as the driver computes it.
struct SinusoidalPitching {
  double mean_deg = 0.0;
  double amplitude_deg = 10.0;
  double reduced_frequency = 0.1;  ///< k = pi f c / U = omega_pitch c / (2 U)
  double cycles = 6.0;
  int steps_per_cycle = 1440;
  double speed_m_s = 6.8;
  double kinematic_viscosity_m2_s = 1.5e-5;
};
/// Throws std::invalid_argument for non-positive chord, speed, k, cycles or steps.
AerofoilTimeSeries sinusoidal_pitching(const SinusoidalPitching& s, double chord_m);

// --- Periodic solution over one revolution (MODEL 11.2). ---

struct PeriodicOptions {
  double tolerance = 1e-8;    ///< on the largest change of C_L, C_D or C_M at any sample between revolutions
  int max_revolutions = 200;
  /// Take the closed form (`DynamicStallModel::periodic_states`) where it is exact instead of marching:
  /// the outputs at every sample from the closed-form states, zero revolutions. Elsewhere (hgm_vortex, a
  /// cutout blend, abm4) the march runs as without it. Off: always march (the second revolution checks).
  bool closed_form = false;
};

template <typename T>
struct PeriodicSolution {
  std::vector<DynamicStallOutput<T>> outputs;  ///< the last revolution, one per sample
  DynamicStallState<T> start;                  ///< the state at sample 0 of the last revolution
  int revolutions = 0;   ///< revolutions marched (at least 2; 0 when the closed form was taken)
  double residual = 0.0; ///< the last revolution's change
  bool converged = false;
};

/// Marches a periodic input history (N samples, one revolution; dt_s[j] is the time from sample j to
/// sample j + 1, the last one back to sample 0) revolution after revolution until the outputs change by less
/// than the tolerance. The start is `DynamicStallModel::periodic_start`: x1, x2 from the closed-form periodic
/// solution of their linear recursion, as indicial.cc solves MODEL 4.2, then x3 and x4 the same way given
/// the states before them, x5 = 0. For hgm and oye with the indicial integrator (and no cutout blend) the
/// first revolution is then periodic and the march stops after the second, which checks it.
/// For Jet scalars the derivatives are carried through the march: they are those of the marched map, which
/// converge to the periodic solution's at the same geometric rate as the values (the residual bounds both).
/// Throws std::invalid_argument for fewer than 2 samples, mismatched lengths or dt <= 0.
template <typename T>
PeriodicSolution<T> periodic_solution(const DynamicStallModel& model, std::span<const DynamicStallInput<T>> samples,
                                      std::span<const double> dt_s, const PeriodicOptions& options = {});
/// The same on prepared inputs (`DynamicStallModel::prepare`), e.g. when the caller has the parameters.
template <typename T>
PeriodicSolution<T> periodic_solution(const DynamicStallModel& model, std::span<const PreparedInput<T>> samples,
                                      std::span<const double> dt_s, const PeriodicOptions& options = {});
/// The same into `out`, reusing its buffers (a caller that solves many revolutions allocates once).
template <typename T>
void periodic_solution(const DynamicStallModel& model, std::span<const PreparedInput<T>> samples,
                       std::span<const double> dt_s, const PeriodicOptions& options, PeriodicSolution<T>* out);
/// The same from a given state at sample 0, e.g. the previous solution's `start` when an outer iteration
/// (the inflow) changes the inputs a little: the march then usually needs only its two checking revolutions.
template <typename T>
PeriodicSolution<T> periodic_solution(const DynamicStallModel& model, std::span<const DynamicStallInput<T>> samples,
                                      std::span<const double> dt_s, const DynamicStallState<T>& start,
                                      const PeriodicOptions& options = {});

}  // namespace cyclo::rotor
