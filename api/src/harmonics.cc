#include "cyclo/api/harmonics.h"

#include <algorithm>

namespace cyclo::api {

std::vector<int> decode_harmonic_list(Reader& r, const char* member, const HarmonicListRules& rules) {
  if (!r.has(member)) {
    r.raw(member);
    return rules.fallback;
  }
  const std::string ptr = r.pointer_of(member);
  const json& a = r.array(member, rules.max_items);
  if (a.empty()) {
    if (rules.empty_is_fallback) return rules.fallback;
    throw FieldError(code::kOutOfRange, ptr, "at least one harmonic", "an empty array");
  }
  std::vector<int> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string p = pointer_index(ptr, i);
    if (rules.core_checks) {
      out.push_back(Reader::check_integer(a[i], p, {.max = double(rules.top)}));
      continue;
    }
    const int n = Reader::check_integer(a[i], p, {.min = 1, .max = double(rules.top)});
    if (std::find(out.begin(), out.end(), n) != out.end())
      throw FieldError(code::kInvalidValue, p, "each harmonic at most once", std::to_string(n) + " (repeated)");
    out.push_back(n);
  }
  return out;
}

}  // namespace cyclo::api
