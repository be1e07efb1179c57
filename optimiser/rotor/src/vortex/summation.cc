#include "cyclo/rotor/vortex/summation.h"

// GCC 12 warns of "uninitialised" values inside its own AVX-512 intrinsics (_mm512_undefined_pd).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <array>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "parallel.h"

namespace cyclo::rotor::vortex {
namespace {

constexpr double kInvTwoPi = 1.0 / (2.0 * 3.14159265358979323846);
constexpr int kMaxDepth = 48;
// Below these sizes a sum is done on the calling thread: waking the workers costs more.
constexpr double kParallelPairs = 1.0e5;
constexpr long kParallelTargets = 512;

// Complex numbers as two doubles: std::complex<double>'s operator* goes through a NaN-safe library
// call unless the whole program is built with -fcx-limited-range.
struct Cx {
  double re = 0.0, im = 0.0;
};
inline Cx mul(Cx a, Cx b) { return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re}; }
inline Cx add(Cx a, Cx b) { return {a.re + b.re, a.im + b.im}; }

// Direct sum of the sources [begin, end) at the targets [0, nt), added into u, v; g is Gamma / (2 pi),
// c4 is core^4. The exact form: the reference.
void direct_block_exact(const double* sx, const double* sy, const double* g, const double* c4, int begin,
                        int end, const double* tx, const double* ty, long nt, double* u, double* v) {
  for (long i = 0; i < nt; ++i) {
    double su = 0.0, sv = 0.0;
    const double x = tx[i], y = ty[i];
#pragma omp simd reduction(+ : su, sv)
    for (int k = begin; k < end; ++k) {
      const double dx = x - sx[k], dy = y - sy[k];
      const double r2 = dx * dx + dy * dy;
      const double d = std::sqrt(r2 * r2 + c4[k]);
      const double f = d > 0.0 ? g[k] / d : 0.0;
      su -= f * dy;
      sv += f * dx;
    }
    u[i] += su, v[i] += sv;
  }
}

// The same with AVX2: 1 / sqrt(r^4 + c^4) from the single-precision estimate and two Newton steps in
// double (relative error below 1e-13), four sources at a time. q is clamped at 1e-36 (a core or a
// distance below 1e-9 m); a coincident source with no core has dx = dy = 0 and adds nothing.
__attribute__((target("avx2,fma"))) void direct_block_avx2(const double* sx, const double* sy,
                                                           const double* g, const double* c4, int begin,
                                                           int end, const double* tx, const double* ty,
                                                           long nt, double* u, double* v) {
  const __m256d half = _mm256_set1_pd(0.5), three_halves = _mm256_set1_pd(1.5), tiny = _mm256_set1_pd(1e-36);
  for (long i = 0; i < nt; ++i) {
    const __m256d x = _mm256_set1_pd(tx[i]), y = _mm256_set1_pd(ty[i]);
    __m256d au = _mm256_setzero_pd(), av = _mm256_setzero_pd();
    int k = begin;
    for (; k + 4 <= end; k += 4) {
      const __m256d dx = _mm256_sub_pd(x, _mm256_loadu_pd(sx + k));
      const __m256d dy = _mm256_sub_pd(y, _mm256_loadu_pd(sy + k));
      const __m256d r2 = _mm256_fmadd_pd(dx, dx, _mm256_mul_pd(dy, dy));
      const __m256d q = _mm256_max_pd(_mm256_fmadd_pd(r2, r2, _mm256_loadu_pd(c4 + k)), tiny);
      __m256d r = _mm256_cvtps_pd(_mm_rsqrt_ps(_mm256_cvtpd_ps(q)));
      const __m256d hq = _mm256_mul_pd(half, q);
      r = _mm256_mul_pd(r, _mm256_fnmadd_pd(hq, _mm256_mul_pd(r, r), three_halves));
      r = _mm256_mul_pd(r, _mm256_fnmadd_pd(hq, _mm256_mul_pd(r, r), three_halves));
      const __m256d f = _mm256_mul_pd(_mm256_loadu_pd(g + k), r);
      au = _mm256_fnmadd_pd(f, dy, au);
      av = _mm256_fmadd_pd(f, dx, av);
    }
    alignas(32) double bu[4], bv[4];
    _mm256_store_pd(bu, au), _mm256_store_pd(bv, av);
    double su = bu[0] + bu[1] + bu[2] + bu[3], sv = bv[0] + bv[1] + bv[2] + bv[3];
    for (; k < end; ++k) {
      const double dx = tx[i] - sx[k], dy = ty[i] - sy[k];
      const double r2 = dx * dx + dy * dy;
      const double d = std::sqrt(r2 * r2 + c4[k]);
      const double f = d > 0.0 ? g[k] / d : 0.0;
      su -= f * dy;
      sv += f * dx;
    }
    u[i] += su, v[i] += sv;
  }
}

// The same with AVX-512, eight sources at a time: 1 / sqrt from the 14-bit double-precision estimate
// (vrsqrt14pd) and two Newton steps (relative error 1.5 (1.5 2^-28)^2 ~ 5e-17, i.e. round-off); the
// last sources under a mask (masked-off lanes load zeros: no circulation, nothing added).
__attribute__((target("avx512f"), always_inline)) inline void avx512_pairs(__m512d x, __m512d y, __m512d px,
                                                                            __m512d py, __m512d pg,
                                                                            __m512d pc4, __m512d& au,
                                                                            __m512d& av) {
  const __m512d half = _mm512_set1_pd(0.5), three_halves = _mm512_set1_pd(1.5), tiny = _mm512_set1_pd(1e-36);
  const __m512d dx = _mm512_sub_pd(x, px), dy = _mm512_sub_pd(y, py);
  const __m512d r2 = _mm512_fmadd_pd(dx, dx, _mm512_mul_pd(dy, dy));
  const __m512d q = _mm512_max_pd(_mm512_fmadd_pd(r2, r2, pc4), tiny);
  __m512d r = _mm512_rsqrt14_pd(q);
  const __m512d hq = _mm512_mul_pd(half, q);
  r = _mm512_mul_pd(r, _mm512_fnmadd_pd(hq, _mm512_mul_pd(r, r), three_halves));
  r = _mm512_mul_pd(r, _mm512_fnmadd_pd(hq, _mm512_mul_pd(r, r), three_halves));
  const __m512d f = _mm512_mul_pd(pg, r);
  au = _mm512_fnmadd_pd(f, dy, au);
  av = _mm512_fmadd_pd(f, dx, av);
}

__attribute__((target("avx512f"))) void direct_block_avx512(const double* sx, const double* sy, const double* g,
                                                            const double* c4, int begin, int end,
                                                            const double* tx, const double* ty, long nt,
                                                            double* u, double* v) {
  const int full = begin + ((end - begin) & ~7);
  const __mmask8 tail = static_cast<__mmask8>((1u << ((end - begin) & 7)) - 1u);
  for (long i = 0; i < nt; ++i) {
    const __m512d x = _mm512_set1_pd(tx[i]), y = _mm512_set1_pd(ty[i]);
    __m512d au = _mm512_setzero_pd(), av = _mm512_setzero_pd();
    for (int k = begin; k < full; k += 8)
      avx512_pairs(x, y, _mm512_loadu_pd(sx + k), _mm512_loadu_pd(sy + k), _mm512_loadu_pd(g + k),
                   _mm512_loadu_pd(c4 + k), au, av);
    if (tail)
      avx512_pairs(x, y, _mm512_maskz_loadu_pd(tail, sx + full), _mm512_maskz_loadu_pd(tail, sy + full),
                   _mm512_maskz_loadu_pd(tail, g + full), _mm512_maskz_loadu_pd(tail, c4 + full), au, av);
    u[i] += _mm512_reduce_add_pd(au), v[i] += _mm512_reduce_add_pd(av);
  }
}

const bool kHaveAvx512 = __builtin_cpu_supports("avx512f");
const bool kHaveAvx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");

inline void direct_block(const double* sx, const double* sy, const double* g, const double* c4, int begin,
                         int end, const double* tx, const double* ty, long nt, double* u, double* v) {
  if (kHaveAvx512) {
    direct_block_avx512(sx, sy, g, c4, begin, end, tx, ty, nt, u, v);
  } else if (kHaveAvx2) {
    direct_block_avx2(sx, sy, g, c4, begin, end, tx, ty, nt, u, v);
  } else {
    direct_block_exact(sx, sy, g, c4, begin, end, tx, ty, nt, u, v);
  }
}

// Multipole-to-local translation (Greengard and Rokhlin 1987) of one source cell into one target
// cell, D = z_target - z_source:
//
//   b_l += (-1)^l D^-(l + 1) sum_k C(k + l, k) a_k D^-k,   k, l = 0..p,
//
// on split real and imaginary arrays padded with zeros to TP (a multiple of 8) terms, so that every
// loop runs over whole vectors: the powers D^-m by doubling (D^-(s + j) = D^-s D^-j, four rounds
// for p = 12 instead of a chain of twelve products), the sums over k as TP-wide multiply-adds into
// all l at once. binom holds row k as C(k + l, k), l = 0..TP-1 (zero beyond p). The algebra is the
// textbook one; only the order of the additions (round-off) differs from a term-by-term loop.
constexpr int kMaxPad = 48;  // expansion order <= 40: at most 41 terms, padded to 48

template <int TP>
__attribute__((always_inline)) inline void m2l_body(const double* __restrict a_re, const double* __restrict a_im,
                                                    double dre, double dim, const double* __restrict binom,
                                                    int terms, int tp_runtime, double* __restrict b_re,
                                                    double* __restrict b_im) {
  const int tp = TP > 0 ? TP : tp_runtime;
  alignas(64) double p_re[kMaxPad + 8], p_im[kMaxPad + 8];
  const double id = 1.0 / (dre * dre + dim * dim);
  p_re[0] = 1.0, p_im[0] = 0.0, p_re[1] = dre * id, p_im[1] = -dim * id;
  for (int s = 1; s < terms; s *= 2) {
    const double sr = p_re[s], si = p_im[s];
    const int lim = std::min(s, terms - s);
    for (int j = 1; j <= lim; ++j) {
      p_re[s + j] = sr * p_re[j] - si * p_im[j];
      p_im[s + j] = sr * p_im[j] + si * p_re[j];
    }
  }
  for (int m = terms + 1; m <= tp; ++m) p_re[m] = 0.0, p_im[m] = 0.0;
  alignas(64) double ap_re[kMaxPad], ap_im[kMaxPad], acc_re[kMaxPad], acc_im[kMaxPad];
#pragma omp simd
  for (int k = 0; k < tp; ++k) {
    ap_re[k] = a_re[k] * p_re[k] - a_im[k] * p_im[k];
    ap_im[k] = a_re[k] * p_im[k] + a_im[k] * p_re[k];
    acc_re[k] = 0.0, acc_im[k] = 0.0;
  }
  for (int k = 0; k < terms; ++k) {
    const double xr = ap_re[k], xi = ap_im[k];
    const double* row = binom + static_cast<std::size_t>(k) * tp;
#pragma omp simd
    for (int l = 0; l < tp; ++l) acc_re[l] += row[l] * xr, acc_im[l] += row[l] * xi;
  }
#pragma omp simd
  for (int l = 0; l < tp; ++l) {
    const double sg = (l & 1) ? -1.0 : 1.0;
    const double qr = sg * p_re[l + 1], qi = sg * p_im[l + 1];
    b_re[l] += acc_re[l] * qr - acc_im[l] * qi;
    b_im[l] += acc_re[l] * qi + acc_im[l] * qr;
  }
}

__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void m2l_add(
    const double* a_re, const double* a_im, double dre, double dim, const double* binom, int terms, int tp,
    double* b_re, double* b_im) {
  switch (tp) {
    case 8: return m2l_body<8>(a_re, a_im, dre, dim, binom, terms, tp, b_re, b_im);
    case 16: return m2l_body<16>(a_re, a_im, dre, dim, binom, terms, tp, b_re, b_im);
    case 24: return m2l_body<24>(a_re, a_im, dre, dim, binom, terms, tp, b_re, b_im);
    default: return m2l_body<0>(a_re, a_im, dre, dim, binom, terms, tp, b_re, b_im);
  }
}

// Multipole of sources [0, n) about (cx, cy): a_m += sum_k g_k (z_k - z_c)^m, m = 0..terms-1, eight
// sources at a time (one lane each), the lanes added at the end.
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void p2m_add(
    const double* x, const double* y, const double* g, int n, double cx, double cy, int terms, double* a_re,
    double* a_im) {
  constexpr int W = 8;
  alignas(64) double acc_re[kMaxPad][W] = {}, acc_im[kMaxPad][W] = {};
  for (int k0 = 0; k0 < n; k0 += W) {
    alignas(64) double zr[W], zi[W], pr[W], pi[W];
    for (int l = 0; l < W; ++l) {
      const bool in = k0 + l < n;
      zr[l] = in ? x[k0 + l] - cx : 0.0, zi[l] = in ? y[k0 + l] - cy : 0.0;
      pr[l] = in ? g[k0 + l] : 0.0, pi[l] = 0.0;
    }
    for (int m = 0; m < terms; ++m) {
#pragma omp simd
      for (int l = 0; l < W; ++l) {
        acc_re[m][l] += pr[l], acc_im[m][l] += pi[l];
        const double t = pr[l] * zr[l] - pi[l] * zi[l];
        pi[l] = pr[l] * zi[l] + pi[l] * zr[l];
        pr[l] = t;
      }
    }
  }
  for (int m = 0; m < terms; ++m) {
    double sr = 0.0, si = 0.0;
    for (int l = 0; l < W; ++l) sr += acc_re[m][l], si += acc_im[m][l];
    a_re[m] += sr, a_im[m] += si;
  }
}

// Local expansion at targets [0, n): w = sum_l b_l (z - z_c)^l (Horner), eight targets at a time.
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void l2p(
    const double* b_re, const double* b_im, int terms, const double* x, const double* y, int n, double cx,
    double cy, double* w_re, double* w_im) {
  constexpr int W = 8;
  for (int k0 = 0; k0 < n; k0 += W) {
    alignas(64) double zr[W], zi[W], wr[W], wi[W];
    for (int l = 0; l < W; ++l) {
      const bool in = k0 + l < n;
      zr[l] = in ? x[k0 + l] - cx : 0.0, zi[l] = in ? y[k0 + l] - cy : 0.0;
      wr[l] = b_re[terms - 1], wi[l] = b_im[terms - 1];
    }
    for (int m = terms - 2; m >= 0; --m) {
      const double br = b_re[m], bi = b_im[m];
#pragma omp simd
      for (int l = 0; l < W; ++l) {
        const double t = wr[l] * zr[l] - wi[l] * zi[l] + br;
        wi[l] = wr[l] * zi[l] + wi[l] * zr[l] + bi;
        wr[l] = t;
      }
    }
    for (int l = 0; l < W && k0 + l < n; ++l) w_re[k0 + l] = wr[l], w_im[k0 + l] = wi[l];
  }
}

struct Cell {
  double cx = 0, cy = 0;   // expansion centre (centre of the square)
  double radius = 0;       // largest distance of a source from the centre
  double max_core = 0;     // largest core radius in the cell
  int begin = 0, end = 0;  // sources, in tree order
  std::array<int, 4> child{-1, -1, -1, -1};
  int children = 0;
};

// Everything a tree holds, kept per thread between calls so that the arrays are not reallocated at
// every step of a march (freeing them returned the memory to the system each time).
struct Store {
  std::vector<int> perm;
  std::vector<double> x, y, g, c4;
  std::vector<Cell> cells;
  std::vector<double> a, local;  // per cell: TP real parts, then TP imaginary parts (padded_terms())
  std::vector<std::pair<int, int>> m2l, p2p;
  std::vector<int> m2l_start, m2l_source, p2p_start, p2p_source, leaves;
  std::vector<double> binom;
  std::vector<double> m2l_binom;  // (p + 1) x TP: row k holds C(k + l, k), l = 0..p, zero-padded to TP
};

Store& thread_store() {
  thread_local Store s;
  return s;
}

// Sorts (target, source) pairs into per-target lists (counting sort): start[t]..start[t+1] in source.
void group(const std::vector<std::pair<int, int>>& pairs, int nc, std::vector<int>& start,
           std::vector<int>& source) {
  start.assign(nc + 1, 0);
  for (const auto& e : pairs) ++start[e.first + 1];
  for (int c = 0; c < nc; ++c) start[c + 1] += start[c];
  source.resize(pairs.size());
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (const auto& e : pairs) source[fill[e.first]++] = e.second;
}

class Tree {
 public:
  Tree(const BlobSet& s, const SummationOptions& o, Store& st)
      : p_(o.expansion_order),
        theta_(o.opening_angle),
        clearance_(o.core_clearance),
        leaf_(o.leaf_size),
        s_(st) {
    const int n = static_cast<int>(s.size());
    s_.perm.resize(n);
    std::iota(s_.perm.begin(), s_.perm.end(), 0);
    double x0 = s.x[0], x1 = s.x[0], y0 = s.y[0], y1 = s.y[0];
    for (int k = 1; k < n; ++k) {
      x0 = std::min(x0, s.x[k]), x1 = std::max(x1, s.x[k]);
      y0 = std::min(y0, s.y[k]), y1 = std::max(y1, s.y[k]);
    }
    const double half = 0.5 * std::max({x1 - x0, y1 - y0, 1e-300}) * (1.0 + 1e-12);
    s_.cells.clear();
    build(s, 0, n, 0.5 * (x0 + x1), 0.5 * (y0 + y1), half, 0);
    s_.x.resize(n), s_.y.resize(n), s_.g.resize(n), s_.c4.resize(n);
    for (int k = 0; k < n; ++k) {
      const int j = s_.perm[k];
      s_.x[k] = s.x[j], s_.y[k] = s.y[j], s_.g[k] = s.gamma[j] * kInvTwoPi;
      const double c2 = s.core[j] * s.core[j];
      s_.c4[k] = c2 * c2;
    }
    const int nb = 2 * p_ + 2;
    s_.binom.assign(static_cast<std::size_t>(nb) * nb, 0.0);
    for (int m = 0; m < nb; ++m) {
      s_.binom[m * nb] = 1.0;
      for (int l = 1; l <= m; ++l)
        s_.binom[m * nb + l] = s_.binom[(m - 1) * nb + l - 1] + (l < m ? s_.binom[(m - 1) * nb + l] : 0.0);
    }
    const int terms = p_ + 1;
    const int tp = padded_terms();
    s_.m2l_binom.assign(static_cast<std::size_t>(terms) * tp, 0.0);
    for (int k = 0; k < terms; ++k)
      for (int l = 0; l < terms; ++l) s_.m2l_binom[k * tp + l] = s_.binom[(k + l) * nb + k];
    multipoles();
  }

