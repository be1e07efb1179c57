// The whole cycloidal rotor in one 2D vortex field (issue 17): every blade an LDVM thin aerofoil
// (ldvm.h) in its own rotating and pitching frame, in hover (no free stream: the rotor's own wake
// carries the momentum).
//
//   const RotorGeometry g;                                   // Bath rig
//   const EccentricLinkage link(g);
//   const PitchSchedule schedule(link, link.eccentricity_for_peak(40 * kRadPerDeg), 0.0);
//   VortexRotorResult r = run_vortex_rotor(g, AirProperties{}, 600.0, schedule, VortexRotorOptions{});
//   // r.mean.ct, r.ctx[3] (4/Rev), r.blades[q].normal_n[j], r.hub.fx_n[j], r.snapshots ...
//
// Kinematics and signs are MODEL 1, 3 and 4.1: blade q (q = 0..Nb-1) at psi_q = omega t + 2 pi q / Nb,
// pivot p = R r(psi_q), pitch theta(psi_q) from the schedule (theta' = omega dtheta/dpsi), chord unit
// vector c = cos(theta) t + sin(theta) r (towards the leading edge), so its direction is
// phi = psi_q + pi/2 - theta and turns at omega - theta'; n = -sin(theta) t + cos(theta) r. The
// three-quarter-chord point is not singled out: the thin-aerofoil boundary condition is met at every
// collocation point, so flow curvature and pitch rate enter through the downwash W(x) itself.
//
// Time marching: dt = 2 pi / (omega N_psi), the rotor started impulsively from rest at psi = 0. After
// each revolution the hub-load coefficients' mean and harmonics 1..harmonic_count (C_Tx, C_Ty) are
// compared with the previous revolution's; the run stops when the largest change is below
// `periodicity_tolerance` (C_T units) after at least `min_revolutions`, or at `max_revolutions`
// (then `converged` is false and the last revolution is reported as it is). The reported series are
// the last revolution (or the phase average of the last `average_revolutions`), sampled at blade 1's
// azimuth psi_j = 2 pi j / N_psi (j = 0..N-1), as MODEL 7. Where the flow does not settle (large
// pitch), `periodicity` kStandardError averages every revolution after `transient_revolutions` and
// stops when the standard error of that average is below `standard_error_tolerance` (see the option).
//
// Hub loads: F = sum_q F_q (aerodynamic, as MODEL 4.3); torque about +Z = sum_q (p_q x F_q)_z (as the
// blade-element model) plus the blades' pitching moments about their pitch axes (-M_pivot, as
// nose-up turns the chord clockwise seen from +Z); P = -omega mean(Q_z).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "cyclo/rotor/kinematics.h"
#include "cyclo/rotor/model.h"
#include "cyclo/rotor/rotor.h"
#include "cyclo/rotor/vortex/ldvm.h"

