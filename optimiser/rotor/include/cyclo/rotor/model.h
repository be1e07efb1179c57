// The reduced-order unsteady blade-element model of a hovering cycloidal rotor (MODEL.md 4-7).
//
//   PerformanceCase c;                      // Bath rig defaults
//   c.rpm = 600;
//   c.eccentricity_m = EccentricLinkage(c.rotor).eccentricity_for_peak(40 * kRadPerDeg);
//   RotorModel model(c);
//   PerformanceResult r = model.evaluate();  // r.mean.ct = 0.2562, r.vibration.z, ...
//
// One element per blade at mid span. Blade loads act at the pitch axis; the three-quarter-chord
// point carries the flow-curvature and pitch-rate effects. One revolution runs in stages, each a
// plug-in chosen by name in ModelOptions (revolution.h lists them):
//
//   kinematics    pitch per blade grid and sample                      kinematics<T>()
//   inflow        state x -> air velocity at the blades; its own solve  InflowModel ("uniform")
//   aerodynamics  flow -> blade forces                                  RotorAerodynamics / BladeAerodynamics ("attached")
//   loads         blade forces -> hub series, by contribution          loads<T>()
//
// evaluate() solves the inflow (each iteration one revolution: "attached" finds its periodic state in
// closed form), then reports the mean loads, the harmonics and the vibration vector of the converged
// revolution.
//
// Identical blades run the same schedule of their own azimuth, so when N_psi q / Nb is an integer
// blade q's periodic history is blade 1's shifted by that many samples and is computed once.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "cyclo/rotor/aerodynamics.h"
#include "cyclo/rotor/case.h"
#include "cyclo/rotor/inflow.h"
#include "cyclo/rotor/jet.h"
#include "cyclo/rotor/kinematics.h"
#include "cyclo/rotor/loads.h"
#include "cyclo/rotor/rotor.h"
#include "cyclo/rotor/scalars.h"