  // Barnes-Hut: the velocity at one target.
  void evaluate(double x, double y, double* u, double* v) const {
    double su = 0.0, sv = 0.0;
    Cx w;
    int stack[4 * kMaxDepth + 8];
    int top = 0;
    stack[top++] = 0;
    const int tp = padded_terms();
    while (top > 0) {
      const int ci = stack[--top];
      const Cell& c = s_.cells[ci];
      const double dx = x - c.cx, dy = y - c.cy;
      const double d2 = dx * dx + dy * dy, d = std::sqrt(d2);
      if (c.radius < theta_ * d && d - c.radius > clearance_ * c.max_core) {
        const Cx zeta{dx / d2, -dy / d2};  // 1 / (z - z_c)
        const double* a = &s_.a[static_cast<std::size_t>(ci) * 2 * tp];
        Cx sum{a[p_], a[tp + p_]};
        for (int m = p_ - 1; m >= 0; --m) sum = add(mul(sum, zeta), Cx{a[m], a[tp + m]});
        w = add(w, mul(sum, zeta));
      } else if (c.children == 0) {
        direct_block(s_.x.data(), s_.y.data(), s_.g.data(), s_.c4.data(), c.begin, c.end, &x, &y, 1, &su,
                     &sv);
      } else {
        for (int q = 0; q < 4; ++q)
          if (c.child[q] >= 0) stack[top++] = c.child[q];
      }
    }
    // u - i v = -i w.
    *u = su + w.im;
    *v = sv + w.re;
  }

