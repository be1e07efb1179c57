// Simulated rig campaigns: how many cams a lab prints before the vibration is down, with this rig's noise
// and this model's error (thesis 8.4.4 run as a closed loop, controller.h).
//
// A campaign has a PLANT, the rotor as the rig measures it, and a CONTROLLER MODEL, the model the lab
// believes. Both are ResponseModels (RotorResponse in any configuration, or LinearResponse). Around the plant
// sits the rig:
//
//   u_applied  = u_commanded + e,           e ~ N(0, cam_error_sd^2) per input  (cam manufacturing error)
//   z_true     = plant z(u_applied)
//   z_measured = G z_true + v,              v ~ N(0, measurement_sd^2) per entry
//
// G is block diagonal: one complex gain per (sine, cosine) pair of z multiplying its phasor cosine - i sine
// (the convention of cyclo/rig/reduction.h); it is the rig's transfer function left uncorrected (or the error of
// its calibration). rig_gains() makes G from per-axis transfer functions at each entry's frequency.
//
// The campaign: a baseline run (u = 0); with Start::kPerturbations, one run per input at
// +perturbation_amplitude (and at - too when perturbation_both_signs), sine and cosine of each harmonic; then
// control runs from the controller until its stopping rule (controller.h) ends the loop. The controller's
// start matrix (Start::kModelMatrix) is the controller model's exact dz/du at u = 0. Every run after the
// baseline is a printed cam. The controller is given the commanded inputs (it cannot know the cam error).
//
// Per run the record holds the inputs, the true and measured J = (z - zref)^T Wz (z - zref) and V = sqrt(J),
// the prediction made for it, and the matrix error |T_est - T_plant|_F / |T_plant|_F of the controller's
// estimate after the run against the measured plant's matrix G dz/du at the commanded inputs (exact, or central
// differences: matrix_scheme). Totals: cams printed, cams until the true V first falls by 50, 90 and 99 %
// (-1 when never), and the change of power loading from the baseline to the last run.
//
// Random numbers: std::mt19937_64 (bit-exact by the standard) with normal variates by Box-Muller written
// here, so a seed gives the same campaign with any standard library (up to libm's last-bit rounding of log, sin
// and cos). The measurement noise and the cam error draw from separate streams of the seed, so switching one
// on does not change the other's draws.
//
//   hhc::RotorResponse plant(plant_model, {3}), controller(controller_model, {3});
//   hhc::CampaignSimulationOptions o;                  // rls from the model matrix, noise-free rig
//   o.rig.measurement_sd = Eigen::VectorXd::Constant(1, 7e-4);
//   o.controller.measurement_sd = o.rig.measurement_sd;
//   hhc::CampaignSimulation s = hhc::simulate_campaign(plant, controller, o, {}, nullptr);
//   s.cams_to_v_reduction[1];                          // cams until V is down by 90 %
//   hhc::MonteCarloSummary mc = hhc::monte_carlo_campaigns(plant, controller, o, {.seeds = 100}, {}, nullptr);
//
// Validation throws std::invalid_argument naming the setting; the simulation itself never throws for a plant
// or controller that misbehaves (an inflow that did not converge is flagged per run; a proposal that fails ends
// the campaign with LoopStatus::kFailed and a message).
#pragma once

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "cyclo/hhc/controller.h"
#include "cyclo/hhc/response.h"
#include "cyclo/hhc/sensitivity.h"
#include "cyclo/rotor/model.h"