namespace cyclo::rotor {


/// Fourier component of a periodic signal: f = mean + sum amplitude cos(n psi - phase).
struct Harmonic {
  int n = 0;
  double sine = 0.0;    ///< b_n = (2/N) sum f sin(n psi)
  double cosine = 0.0;  ///< a_n = (2/N) sum f cos(n psi)
  double amplitude = 0.0;
  double phase_rad = 0.0;  ///< atan2(b_n, a_n), in (-pi, pi]
};


/// sin and cos of 2 pi k / N for k = 0..N-1: the only angles a DFT over N samples needs.
struct TrigTable {
  explicit TrigTable(std::size_t n);
  std::vector<double> sin, cos;
};

/// Harmonics n = 1..count of samples taken at psi_j = 2 pi j / N.
std::vector<Harmonic> fourier(std::span<const double> samples, int count);
std::vector<Harmonic> fourier(std::span<const double> samples, int count, const TrigTable& table);
/// The same for three series of one length in one pass (a hub series' C_Tx, C_Ty and C_Q): each result is
/// fourier()'s to the bit (the same products summed in the same order); the table is read once for all three.
void fourier3(std::span<const double> x, std::span<const double> y, std::span<const double> q, int count,
              const TrigTable& table, std::vector<Harmonic>* hx, std::vector<Harmonic>* hy, std::vector<Harmonic>* hq);

/// Sine and cosine components of harmonic n, generic in the scalar (for exact derivatives).
template <typename T>
void fourier_component(std::span<const T> samples, int n, T* sine, T* cosine, const TrigTable& table);

struct MeanLoads {
  double ct = 0, ctx = 0, cty = 0, cp = 0, cq = 0;
  double fx_n = 0, fy_n = 0, thrust_n = 0;
  double thrust_direction_rad = 0;  ///< angle of the mean hub force from +X towards +Y
  double aero_power_w = 0, end_plate_power_w = 0, power_w = 0;
  double torque_n_m = 0;            ///< shaft torque required (positive driving)
  double power_loading_n_per_w = 0; ///< T / P
  double disc_loading_n_per_m2 = 0; ///< T / A_R
};


struct Vibration {
  std::vector<std::string> labels;  ///< ctx_s_4, ctx_c_4, cty_s_4, cty_c_4, ctx_s_8, ...
  std::vector<double> z;
  double j = 0;  ///< z^T z
  double v = 0;  ///< sqrt(J)
};

/// Periodic revolution sampled at the rotor azimuth grid (blade 1 azimuth psi_j = 2 pi j / N).
struct TimeHistory {
  std::vector<double> psi_rad;
  // Hub, SI and coefficients.
  std::vector<double> hub_fx_n, hub_fy_n, hub_torque_n_m, ctx, cty, cq;
  // Blade 1 (the others are the same function of their own azimuth).
  // alpha_e_rad is the aerodynamics model's "alpha_e" channel; a model without one (no lag) reports
  // the quasi-steady alpha there.
  std::vector<double> theta_rad, dtheta_rad_s, alpha_rad, alpha_e_rad, cl, cd, speed_m_s, blade_fx_n, blade_fy_n;
  /// The inflow along the orbit: the air velocity the inflow model gives at blade 1 (m/s, inertial X and Y;
  /// the same vector everywhere for uniform inflow, varying with azimuth for "dmst").
  std::vector<double> inflow_x_m_s, inflow_y_m_s;
  /// Blade 1's aerodynamic moment about the pitch axis (N m, nose-up positive; zero for a model without one,
  /// such as "attached", whose forces act at the pitch axis): M_aero of MODEL 11.4.
  std::vector<double> blade_moment_n_m;
  /// Every trace channel of the aerodynamics model for blade 1 ("alpha_e", ...), in its order.
  std::vector<TraceChannel> channels;
};

/// One hub-load series of the converged revolution as coefficients (MODEL 7, 11.3): "aerodynamic", each
/// extra contribution by its name ("inertial"), and "total" (their sum) when there is more than one.
struct HubLoadHarmonics {
  std::string name;
  double mean_ctx = 0, mean_cty = 0, mean_cq = 0;  ///< means (an inertial load of a periodic motion: zero)
  std::vector<Harmonic> ctx, cty, cq;              ///< n = 1..max(harmonic_count, K Nb), like PerformanceResult's
};

struct PerformanceResult {
  double omega_rad_s = 0, tip_speed_m_s = 0, density_kg_m3 = 0;
  double eccentricity_m = 0, eccentric_rotation_rad = 0;
  Extremum peak, trough;
  MeanLoads mean;
  InflowState inflow;
  std::vector<Harmonic> ctx, cty, cq;  ///< n = 1..max(harmonic_count, K Nb), of the hub series hub_loads names
  /// Every hub series side by side: aerodynamic, each extra contribution, total (when there are extras).
  std::vector<HubLoadHarmonics> hub_loads;
  Vibration vibration;
  TimeHistory history;  ///< filled when ModelOptions::time_history
  AeroStatistics aerodynamics;  ///< how the aerodynamics model reached the converged revolution
};


class RotorModel {
 public:
  /// Validates the case (throws InvalidField naming the field, validation.h, or GeometryError; an unknown model name is an
  /// std::invalid_argument naming the registered ones), tabulates the baseline kinematics and builds
  /// the selected models for every scalar they support.
  explicit RotorModel(PerformanceCase c);

  const PerformanceCase& performance_case() const { return case_; }
  const BladeLayout& layout() const { return layout_; }

  /// Full solve with the case's own harmonic inputs.
  PerformanceResult evaluate() const { return evaluate(case_.harmonics); }
  /// Full solve with other harmonic inputs on the same baseline (used by HHC). `start`, when given,
  /// warm-starts the inflow fixed point from a converged state (e.g. the baseline's); the
  /// convergence test is unchanged, so the answer agrees with a cold start to the inflow tolerance.
  PerformanceResult evaluate(std::span<const HarmonicInput> harmonics, const InflowState* start = nullptr) const;

  // --- kinematics stage -------------------------------------------------------------------------
  template <typename T>
  using Kinematics = rotor::Kinematics<T>;
  /// Pitch kinematics of every computed blade grid for given harmonic inputs (revolution.h).
  template <typename T>
  Kinematics<T> kinematics(std::span<const HarmonicInputT<T>> harmonics) const;
  /// A double kinematics table as Jet<2> constants (for the Newton Jacobian in the inflow).
  static Kinematics<Jet<2>> lift_kinematics(const Kinematics<double>& k) { return lift<Jet<2>>(k); }

