// Rotor, air and model-option descriptions (SI units inside the core; see MODEL.md sections 1-2).
// Defaults are the University of Bath test rig (thesis table 3.1).
#pragma once

#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "cyclo/rotor/blade_mass.h"
#include "cyclo/rotor/validation.h"

namespace cyclo::rotor {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDegPerRad = 180.0 / kPi;
inline constexpr double kRadPerDeg = kPi / 180.0;

struct Aerofoil;  // cyclo/rotor/aerofoil.h

struct RotorGeometry {
  double radius_m = 0.100;                   ///< R, radius of the pitch-axis circle
  double span_m = 0.230;                     ///< S
  double chord_m = 0.050;                    ///< c
  int blade_count = 4;                       ///< Nb
  double pitch_axis_chord_fraction = 0.25;   ///< x_p, from the leading edge
  double pitch_pin_chord_fraction = 0.65;    ///< x_pin, from the leading edge (behind the axis)
  double lift_slope_2d_per_rad = 5.20;       ///< a0
  double drag_d0 = 0.031;                    ///< profile drag C_D = d0 + d1|a| + d2 a^2 (a in rad)
  double drag_d1 = 0.0;
  double drag_d2 = 2.40;
  double end_plate_diameter_m = 0.270;
  double end_plate_thickness_m = 0.003;
  /// The blade section's tables for the table aerodynamics models ("quasi_steady_table", "dynamic_stall";
  /// MODEL 11.1): null means the default NACA 0018 tables (default_aerofoil(), cyclo/rotor/aerofoil_io.h).
  /// "attached" does not read it (it uses lift_slope_2d_per_rad and the drag polar above).
  std::shared_ptr<const Aerofoil> aerofoil;
  /// Read the tables at this fixed chord Reynolds number instead of the local rho V c / mu of each sample.
  std::optional<double> aerofoil_reynolds;
  /// Blade mass properties (MODEL 11.3-11.4; blade_mass.h): mass with fittings, pins and pin bearing; chordwise
  /// CG offset behind the pitch axis (+ towards the trailing edge); inertia about the pitch axis. Defaults: the
  /// documented estimate for the Bath blade (estimate_blade_mass), not a measurement.
  double blade_mass_kg = default_blade_mass_kg();
  double cg_behind_pitch_axis_m = default_cg_behind_pitch_axis_m();
  double pitch_inertia_kg_m2 = default_pitch_inertia_kg_m2();

  BladeMassProperties blade_mass() const { return {blade_mass_kg, cg_behind_pitch_axis_m, pitch_inertia_kg_m2}; }

  /// t = (x_pin - x_p) c: pitch-pin offset behind the pitch axis.
  double pin_offset_m() const { return (pitch_pin_chord_fraction - pitch_axis_chord_fraction) * chord_m; }
  /// L = sqrt(R^2 + t^2) (5.3): link length from the eccentric to each pin.
  double link_length_m() const { return std::hypot(radius_m, pin_offset_m()); }
  /// A_R = 2 R S (5.11): projected planform area used for every coefficient.
  double planform_area_m2() const { return 2.0 * radius_m * span_m; }
  double blade_area_m2() const { return chord_m * span_m; }
  double aspect_ratio() const { return span_m / chord_m; }
  /// a = a0 / (1 + a0 / (pi AR)) (5.23).
  double lift_slope_3d_per_rad() const {
    return lift_slope_2d_per_rad / (1.0 + lift_slope_2d_per_rad / (kPi * aspect_ratio()));
  }
  /// The first field that makes the description no physical rotor (paths from the geometry: "blade_mass_kg").
  Validation validate() const;
  /// False with validate()'s message.
  bool IsValid(std::string* why) const;
};

struct AirProperties {
  double pressure_pa = 101325.0;
  double temperature_k = 288.15;
  double gas_constant_j_per_kg_k = 287.05;
  double gamma = 1.4;
  double viscosity_pa_s = 1.81e-5;