namespace cyclo::rotor::vortex {

/// Default critical LESP for the NACA 0018 at a chord Reynolds number of order 3e4.
///
/// No published LESP_crit for the NACA 0018 at this Reynolds number was found. Two routes give the
/// same value to within 0.01: (1) Ramesh et al. (2014) found LESP_crit = 0.18 for the SD7003 (8.5 %
/// thick, rounded leading edge) at Re = 3e4 (their case 1, pitch ramp-return about the leading edge,
/// K = 0.11), the nearest published case in aerofoil and Reynolds number; (2) in steady flow the LESP
/// of a symmetric thin aerofoil is its incidence, A0 = alpha, and LDVM's criterion reads as leading-edge
/// separation at the static stall angle; the NACA 0018 at Re = 2-5e4 stalls near 10 deg (MODEL 11),
/// A0 = 0.175. 0.18 is used. It is an input (VortexRotorOptions::lesp_critical).
inline constexpr double kNaca0018LespCritical = 0.18;

struct VortexRotorOptions {
  /// N_psi (2 deg steps: the blade travels 0.07 c per step); a multiple of the blade count keeps the
  /// blades on one grid. The mean C_T at 10 deg moves by 5 % from 120 to 360 steps (README).
  int steps_per_revolution = 180;
  int chord_points = 40;   ///< collocation points per blade (LDVM: 70)
  int fourier_terms = 20;  ///< A_1..A_K of the bound vorticity (LDVM: 35)
  bool leading_edge_shedding = true;
  double lesp_critical = kNaca0018LespCritical;
  /// The starting vortices at infinity (ldvm.h): without this, the starting vortices of the blades'
  /// mean (flow-curvature) circulation orbit the rotor and act on it like a cross-flow for many
  /// revolutions.
  bool start_vortex_at_infinity = true;
  /// Vatistas core radius as a multiple of the distance a blade travels in one step, omega R dt: LDVM's
  /// 0.02 c core is 1.3 x its 0.015 c step (Ramesh et al. 2014).
  double core_radius_factor = 1.3;
  /// Shedding: a new vortex goes this fraction of the way from its edge to the previous one, and is
  /// a point vortex (core newborn_core_factor x omega R dt) in its first step (ldvm.h).
  double shed_fraction = 0.2;
  double newborn_core_factor = 0.05;
  /// Lifting-line (elliptic) finite-span correction with AR = S / c (ldvm.h), as the blade-element
  /// model's 3D lift slope (5.23) and induced drag; false = a purely 2D rotor.
  bool finite_span = true;
  /// Wake control (ldvm.h). Amalgamation: merge neighbours of a sheet when the quadrupole the merge
  /// drops is below this fraction of the merged vortex's own velocity at the nearest blade or the
  /// blade circle; 0 = never. README: at 10 deg, 1e-3 moves the 4/Rev by less than 1 %.
  double amalgamation_tolerance = 1e-3;
  double amalgamation_min_distance_chords = 1.0;  ///< no merging this close to a blade or the blade circle
  double drop_radius_radii = 30.0;  ///< drop vortices beyond this radius from the axis; 0 = never
  int min_revolutions = 6;
  int max_revolutions = 12;
  /// When the march stops (README, "Periodicity"):
  /// - kChange: the revolution-to-revolution change of the hub-load signature (the mean and harmonics
  ///   1..harmonic_count of C_Tx, C_Ty) is below periodicity_tolerance after at least min_revolutions;
  ///   the report is the phase average of the last average_revolutions. Meaningful where the flow
  ///   settles to a periodic state (small pitch).
  /// - kStandardError: every revolution after the first transient_revolutions enters the phase
  ///   average; the march stops when the standard error of the phase-averaged signature
  ///   (VortexConvergence::standard_error: the revolution-to-revolution standard deviation of each
  ///   component over the square root of the revolutions averaged, corrected for their lag-1
  ///   correlation; the largest component) is below standard_error_tolerance, after at least
  ///   min_revolutions and 3 averaged revolutions. Meaningful where the flow does not settle
  ///   (leading-edge shedding at large pitch is chaotic in a 2D inviscid field): the answer is the
  ///   average, and its standard error says how well the revolutions marched pin it down.
  /// Either way, at max_revolutions the march stops with converged false.
  enum class Periodicity { kChange, kStandardError };
  Periodicity periodicity = Periodicity::kChange;
  double periodicity_tolerance =
      2e-3;  ///< C_T units, on the mean and harmonics 1..harmonic_count of C_Tx, C_Ty
  double standard_error_tolerance = 0.01;  ///< C_T units (kStandardError; README: 40 deg needs ~1000 revolutions)
  int transient_revolutions = 4;           ///< revolutions left out of the phase average (kStandardError)
  /// The reported series, means and harmonics are the phase average over the last this many
  /// revolutions (1 = the last revolution; kChange only: kStandardError averages every revolution
  /// after the transient). Where the flow does not settle the average is what a rig's phase-locked
  /// average measures; the convergence record still compares single revolutions.
  int average_revolutions = 4;
  int harmonic_count = 16;           ///< harmonics reported, n = 1..this
  int vibration_harmonic_count = 4;  ///< K: z holds k Nb/Rev for k = 1..K (MODEL 7)
  int snapshot_count = 0;            ///< flow pictures over the reported revolution, evenly spaced in azimuth
  Vec2 free_stream_m_s;              ///< a uniform free stream (inertial); zero in hover
  SummationOptions summation;
  /// Called on the marching thread before each revolution with the revolutions done so far and the most
  /// the march will run (max_revolutions): progress, and a cancellation point (it may throw; the march
  /// then stops and the exception propagates). Empty: none.
  std::function<void(int done, int most)> on_revolution;