  // Velocities at the sources themselves, in the caller's order: a fast multipole method (dual
  // traversal, M2L into local expansions, L2L down the tree, L2P and P2P at the leaves).
  void self_velocities(std::span<double> u, std::span<double> v, int threads) const {
    const int nc = static_cast<int>(s_.cells.size()), terms = p_ + 1, nb = 2 * p_ + 2;
    s_.m2l.clear(), s_.p2p.clear();
    dual(0, 0);
    group(s_.m2l, nc, s_.m2l_start, s_.m2l_source);
    group(s_.p2p, nc, s_.p2p_start, s_.p2p_source);
    const int tp = padded_terms();
    s_.local.assign(static_cast<std::size_t>(nc) * 2 * tp, 0.0);
    detail::parallel_for(nc, threads, 16, [&](long lo, long hi) {
      for (long tc = lo; tc < hi; ++tc) {
        double* b = &s_.local[static_cast<std::size_t>(tc) * 2 * tp];
        for (int e = s_.m2l_start[tc]; e < s_.m2l_start[tc + 1]; ++e) {
          const int sc = s_.m2l_source[e];
          const double* a = &s_.a[static_cast<std::size_t>(sc) * 2 * tp];
          m2l_add(a, a + tp, s_.cells[tc].cx - s_.cells[sc].cx, s_.cells[tc].cy - s_.cells[sc].cy,
                  s_.m2l_binom.data(), terms, tp, b, b + tp);
        }
      }
    });
    // L2L: parents come before their children in the cell list.
    Cx dpow[kMaxPad];
    for (int ci = 0; ci < nc; ++ci) {
      const Cell& c = s_.cells[ci];
      const double* b = &s_.local[static_cast<std::size_t>(ci) * 2 * tp];
      for (int q = 0; q < 4; ++q) {
        const int ch = c.child[q];
        if (ch < 0) continue;
        const Cx d{s_.cells[ch].cx - c.cx, s_.cells[ch].cy - c.cy};
        dpow[0] = {1.0, 0.0};
        for (int k = 1; k < terms; ++k) dpow[k] = mul(dpow[k - 1], d);
        double* cb = &s_.local[static_cast<std::size_t>(ch) * 2 * tp];
        for (int m = 0; m < terms; ++m) {
          Cx acc;
          for (int l = m; l < terms; ++l) {
            const Cx t = mul(Cx{b[l], b[tp + l]}, dpow[l - m]);
            const double f = s_.binom[l * nb + m];
            acc.re += f * t.re, acc.im += f * t.im;
          }
          cb[m] += acc.re, cb[tp + m] += acc.im;
        }
      }
    }
    s_.leaves.clear();
    for (int ci = 0; ci < nc; ++ci)
      if (s_.cells[ci].children == 0) s_.leaves.push_back(ci);
    detail::parallel_for(static_cast<long>(s_.leaves.size()), threads, 4, [&](long lo, long hi) {
      // The sources of a leaf's near cells, gathered into one contiguous run: one pass over them per
      // target (one reduction, one partial vector) instead of one per cell.
      std::vector<double> su, sv, wr, wi, gx, gy, gg, gc4;
      for (long li = lo; li < hi; ++li) {
        const int tc = s_.leaves[li];
        const Cell& c = s_.cells[tc];
        const double* b = &s_.local[static_cast<std::size_t>(tc) * 2 * tp];
        const int nt = c.end - c.begin;
        su.assign(nt, 0.0), sv.assign(nt, 0.0), wr.resize(nt), wi.resize(nt);
        gx.clear(), gy.clear(), gg.clear(), gc4.clear();
        for (int e = s_.p2p_start[tc]; e < s_.p2p_start[tc + 1]; ++e) {
          const Cell& sc = s_.cells[s_.p2p_source[e]];
          gx.insert(gx.end(), s_.x.begin() + sc.begin, s_.x.begin() + sc.end);
          gy.insert(gy.end(), s_.y.begin() + sc.begin, s_.y.begin() + sc.end);
          gg.insert(gg.end(), s_.g.begin() + sc.begin, s_.g.begin() + sc.end);
          gc4.insert(gc4.end(), s_.c4.begin() + sc.begin, s_.c4.begin() + sc.end);
        }
        direct_block(gx.data(), gy.data(), gg.data(), gc4.data(), 0, static_cast<int>(gx.size()), &s_.x[c.begin],
                     &s_.y[c.begin], nt, su.data(), sv.data());
        l2p(b, b + tp, terms, &s_.x[c.begin], &s_.y[c.begin], nt, c.cx, c.cy, wr.data(), wi.data());
        for (int k = c.begin; k < c.end; ++k) {
          u[s_.perm[k]] = su[k - c.begin] + wi[k - c.begin];
          v[s_.perm[k]] = sv[k - c.begin] + wr[k - c.begin];
        }
      }
    });
  }