namespace cyclo::hhc {

enum class Start { kModelMatrix, kPerturbations };
const char* to_string(Start s);

struct RigOptions {
  /// Standard deviation of each measured z entry (z units): one for all, or one per entry; empty = none.
  Eigen::VectorXd measurement_sd;
  double cam_error_sd_rad = 0.0;    ///< per input component (sine and cosine of each harmonic), >= 0
  /// Complex gain per (sine, cosine) pair of z (outputs / 2 entries); empty = 1.
  Eigen::VectorXcd gains;
  Scheme matrix_scheme = Scheme::kExact;  ///< the plant's true matrix (kExact or kCentral)
  double matrix_step_rad = 0.05 * rotor::kRadPerDeg;  ///< central differences
  bool matrix_error = true;               ///< compute the matrix error per run (one plant Jacobian each)
};

struct CampaignSimulationOptions {
  ControllerOptions controller;
  Start start = Start::kModelMatrix;
  double perturbation_amplitude_rad = 3.0 * rotor::kRadPerDeg;
  bool perturbation_both_signs = false;
  RigOptions rig;
  unsigned long long seed = 1;

  /// Checks against a plant with `outputs` z entries (-1: size-independent checks only). The path is
  /// the member's ({"controller", "forgetting_factor"}, {"rig", "cam_error_sd_rad"}; cyclo/rotor/validation.h).
  rotor::Validation validate(int outputs = -1) const;
  /// False with validate()'s message.
  bool IsValid(int outputs, std::string* why) const;
  bool IsValid(std::string* why) const { return IsValid(-1, why); }
};

struct SimulatedRun {
  RunKind kind = RunKind::kBaseline;
  Eigen::VectorXd u_commanded, u_applied;  ///< rad
  Eigen::VectorXd z_true, z_measured;
  double j_true = 0, v_true = 0, j_measured = 0, v_measured = 0;
  double predicted_j = 0, predicted_j_sd = 0;  ///< control runs: the controller's prediction for this run
  double matrix_error = 0;                     ///< after this run's update (NaN while not identified, or off)
  double thrust_n = 0, power_w = 0, power_loading_n_per_w = 0;
  bool converged = true;                       ///< the plant's inflow fixed point
};

struct CampaignSimulation {
  LoopStatus status = LoopStatus::kFailed;
  std::string message;
  /// A complete campaign (whatever its outcome); a cancelled or failed one holds the runs done so far.
  bool usable() const { return status != LoopStatus::kFailed && status != LoopStatus::kCancelled; }

