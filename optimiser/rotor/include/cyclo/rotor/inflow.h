// The inflow stage of the revolution (MODEL.md 5, 11.5), a plug-in: InflowModel<T>.
//
// An inflow model has a state x of size m (its unknowns) and defines
//
//   air_velocity(x)   the air velocity at every blade sample (AirField, revolution.h)
//   update(x, loads)  g(x, loads) of the fixed point x = g(x, loads(x)), generic in T so that the
//                     implicit function theorem can be applied to it (hhc/response.h)
//   solve(problem)    its own solution of the fixed point, in double
//
// "uniform" (MODEL 5, the default): m = 2, x = (V_i, phi), the induced velocity's magnitude (m/s) and
// the direction it moves (rad, opposite the mean thrust); the same vector V_i (cos phi, sin phi) at
// every sample; g = (kappa sqrt(T / (2 rho A_R)), direction of the mean aerodynamic hub force + pi),
// with zero thrust giving zero inflow. Its solve iterates on the Cartesian components (relaxation,
// a stall detector, damped Newton with the exact 2x2 Jacobian, the stopping rule of MODEL 5) and
// reports x. A double multiple stream tube model (issue 13) has one unknown per tube and half and
// an air velocity that varies with azimuth.
//
// Example (Bath rig defaults, 600 RPM, 40 deg): the uniform solve stops after 9 iterations at
// x = (V_i, phi) = (2.249 m/s, -79.70 deg); the mean thrust, 0.570 N, points at 100.30 deg.
//
// Only the double instance is asked to solve; instances for Jets serve the derivative passes.
#pragma once

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "cyclo/rotor/loads.h"

namespace cyclo::rotor {

struct InflowState {
  double velocity_m_s = 0;     ///< V_i (a non-uniform model: its mean magnitude)
  double direction_rad = 0;    ///< direction the induced flow moves (opposite the mean thrust)
  int iterations = 0;          ///< revolutions the solve computed at its iterates
  double residual_velocity = 0;   ///< last |g(V) - V| / V
  double residual_direction_rad = 0;
  bool converged = false;
  bool newton = false;  ///< the relaxed iteration stopped contracting and Newton finished the solve
  std::vector<double> state;  ///< the model's unknowns x at the solution (uniform: V_i, direction)
};

class InflowProblem;

/// The converged inflow and the revolution at it.
struct InflowSolution {
  InflowState state;
  RotorLoads<double> loads;
};

template <typename T>
class InflowModel {
 public:
  virtual ~InflowModel() = default;
  /// m, the size of the state vector.
  virtual int state_size() const = 0;
  /// The air velocity at every blade sample for state x.
  virtual void air_velocity(std::span<const T> x, const BladeLayout& layout, AirField<T>* air) const = 0;
  /// g(x, loads) into g (size m); `loads` is the revolution at air_velocity(x).
  virtual void update(std::span<const T> x, const BladeLayout& layout, const RotorLoads<T>& loads,
                      std::span<T> g) const = 0;
  /// Solves the fixed point (the double instance). `start`, when given, is a converged state of the same
  /// model to warm-start from (the stopping rule is unchanged).
  virtual InflowSolution solve(const InflowProblem& problem, const InflowState* start) const;
};

class RotorModel;

/// What an inflow solve may ask of the rotor: revolutions at a given air field, for fixed kinematics.
class InflowProblem {
 public:
  InflowProblem(const RotorModel& model, const Kinematics<double>& kinematics)
      : model_(model), kin_(kinematics) {}

  const RotorModel& model() const { return model_; }
  const Kinematics<double>& kinematics() const { return kin_; }
  const BladeLayout& layout() const;
  const ModelOptions& options() const;
  double force_reference_n() const;
  /// True when the aerodynamics (and loads) support Jets, i.e. exact Jacobians are available.
  bool exact_jacobians() const;

  /// One revolution at the air field, the aerodynamic contribution only (RotorModel::solve adds the others to
  /// the converged revolution). For a Jet scalar the kinematics enter as constants, so the
  /// derivatives are those with respect to whatever the air field was seeded with.
  template <typename T>
  RotorLoads<T> loads(const AirField<T>& air) const;

  /// g(x) and dg/dx (m x m) of `inflow` (this model's double instance's Jet siblings are used):
  /// forward-mode passes in chunks of the Jet sizes, or central differences with step h_j =
  /// 1e-6 (1 + |x_j|) when the aerodynamics are double-only.
  void update_jacobian(std::span<const double> x, std::vector<double>* g, Eigen::MatrixXd* dg_dx) const;

 private:
  const RotorModel& model_;
  const Kinematics<double>& kin_;
};

}  // namespace cyclo::rotor
