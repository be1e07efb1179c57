// Harmonics of periodic series sampled at psi_j = 2 pi j / N (MODEL.md 7).
#include <cmath>
#include <stdexcept>

#include "cyclo/rotor/model.h"

namespace cyclo::rotor {

TrigTable::TrigTable(std::size_t n) : sin(n), cos(n) {
  for (std::size_t k = 0; k < n; ++k) {
    sin[k] = std::sin(2.0 * kPi * double(k) / double(n));
    cos[k] = std::cos(2.0 * kPi * double(k) / double(n));
  }
}

std::vector<Harmonic> fourier(std::span<const double> f, int count) { return fourier(f, count, TrigTable(f.size())); }

std::vector<Harmonic> fourier(std::span<const double> f, int count, const TrigTable& table) {
  std::vector<Harmonic> out;
  out.reserve(count);
  for (int n = 1; n <= count; ++n) {
    Harmonic h;
    h.n = n;
    fourier_component<double>(f, n, &h.sine, &h.cosine, table);
    h.amplitude = std::hypot(h.sine, h.cosine);
    h.phase_rad = std::atan2(h.sine, h.cosine);
    out.push_back(h);
  }
  return out;
}

namespace {

Harmonic harmonic_of(int n, double s, double c, std::size_t N) {
  Harmonic h;
  h.n = n;
  h.sine = s * (2.0 / N);
  h.cosine = c * (2.0 / N);
  h.amplitude = std::hypot(h.sine, h.cosine);
  h.phase_rad = std::atan2(h.sine, h.cosine);
  return h;
}

}  // namespace

void fourier3(std::span<const double> x, std::span<const double> y, std::span<const double> q, int count,
              const TrigTable& table, std::vector<Harmonic>* hx, std::vector<Harmonic>* hy, std::vector<Harmonic>* hq) {
  const std::size_t N = x.size();
  if (y.size() != N || q.size() != N || table.sin.size() != N)
    throw std::invalid_argument("fourier3: the three series and the table must have one length");
  for (auto* h : {hx, hy, hq}) h->clear(), h->reserve(count);
  for (int n = 1; n <= count; ++n) {
    // fourier_component's loop for the three series at once: per series the same products in the same order.
    double sx = 0.0, cx = 0.0, sy = 0.0, cy = 0.0, sq = 0.0, cq = 0.0;
    std::size_t k = 0;
    const std::size_t step = static_cast<std::size_t>(n) % N;
    for (std::size_t j = 0; j < N; ++j) {
      const double sn = table.sin[k], cs = table.cos[k];
      sx += x[j] * sn, cx += x[j] * cs;
      sy += y[j] * sn, cy += y[j] * cs;
      sq += q[j] * sn, cq += q[j] * cs;
      k += step;
      if (k >= N) k -= N;
    }
    hx->push_back(harmonic_of(n, sx, cx, N));
    hy->push_back(harmonic_of(n, sy, cy, N));
    hq->push_back(harmonic_of(n, sq, cq, N));
  }
}

template <typename T>
void fourier_component(std::span<const T> f, int n, T* sine, T* cosine, const TrigTable& table) {
  const std::size_t N = f.size();
  T s = 0.0, c = 0.0;
  // Index arithmetic modulo N keeps the angle exact for any n.
  std::size_t k = 0;
  const std::size_t step = static_cast<std::size_t>(n) % N;
  for (std::size_t j = 0; j < N; ++j) {
    s += f[j] * table.sin[k];
    c += f[j] * table.cos[k];
    k += step;
    if (k >= N) k -= N;
  }
  *sine = s * (2.0 / N);
  *cosine = c * (2.0 / N);
}

#define CYCLO_INSTANTIATE_FOURIER(T) \
  template void fourier_component<T>(std::span<const T>, int, T*, T*, const TrigTable&);
CYCLO_FOR_EACH_MODEL_SCALAR(CYCLO_INSTANTIATE_FOURIER)
#undef CYCLO_INSTANTIATE_FOURIER

}  // namespace cyclo::rotor