  std::vector<SimulatedRun> runs;  ///< the baseline first
  int cams = 0;                    ///< printed: perturbation and control runs
  int perturbation_cams = 0, control_iterations = 0;
  /// Cams until the true V is first down by 50, 90, 99 % (-1: never in this campaign).
  std::array<int, 3> cams_to_v_reduction = {-1, -1, -1};
  static constexpr std::array<double, 3> kLevels = {0.5, 0.9, 0.99};
  double reduction_v_final = 0, reduction_j_final = 0;  ///< true, last run against the baseline
  double power_loading_change = 0;                      ///< PL_last / PL_baseline - 1 (true)
  double start_matrix_error = 0;  ///< the start matrix (kModelMatrix) against the plant's at u = 0, else NaN
  ControllerEstimate estimate;     ///< the controller's at the end
  Counters plant_work, controller_work;
};

/// Runs one campaign. `progress` (may be empty) receives non-decreasing fractions in [0, 1] from this thread.
/// When *cancel becomes true the campaign stops before the next run (status kCancelled).
/// Throws std::invalid_argument for invalid options or a plant and controller model that do not match.
CampaignSimulation simulate_campaign(const ResponseModel& plant, const ResponseModel& controller_model,
                                     const CampaignSimulationOptions& options,
                                     const std::function<void(double fraction)>& progress,
                                     const std::atomic<bool>* cancel);

struct MonteCarloOptions {
  int seeds = 100;                     ///< campaigns, seeds first_seed, first_seed + 1, ...
  unsigned long long first_seed = 1;
  int threads = 1;                     ///< std::threads sharing the seeds (the answer does not depend on it)
  /// The issue names the member ({"seeds"}, {"threads"}; cyclo/rotor/validation.h).
  rotor::Validation validate() const;
  /// False with validate()'s message.
  bool IsValid(std::string* why) const;
};

struct MonteCarloSummary {
  int seeds = 0, finished = 0;
  bool cancelled = false;
  /// Per level (50, 90, 99 % of V): campaigns that reached it, and the median and 90th percentile of the
  /// cams needed (nearest rank over all seeds, a campaign that never reached it counting as infinitely many;
  /// -1 when that rank falls on one).
  std::array<int, 3> reached = {0, 0, 0};
  std::array<int, 3> median_cams = {-1, -1, -1}, p90_cams = {-1, -1, -1};
  double median_cams_printed = 0;       ///< cams printed in all before the stopping rule ended the loop
  double median_reduction_v_final = 0;  ///< true
  double median_power_loading_change = 0;
  std::array<int, 7> outcomes = {};     ///< campaigns per LoopStatus (indexed by its value)
  std::vector<std::array<int, 3>> cams_per_seed;  ///< cams_to_v_reduction of each seed, in seed order
};

/// One seed's campaign as the Monte Carlo summary counts it.
struct MonteCarloSeed {
  bool done = false;  ///< false: not run (cancelled before it)
  LoopStatus status = LoopStatus::kFailed;
  std::array<int, 3> cams{};  ///< cams_to_v_reduction
  int printed = 0;
  double reduction_v = 0, pl_change = 0;
};

/// The campaigns of seeds first_seed .. first_seed + seeds - 1 on mc.threads threads, in seed order (each a
/// function of its seed alone, so any split of the seeds gives the same list). `progress` and `cancel` as below.
std::vector<MonteCarloSeed> monte_carlo_seeds(const ResponseModel& plant, const ResponseModel& controller_model,
                                             const CampaignSimulationOptions& options, const MonteCarloOptions& mc,
                                             const std::function<void(double fraction)>& progress,
                                             const std::atomic<bool>* cancel);

/// The summary of the seeds' campaigns in seed order (those not done left out; cancelled when any is missing
/// and `cancelled`).
MonteCarloSummary summarise_monte_carlo(const std::vector<MonteCarloSeed>& seeds, bool cancelled);

/// The same campaign over seeds. `progress` as simulate_campaign's (called from one thread at a time).
MonteCarloSummary monte_carlo_campaigns(const ResponseModel& plant, const ResponseModel& controller_model,
                                        const CampaignSimulationOptions& options, const MonteCarloOptions& mc,
                                        const std::function<void(double fraction)>& progress,
                                        const std::atomic<bool>* cancel);

/// Gains for RigOptions::gains from per-axis transfer functions (e.g. cyclo::rig::TransferFunction) evaluated
/// at each z pair's frequency k Nb f_rev, read from the model's labels (ctx_s_4: axis x, harmonic 4).
/// Throws std::invalid_argument for labels of another form or a transfer function that throws.
Eigen::VectorXcd rig_gains(const std::vector<std::string>& labels, double revolution_hz,
                           const std::function<std::complex<double>(double hz)>& fx,
                           const std::function<std::complex<double>(double hz)>& fy);

/// A plant and a controller model that differ in one modelling choice, both from one base case.
struct ModelPairing {
  std::string name, description;
  rotor::PerformanceCase plant, controller;
};

/// The pairings the model can make today, from `base` (the controller's case in each):
///   model                  plant = controller
///   quasi_steady_model     the controller's aerodynamics quasi-steady, the plant indicial (Wagner)
///   no_apparent_mass_model the controller without the apparent-mass lift, the plant with it
///   inflow_factor_1.15     the plant's induced-power factor kappa 1.15, the controller's that of base
///   thin_aerofoil_lift_slope  the controller's 2-D lift slope 2 pi (thin aerofoil), the plant's that of base
/// (A rig speed error is no pairing: in coefficient units the model does not depend on rpm, MODEL 10.4, and
/// z is measured in those units, so the matrices agree to round-off.)
/// The thesis's own situation, a plant whose measured hub load includes the blade inertial loads (MODEL 11.3)
/// and a controller without them, is one more pairing of this kind: its plant sets the model option that
/// chooses the total hub load, once the model has it.
std::vector<ModelPairing> model_pairings(const rotor::PerformanceCase& base);

}  // namespace cyclo::hhc
