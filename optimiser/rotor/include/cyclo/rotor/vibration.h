// The hub-vibration vector's convention (MODEL.md 8): its labels, its order and its force reference, shared
// by the model (RotorModel) and by measured records reduced to the same vector (rig records, api).
//
//   z = [ctx_s_Nb, ctx_c_Nb, cty_s_Nb, cty_c_Nb, ctx_s_2Nb, ...]   (k = 1 .. harmonic_count),
//   ctx_s_n = F_x,n^sine / (rho A_R (Omega R)^2), and so on.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "cyclo/rotor/rotor.h"

namespace cyclo::rotor {

/// ctx_s_4, ctx_c_4, cty_s_4, cty_c_4, ctx_s_8, ... for harmonics k Nb, k = 1 .. harmonic_count.
std::vector<std::string> vibration_labels(int blade_count, int harmonic_count);

/// rho A_R (Omega R)^2, the force a hub-load coefficient is made with.
double force_reference_n(double density_kg_m3, const RotorGeometry& g, double omega_rad_s);

/// z in the order of vibration_labels from hub-force harmonics in newtons, indexed n - 1 (sine and cosine
/// of F_x and F_y at n/Rev); each span must reach harmonic_count x blade_count.
std::vector<double> vibration_from_harmonics(std::span<const double> fx_sine, std::span<const double> fx_cosine,
                                             std::span<const double> fy_sine, std::span<const double> fy_cosine,
                                             int blade_count, int harmonic_count, double force_reference_n);

}  // namespace cyclo::rotor
