#include "cyclo/rotor/vibration.h"

#include <stdexcept>

namespace cyclo::rotor {

std::vector<std::string> vibration_labels(int blade_count, int harmonic_count) {
  std::vector<std::string> l;
  for (int k = 1; k <= harmonic_count; ++k) {
    const std::string h = std::to_string(k * blade_count);
    for (const char* a : {"ctx", "cty"})
      for (const char* sc : {"s", "c"}) l.push_back(std::string(a) + "_" + sc + "_" + h);
  }
  return l;
}

double force_reference_n(double density_kg_m3, const RotorGeometry& g, double omega_rad_s) {
  const double tip = omega_rad_s * g.radius_m;
  return density_kg_m3 * g.planform_area_m2() * tip * tip;
}

std::vector<double> vibration_from_harmonics(std::span<const double> fx_sine, std::span<const double> fx_cosine,
                                             std::span<const double> fy_sine, std::span<const double> fy_cosine,
                                             int blade_count, int harmonic_count, double force_reference_n) {
  const std::size_t top = static_cast<std::size_t>(harmonic_count * blade_count);
  if (fx_sine.size() < top || fx_cosine.size() < top || fy_sine.size() < top || fy_cosine.size() < top)
    throw std::invalid_argument("the hub-force harmonics must reach " + std::to_string(top) + "/Rev");
  std::vector<double> z;
  for (int k = 1; k <= harmonic_count; ++k) {
    const std::size_t i = static_cast<std::size_t>(k * blade_count - 1);
    for (const auto& [s, c] : {std::pair{fx_sine, fx_cosine}, std::pair{fy_sine, fy_cosine}}) {
      z.push_back(s[i] / force_reference_n);
      z.push_back(c[i] / force_reference_n);
    }
  }
  return z;
}

}  // namespace cyclo::rotor
