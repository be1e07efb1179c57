// Velocities induced by a cloud of 2D vortex blobs: a direct sum and a Barnes-Hut tree code.
//
// A blob of circulation Gamma (m^2/s, counter-clockwise positive, seen from +Z) at x_k with core radius
// r_c induces the Vatistas (n = 2) velocity
//
//   u(x) = Gamma / (2 pi) * e_z x (x - x_k) / sqrt(|x - x_k|^4 + r_c^4)
//
// which is the point vortex outside the core and solid-body-like inside it (Vatistas, Kozel and
// Mih 1991, "A simpler model for concentrated vortices", Exp. Fluids 11). The self-induced velocity is
// zero.
//
// The tree code (Barnes and Hut 1986, with complex multipole expansions as in Greengard and Rokhlin
// 1987) sorts the sources into a quadtree, holds for every cell the expansion
//
//   u - i v = -i sum_m a_m / (z - z_c)^(m+1),   a_m = sum_k (Gamma_k / 2 pi) (z_k - z_c)^m,  m = 0..p
//
// and uses a cell whole for a target at distance d from its centre when r / d < theta (r the largest
// distance of a source from the centre) and the target is more than `core_clearance` core radii
// outside the cell, so the point-vortex expansion is exact to (r_c / d)^4 / 2. The truncation error is
// below (theta^(p+1) / (1 - theta)) sum |Gamma| / (2 pi (d - r)) for each cell used. Nearer cells are
// summed directly (AVX-512 or AVX2 where the processor has them, to round-off of the exact kernel).
// Targets are shared out over `threads` threads (a pool of sleeping workers; small sums stay on the
// calling thread).
//
//   BlobSet s;  s.push_back(0.0, 0.0, 1.0, 0.01);
//   std::vector<double> tx{1.0}, ty{0.0}, u(1), v(1);
//   induced_velocities(s, tx, ty, u, v, SummationOptions{});  // v[0] = 1 / (2 pi)
#pragma once

#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace cyclo::rotor::vortex {

/// Vortex blobs, structure of arrays. gamma in m^2/s (counter-clockwise positive), core radius in m.
struct BlobSet {
  std::vector<double> x, y, gamma, core;

  std::size_t size() const { return x.size(); }
  bool empty() const { return x.empty(); }
  void clear() { x.clear(), y.clear(), gamma.clear(), core.clear(); }
  void reserve(std::size_t n) { x.reserve(n), y.reserve(n), gamma.reserve(n), core.reserve(n); }
  void push_back(double px, double py, double g, double rc) {
    x.push_back(px), y.push_back(py), gamma.push_back(g), core.push_back(rc);
  }
};

struct SummationOptions {
  enum class Method { kDirect, kTree };
  Method method = Method::kTree;
  double opening_angle = 0.5;  ///< theta in (0, 1): cell radius / distance below which a cell is used whole
  /// p: multipole terms a_0 .. a_p. 10 is the lowest order whose velocity error stays within the
  /// budget of 1e-5 of the largest velocity (on the tests' cloud and on the rotor's wakes at 10 and
  /// 40 deg: 2-5e-6); above it the error no longer falls, being set by the blobs' cores at
  /// core_clearance (README, "Cost").
  int expansion_order = 10;
  int leaf_size = 64;  ///< at most this many sources in a leaf cell (README, "Cost": 64 beats 32 and 96)
  double core_clearance = 8.0;  ///< a cell is used whole only beyond this many core radii outside it
  int threads = 2;              ///< threads sharing the targets (the caller included)
  /// Below this many source x target pairs the direct sum is used whatever `method` says.
  double direct_below_pairs = 2.0e5;

  bool IsValid(std::string* why) const;
};

/// Velocity (u, v) at offset (dx, dy) = target - source from a blob of circulation `gamma` and core `core`.
inline void blob_velocity(double dx, double dy, double gamma, double core, double* u, double* v) {
  const double r2 = dx * dx + dy * dy, c2 = core * core;
  const double d = std::sqrt(r2 * r2 + c2 * c2);
  if (!(d > 0.0)) {
    *u = 0.0, *v = 0.0;
    return;
  }
  const double f = gamma / (2.0 * 3.14159265358979323846 * d);
  *u = -f * dy, *v = f * dx;
}

/// Velocities induced by `sources` at the targets (tx[i], ty[i]); writes u[i], v[i] (overwritten).
/// Throws std::invalid_argument if the spans differ in length or the options are invalid.
void induced_velocities(const BlobSet& sources, std::span<const double> tx, std::span<const double> ty,
                        std::span<double> u, std::span<double> v, const SummationOptions& options);

/// Velocities induced by `sources` at the sources themselves (the self-induced velocity of each is
/// zero), by a fast multipole method on the same tree: cell pairs well separated in the sense
/// (r_A + r_B) / d < theta (and core_clearance) interact through multipole-to-local translations,
/// local expansions are passed down the tree, touching leaves are summed directly. Same error
/// bound per interaction as the tree code. Throws std::invalid_argument if u, v differ in length from
/// the sources or the options are invalid.
void self_induced_velocities(const BlobSet& sources, std::span<double> u, std::span<double> v,
                             const SummationOptions& options);

/// The plain O(N M) sum, single-threaded: the reference the tree code is tested against.
void induced_velocities_direct(const BlobSet& sources, std::span<const double> tx, std::span<const double> ty,
                               std::span<double> u, std::span<double> v);

/// The direct kernels this processor runs, the one the sums use first: "avx512", "avx2" (where
/// available), "exact". For tests: each against the exact one.
std::vector<std::string> direct_kernels();

/// The plain sum with the named kernel (one of direct_kernels()), single-threaded. Throws
/// std::invalid_argument for another name.
void induced_velocities_direct_with(const std::string& kernel, const BlobSet& sources,
                                    std::span<const double> tx, std::span<const double> ty, std::span<double> u,
                                    std::span<double> v);

}  // namespace cyclo::rotor::vortex
