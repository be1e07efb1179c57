// "dmst": double-multiple-stream-tube inflow, MODEL.md 11.5 (the tube equations, their sources and the exact
// correspondence with MODEL 5 are in dmst.h and the README's model section).
//
// State x (m = 2 n + 1, n = ModelOptions::dmst_tubes): the n upstream inductions w_u,k, the n downstream
// increments w_d,k (m/s) and the tube axis psi_T (rad, the direction of the mean thrust). The air at a blade
// sample is DmstInflow::induced_velocity (it varies with the blade's azimuth, so the air field is sampled per
// blade grid); the update g(x, loads) is DmstInflow::update with the aerodynamic contribution's blade forces
// (blade 1's series standing for itself and every blade shifted from it; a blade on its own grid for itself).
// Both are generic in the scalar, so the HHC layer's implicit-function-theorem derivatives apply unchanged.
//
// Solve (double): start from the state that uniform loading gives at the thrust of one revolution in still air
// (DmstInflow::uniform_start), or from a converged state of the same size (warm start). Each iteration computes one
// revolution at x and from its window loads both g(x) (the stopping rule) and DmstInflow::linearised_update, the
// tube rule solved with each window's load linearised in its own velocity: where a half's load changes sign g's
// square root has an infinite slope and a relaxed x <- x + lambda (g - x) oscillates about that tube (at 36 tubes,
// 40 deg, tube 26's upstream half: dT/dV = -3.2e-3 N s/m against 2 rho A V = 7.8e-4, a local slope of g of -4);
// the linearised update's slope there is finite. The load slopes dT_w/dV_w come from one extra revolution with the
// window velocities perturbed by +-h alternately (load_slopes), measured again when the axis has moved by
// kSlopeAxisRad. The inductions take the linearised update whole, the axis relaxed by lambda, and Anderson
// acceleration (depth kAndersonDepth) combines the last iterates. Where that stops contracting (kStallLimit
// iterations without a 10 % decrease of the best residual), the earlier solve takes over from the iterate: relaxed
// iteration, then Newton on the momentum residuals (DmstInflow::residual) with their exact Jacobian (forward-mode
// passes), a trust region (a quarter of the largest induction, 0.1 rad of axis) and backtracking. Stopping rule,
// MODEL 5's applied to the field and the same for every path: the largest change of an induction by g below
// inflow_tolerance of the largest induction, and of the axis below inflow_tolerance rad. Reported: iterations
// (revolutions at the iterates), residuals, the orbit-mean inflow speed and its direction. The exact HHC
// derivatives use g's Jacobian at the solution (implicit function theorem), whatever path reached it.
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "cyclo/rotor/dmst.h"
#include "cyclo/rotor/registry.h"

namespace cyclo::rotor {
namespace {

constexpr double kZeroThrustRel = 1e-12;  // of rho A_R (omega R)^2, as the uniform model
constexpr int kAndersonDepth = 4;         // earlier iterates the accelerated step combines
constexpr double kSlopeAxisRad = 0.2;     // the window load slopes are measured again when the axis has moved this far
constexpr int kStallLimit = 6;            // iterations without a 10 % decrease of the best residual before Newton

DmstGeometry geometry_of(const ModelContext& ctx) {
  const PerformanceCase& c = ctx.performance_case;
  DmstGeometry g;
  g.tube_pairs = c.model.dmst_tubes;
  g.radius_m = c.rotor.radius_m;
  g.span_m = c.rotor.span_m;
  g.density_kg_m3 = ctx.density_kg_m3;
  g.inflow_factor = c.model.inflow_factor;
  g.zero_thrust_n = kZeroThrustRel * ctx.force_reference_n;
  return g;
}

template <typename T>
class DmstInflowModel final : public InflowModel<T> {
 public:
  explicit DmstInflowModel(const ModelContext& ctx) : o_(ctx.performance_case.model), dmst_(geometry_of(ctx)) {}

  int state_size() const override { return dmst_.state_size(); }

  void air_velocity(std::span<const T> x, const BladeLayout& layout, AirField<T>* air) const override {
    air_of<T>(x, layout, air);
  }

  void update(std::span<const T> x, const BladeLayout& layout, const RotorLoads<T>& loads, std::span<T> g) const override {
    dmst_.update<T>(x, forces_of<T>(layout, loads), g);
  }

