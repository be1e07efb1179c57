// Blade inertial loads: what a force balance measures besides the air loads (MODEL.md 11.3), and the
// inertial part of the pitch-pin moment (MODEL.md 11.4). Generic in the scalar, like the blade-element kernel,
// so exact derivatives with respect to the harmonic inputs carry through.
//
//   const RotorFrame frame{omega, R, Nb};
//   std::vector<std::vector<PitchSample<T>>> grids = ...;  // per blade grid, like RotorModel::Kinematics<T>
//                                                          // (same members: a field-by-field copy)
//   InertialHubBasis<T> basis = inertial_hub_basis<T>(frame, grids);         // per unit m, m x_g, I_p
//   HubRevolution<T> inertial = inertial_hub_loads<T>(basis, mass);          // fx, fy (N), qz (N m)
//   BladeInertialSample<T> s = blade_inertial_sample<T>(mass, frame, psi, grids[0][j]);  // r_G, a_G, M_pin
//
// Frames and signs (MODEL 1). r = (cos psi, sin psi), t = (-sin psi, cos psi), chord towards the leading edge
// c = cos(theta) t + sin(theta) r = (sin b, cos b) with b = theta - psi, outward normal
// n = -sin(theta) t + cos(theta) r. The chord's direction angle from +X is psi - theta + pi/2, so the blade
// turns at Omega_b = omega - theta' about +Z: increasing theta turns it clockwise seen from +Z. Hence, at
// constant omega, dc/dt = (theta' - omega) n and dn/dt = (omega - theta') c.
//
// Kinematics of the centre of gravity G, x_g behind the pitch axis p = R r:
//
//   r_G = R r - x_g c
//   v_G = omega R t - x_g (theta' - omega) n
//   a_G = -R omega^2 r - x_g (theta'' n - (theta' - omega)^2 c)                           (MODEL 11.3)
//
// Force of the blade on the rotor structure (inertial frame): F_q = F_aero,q - m a_G,q. Its inertial part is
//
//   F_in = m R omega^2 r + (m x_g) [theta'' n - (theta' - omega)^2 c]
//
// The first term sums to zero over Nb >= 2 blades evenly spaced (sum of r_q = 0); the bracket does not cancel.
//
// Torque about +Z. The blade's angular momentum about the rotor axis is
// H = m (r_G x v_G)_z + I_G (omega - theta'), I_G = I_p - m x_g^2, and the torque the blade exerts on the rotor
// is -dH/dt. With (r,t) right-handed and, in that basis, c = (sin theta, cos theta), n = (cos theta, -sin theta):
// r x c = cos theta, r x n = -sin theta, c x r = -cos theta, c x n = -1, so
//
//   Q_in = -m (r_G x a_G)_z + I_G theta''
//        = I_p theta'' - (m x_g) R [theta'' sin(theta) + (theta'^2 - 2 omega theta') cos(theta)]
//
// (the m x_g^2 terms of both parts cancel into I_p). Its mean over a periodic revolution is zero.
//
// Pitch-pin moment. Moments about the pivot p (which accelerates) for the rigid blade:
// sum M_p = I_G dOmega_b/dt + ((r_G - p) x m a_G)_z, with r_G - p = -x_g c and dOmega_b/dt = omega_dot - theta''.
// (c x a_G)_z = R omega^2 cos(theta) + R omega_dot sin(theta) + x_g (theta'' - omega_dot), so
//
//   sum M_p,z = -I_p (theta'' - omega_dot) - m x_g R (omega^2 cos(theta) + omega_dot sin(theta)).
//
// The pin moment M_pin and the aerodynamic moment M_aero are positive in the sense of increasing theta
// (about -Z), so sum M_p,z = -M_pin - M_aero and
//
//   M_pin = I_p (theta'' - omega_dot) + m x_g R (omega^2 cos(theta) + omega_dot sin(theta)) - M_aero.
//
// At constant omega (this model: omega_dot = 0) that is MODEL 11.4's expression exactly,
// M_pin = I_p theta'' + m x_g R omega^2 cos(theta) - M_aero: nothing in theta' appears (the centrifugal and
// Coriolis parts of a_G are parallel to c, i.e. through G along the arm, and have no moment about p); MODEL 11.4
// is complete for constant omega. The omega_dot terms matter only during spin-up and are not modelled.
// Neglected: gravity (its moment m g x_g is g / (R omega^2) = 2.5 % of the centrifugal term at 600 RPM and
// R = 0.1 m; its hub force is a constant tare), the pin bearing's own spin, blade flexibility.
//
// Linearity (for identifying m x_g and I_p from measured loads): every inertial load is
//
//   load = m * (centrifugal per kg) + (m x_g) * (per kg m) + I_p * (per kg m^2)
//
// and the basis below holds the three unit series, so a least-squares fit of measured minus aerodynamic hub
// loads on the per-(m x_g) series is direct. I_p enters the torque and M_pin, not the hub force.
#pragma once

#include <span>
#include <vector>

#include "cyclo/rotor/blade_mass.h"
#include "cyclo/rotor/model.h"

