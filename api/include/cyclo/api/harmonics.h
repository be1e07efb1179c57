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
  /// The list goes to options that check it (hhc::validate_harmonics: each >= 1, none repeated, at the element's
  /// path): the decoder reads integers up to `top` and leaves those two rules to the caller's require_valid.
  bool core_checks = false;
};

/// Reads `member` of `r` (marks it read): distinct integers in [1, rules.top], at most rules.max_items; an
/// element error points at it (/optimisation/harmonics/1), a repeated harmonic is 422 invalid_value (with
/// rules.core_checks the options' validate() says both, at the same pointers).
std::vector<int> decode_harmonic_list(Reader& r, const char* member, const HarmonicListRules& rules);

}  // namespace cyclo::api