 private:
  int padded_terms() const { return (p_ + 1 + 7) / 8 * 8; }

  int build(const BlobSet& s, int begin, int end, double cx, double cy, double half, int depth) {
    const int ci = static_cast<int>(s_.cells.size());
    s_.cells.push_back(Cell{});
    double r2max = 0.0, max_core = 0.0;
    for (int k = begin; k < end; ++k) {
      const int j = s_.perm[k];
      const double dx = s.x[j] - cx, dy = s.y[j] - cy;
      r2max = std::max(r2max, dx * dx + dy * dy);
      max_core = std::max(max_core, s.core[j]);
    }
    {
      Cell& c = s_.cells[ci];
      c.cx = cx, c.cy = cy, c.radius = std::sqrt(r2max), c.max_core = max_core, c.begin = begin, c.end = end;
    }
    if (end - begin <= leaf_ || depth >= kMaxDepth) return ci;
    // Quadrants: 0 = (-,-), 1 = (+,-), 2 = (-,+), 3 = (+,+).
    int* base = s_.perm.data();
    int* b = base + begin;
    int* e = base + end;
    int* ymid = std::partition(b, e, [&](int j) { return s.y[j] < cy; });
    int* xa = std::partition(b, ymid, [&](int j) { return s.x[j] < cx; });
    int* xb = std::partition(ymid, e, [&](int j) { return s.x[j] < cx; });
    const int bounds[5] = {begin, static_cast<int>(xa - base), static_cast<int>(ymid - base),
                           static_cast<int>(xb - base), end};
    const double h = 0.5 * half;
    for (int q = 0; q < 4; ++q) {
      if (bounds[q + 1] == bounds[q]) continue;
      const double qx = cx + ((q & 1) ? h : -h), qy = cy + ((q & 2) ? h : -h);
      const int child = build(s, bounds[q], bounds[q + 1], qx, qy, h, depth + 1);
      Cell& c = s_.cells[ci];
      c.child[q] = child;
      ++c.children;
    }
    return ci;
  }

