// "inertial": the blades' inertial load on the rotor structure, -m a_G per blade (MODEL.md 11.3), a hub-load
// contribution (loads.h) with the mass properties of RotorGeometry (blade_mass_kg, cg_behind_pitch_axis_m,
// pitch_inertia_kg_m2). Per computed blade grid and sample, from the kinematics stage's pitch state:
//
//   F_in = m R omega^2 r + (m x_g) [theta'' n - (theta' - omega)^2 c]        (force of the blade on the rotor)
//   Q_in = I_p theta'' - (m x_g) R [theta'' sin(theta) + (theta'^2 - 2 omega theta') cos(theta)]
//
// (inertial_loads.h derives both). The loads stage sums the blades (shifted ones by index), so the centrifugal
// term cancels over the tracked rotor and what remains is the m x_g part at the k Nb harmonics. It does not
// depend on the air, and it is generic in the scalar: a Jet pass carries d/du of theta, theta', theta'' through
// it, so the vibration vector of hub_loads "total" keeps exact derivatives.
#include "cyclo/rotor/inertial_loads.h"
#include "cyclo/rotor/registry.h"

namespace cyclo::rotor {
namespace {

template <typename T>
class InertialLoad final : public LoadContribution<T> {
 public:
  explicit InertialLoad(const ModelContext& c)
      : frame_{c.omega_rad_s, c.performance_case.rotor.radius_m, c.performance_case.rotor.blade_count},
        mass_(c.performance_case.rotor.blade_mass()) {}

  void evaluate(const LoadInput<T>& in, std::vector<BladeLoads<T>>* blades) const override {
    const int n = in.layout.samples;
    for (std::size_t q = 0; q < in.layout.grids.size(); ++q) {
      BladeLoads<T>& l = (*blades)[q];
      if (!in.layout.computed(q)) {
        l = {};
        continue;
      }
      const BladeGrid& b = in.layout.grids[q];
      const auto& ks = in.kinematics.grids[q];
      l.fx.resize(n), l.fy.resize(n), l.qz.resize(n);
      for (int j = 0; j < n; ++j) {
        const PitchSample<T> s{ks[j].sin_theta, ks[j].cos_theta, ks[j].dtheta_rad_s, ks[j].d2theta_rad_s2};
        const BladeInertialLoad<T> i = blade_inertial_load<T>(mass_, frame_, b.cos_psi[j], b.sin_psi[j], s);
        l.fx[j] = i.fx, l.fy[j] = i.fy, l.qz[j] = i.qz;
      }
    }
  }

 private:
  RotorFrame frame_;
  BladeMassProperties mass_;
};

}  // namespace

void register_inertial_loads(ModelRegistry& r) {
  r.add_load_contribution<InertialLoad>("inertial", "blade inertial load -m a_G on the rotor structure (MODEL 11.3)");
}

}  // namespace cyclo::rotor
