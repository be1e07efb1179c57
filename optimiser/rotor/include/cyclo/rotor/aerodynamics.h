// The aerodynamics stage of the revolution (MODEL.md 4, 11.1-11.2), a plug-in at two levels.
//
// Per blade, BladeAerodynamics<T>: the flow at every sample of one periodic revolution in, section
// coefficients C_L, C_D, C_M out. This is where attached flow ("attached", MODEL 4.2), aerofoil tables
// and dynamic stall go. The flow is computed once per blade by blade_flow() (MODEL 4.1):
//
//   chord and normal   c = cos(theta) t + sin(theta) r,   n = -sin(theta) t + cos(theta) r
//   relative air at 3/4 chord, chord frame (d34 = (0.75 - x_p) c, v_air from the inflow stage)
//     w_c = v_air.c - omega R cos(theta)
//     w_n = v_air.n + omega R sin(theta) - d34 (omega - theta')
//   alpha = atan2(w_n, -w_c),   V = |w|,   ds_j = (V_j + V_{j-1}) dt / c  (semichords, trapezoidal 2 V dt / c)
//
// and, when the model asks for them (FlowNeeds):
//   mid_chord_rate       d(alpha at mid-chord)/dt (rad/s), analytic: the frame turns at omega - theta'
//   pitch_axis_velocity  w at the pitch axis: (w_c, v_air.n + omega R sin(theta))
//   curvature            the flow-curvature part of alpha, alpha - atan2(w_n + d34 omega, -w_c): the part
//                        the chord frame's turn at omega puts into the 3/4-chord angle (MODEL 11.1's
//                        virtual camber). The rest is the pitch-axis flow angle plus the pitch-rate part.
//
// Worked example (Bath rig, 600 RPM, theta = 0, still air): omega = 62.83 rad/s, w_c = -6.283 m/s,
// w_n = -d34 omega = -1.571 m/s, alpha = -atan(d34 / R) = -14.04 deg (all of it curvature), V = 6.476 m/s,
// ds = 0.0720 semichords per 1 deg step.
//
// Per rotor, RotorAerodynamics<T>: the whole rotor's kinematics and air field in, per blade grid and
// sample the force on the blade (chord-frame components, N) and its moment about the pitch axis out.
// Coupled models (a free vortex wake couples every blade with the wake) implement this directly.
// BladeElementRotor<T> adapts a BladeAerodynamics<T> to it: one blade_flow() and one evaluate() per
// computed blade grid (shifted blades reuse blade 1's, see revolution.h), then MODEL 4.3:
//
//   q = 0.5 rho V^2 c S,   F = q (C_L l + C_D w / V),   l = sin(alpha) c + cos(alpha) n
//   f_c = q (C_L sin(alpha) - C_D cos(alpha)),   f_n = q (C_L cos(alpha) + C_D sin(alpha)),   M_p = C_M q c
//
// The forces act at the pitch axis (MODEL 4.3). The moment is about the pitch axis, nose-up positive
// (increasing theta, MODEL 11.4); C_M is therefore about the pitch axis too (a table about the quarter
// chord is transferred by its model). Units: SI, angles in rad, rates per second.
//
// Calls are per revolution (virtual), never per sample. evaluate() is const and may run concurrently
// on several threads: a model keeps no state between calls (a marching model marches inside one call).
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "cyclo/rotor/revolution.h"