namespace cyclo::rotor {

/// Pitch state of one blade sample: the same members as RotorModel::Kinematics<T>::Sample.
template <typename T>
struct PitchSample {
  T sin_theta = 0.0, cos_theta = 0.0;
  T dtheta_rad_s = 0.0;    ///< theta' (rad/s)
  T d2theta_rad_s2 = 0.0;  ///< theta'' (rad/s^2)
};

/// What the inertial loads need of the rotor: constant speed, radius of the pitch-axis circle, blade count.
struct RotorFrame {
  double omega_rad_s = 0.0;
  double radius_m = 0.0;
  int blade_count = 0;
  bool IsValid(std::string* why) const;
};

/// Per-unit inertial loads of one blade sample (the linear basis).
template <typename T>
struct InertialUnitSample {
  double fx_per_kg = 0.0, fy_per_kg = 0.0;         ///< R omega^2 r (N/kg), centrifugal
  T fx_per_kg_m = 0.0, fy_per_kg_m = 0.0;          ///< theta'' n - (theta' - omega)^2 c (N per kg m)
  T qz_per_kg_m = 0.0;                             ///< -R [theta'' sin + (theta'^2 - 2 omega theta') cos] (N m per kg m)
  T mpin_per_kg_m = 0.0;                           ///< R omega^2 cos(theta) (N m per kg m)
  T qz_per_kg_m2 = 0.0, mpin_per_kg_m2 = 0.0;      ///< both theta'' (N m per kg m^2)
};

/// Inertial state and loads of one blade sample.
template <typename T>
struct BladeInertialSample {
  T rg_x = 0.0, rg_y = 0.0;  ///< r_G (m)
  T vg_x = 0.0, vg_y = 0.0;  ///< v_G (m/s)
  T ag_x = 0.0, ag_y = 0.0;  ///< a_G (m/s^2)
  T fx = 0.0, fy = 0.0;      ///< -m a_G: force of the blade on the rotor (N, inertial frame)
  T qz = 0.0;                ///< torque about +Z the blade's inertia exerts on the rotor, -dH/dt (N m)
  T m_pin = 0.0;             ///< inertial part of M_pin, I_p theta'' + m x_g R omega^2 cos(theta) (N m)
};

template <typename T>
InertialUnitSample<T> inertial_unit_sample(const RotorFrame& frame, double psi_rad, const PitchSample<T>& s);

/// The part of BladeInertialSample the hub loads need: a_G, the force -m a_G and the torque Q_in (the same
/// arithmetic, so the same values to the bit), at an azimuth given by its cosine and sine.
template <typename T>
struct BladeInertialLoad {
  T ag_x = 0.0, ag_y = 0.0, fx = 0.0, fy = 0.0, qz = 0.0;
};
template <typename T>
BladeInertialLoad<T> blade_inertial_load(const BladeMassProperties& mass, const RotorFrame& frame, double cos_psi,
                                         double sin_psi, const PitchSample<T>& s);

template <typename T>
BladeInertialSample<T> blade_inertial_sample(const BladeMassProperties& mass, const RotorFrame& frame,
                                             double psi_rad, const PitchSample<T>& s);
/// The same at an azimuth given by its cosine and sine (a grid's precomputed values: no trigonometry per sample).
template <typename T>
BladeInertialSample<T> blade_inertial_sample(const BladeMassProperties& mass, const RotorFrame& frame,
                                             double cos_psi, double sin_psi, const PitchSample<T>& s);

/// Hub series of the inertial loads per unit mass property, over one revolution sampled at rotor azimuth
/// psi_j = 2 pi j / N (blade 1 at psi_j, blade q at psi_j + 2 pi (q - 1) / Nb).
template <typename T>
struct InertialHubBasis {
  std::vector<double> fx_per_kg, fy_per_kg;   ///< centrifugal: zero to round-off for Nb >= 2
  std::vector<T> fx_per_kg_m, fy_per_kg_m;    ///< N per (kg m) of m x_g
  std::vector<T> qz_per_kg_m;                 ///< N m per (kg m)
  std::vector<T> qz_per_kg_m2;                ///< N m per (kg m^2) of I_p
};

/// Sums the blades. `grids[q]` holds blade q's N samples at its own azimuths psi_j + 2 pi q / Nb; an empty
/// grids[q] (q > 0) means blade 1's series shifted by N q / Nb samples, as RotorModel::Kinematics does (then
/// N q must be a multiple of Nb). Throws std::invalid_argument for an invalid frame, a grid count other than
/// Nb, grids[0] empty or fewer than 3 samples, unequal grid sizes, or a shift that is not whole.
template <typename T>
InertialHubBasis<T> inertial_hub_basis(const RotorFrame& frame, std::span<const std::vector<PitchSample<T>>> grids);

/// The inertial hub loads of blades with the given mass properties:
/// fx = m fx_per_kg + m x_g fx_per_kg_m (likewise fy), qz = m x_g qz_per_kg_m + I_p qz_per_kg_m2; means set.
/// Throws std::invalid_argument when !mass.IsValid().
template <typename T>
HubRevolution<T> inertial_hub_loads(const InertialHubBasis<T>& basis, const BladeMassProperties& mass);

/// The vibration vector (MODEL 7, the model's labels) of the inertial hub load per unit mass moment m x_g
/// (C_T units per kg m) at these harmonic inputs: the regressor of a campaign's m x_g identification. The
/// inertial hub load of blades (m, x_g, I_p) is m x_g times this exactly (the centrifugal part cancels over the
/// rotor, I_p does not reach the hub force), whatever the air and the aerodynamics model.
std::vector<double> inertial_vibration_per_mass_moment(const RotorModel& model, std::span<const HarmonicInput> harmonics);

/// Harmonics n = 1..count of hub series as coefficients, like PerformanceResult's: ctx = fx / force_ref,
/// cty = fy / force_ref, cq = -qz / (force_ref R) (torque required, MODEL 7).
struct HubHarmonics {
  std::vector<Harmonic> ctx, cty, cq;
};
HubHarmonics hub_harmonics(const HubRevolution<double>& hub, double force_reference_n, double radius_m, int count);

}  // namespace cyclo::rotor