  InflowSolution solve(const InflowProblem& problem, const InflowState* start) const override {
    if constexpr (std::is_same_v<T, double>) {
      return solve_double(problem, start);
    } else {
      return InflowModel<T>::solve(problem, start);
    }
  }

 private:
  struct Step {
    RotorLoads<double> loads;
    std::vector<double> g;
    double change = 0.0, axis_change = 0.0, scale = 0.0, norm = 0.0;
  };

  Step evaluate(const InflowProblem& p, const std::vector<double>& x) const {
    Step s;
    AirField<double> air;
    air_velocity(x, p.layout(), &air);
    s.loads = p.loads(air);
    s.g.assign(x.size(), 0.0);
    update(x, p.layout(), s.loads, s.g);
    measure(x, &s);
    return s;
  }

  void measure(const std::vector<double>& x, Step* s) const {
    const int ax = dmst_.direction_index();
    s->change = s->scale = s->norm = 0.0;
    for (int i = 0; i < ax; ++i) {
      s->change = std::max(s->change, std::abs(s->g[i] - x[i]));
      s->scale = std::max(s->scale, std::abs(s->g[i]));
      s->norm += (s->g[i] - x[i]) * (s->g[i] - x[i]);
    }
    s->axis_change = std::abs(std::remainder(s->g[ax] - x[ax], 2.0 * kPi));
    s->norm = std::sqrt(s->norm + std::pow(s->axis_change * std::max(s->scale, 1e-300), 2));
  }

  /// Blade force series of a revolution for DmstInflow (blade 1's standing for itself and every shifted blade).
  template <typename S>
  static std::vector<DmstForces<S>> forces_of(const BladeLayout& layout, const RotorLoads<S>& loads) {
    const std::vector<BladeLoads<S>>& blades = loads.aerodynamic_contribution().blades;
    std::vector<DmstForces<S>> f;
    for (std::size_t q = 0; q < layout.grids.size(); ++q) {
      if (!layout.computed(q)) continue;
      double multiplicity = 1.0;
      if (q == 0)
        for (std::size_t k = 1; k < layout.grids.size(); ++k) multiplicity += layout.grids[k].shift >= 0 ? 1.0 : 0.0;
      f.push_back({layout.grids[q].psi, blades[q].fx, blades[q].fy, multiplicity});
    }
    return f;
  }

  template <typename S>
  void air_of(std::span<const S> x, const BladeLayout& layout, AirField<S>* air) const {
    *air = AirField<S>::sampled(layout);
    for (std::size_t q = 0; q < layout.grids.size(); ++q) {
      if (!layout.computed(q)) continue;
      dmst_.induced_velocity<S>(x, layout.grids[q].psi, air->grid_x[q], air->grid_y[q]);
    }
  }

  std::vector<double> residual_at(const InflowProblem& p, const std::vector<double>& x) const {
    AirField<double> air;
    air_of<double>(x, p.layout(), &air);
    const RotorLoads<double> loads = p.loads(air);
    std::vector<double> r(x.size());
    dmst_.residual<double>(x, forces_of(p.layout(), loads), r);
    return r;
  }

  template <int N>
  void residual_pass(const InflowProblem& p, const std::vector<double>& x, int first, int count, std::vector<double>* r,
                     Eigen::MatrixXd* dr) const {
    using J = Jet<N>;
    const int m = static_cast<int>(x.size());
    std::vector<J> xs(m);
    for (int i = 0; i < m; ++i) {
      xs[i] = J(x[i]);
      if (i >= first && i < first + count) xs[i].d[i - first] = 1.0;
    }
    AirField<J> air;
    air_of<J>(xs, p.layout(), &air);
    const RotorLoads<J> loads = p.loads(air);
    std::vector<J> rj(m);
    dmst_.residual<J>(xs, forces_of(p.layout(), loads), rj);
    for (int i = 0; i < m; ++i) {
      (*r)[i] = rj[i].v;
      for (int c = 0; c < count; ++c) (*dr)(i, first + c) = rj[i].d[c];
    }
  }

