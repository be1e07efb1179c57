// The inflow stage's common parts: the problem an inflow solve works on (inflow.h).
#include "cyclo/rotor/inflow.h"

#include <stdexcept>
#include <type_traits>

#include "cyclo/rotor/model.h"
#include "cyclo/rotor/registry.h"

namespace cyclo::rotor {

template <typename T>
InflowSolution InflowModel<T>::solve(const InflowProblem&, const InflowState*) const {
  throw std::logic_error("inflow solve asked of the " + scalar_name<T>() + " instance; only double solves");
}

const BladeLayout& InflowProblem::layout() const { return model_.layout(); }
const ModelOptions& InflowProblem::options() const { return model_.performance_case().model; }
double InflowProblem::force_reference_n() const { return model_.force_reference_n(); }
bool InflowProblem::exact_jacobians() const { return model_.supports_exact_derivatives(); }

template <typename T>
RotorLoads<T> InflowProblem::loads(const AirField<T>& air) const {
  if constexpr (std::is_same_v<T, double>) {
    return model_.aerodynamic_loads<double>(kin_, air);
  } else {
    return model_.aerodynamic_loads<T>(lift<T>(kin_), air);
  }
}

namespace {

template <int N>
void update_pass(const InflowProblem& p, std::span<const double> x, int first, int count, std::vector<double>* g,
                 Eigen::MatrixXd* dg_dx) {
  using J = Jet<N>;
  const int m = static_cast<int>(x.size());
  std::vector<J> xs(m);
  for (int i = 0; i < m; ++i) {
    xs[i] = J(x[i]);
    if (i >= first && i < first + count) xs[i].d[i - first] = 1.0;
  }
  const InflowModel<J>& model = p.model().inflow_model<J>();
  AirField<J> air;
  model.air_velocity(xs, p.layout(), &air);
  const RotorLoads<J> loads = p.loads(air);
  std::vector<J> gj(m);
  model.update(xs, p.layout(), loads, gj);
  for (int r = 0; r < m; ++r) {
    (*g)[r] = gj[r].v;
    for (int c = 0; c < count; ++c) (*dg_dx)(r, first + c) = gj[r].d[c];
  }
}

}  // namespace

void InflowProblem::update_jacobian(std::span<const double> x, std::vector<double>* g, Eigen::MatrixXd* dg_dx) const {
  const int m = static_cast<int>(x.size());
  g->assign(m, 0.0);
  dg_dx->setZero(m, m);
  if (!exact_jacobians()) {
    const InflowModel<double>& model = model_.inflow_model<double>();
    auto eval = [&](std::span<const double> at, std::vector<double>* out) {
      AirField<double> air;
      model.air_velocity(at, layout(), &air);
      out->assign(m, 0.0);
      model.update(at, layout(), loads(air), *out);
    };
    eval(x, g);
    std::vector<double> xp(x.begin(), x.end()), gp, gm;
    for (int c = 0; c < m; ++c) {
      const double h = 1e-6 * (1.0 + std::abs(x[c]));
      xp[c] = x[c] + h, eval(xp, &gp);
      xp[c] = x[c] - h, eval(xp, &gm);
      xp[c] = x[c];
      for (int r = 0; r < m; ++r) (*dg_dx)(r, c) = (gp[r] - gm[r]) / (2.0 * h);
    }
    return;
  }
  for (int first = 0; first < m;) {
    const int left = m - first;
    const int count = std::min(left, 34);
    if (count <= 4) update_pass<4>(*this, x, first, count, g, dg_dx);
    else if (count <= 8) update_pass<8>(*this, x, first, count, g, dg_dx);
    else if (count <= 16) update_pass<16>(*this, x, first, count, g, dg_dx);
    else update_pass<34>(*this, x, first, count, g, dg_dx);
    first += count;
  }
}

#define CYCLO_INSTANTIATE_INFLOW(T)  \
  template class InflowModel<T>;     \
  template RotorLoads<T> InflowProblem::loads<T>(const AirField<T>&) const;
CYCLO_FOR_EACH_MODEL_SCALAR(CYCLO_INSTANTIATE_INFLOW)
#undef CYCLO_INSTANTIATE_INFLOW

}  // namespace cyclo::rotor
