#include "cyclo/rig/identification.h"

#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <cstdio>
#include <limits>

namespace cyclo::rig {

Identification identify(const Eigen::VectorXd& z0, const std::vector<IdentificationRun>& runs, double max_condition) {
  if (runs.empty()) throw std::invalid_argument("no perturbation runs: at least one per input is needed");
  const int p = int(runs.front().u.size()), m = int(z0.size()), r = int(runs.size());
  if (p < 1) throw std::invalid_argument("runs carry no inputs");
  for (int k = 0; k < r; ++k) {
    if (runs[k].u.size() != p)
      throw std::invalid_argument("run " + std::to_string(k) + " has " + std::to_string(runs[k].u.size()) +
                                  " inputs, the first has " + std::to_string(p));
    if (runs[k].z.size() != m)
      throw std::invalid_argument("run " + std::to_string(k) + " has " + std::to_string(runs[k].z.size()) +
                                  " outputs, the baseline has " + std::to_string(m));
  }
  if (r < p) {
    throw std::invalid_argument("too few perturbation runs: " + std::to_string(r) + " runs cannot identify " +
                                std::to_string(p) + " inputs (need at least one independent run per input)");
  }
  Eigen::MatrixXd U(p, r), dZ(m, r);
  for (int k = 0; k < r; ++k) {
    U.col(k) = runs[k].u;
    dZ.col(k) = runs[k].z - z0;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(U.transpose(), Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& s = svd.singularValues();
  Identification id;
  id.runs = r, id.inputs = p, id.outputs = m;
  id.condition_number = s(p - 1) > 0 ? s(0) / s(p - 1) : std::numeric_limits<double>::infinity();
  if (!(id.condition_number <= max_condition)) {
    char b[200];
    std::snprintf(b, sizeof b,
                  "collinear perturbations: the input matrix has condition number %.3g (limit %.3g); perturb each "
                  "input independently, e.g. sine and cosine of each harmonic in separate runs",
                  id.condition_number, max_condition);
    throw std::invalid_argument(b);
  }
  // T = dZ U^+ : the least-squares solution of T U = dZ, i.e. of U^T T^T = dZ^T.
  id.T = svd.solve(dZ.transpose()).transpose();
  const Eigen::MatrixXd res = dZ - id.T * U;
  id.residual_norm = res.colwise().norm().transpose();
  id.residual_rms = std::sqrt(res.squaredNorm() / double(res.size()));
  return id;
}

MassMomentFit fit_mass_moment(const std::vector<MassMomentRun>& runs, double unit_scale) {
  if (runs.empty()) throw std::invalid_argument("no measured runs: the mass moment needs at least one");
  const Eigen::Index m = runs.front().measured.size();
  double gg = 0, gy = 0;
  int n = 0;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const MassMomentRun& r = runs[k];
    if (r.measured.size() != m || r.aerodynamic.size() != m || r.unit.size() != m)
      throw std::invalid_argument("run " + std::to_string(k) + ": measured, aerodynamic and unit vectors of unequal sizes");
    if (!r.measured.allFinite() || !r.aerodynamic.allFinite() || !r.unit.allFinite())
      throw std::invalid_argument("run " + std::to_string(k) + ": a value that is not finite");
    gg += r.unit.squaredNorm();
    gy += r.unit.dot(r.measured - r.aerodynamic);
    n += int(m);
  }
  if (n < 2) throw std::invalid_argument("one measured entry cannot give the mass moment and its scatter");
  const double floor = 1e-9 * unit_scale * std::sqrt(double(n));
  if (!(std::sqrt(gg) > floor)) {
    char b[300];
    std::snprintf(b, sizeof b,
                  "the runs cannot determine the mass moment: the inertial response per unit m x_g is %.3g over them, "
                  "indistinguishable from none (below %.3g); runs with pitch motion (a nonzero eccentricity or inputs) "
                  "are needed",
                  std::sqrt(gg), floor);
    throw std::invalid_argument(b);
  }
  MassMomentFit f;
  f.runs = int(runs.size());
  f.entries = n;
  f.dof = n - 1;
  f.response_norm = std::sqrt(gg);
  f.estimate_kg_m = gy / gg;
  f.residual_norm.resize(Eigen::Index(runs.size()));
  double ss = 0;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const Eigen::VectorXd e = runs[k].measured - runs[k].aerodynamic - f.estimate_kg_m * runs[k].unit;
    f.residual_norm(Eigen::Index(k)) = e.norm();
    ss += e.squaredNorm();
  }
  f.residual_rms = std::sqrt(ss / f.dof);
  f.sd_kg_m = f.residual_rms / f.response_norm;
  const boost::math::students_t t(f.dof);
  f.ci95_kg_m = boost::math::quantile(t, 0.975) * f.sd_kg_m;
  return f;
}

}  // namespace cyclo::rig
