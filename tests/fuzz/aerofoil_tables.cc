// libFuzzer target: an aerofoil table file (any bytes) read by the readers of optimiser/rotor
// (cyclo/rotor/aerofoil_io.h). The first byte picks the reader and its arguments: bit 0 the CSV reader
// (parse_csv) instead of AeroDyn (parse_aerodyn); bits 1-3 the Reynolds number given to the CSV reader
// (valid ones, and 0, negative, subnormal, huge and NaN, which must be refused); bit 4 an empty source name.
//
// A file may be refused only with an AerofoilError. A file that is accepted must be what the header promises:
// a valid aerofoil (validate_aerofoil), written back by write_aerodyn and write_csv to text the readers give
// back the same tables from, and a lookup whose coefficients are finite at any angle and Reynolds number.
// Anything else is a finding: it aborts with what went wrong.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <string_view>

#include "cyclo/rotor/aerofoil.h"
#include "cyclo/rotor/aerofoil_io.h"
#include "cyclo/rotor/rotor.h"

namespace {

using namespace cyclo::rotor;

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "aerofoil fuzz finding: %s\n", what.c_str());
  std::abort();
}

bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

// The Reynolds number goes through the AeroDyn file in millions (shortest text of Re / 1e6, read back and
// multiplied by 1e6): two roundings, so a few ulps.
bool close_reynolds(double a, double b) { return std::abs(a - b) <= 0x1p-50 * std::abs(a); }

// `back` has the tables of `a` (the values only when `values_only`: a CSV carries no UA lines or UserProp).
void expect_same_tables(const Aerofoil& a, const Aerofoil& back, const char* how, bool values_only, std::size_t first,
                        std::size_t count) {
  if (back.polars.size() != count) finding(std::string(how) + ": table count changed");
  for (std::size_t k = 0; k < count; ++k) {
    const AerofoilPolar& p = a.polars[first + k];
    const AerofoilPolar& q = back.polars[k];
    const std::string where = std::string(how) + ": table " + std::to_string(first + k + 1);
    if (!close_reynolds(p.reynolds, q.reynolds)) finding(where + ": Reynolds number changed");
    if (p.alpha_deg.size() != q.alpha_deg.size()) finding(where + ": row count changed");
    if (p.has_cm != q.has_cm) finding(where + ": C_M column appeared or vanished");
    for (std::size_t i = 0; i < p.alpha_deg.size(); ++i) {
      if (!same(p.alpha_deg[i], q.alpha_deg[i]) || !same(p.cl[i], q.cl[i]) || !same(p.cd[i], q.cd[i]) ||
          !same(p.cm[i], q.cm[i]))
        finding(where + ": row " + std::to_string(i + 1) + " changed");
    }
    if (values_only) continue;
    if (!same(p.user_prop, q.user_prop)) finding(where + ": UserProp changed");
    if (p.include_ua_data != q.include_ua_data) finding(where + ": InclUAdata changed");
    if (p.ua_coefficients.size() != q.ua_coefficients.size()) finding(where + ": UA line count changed");
    for (std::size_t i = 0; i < p.ua_coefficients.size(); ++i) {
      const auto& u = p.ua_coefficients[i];
      const auto& v = q.ua_coefficients[i];
      if (u.name != v.name || u.value.has_value() != v.value.has_value() || (u.value && !same(*u.value, *v.value)))
        finding(where + ": UA line " + u.name + " changed");
    }
  }
  if (!values_only && !same(a.relative_thickness, back.relative_thickness)) finding(std::string(how) + ": RelThickness changed");
}

void check_accepted(const Aerofoil& a) {
  try {
    validate_aerofoil(a);
  } catch (const AerofoilError& e) {
    finding(std::string("a reader returned an aerofoil validate_aerofoil refuses: ") + e.what());
  }
  // Written back and read again: the same tables.
  try {
    expect_same_tables(a, parse_aerodyn(write_aerodyn(a), "written.dat"), "write_aerodyn then parse_aerodyn", false, 0,
                       a.polars.size());
  } catch (const AerofoilError& e) {
    finding(std::string("write_aerodyn's text does not read back: ") + e.what());
  }
  for (std::size_t k = 0; k < a.polars.size(); ++k) {
    try {
      expect_same_tables(a, parse_csv(write_csv(a, k), "written.csv", a.polars[k].reynolds), "write_csv then parse_csv",
                         true, k, 1);
    } catch (const AerofoilError& e) {
      finding(std::string("write_csv's text does not read back: ") + e.what());
    }
  }
  // Finite coefficients everywhere, clamped Reynolds numbers and wrapped angles included.
  try {
    const AerofoilLookup table(a);
    const double lo = table.min_reynolds(), hi = table.max_reynolds();
    for (double re : {lo, hi, std::sqrt(lo) * std::sqrt(hi), 0.5 * lo, 2.0 * hi}) {
      if (!(re > 0) || !std::isfinite(re)) continue;
      for (double deg : {-540.0, -180.0, -179.99, -90.0, -1.0, 0.0, 0.5, 10.0, 89.0, 179.99, 180.0, 725.0}) {
        const auto c = table.lookup(deg * kRadPerDeg, re);
        if (!std::isfinite(c.cl) || !std::isfinite(c.cd) || !std::isfinite(c.cm))
          finding("a non-finite coefficient at " + std::to_string(deg) + " deg, Re " + std::to_string(re));
      }
    }
  } catch (const AerofoilError&) {
    // The lookup may refuse a table its derived properties cannot be found for; it says so by name.
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const unsigned flags = data[0];
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  const bool csv = flags & 1;
  static constexpr double kReynolds[8] = {4e4, 1e4, 1.6e5, 0.0, -4e4, 1e-310, 1e300,
                                          std::numeric_limits<double>::quiet_NaN()};
  const double reynolds = kReynolds[(flags >> 1) & 7];
  const std::string_view name = flags & 16 ? std::string_view() : std::string_view(csv ? "fuzz.csv" : "fuzz.dat");
  Aerofoil a;
  try {
    a = csv ? parse_csv(text, name, reynolds) : parse_aerodyn(text, name);
  } catch (const AerofoilError& e) {
    if (std::string(e.what()).empty()) finding("an AerofoilError without a message");
    return 0;
  }
  check_accepted(a);
  return 0;
}