  void multipoles() {
    const int terms = p_ + 1, nb = 2 * p_ + 2, tp = padded_terms();
    s_.a.assign(s_.cells.size() * 2 * tp, 0.0);
    Cx dpow[kMaxPad];
    // Children are created after their parent, so a reverse sweep sees every child first.
    for (int ci = static_cast<int>(s_.cells.size()) - 1; ci >= 0; --ci) {
      const Cell& c = s_.cells[ci];
      double* a = &s_.a[static_cast<std::size_t>(ci) * 2 * tp];
      if (c.children == 0) {
        p2m_add(&s_.x[c.begin], &s_.y[c.begin], &s_.g[c.begin], c.end - c.begin, c.cx, c.cy, terms, a, a + tp);
        continue;
      }
      for (int q = 0; q < 4; ++q) {
        const int ch = c.child[q];
        if (ch < 0) continue;
        const Cx d{s_.cells[ch].cx - c.cx, s_.cells[ch].cy - c.cy};
        dpow[0] = {1.0, 0.0};
        for (int m = 1; m < terms; ++m) dpow[m] = mul(dpow[m - 1], d);
        const double* b = &s_.a[static_cast<std::size_t>(ch) * 2 * tp];
        // a_m += sum_l C(m, l) b_l d^(m - l)
        for (int m = 0; m < terms; ++m) {
          Cx acc;
          for (int l = 0; l <= m; ++l) {
            const Cx t = mul(Cx{b[l], b[tp + l]}, dpow[m - l]);
            const double f = s_.binom[m * nb + l];
            acc.re += f * t.re, acc.im += f * t.im;
          }
          a[m] += acc.re, a[tp + m] += acc.im;
        }
      }
    }
  }

