// Identification of the HHC sensitivity matrix from measured runs (thesis 8.4.4): each run applies inputs u_r
// (rad) and measures z_r; with the baseline z_0, least squares on z_r - z_0 = T u_r.
#pragma once

#include <Eigen/Dense>
#include <stdexcept>
#include <string>
#include <vector>

namespace cyclo::rig {

struct IdentificationRun {
  Eigen::VectorXd u;  ///< inputs [theta_ns, theta_nc, ...] (rad)
  Eigen::VectorXd z;  ///< measured vibration vector
};

struct Identification {
  Eigen::MatrixXd T;             ///< dz/du, rows like z, columns like u (per rad)
  Eigen::VectorXd residual_norm; ///< |z_r - z_0 - T u_r| per run
  double residual_rms = 0;       ///< over all runs and rows
  double condition_number = 0;   ///< of the input matrix U (columns u_r)
  int runs = 0, inputs = 0, outputs = 0;
};

/// Throws std::invalid_argument with a clear message when the runs cannot identify T: too few runs,
/// mismatched sizes, or collinear perturbations (condition number above `max_condition`).
Identification identify(const Eigen::VectorXd& z0, const std::vector<IdentificationRun>& runs,
                        double max_condition = 1e8);

/// One measured run for the blade mass-moment fit: its vibration vector, the aerodynamic model's at its inputs,
/// and the inertial response per unit m x_g at its inputs (all in the same labels and units).
struct MassMomentRun {
  Eigen::VectorXd measured, aerodynamic, unit;
};

/// The least-squares mass moment (MODEL 11.3: the inertial hub load is linear in m x_g). With every run's
/// entries stacked, y = measured - aerodynamic and g = unit,
///
///   y = mu g + e,   mu^ = g.y / g.g,   s^2 = |y - mu^ g|^2 / (N - 1),   sd(mu^) = s / |g|,
///
/// N the number of stacked entries; the 95 % half-width is Student's t(0.975, N - 1) sd. The residual e holds the
/// measurement noise and whatever the aerodynamic model gets wrong; both count as scatter, so sd is honest only
/// when the model's error does not follow the inertial response.
struct MassMomentFit {
  double estimate_kg_m = 0;  ///< mu^
  double sd_kg_m = 0;        ///< its standard deviation
  double ci95_kg_m = 0;      ///< 95 % half-width
  int dof = 0;               ///< N - 1
  int runs = 0, entries = 0;
  double residual_rms = 0;   ///< s
  double response_norm = 0;  ///< |g|, per kg m
  Eigen::VectorXd residual_norm;  ///< |y_r - mu^ g_r| per run
};

/// Throws std::invalid_argument with a clear message when the runs cannot determine m x_g: no runs, unequal
/// sizes, non-finite values, fewer than two stacked entries, or an inertial response indistinguishable from
/// none: |g| <= 1e-9 unit_scale sqrt(N), unit_scale being the size of one blade's response (for the rotor:
/// omega^2 / (rho A_R (omega R)^2) per kg m in C_T units), as with no pitch motion at all.
MassMomentFit fit_mass_moment(const std::vector<MassMomentRun>& runs, double unit_scale);

}  // namespace cyclo::rig