namespace cyclo::rotor {

/// Optional parts of the flow a model asks blade_flow() for (the rest is always computed).
struct FlowNeeds {
  bool mid_chord_rate = false;
  bool pitch_axis_velocity = false;
  bool curvature = false;
};

/// The flow at every sample of one periodic revolution of one blade (sample j at the blade's own
/// azimuth grid.psi[j], time j dt).
template <typename T>
struct BladeFlow {
  int samples = 0;
  double dt_s = 0.0;
  double chord_m = 0.0;
  const BladeGrid* grid = nullptr;                  ///< psi, sin/cos psi of each sample
  std::span<const KinematicsSample<T>> kinematics;  ///< sin/cos theta, theta', theta'' of each sample
  std::vector<T> alpha;           ///< quasi-steady three-quarter-chord angle of attack (rad)
  std::vector<T> sin_alpha, cos_alpha;
  std::vector<T> speed;           ///< V (m/s)
  std::vector<T> ds;              ///< semichords travelled from sample j-1 to j (j = 0 wraps to N-1)
  std::vector<T> dalpha_mid;      ///< mid-chord angle rate (rad/s); FlowNeeds::mid_chord_rate, else empty
  std::vector<T> w_c_pitch_axis;  ///< relative air at the pitch axis, chord frame (m/s); FlowNeeds::pitch_axis_velocity
  std::vector<T> w_n_pitch_axis;
  std::vector<T> alpha_curvature; ///< flow-curvature part of alpha (rad); FlowNeeds::curvature
};

/// A named per-sample series a model reports for the time history (double values of blade 1).
struct TraceChannel {
  std::string name;
  std::vector<double> values;
};

/// Where blade 1 stalls over the revolution (table models; `available` false for "attached"). Separated:
/// the separation point f (the dynamic state x4 for "dynamic_stall", f_st at the table angle for
/// "quasi_steady_table") below kSeparatedBelow.
struct StallSummary {
  static constexpr double kSeparatedBelow = 0.7;
  bool available = false;
  double separated_fraction = 0.0;  ///< fraction of the revolution's samples with f < 0.7
  /// Azimuth ranges (blade 1's own azimuth, rad, in [0, 2 pi)) of the separated runs, in order; a run that
  /// wraps through psi = 0 has begin > end. Begin and end are the first and last separated samples.
  std::vector<std::pair<double, double>> ranges_rad;
  double min_f = 1.0;
  double peak_alpha_rad = 0.0;        ///< peak |alpha| of the quasi-steady three-quarter-chord angle (MODEL 4.1)
  double peak_alpha_at_rad = 0.0;     ///< the azimuth of that peak
  double peak_table_alpha_rad = 0.0;  ///< peak |angle the table is read at| (lagged, 2D, camber removed)
};

namespace vortex {
struct FlowSnapshot;  // vortex/rotor.h
}

/// How a model reached its periodic state (zero for closed-form periodic models such as "attached").
struct AeroStatistics {
  int revolutions = 0;               ///< revolutions marched (the largest over the blades)
  double periodicity_residual = 0.0; ///< the model's own measure at the last revolution (the largest)
  bool converged = true;             ///< false when a march stopped at its revolution limit
  int reynolds_clamped_samples = 0;  ///< samples whose Re lay outside the tables' range (all computed blades)
  StallSummary stall;                ///< blade 1
  // "vortex" only (zero and empty for the other models):
  long free_vortices = 0;            ///< free vortices in the field at the end of the march
  /// The march's record (vortex/rotor.h VortexConvergence): the last revolution-to-revolution change and
  /// the standard errors of the reported phase average (C_T units: the largest component, the mean C_T,
  /// the blade-passage harmonic), whichever criterion stopped it.
  double last_change = 0.0;
  double standard_error = 0.0;
  double standard_error_ct = 0.0;
  double standard_error_blade_passage = 0.0;
  int averaged_revolutions = 0;
  double lev_fraction = 0.0;         ///< fraction of blade 1's march steps (reported revolution) shedding at its leading edge
  /// The flow at VortexModelOptions::flow_frames azimuths of the last revolution (vortex/svg.h draws them).
  std::shared_ptr<const std::vector<vortex::FlowSnapshot>> flow;
};

/// What a marched aerodynamics model ("vortex") calls on the evaluating thread before each revolution:
/// the revolutions done and the most it will march. It may throw (a cancelled job, a passed deadline) to
/// stop the evaluation; the exception propagates out of RotorModel::evaluate. Installed for the calling
/// thread while a ScopedMarchObserver lives (nested ones restore the outer one); none by default.
using MarchObserver = std::function<void(int done, int most)>;

class ScopedMarchObserver {
 public:
  explicit ScopedMarchObserver(MarchObserver f) : f_(std::move(f)), previous_(slot()) { slot() = &f_; }
  ~ScopedMarchObserver() { slot() = previous_; }
  ScopedMarchObserver(const ScopedMarchObserver&) = delete;
  ScopedMarchObserver& operator=(const ScopedMarchObserver&) = delete;
  /// The calling thread's innermost observer, or null.
  static const MarchObserver* current() { return slot(); }