  // Dual traversal (Dehnen 2002): well-separated cell pairs go to the M2L list, touching leaves to
  // the P2P list, each pair in both directions as (target, source).
  void dual(int A, int B) const {
    const Cell& a = s_.cells[A];
    const Cell& b = s_.cells[B];
    if (A == B) {
      if (a.children == 0) {
        s_.p2p.emplace_back(A, A);
        return;
      }
      for (int i = 0; i < 4; ++i) {
        if (a.child[i] < 0) continue;
        for (int j = i; j < 4; ++j)
          if (a.child[j] >= 0) dual(a.child[i], a.child[j]);
      }
      return;
    }
    const double dx = a.cx - b.cx, dy = a.cy - b.cy, d = std::sqrt(dx * dx + dy * dy);
    if (a.radius + b.radius < theta_ * d &&
        d - a.radius - b.radius > clearance_ * std::max(a.max_core, b.max_core)) {
      s_.m2l.emplace_back(A, B), s_.m2l.emplace_back(B, A);
      return;
    }
    if (a.children == 0 && b.children == 0) {
      s_.p2p.emplace_back(A, B), s_.p2p.emplace_back(B, A);
      return;
    }
    if (b.children == 0 || (a.children != 0 && a.radius >= b.radius)) {
      for (int q = 0; q < 4; ++q)
        if (a.child[q] >= 0) dual(a.child[q], B);
    } else {
      for (int q = 0; q < 4; ++q)
        if (b.child[q] >= 0) dual(A, b.child[q]);
    }
  }

