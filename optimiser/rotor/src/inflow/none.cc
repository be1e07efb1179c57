// "none": no induced velocity from an inflow model (m = 0, still air at every blade). For an
// aerodynamics model that carries the induced flow itself ("vortex": its free wake), and for a
// rotor in still air without momentum inflow. The solve is one revolution.
#include "cyclo/rotor/model.h"
#include "cyclo/rotor/registry.h"

namespace cyclo::rotor {
namespace {

template <typename T>
class NoInflow final : public InflowModel<T> {
 public:
  explicit NoInflow(const ModelContext&) {}
  int state_size() const override { return 0; }
  void air_velocity(std::span<const T>, const BladeLayout&, AirField<T>* air) const override {
    *air = AirField<T>::uniform_field(T(0.0), T(0.0));
  }
  void update(std::span<const T>, const BladeLayout&, const RotorLoads<T>&, std::span<T>) const override {}
  InflowSolution solve(const InflowProblem& problem, const InflowState* start) const override {
    if constexpr (std::is_same_v<T, double>) {
      InflowSolution s;
      s.loads = problem.loads(AirField<double>::uniform_field(0.0, 0.0));
      s.state.iterations = 1;
      s.state.converged = true;
      return s;
    } else {
      return InflowModel<T>::solve(problem, start);
    }
  }
};

}  // namespace

void register_no_inflow(ModelRegistry& r) {
  r.add_inflow<NoInflow>("none", "no inflow model: still air at the blades (m = 0); for models that carry their own wake");
}

}  // namespace cyclo::rotor
