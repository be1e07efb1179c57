// One operating point of one rotor: what every stage of the model is built from (MODEL.md 1-3).
//
//   PerformanceCase c;                      // Bath rig defaults (rotor.h), 600 RPM
//   c.eccentricity_m = EccentricLinkage(c.rotor).eccentricity_for_peak(40 * kRadPerDeg);
//   c.harmonics = {harmonic_from_polar(3, 2 * kRadPerDeg, 0.1)};
//   c.model.aerodynamics = "attached";      // a registered model (registry.h); the default
#pragma once

#include <string>
#include <vector>

#include "cyclo/rotor/kinematics.h"
#include "cyclo/rotor/rotor.h"
#include "cyclo/rotor/validation.h"

namespace cyclo::rotor {

struct PerformanceCase {
  RotorGeometry rotor;
  AirProperties air;
  ModelOptions model;
  double rpm = 600.0;
  double eccentricity_m = 0.0;          ///< resolve a nominal amplitude with eccentricity_for_peak
  double eccentric_rotation_rad = 0.0;  ///< delta: theta(psi) -> theta(psi - delta)
  std::vector<HarmonicInput> harmonics;

  double omega_rad_s() const { return 2.0 * kPi * rpm / 60.0; }
  /// The rotor's, air's and model's issues under "rotor.", "air.", "model."; then "rpm" and the sampling
  /// ("model.steps_per_revolution" against the highest harmonic analysed).
  Validation validate() const;
  bool IsValid(std::string* why) const;
};

}  // namespace cyclo::rotor