  /// R(x) and dR/dx: forward-mode passes in chunks (central differences when the aerodynamics are double-only).
  void residual_jacobian(const InflowProblem& p, const std::vector<double>& x, std::vector<double>* r,
                         Eigen::MatrixXd* dr) const {
    const int m = static_cast<int>(x.size());
    r->assign(m, 0.0);
    dr->setZero(m, m);
    if (!p.exact_jacobians()) {
      *r = residual_at(p, x);
      std::vector<double> xp = x;
      for (int c = 0; c < m; ++c) {
        const double h = 1e-6 * (1.0 + std::abs(x[c]));
        xp[c] = x[c] + h;
        const std::vector<double> rp = residual_at(p, xp);
        xp[c] = x[c] - h;
        const std::vector<double> rm = residual_at(p, xp);
        xp[c] = x[c];
        for (int i = 0; i < m; ++i) (*dr)(i, c) = (rp[i] - rm[i]) / (2.0 * h);
      }
      return;
    }
    for (int first = 0; first < m;) {
      const int count = std::min(m - first, 34);
      if (count <= 4) residual_pass<4>(p, x, first, count, r, dr);
      else if (count <= 8) residual_pass<8>(p, x, first, count, r, dr);
      else if (count <= 16) residual_pass<16>(p, x, first, count, r, dr);
      else residual_pass<34>(p, x, first, count, r, dr);
      first += count;
    }
  }

  bool converged(const Step& s) const {
    if (s.scale == 0.0) return s.change == 0.0;  // no thrust, no inflow
    return s.change < o_.inflow_tolerance * s.scale && s.axis_change < o_.inflow_tolerance;
  }

  InflowSolution solve_double(const InflowProblem& problem, const InflowState* start) const {
    return solve_linearised(problem, start);
  }

  /// The window loads' slopes dT_w / dV_w (N per m/s, window order) at x, from one revolution at x + h d with d = +-1
  /// alternating from window to window: a smooth coupling between windows (the blades' lagged response to the air
  /// at earlier azimuths, the axis) cancels between neighbours, so the response is close to the diagonal of dT/dV.
  std::vector<double> load_slopes(const InflowProblem& p, const std::vector<double>& x, const DmstTubeLoads<double>& at,
                                  double scale) const {
    const int n = dmst_.tube_pairs();
    const double h = 1e-3 * scale;
    std::vector<double> xp(x);
    auto sign = [](int w) { return w % 2 == 0 ? 1.0 : -1.0; };
    for (int k = 0; k < n; ++k) {
      const double du = h * sign(k), dd = h * sign(2 * n - 1 - k);  // windows k (upstream) and 2n - 1 - k
      xp[dmst_.upstream_index(k)] += du;
      xp[dmst_.downstream_index(k)] += dd - 2.0 * du;
    }
    AirField<double> air;
    air_of<double>(xp, p.layout(), &air);
    const RotorLoads<double> loads = p.loads(air);
    const DmstTubeLoads<double> tl = dmst_.tube_loads<double>(xp, forces_of(p.layout(), loads));
    std::vector<double> a(2 * n);
    for (int k = 0; k < n; ++k) {
      a[k] = (tl.upstream_n[k] - at.upstream_n[k]) / (h * sign(k));
      a[2 * n - 1 - k] = (tl.downstream_n[k] - at.downstream_n[k]) / (h * sign(2 * n - 1 - k));
    }
    return a;
  }