  double density_kg_m3() const { return pressure_pa / (gas_constant_j_per_kg_k * temperature_k); }
  double speed_of_sound_m_s() const { return std::sqrt(gamma * gas_constant_j_per_kg_k * temperature_k); }
  Validation validate() const;
  bool IsValid(std::string* why) const;
};

/// OpenFAST UnsteadyAero formulations (MODEL 11.2): hgm = UAMod 4 (Hansen-Gaunaa-Madsen), hgm_vortex =
/// UAMod 5 (HGM with a vortex-lift state), oye = UAMod 6 (Oye's one-state model).
enum class DynamicStallFormulation { hgm, hgm_vortex, oye };
/// How the static separation point f_st is built from a table (cyclo/rotor/separation.h).
enum class SeparationConstruction { monotone, openfast };

/// The angle a table is read at (MODEL 11.1, flow curvature).
enum class TableAngle {
  kVirtualCamber,     ///< without the flow-curvature part; that part shifts the attached lift's zero-lift angle
  kThreeQuarterChord, ///< the plain three-quarter-chord angle of MODEL 4.1
};

/// Settings of the "dynamic_stall" aerodynamics model (MODEL 11.2). Time constants in semichords, with
/// OpenFAST UnsteadyAero's defaults. The shed-wake (Wagner) states use MODEL 4.2's coefficients.
struct DynamicStallSettings {
  DynamicStallFormulation formulation = DynamicStallFormulation::hgm;
  SeparationConstruction f_st = SeparationConstruction::monotone;
  double t_f0 = 3.0;   ///< separation-point lag T_f0
  double t_p = 1.7;    ///< leading-edge pressure lag T_p
  double t_v0 = 6.0;   ///< vortex decay T_V0 (hgm_vortex)
  double t_vl = 11.0;  ///< vortex travel over the chord T_VL (hgm_vortex)
  /// The attached limit of MODEL 11.6 invariant 8: f_st and the separation state held at 1.
  bool hold_attached = false;
  /// The formulation's induced and separation drag terms (off: C_D is the table's at alpha_E).
  bool unsteady_drag = true;
  /// Periodic march (MODEL 11.2): stop when no sample's C_L, C_D or C_M changes by more than this between
  /// two revolutions (see the README's model section for what that means in C_T units).
  double periodic_tolerance = 1e-9;
  int max_revolutions = 200;
  /// Where the periodic solution has a closed form that is exact (hgm, oye: no cutout blend at any sample;
  /// `DynamicStallModel::periodic_states`), take it instead of marching (0 revolutions). Off: march always
  /// (the answer agrees to round-off; kept for the tests that compare the two).
  bool closed_form = true;
  bool operator==(const DynamicStallSettings&) const = default;
};

/// Variants of the "attached" aerodynamics model (MODEL 4.2).
enum class AeroModel { kIndicial, kQuasiSteady };

/// Which hub series the harmonics and the vibration vector use (MODEL 11.3).
enum class HubLoads {
  kAerodynamic,  ///< the aerodynamic contribution alone (the thesis' hub load; the default)
  kTotal,        ///< the sum of every contribution (what a force balance measures)
};

/// Settings of the "vortex" aerodynamics model (vortex/rotor.h's VortexRotorOptions, the ones a user
/// chooses; the rest keep their defaults there). README, "The vortex model".
struct VortexModelOptions {
  /// Time steps per revolution of the vortex march; ModelOptions::steps_per_revolution must be a
  /// multiple of it (the forces are carried to the finer grid by trigonometric interpolation, exact
  /// for every harmonic below steps_per_revolution / 2).
  int steps_per_revolution = 180;
  int min_revolutions = 6;
  int max_revolutions = 12;
  int average_revolutions = 4;          ///< the reported revolution is the phase average of the last these
  double periodicity_tolerance = 2e-3;  ///< C_T units, on the mean and harmonics of C_Tx, C_Ty
  /// When the march stops (vortex/rotor.h, VortexRotorOptions::periodicity): "change" (the
  /// revolution-to-revolution change below periodicity_tolerance) or "standard_error" (the standard
  /// error of the phase average over every revolution after transient_revolutions below
  /// standard_error_tolerance).
  std::string periodicity = "change";
  double standard_error_tolerance = 0.01;  ///< C_T units ("standard_error")
  int transient_revolutions = 4;           ///< left out of the phase average ("standard_error")
  double lesp_critical = 0.18;          ///< vortex::kNaca0018LespCritical (NACA 0018, Re ~ 3e4)
  bool leading_edge_shedding = true;
  bool finite_span = true;              ///< the lifting-line correction with AR = S / c
  /// Flow pictures kept (AeroStatistics::flow): the field at this many azimuths of the last revolution,
  /// evenly spaced; in [0, steps_per_revolution]. 0: none.
  int flow_frames = 0;

  Validation validate() const;
  bool IsValid(std::string* why) const;
};

struct ModelOptions {
  int steps_per_revolution = 360;        ///< N_psi (5.62)
  double inflow_factor = 1.0;            ///< kappa in V_i = kappa sqrt(T / (2 rho A_R))
  double inflow_relaxation = 0.5;        ///< under-relaxation of the inflow fixed point, (0, 1]
  double inflow_tolerance = 1e-4;        ///< relative on V_i and absolute (rad) on direction
  int max_inflow_iterations = 200;
  /// Registered models by name (registry.h): "attached" is MODEL 4.2, "uniform" MODEL 5.
  std::string aerodynamics = "attached";
  std::string inflow = "uniform";
  /// "dmst" (MODEL 11.5): the number of stream tubes, each crossing the orbit twice (an upstream and a
  /// downstream actuator; dmst.h's tube pairs). State size 2 dmst_tubes + 1.
  int dmst_tubes = 18;
  /// Hub-load contributions beyond the aerodynamic one, by registered name. "inertial" (MODEL 11.3, the
  /// blades' -m a_G with RotorGeometry's mass properties) is on by default: it changes no default output (the
  /// vibration vector, means and inflow use the aerodynamic contribution unless hub_loads is kTotal) and adds
  /// the inertial and total hub harmonics to the result.
  std::vector<std::string> extra_loads{"inertial"};
  HubLoads hub_loads = HubLoads::kAerodynamic;
  AeroModel aero = AeroModel::kIndicial; ///< "attached": indicial (Wagner) or quasi-steady
  bool apparent_mass = true;             ///< "attached": non-circulatory lift term
  bool end_plates = false;               ///< add end-plate friction power (5.64-5.70)
  int vibration_harmonic_count = 4;      ///< K: z holds k Nb/Rev for k = 1..K
  int harmonic_count = 16;               ///< harmonics reported, n = 1..this
  bool time_history = false;             ///< keep the periodic revolution, per blade and hub
  /// "quasi_steady_table" and "dynamic_stall": the angle the table is read at (MODEL 11.1).
  TableAngle table_angle = TableAngle::kVirtualCamber;
  DynamicStallSettings dynamic_stall;    ///< "dynamic_stall"
  VortexModelOptions vortex;             ///< "vortex" aerodynamics

  /// Paths from the options, by member name ("harmonic_count", "dynamic_stall.t_f0", "extra_loads.1").
  Validation validate() const;
  bool IsValid(std::string* why) const;
};

}  // namespace cyclo::rotor