  int p_;
  double theta_, clearance_;
  int leaf_;
  Store& s_;
};

void check_spans(std::span<const double> tx, std::span<const double> ty, std::span<double> u,
                 std::span<double> v) {
  if (ty.size() != tx.size() || u.size() != tx.size() || v.size() != tx.size())
    throw std::invalid_argument("induced_velocities: target and output spans must have the same length");
}

// The direct kernels' source arrays: Gamma / (2 pi) and the Vatistas core's c^4, one per vortex.
void kernel_sources(const BlobSet& s, std::vector<double>& g, std::vector<double>& c4) {
  const std::size_t n = s.size();
  g.resize(n), c4.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    g[k] = s.gamma[k] * kInvTwoPi;
    const double c2 = s.core[k] * s.core[k];
    c4[k] = c2 * c2;
  }
}

void direct_parallel(const BlobSet& s, std::span<const double> tx, std::span<const double> ty,
                     std::span<double> u, std::span<double> v, int threads, bool exact = false) {
  const int n = static_cast<int>(s.size());
  std::vector<double> g, c4;
  kernel_sources(s, g, c4);
  const long m = static_cast<long>(tx.size());
  if (static_cast<double>(m) * n < kParallelPairs) threads = 1;
  detail::parallel_for(m, threads, 64, [&](long b, long e) {
    std::fill(u.begin() + b, u.begin() + e, 0.0), std::fill(v.begin() + b, v.begin() + e, 0.0);
    (exact ? direct_block_exact : direct_block)(s.x.data(), s.y.data(), g.data(), c4.data(), 0, n,
                                                tx.data() + b, ty.data() + b, e - b, u.data() + b,
                                                v.data() + b);
  });
}