  InflowSolution solve_linearised(const InflowProblem& problem, const InflowState* start) const {
    InflowState st;
    std::vector<double> x;
    int it = 0;
    const int m = state_size(), ax = dmst_.direction_index(), n = dmst_.tube_pairs();
    if (start && static_cast<int>(start->state.size()) == m) {
      x = start->state;
    } else {
      const RotorLoads<double> still = problem.loads(AirField<double>::uniform_field(0.0, 0.0));
      const HubRevolution<double>& h = still.aerodynamic();
      const double thrust = std::hypot(h.mean_fx, h.mean_fy);
      x = dmst_.uniform_start(thrust > dmst_.geometry().zero_thrust_n ? thrust : 0.0, std::atan2(h.mean_fy, h.mean_fx));
      ++it;
    }
    std::vector<double> slope(2 * n, 0.0);
    bool have_slope = false;
    double slope_axis = 0.0;
    std::vector<Eigen::VectorXd> xs, fs;  // Anderson history
    double best_norm = std::numeric_limits<double>::infinity();
    int stalls = 0;

    Step s;
    while (it < o_.max_inflow_iterations) {
      ++it;
      AirField<double> air;
      air_velocity(x, problem.layout(), &air);
      s.loads = problem.loads(air);
      const DmstTubeLoads<double> tl = dmst_.tube_loads<double>(x, forces_of(problem.layout(), s.loads));
      s.g.assign(m, 0.0);
      dmst_.update_from_loads(x, tl, s.g);
      measure(x, &s);
      if (converged(s)) { st.converged = true; break; }
      if (s.norm < 0.9 * best_norm) best_norm = s.norm, stalls = 0;
      else ++stalls;
      if (stalls >= kStallLimit) {  // the accelerated iteration stopped contracting: Newton with the exact Jacobian
        InflowState from;
        from.state = x;
        InflowSolution sol = solve_newton(problem, &from, o_.max_inflow_iterations - it);
        sol.state.iterations += it;
        return sol;
      }
      if (s.norm > 10.0 * best_norm) xs.clear(), fs.clear();
      if (s.scale > 0.0 && (!have_slope || std::abs(std::remainder(x[ax] - slope_axis, 2 * kPi)) > kSlopeAxisRad)) {
        slope = load_slopes(problem, x, tl, s.scale);
        have_slope = true, slope_axis = x[ax];
      }
      std::vector<double> gl(m);
      dmst_.linearised_update(x, tl, slope, gl);
      Eigen::VectorXd xv = Eigen::Map<const Eigen::VectorXd>(x.data(), m), f(m);
      for (int i = 0; i < m; ++i) f[i] = gl[i] - x[i];
      f[ax] = std::remainder(f[ax], 2 * kPi);
      const double w = std::max(s.scale, 1e-300);
      f[ax] *= o_.inflow_relaxation;  // the axis relaxed as before; the inductions take the linearised update whole
      Eigen::VectorXd next = xv + f;
      {
        xs.push_back(xv), fs.push_back(f);
        if (static_cast<int>(xs.size()) > kAndersonDepth + 1) xs.erase(xs.begin()), fs.erase(fs.begin());
        const int k = static_cast<int>(xs.size()) - 1;
        if (k > 0) {
          Eigen::MatrixXd dF(m, k), dX(m, k);
          for (int j = 0; j < k; ++j) dF.col(j) = fs[j + 1] - fs[j], dX.col(j) = xs[j + 1] - xs[j];
          Eigen::VectorXd fw = f;
          dF.row(ax) *= w, fw[ax] *= w;
          const Eigen::VectorXd gamma = dF.colPivHouseholderQr().solve(fw);
          dF.row(ax) /= w;
          if (gamma.allFinite()) next = xv + f - (dX + dF) * gamma;
        }
      }
      for (int i = 0; i < m; ++i) x[i] = next[i];
      for (int k = 0; k < n; ++k) {  // velocities stay >= 0 (the tube rule's range): V_u = w_u, V_d = 2 w_u + w_d
        const int u = dmst_.upstream_index(k), d = dmst_.downstream_index(k);
        x[u] = std::max(x[u], 0.0);
        x[d] = std::max(x[d], -2.0 * x[u]);
      }
    }
    return finish(problem, std::move(x), std::move(s), it, std::move(st));
  }

