// Harmonic lists in requests ("harmonics": [3, 5]): the one decoder every operation uses (HHC
// sensitivity, optimisation and sweeps, identification, campaigns).
#pragma once

#include <cstddef>
#include <vector>

#include "cyclo/api/reader.h"

namespace cyclo::api {

struct HarmonicListRules {
  std::vector<int> fallback;       ///< the list when the member is absent
  std::size_t max_items = 16;      ///< longest list
  int top = 64;                    ///< largest harmonic (the limit's max_harmonic, or an operation's own)
  bool empty_is_fallback = false;  ///< [] reads as the fallback (else 422 out_of_range)
};

/// Reads `member` of `r` (marks it read): distinct integers in [1, rules.top], at most rules.max_items; an
/// element error points at it (/optimisation/harmonics/1), a repeated harmonic is 422 invalid_value.
std::vector<int> decode_harmonic_list(Reader& r, const char* member, const HarmonicListRules& rules);

}  // namespace cyclo::api
