// Ipopt back end. Dense problem: n = 2 x harmonics inputs, m constraints of the form c(x) <= 0.
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <mutex>

#include "solvers.h"

namespace cyclo::hhc::internal {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Ipopt 3.11 with MUMPS keeps global state: one solve at a time in the whole process.
std::mutex& ipopt_mutex() {
  static std::mutex m;
  return m;
}

class HhcNlp final : public Ipopt::TNLP {
 public:
  HhcNlp(Problem& p, const Eigen::VectorXd& x0) : p_(p), x0_(x0), final_x_(x0) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = p_.n(), m = p_.m();
    nnz_jac_g = n * m;
    nnz_h_lag = n * (n + 1) / 2;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    for (Index i = 0; i < n; ++i) x_l[i] = p_.lower()[i], x_u[i] = p_.upper()[i];
    for (Index i = 0; i < m; ++i) g_l[i] = -2e19, g_u[i] = 0.0;
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    if (init_x)
      for (Index i = 0; i < n; ++i) x[i] = x0_[i];
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = p_.at(x, false).f;
    return std::isfinite(f);
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    const auto& pt = p_.at(x, true);
    for (Index i = 0; i < n; ++i) g[i] = pt.grad_f[i];
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    const auto& pt = p_.at(x, false);
    for (Index i = 0; i < m; ++i) g[i] = pt.c[i];
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool new_x, Index m, Index nele, Index* rows, Index* cols,
                  Number* values) override {
    (void)new_x, (void)nele;
    if (!values) {
      Index k = 0;
      for (Index i = 0; i < m; ++i)
        for (Index j = 0; j < n; ++j) rows[k] = i, cols[k] = j, ++k;
      return true;
    }
    const auto& pt = p_.at(x, true);
    Index k = 0;
    for (Index i = 0; i < m; ++i)
      for (Index j = 0; j < n; ++j) values[k++] = pt.jac_c(i, j);
    return true;
  }
  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool, Index,
              Index* rows, Index* cols, Number* values) override {
    if (!values) {
      Index k = 0;
      for (Index i = 0; i < n; ++i)
        for (Index j = 0; j <= i; ++j) rows[k] = i, cols[k] = j, ++k;
      return true;
    }
    p_.at(x, true);
    Eigen::MatrixXd h = obj_factor * p_.objective_hessian();
    // Amplitude constraints: (x_s^2 + x_c^2) / A^2 - 1, Hessian 2 / A^2 on their block. The other
    // constraints' curvature is left out (Gauss-Newton-like Lagrangian Hessian).
    for (int a = 0; a < p_.amplitude_constraints(); ++a) {
      const double lim = p_.amplitude_limit_deg(a);
      h(2 * a, 2 * a) += lambda[a] * 2.0 / (lim * lim);
      h(2 * a + 1, 2 * a + 1) += lambda[a] * 2.0 / (lim * lim);
    }
    Index k = 0;
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j <= i; ++j) values[k++] = h(i, j);
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    final_x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
  }

  const Eigen::VectorXd& final_x() const { return final_x_; }

 private:
  Problem& p_;
  Eigen::VectorXd x0_, final_x_;
};

}  // namespace

SolverResult run_ipopt(Problem& p, const Eigen::VectorXd& x0) {
  const auto& o = p.options();
  std::lock_guard<std::mutex> lock(ipopt_mutex());
  Ipopt::SmartPtr<HhcNlp> nlp = new HhcNlp(p, x0);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetNumericValue("tol", o.tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", o.constraint_tolerance);
  // The acceptable level: a minimum where the objective is not smooth. On the aerofoil-table models J is
  // piecewise smooth (the tables are linear between 1 deg rows; every sample whose angle crosses a row puts a
  // kink into J(u)), and the optimum lies on such a kink: measured at the default case at n = 3, the gradient
  // of J / J(0) jumps by 6e-4 per deg (quasi_steady_table) and 1e-4 per deg (dynamic_stall hgm) within 0.001
  // deg of input there. The first-order error then stays at half that jump (2e-4 .. 3e-3 in the runs), tol is
  // never met, and the iterates alternate across the kink, J / J(0) changing by 3e-7 (quasi_steady_table),
  // 2e-8 (hgm) and 7e-5 (oye, f_st openfast) from one to the next, until the iteration limit (100) before.
  // So: a first-order error below 1e-2 (1 % of J(0) per degree of input) together with J / J(0) changing by
  // less than 1e-4 (scaled by max(1, |f|); f <= 1 here: a tenth of the 0.1 % to which J reductions are
  // reported) for 5 iterations in a row, with the constraints held to the same tolerance as at the optimal
  // level. Smooth problems (the attached model) meet tol first: their Newton steps shrink the change
  // quadratically, from above 1e-4 to below tol within fewer than 5 iterations.
  app->Options()->SetNumericValue("acceptable_tol", std::max(1e-2, 100 * o.tolerance));
  app->Options()->SetNumericValue("acceptable_obj_change_tol", 1e-4);
  app->Options()->SetIntegerValue("acceptable_iter", 5);
  app->Options()->SetNumericValue("acceptable_constr_viol_tol", o.constraint_tolerance);
  app->Options()->SetNumericValue("acceptable_compl_inf_tol", 100 * o.constraint_tolerance);
  app->Options()->SetIntegerValue("max_iter", o.max_iterations);
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  app->Options()->SetStringValue("hessian_approximation", "exact");
  SolverResult r;
  r.x = x0;
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    r.status = Status::kFailed;
    r.message = "Ipopt failed to initialise";
    return r;
  }
  const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  r.x = nlp->final_x();
  if (Ipopt::IsValid(app->Statistics())) r.iterations = app->Statistics()->IterationCount();
  switch (st) {
    case Ipopt::Solve_Succeeded:
      r.status = Status::kConverged, r.message = "Ipopt: optimal solution found";
      break;
    case Ipopt::Solved_To_Acceptable_Level:
      r.status = Status::kConverged,
      r.message = "Ipopt: solved to the acceptable level (the objective stopped changing at a point that is first-order "
                  "optimal to 1e-2: a minimum where J is not smooth, e.g. at a kink of an aerofoil table)";
      break;
    case Ipopt::Feasible_Point_Found:
      r.status = Status::kConverged, r.message = "Ipopt: feasible point found";
      break;
    case Ipopt::Infeasible_Problem_Detected:
      r.status = Status::kInfeasible, r.message = "Ipopt: the constraints are locally infeasible";
      break;
    case Ipopt::Maximum_Iterations_Exceeded:
      r.status = Status::kIterationLimit, r.message = "Ipopt: iteration limit reached; best point returned";
      break;
    case Ipopt::Maximum_CpuTime_Exceeded:
      r.status = Status::kIterationLimit, r.message = "Ipopt: time limit reached; best point returned";
      break;
    case Ipopt::Search_Direction_Becomes_Too_Small:
      r.status = Status::kConverged, r.message = "Ipopt: search direction became too small (no further progress)";
      break;
    case Ipopt::Restoration_Failed:
      if (p.has_best()) {
        r.status = Status::kFailed, r.message = "Ipopt: restoration phase failed; best feasible point returned";
      } else {
        r.status = Status::kInfeasible, r.message = "Ipopt: restoration phase failed (no feasible point found)";
      }
      break;
    default:
      r.status = Status::kFailed, r.message = "Ipopt: failed with status " + std::to_string(static_cast<int>(st));
      break;
  }
  return r;
}

}  // namespace cyclo::hhc::internal