  /// The earlier solve (relaxed iteration, then Newton with the exact Jacobian), from `start`, within `budget`
  /// iterations: the fallback where the linearised iteration stalls.
  InflowSolution solve_newton(const InflowProblem& problem, const InflowState* start, int budget) const {
    InflowState st;
    std::vector<double> x;
    int it = 0;
    if (start && static_cast<int>(start->state.size()) == state_size()) {
      x = start->state;
    } else {  // one revolution in still air gives the thrust to start the tubes from
      x.assign(state_size(), 0.0);
      const RotorLoads<double> still = problem.loads(AirField<double>::uniform_field(0.0, 0.0));
      const HubRevolution<double>& h = still.aerodynamic();
      const double thrust = std::hypot(h.mean_fx, h.mean_fy);
      // Zero thrust (MODEL 5: zero inflow; a symmetric rotor's round-off thrust must not seed the tubes, whose
      // local loads need not vanish where the mean does): the zero field, whose update is zero.
      x = dmst_.uniform_start(thrust > dmst_.geometry().zero_thrust_n ? thrust : 0.0, std::atan2(h.mean_fy, h.mean_fx));
      ++it;
    }
    Step s;
    double best_norm = std::numeric_limits<double>::infinity();
    int stalls = 0;
    bool newton = false;
    const int m = state_size();
    while (it < budget) {
      ++it;
      if (!newton) {
        s = evaluate(problem, x);
        if (converged(s)) { st.converged = true; break; }
        // Stalled: the best residual so far has not dropped by 10 % in four iterations (an oscillating iteration
        // resets a consecutive count without ever contracting).
        if (s.norm < 0.9 * best_norm) best_norm = s.norm, stalls = 0;
        else ++stalls;
        if (stalls >= 4) { newton = true; st.newton = true; continue; }
        for (int i = 0; i < m; ++i) x[i] += o_.inflow_relaxation * (s.g[i] - x[i]);
        continue;
      }
      // Newton on the momentum residual R(x) (DmstInflow::residual: each tube half's T - 2 rho A |V| w, and the axis),
      // which is smooth where a tube's thrust changes sign (g's square root is not), with its exact Jacobian.
      s = evaluate(problem, x);
      if (converged(s)) { st.converged = true; break; }
      std::vector<double> r0;
      Eigen::MatrixXd jac;
      residual_jacobian(problem, x, &r0, &jac);
      const double tscale = std::max(std::hypot(s.loads.aerodynamic().mean_fx, s.loads.aerodynamic().mean_fy) /
                                         dmst_.tube_pairs(), 1e-300);
      auto merit = [&](const std::vector<double>& r) {
        double sum = 0.0;
        for (int i = 0; i < m; ++i) sum += std::pow(i == dmst_.direction_index() ? r[i] : r[i] / tscale, 2);
        return std::sqrt(sum);
      };
      Eigen::VectorXd rv = Eigen::Map<const Eigen::VectorXd>(r0.data(), m);
      Eigen::VectorXd dx = -jac.partialPivLu().solve(rv);
      bool decreased = false;
      if (dx.allFinite()) {
        // A trust region: no induction moves by more than a quarter of the largest, the axis by at most 0.1 rad.
        const int ax = dmst_.direction_index();
        double reach = 1.0;
        for (int i = 0; i < ax; ++i) reach = std::min(reach, 0.25 * s.scale / std::max(std::abs(dx[i]), 1e-300));
        reach = std::min(reach, 0.1 / std::max(std::abs(dx[ax]), 1e-300));
        dx *= reach;
        const double m0 = merit(r0);
        double t = 1.0;
        for (int k = 0; k < 10; ++k, t *= 0.5) {
          std::vector<double> trial(x);
          for (int i = 0; i < m; ++i) trial[i] += t * dx[i];
          if (merit(residual_at(problem, trial)) < m0) {
            x = std::move(trial);
            decreased = true;
            break;
          }
        }
      }
      if (!decreased) {  // Newton cannot improve here: a relaxed step, back to the relaxed iteration
        for (int i = 0; i < m; ++i) x[i] += 0.5 * o_.inflow_relaxation * (s.g[i] - x[i]);
        newton = false, stalls = 0, best_norm = std::numeric_limits<double>::infinity();
      }
    }
    return finish(problem, std::move(x), std::move(s), it, std::move(st));
  }

  /// Both solves' end: the last step's residuals (evaluated at x when it did not converge), the orbit-mean
  /// inflow (blade 1's samples) and the direction it moves (-e_T).
  InflowSolution finish(const InflowProblem& problem, std::vector<double> x, Step s, int it, InflowState st) const {
    if (!st.converged) s = evaluate(problem, x);
    st.iterations = it;
    st.residual_velocity = s.scale > 0.0 ? s.change / s.scale : 0.0;
    st.residual_direction_rad = s.axis_change;
    std::vector<double> speed(problem.layout().samples);
    dmst_.inflow_speed<double>(x, problem.layout().grids[0].psi, speed);
    double mean = 0.0;
    for (double v : speed) mean += v / speed.size();
    st.velocity_m_s = mean;
    st.direction_rad = std::remainder(x[dmst_.direction_index()] + kPi, 2.0 * kPi);
    st.state = std::move(x);
    return {std::move(st), std::move(s.loads)};
  }

  ModelOptions o_;
  DmstInflow dmst_;
};

}  // namespace

void register_dmst_inflow(ModelRegistry& r) {
  r.add_inflow<DmstInflowModel>("dmst",
                                "double multiple stream tube inflow, ModelOptions::dmst_tubes tubes along the mean "
                                "thrust, each crossing the orbit twice (MODEL 11.5)");
}

}  // namespace cyclo::rotor