bool use_direct(const BlobSet& s, std::size_t targets, const SummationOptions& o) {
  const double pairs = static_cast<double>(s.size()) * static_cast<double>(targets);
  return o.method == SummationOptions::Method::kDirect || pairs < o.direct_below_pairs ||
         static_cast<int>(s.size()) <= o.leaf_size;
}

}  // namespace

bool SummationOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(opening_angle > 0.0 && opening_angle < 1.0)) return fail("summation opening angle must be in (0, 1)");
  if (expansion_order < 1 || expansion_order > 40)
    return fail("summation expansion order must be in [1, 40]");
  if (leaf_size < 1) return fail("summation leaf size must be >= 1");
  if (!(core_clearance >= 0.0)) return fail("summation core clearance must be >= 0");
  if (threads < 1) return fail("summation threads must be >= 1");
  if (!(direct_below_pairs >= 0.0)) return fail("summation direct threshold must be >= 0");
  return true;
}

void induced_velocities_direct(const BlobSet& sources, std::span<const double> tx, std::span<const double> ty,
                               std::span<double> u, std::span<double> v) {
  check_spans(tx, ty, u, v);
  direct_parallel(sources, tx, ty, u, v, 1, true);
}

std::vector<std::string> direct_kernels() {
  std::vector<std::string> k;
  if (kHaveAvx512) k.push_back("avx512");
  if (kHaveAvx2) k.push_back("avx2");
  k.push_back("exact");
  return k;
}

void induced_velocities_direct_with(const std::string& kernel, const BlobSet& s, std::span<const double> tx,
                                    std::span<const double> ty, std::span<double> u, std::span<double> v) {
  check_spans(tx, ty, u, v);
  const auto available = direct_kernels();
  if (std::find(available.begin(), available.end(), kernel) == available.end())
    throw std::invalid_argument("direct kernel \"" + kernel + "\" is not available here");
  const int n = static_cast<int>(s.size());
  std::vector<double> g, c4;
  kernel_sources(s, g, c4);
  std::fill(u.begin(), u.end(), 0.0), std::fill(v.begin(), v.end(), 0.0);
  const long m = static_cast<long>(tx.size());
  auto* f = kernel == "avx512" ? direct_block_avx512 : kernel == "avx2" ? direct_block_avx2 : direct_block_exact;
  f(s.x.data(), s.y.data(), g.data(), c4.data(), 0, n, tx.data(), ty.data(), m, u.data(), v.data());
}

void induced_velocities(const BlobSet& sources, std::span<const double> tx, std::span<const double> ty,
                        std::span<double> u, std::span<double> v, const SummationOptions& o) {
  check_spans(tx, ty, u, v);
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
  if (sources.empty()) {
    std::fill(u.begin(), u.end(), 0.0), std::fill(v.begin(), v.end(), 0.0);
    return;
  }
  if (use_direct(sources, tx.size(), o)) {
    direct_parallel(sources, tx, ty, u, v, o.threads);
    return;
  }
  const Tree tree(sources, o, thread_store());
  const long m = static_cast<long>(tx.size());
  detail::parallel_for(m, m < kParallelTargets ? 1 : o.threads, 64, [&](long b, long e) {
    for (long i = b; i < e; ++i) tree.evaluate(tx[i], ty[i], &u[i], &v[i]);
  });
}

void self_induced_velocities(const BlobSet& sources, std::span<double> u, std::span<double> v,
                             const SummationOptions& o) {
  if (u.size() != sources.size() || v.size() != sources.size())
    throw std::invalid_argument("self_induced_velocities: output spans must have the sources' length");
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
  if (sources.empty()) return;
  if (use_direct(sources, sources.size(), o)) {
    direct_parallel(sources, sources.x, sources.y, u, v, o.threads);
    return;
  }
  const Tree tree(sources, o, thread_store());
  tree.self_velocities(u, v, static_cast<long>(sources.size()) < kParallelTargets ? 1 : o.threads);
}

}  // namespace cyclo::rotor::vortex
