// Shared fixtures for the HHC tests: the default Bath rig case (600 RPM, 40 deg nominal pitch).
#pragma once

#include "cyclo/rotor/model.h"

namespace cyclo::hhc::test {

inline rotor::PerformanceCase default_case() {
  rotor::PerformanceCase c;
  c.rpm = 600.0;
  c.eccentricity_m = rotor::EccentricLinkage(c.rotor).eccentricity_for_peak(40.0 * rotor::kRadPerDeg);
  return c;
}

}  // namespace cyclo::hhc::test