 private:
  static const MarchObserver*& slot() {
    thread_local const MarchObserver* s = nullptr;
    return s;
  }
  MarchObserver f_;
  const MarchObserver* previous_;
};

/// Periodic section coefficients per sample, plus trace channels when asked.
template <typename T>
struct SectionCoefficients {
  std::vector<T> cl, cd;
  std::vector<T> cm;                  ///< about the pitch axis, nose-up positive; empty = zero moment
  std::vector<TraceChannel> channels; ///< e.g. "alpha_e", "f", "cl_circulatory"; only when trace is set
  AeroStatistics statistics;
};

template <typename T>
class BladeAerodynamics {
 public:
  virtual ~BladeAerodynamics() = default;
  /// The optional flow quantities evaluate() reads.
  virtual FlowNeeds needs() const { return {}; }
  /// Fills out->cl, cd (and cm, channels, statistics) for every sample of `flow`. `trace`: the
  /// caller keeps blade 1's time history, so fill `channels`.
  virtual void evaluate(const BladeFlow<T>& flow, bool trace, SectionCoefficients<T>* out) const = 0;
};

/// The whole rotor, for RotorAerodynamics.
template <typename T>
struct RotorAeroInput {
  const BladeLayout& layout;
  const Kinematics<T>& kinematics;
  const AirField<T>& air;
  bool trace = false;  ///< fill RotorForces::trace for blade 1
};

/// Force on one blade at the pitch axis over one revolution.
template <typename T>
struct BladeForces {
  std::vector<T> f_c, f_n;  ///< chord-frame components (N): along c and along n
  std::vector<T> m_p;       ///< moment about the pitch axis (N m, nose-up positive); empty = zero
};

template <typename T>
struct RotorForces {
  std::vector<BladeForces<T>> grids;  ///< like the layout's grids; empty for shifted ones
  /// Blade 1 when asked (N values each): "alpha", "speed", "cl", "cd" (the time history reads these;
  /// one a coupled model leaves out is reported as NaN), then the model's own ("alpha_e", ...).
  std::vector<TraceChannel> trace;
  AeroStatistics statistics;
};

template <typename T>
class RotorAerodynamics {
 public:
  virtual ~RotorAerodynamics() = default;
  virtual void evaluate(const RotorAeroInput<T>& in, RotorForces<T>* out) const = 0;
};

/// Geometry the flow stage needs, copied from a ModelContext (models keep this, not the context).
struct FlowGeometry {
  double omega_rad_s = 0, radius_m = 0, chord_m = 0, dt_s = 0;
  double d34_m = 0;  ///< pitch axis to three-quarter chord, (0.75 - x_p) c
  double dh_m = 0;   ///< pitch axis to mid-chord, (0.5 - x_p) c
  static FlowGeometry of(const ModelContext& ctx);
};

/// The flow stage for blade grid q (MODEL 4.1, equations above): `kin` is that grid's kinematics.
/// Always fills alpha, sin/cos alpha, speed and ds; the rest as `needs` asks. Coupled models may call
/// it too.
template <typename T>
void blade_flow(const FlowGeometry& g, const BladeLayout& layout, std::size_t q,
                std::span<const KinematicsSample<T>> kin, const AirField<T>& air, FlowNeeds needs,
                BladeFlow<T>* out);

/// The generic adapter: a BladeAerodynamics per computed blade grid, forces by MODEL 4.3.
template <typename T>
class BladeElementRotor final : public RotorAerodynamics<T> {
 public:
  BladeElementRotor(const ModelContext& ctx, std::unique_ptr<BladeAerodynamics<T>> blade);
  void evaluate(const RotorAeroInput<T>& in, RotorForces<T>* out) const override;
  const BladeAerodynamics<T>& blade() const { return *blade_; }

 private:
  FlowGeometry geometry_;
  double q_per_v2_ = 0.0;  ///< 0.5 rho c S
  std::unique_ptr<BladeAerodynamics<T>> blade_;
  FlowNeeds needs_;
};

}  // namespace cyclo::rotor