  bool IsValid(std::string* why) const;
};

/// One blade over the reported revolution; sample j is at blade 1's azimuth 2 pi j / N.
struct VortexBladeHistory {
  std::vector<double> psi_rad;           ///< this blade's azimuth
  std::vector<double> theta_rad;         ///< its pitch
  std::vector<double> normal_n;          ///< along n (outward normal), N
  std::vector<double> chordwise_n;       ///< along c (towards the leading edge): suction less induced drag, N
  std::vector<double> fx_n, fy_n;        ///< inertial
  std::vector<double> moment_n_m;        ///< about the pitch axis, nose-up positive
  std::vector<double> circulation_m2_s;  ///< bound circulation, clockwise positive in the chord frame
  std::vector<double> a0, a1, a2, a3;    ///< Fourier coefficients (normalised with omega R)
  std::vector<std::uint8_t> lev;         ///< 1 where a leading-edge vortex was shed
};

struct VortexHubHistory {
  std::vector<double> psi_rad;
  std::vector<double> fx_n, fy_n, torque_n_m;  ///< torque about +Z, pitching moments included
  std::vector<double> ctx, cty, cq;
};

/// The hub loads of one revolution on its own (C_T units): the mean and harmonics 1..harmonic_count.
struct VortexRevolutionLoads {
  double ctx = 0.0, cty = 0.0;
  std::vector<Harmonic> ctx_harmonics, cty_harmonics;
};

struct VortexConvergence {
  int revolutions = 0;
  bool converged = false;
  /// "change" or "standard_error": the criterion the march used (VortexRotorOptions::periodicity).
  std::string criterion = "change";
  double last_change = 0.0;                   ///< C_T units
  int averaged_revolutions = 1;               ///< revolutions in the reported phase average
  int first_averaged_revolution = 1;          ///< the first of them (1-based)
  /// Standard error of the reported phase average (C_T units): for each component of the signature
  /// (mean and harmonics 1..harmonic_count of C_Tx and C_Ty), the revolution-to-revolution sample
  /// standard deviation over the averaged revolutions divided by the square root of their number,
  /// times sqrt((1 + r1) / (1 - r1)) for the component's lag-1 autocorrelation r1 over those
  /// revolutions (clamped to [0, 0.9]: an AR(1) model of the revolutions' memory; at 40 deg the mean
  /// C_Tx, C_Ty have r1 ~ 0.7, README); the largest component. 0 with fewer than 2 averaged
  /// revolutions; with few of them r1, and so the standard error, is itself uncertain.
  double standard_error = 0.0;
  double lag1_correlation = 0.0;   ///< the largest r1 used for standard_error
  double standard_error_ct = 0.0;  ///< the same for the mean C_T (from ct_per_revolution)
  /// The same for the Nb/Rev harmonic (the blade passage, 4/Rev for four blades), the largest of its
  /// sine and cosine parts in C_Tx and C_Ty.
  double standard_error_blade_passage = 0.0;
  /// standard_error after each revolution that entered the average (0 while fewer than 2 had).
  std::vector<double> standard_error_per_revolution;
  std::vector<double> change_per_revolution;  ///< from the second revolution on
  std::vector<double> ct_per_revolution;      ///< mean C_T of every revolution
  std::vector<VortexRevolutionLoads> per_revolution;  ///< every revolution's own hub loads
  double kelvin_residual_max = 0.0;  ///< max over steps of |bound + free + dropped| circulation, m^2/s
  /// Mean hub force over the reported revolution from the change of the vortical impulse,
  /// -S (P_end - P_start) / T (ldvm.h): the momentum the wake took, against the pressure integral's
  /// mean.mean.fx_n, fy_n.
  Vec2 impulse_force_n;
  /// Mean of the blades' lifting-line induced drag over the reported revolution (a 3D force the 2D
  /// wake's impulse does not see): mean hub force = impulse_force_n + induced_drag_force_n.
  Vec2 induced_drag_force_n;
};

struct WakeSummary {
  std::size_t free_vortices = 0;  ///< at the end
  std::size_t max_free_vortices = 0;
  long merged = 0, dropped = 0;
  double dropped_circulation_m2_s = 0.0;
  int max_coupling_sweeps = 0;
  bool coupling_converged = true;
};

/// The vortex field and the blades at one step.
struct FlowSnapshot {
  double time_s = 0.0;
  double psi_rad = 0.0;  ///< blade 1's azimuth
  double rotor_radius_m = 0.0;
  std::vector<std::array<Vec2, 2>> blades;  ///< leading and trailing edge of each blade
  std::vector<Vec2> pivots;
  std::vector<FreeVortex> vortices;
};

struct VortexRotorResult {
  double omega_rad_s = 0, tip_speed_m_s = 0, density_kg_m3 = 0, time_step_s = 0, core_radius_m = 0;
  long steps = 0;
  MeanLoads mean;                      ///< as the blade-element model's (end-plate power not included)
  std::vector<Harmonic> ctx, cty, cq;  ///< n = 1..max(harmonic_count, K Nb)
  Vibration vibration;                 ///< MODEL 7's z, J, V
  std::vector<VortexBladeHistory> blades;
  VortexHubHistory hub;
  VortexConvergence convergence;
  WakeSummary wake;
  std::vector<FlowSnapshot> snapshots;  ///< of the reported revolution
  double elapsed_s = 0.0;               ///< wall-clock time of the run
};

/// Marches the rotor to a periodic state. Throws std::invalid_argument for an invalid rotor, air, rpm
/// or options (the message names the field), GeometryError if the schedule cannot be realised.
VortexRotorResult run_vortex_rotor(const RotorGeometry& rotor, const AirProperties& air, double rpm,
                                   const PitchSchedule& schedule, const VortexRotorOptions& options);

/// The pitch of blade q (0..Nb-1) at sample j (0..N_psi-1) of the revolution, that is at blade azimuth
/// 2 pi (j / N_psi + q / Nb): theta, dtheta/dpsi (d2theta/dpsi2 is not used).
using BladePitch = std::function<PitchState<double>(int blade, int sample)>;

/// The same march with the pitch given per blade and sample (the rotor model's kinematics table,
/// HHC inputs included). Throws std::invalid_argument as above.
VortexRotorResult run_vortex_rotor(const RotorGeometry& rotor, const AirProperties& air, double rpm,
                                   const BladePitch& pitch, const VortexRotorOptions& options);

}  // namespace cyclo::rotor::vortex