  // --- aerodynamics and loads stages ------------------------------------------------------------
  /// One periodic revolution at an air field: the aerodynamics model's forces, then every hub-load
  /// contribution. `trace` (optional) receives blade 1's time history and the model's channels
  /// (the hub part is filled by evaluate()). Throws UnsupportedScalarError for a Jet when a selected
  /// model is double-only.
  template <typename T>
  RotorLoads<T> loads(const Kinematics<T>& kin, const AirField<T>& air, TimeHistory* trace = nullptr) const {
    RotorLoads<T> l = aerodynamic_loads<T>(kin, air, trace);
    add_extra_loads<T>(kin, &l);
    return l;
  }
  /// The aerodynamic contribution alone (what an inflow iteration needs: MODEL 5 and 11.5 are driven by the air
  /// loads), and the extra contributions with their total added to such loads afterwards. The inflow solve runs
  /// its iterations on the first and solve() adds the second once, at the converged revolution.
  template <typename T>
  RotorLoads<T> aerodynamic_loads(const Kinematics<T>& kin, const AirField<T>& air, TimeHistory* trace = nullptr) const;
  template <typename T>
  void add_extra_loads(const Kinematics<T>& kin, RotorLoads<T>* loads) const;

  /// Hub loads (ModelOptions::hub_loads) over one revolution with one air velocity (m/s, inertial)
  /// at every blade, whatever the inflow model: the kernel at a prescribed uniform inflow.
  template <typename T>
  HubRevolution<T> revolution(const Kinematics<T>& kin, const T& inflow_x, const T& inflow_y,
                              TimeHistory* trace = nullptr) const;
  template <typename T>
  HubRevolution<T> revolution(std::span<const HarmonicInputT<T>> harmonics, const T& inflow_x,
                              const T& inflow_y) const {
    return revolution<T>(kinematics<T>(harmonics), inflow_x, inflow_y);
  }

  /// Vibration vector z (MODEL 7) from a hub revolution, generic.
  template <typename T>
  std::vector<T> vibration_vector(const HubRevolution<T>& hub) const;
  /// z from the hub series ModelOptions::hub_loads names.
  template <typename T>
  std::vector<T> vibration_vector(const RotorLoads<T>& loads) const {
    return vibration_vector<T>(loads.hub(case_.model.hub_loads));
  }

  std::vector<std::string> vibration_labels() const;
  double force_reference_n() const { return force_ref_; }   ///< rho A_R (omega R)^2
  double power_reference_w() const { return power_ref_; }   ///< rho A_R (omega R)^3
  double end_plate_power_w() const { return end_plate_power_; }

  // --- inflow stage -----------------------------------------------------------------------------
  /// The selected inflow model's instance for T (throws UnsupportedScalarError when double-only).
  template <typename T>
  const InflowModel<T>& inflow_model() const;
  /// Solves the inflow (the model's own solve, double). `start` (optional) is a warm start: a
  /// previously converged state of the same case; without it the solve starts from zero inflow.
  InflowSolution solve(const Kinematics<double>& kin, const InflowState* start = nullptr) const;
  /// The same, keeping the selected hub series of the converged revolution in `hub`.
  InflowState solve_inflow(const Kinematics<double>& kin, HubRevolution<double>* hub,
                           const InflowState* start = nullptr) const;

  /// True when every selected model supports Jets (exact derivatives through the model).
  bool supports_exact_derivatives() const { return exact_; }
  /// Throws UnsupportedScalarError naming the first double-only selected model, if any.
  void require_exact_derivatives() const;

 private:
  template <typename T>
  using AeroPtr = std::shared_ptr<const RotorAerodynamics<T>>;
  template <typename T>
  using InflowPtr = std::shared_ptr<const InflowModel<T>>;
  template <typename T>
  using LoadPtrs = std::vector<std::shared_ptr<const LoadContribution<T>>>;

  template <typename T>
  const RotorAerodynamics<T>& aerodynamics_model() const;

  PerformanceCase case_;
  double omega_ = 0, rho_ = 0, force_ref_ = 0, power_ref_ = 0, end_plate_power_ = 0;
  TrigTable trig_{1};
  BladeLayout layout_;
  std::vector<std::vector<PitchState<double>>> baseline_;  ///< per computed grid and sample
  PerScalar<AeroPtr> aero_;
  PerScalar<InflowPtr> inflow_;
  PerScalar<LoadPtrs> extra_loads_;
  std::vector<std::string> extra_load_names_;
  bool exact_ = true;
};

/// End-plate friction power (W) for both plates: rim as a rotating cylinder, both faces as free
/// discs (Childs' correlations, thesis 5.64-5.70, written with the plate radius).
double end_plate_power_w(const RotorGeometry& g, const AirProperties& air, double omega_rad_s);

}  // namespace cyclo::rotor
