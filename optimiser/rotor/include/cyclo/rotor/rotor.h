// Rotor, air and model-option descriptions (SI units inside the core; see MODEL.md sections 1-2).
// Defaults are the University of Bath test rig (thesis table 3.1).
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace cyclo::rotor {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDegPerRad = 180.0 / kPi;
inline constexpr double kRadPerDeg = kPi / 180.0;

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
  /// False with a reason when the description is not a physical rotor.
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
  bool IsValid(std::string* why) const;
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
  double lesp_critical = 0.18;          ///< vortex::kNaca0018LespCritical (NACA 0018, Re ~ 3e4)
  bool leading_edge_shedding = true;
  bool finite_span = true;              ///< the lifting-line correction with AR = S / c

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
  /// Hub-load contributions beyond the aerodynamic one, by registered name (e.g. "inertial").
  std::vector<std::string> extra_loads;
  HubLoads hub_loads = HubLoads::kAerodynamic;
  AeroModel aero = AeroModel::kIndicial; ///< "attached": indicial (Wagner) or quasi-steady
  bool apparent_mass = true;             ///< "attached": non-circulatory lift term
  bool end_plates = false;               ///< add end-plate friction power (5.64-5.70)
  int vibration_harmonic_count = 4;      ///< K: z holds k Nb/Rev for k = 1..K
  int harmonic_count = 16;               ///< harmonics reported, n = 1..this
  bool time_history = false;             ///< keep the periodic revolution, per blade and hub
  VortexModelOptions vortex;             ///< "vortex" aerodynamics

  bool IsValid(std::string* why) const;
};

}  // namespace cyclo::rotor
