// Resource ids: ULIDs (26 characters of Crockford base32: 48-bit millisecond time, 80 random bits),
// so ids sort by creation time and a path segment is either a valid id or rejected before any lookup.
#pragma once

#include <string>
#include <string_view>

namespace cyclo::service {

/// A new ULID; monotonic within one process (same millisecond: the random part is incremented).
std::string new_ulid();

/// True for exactly 26 characters of Crockford base32 (upper case, no I, L, O, U).
bool is_ulid(std::string_view s);

/// The current time as RFC 3339 UTC with milliseconds ("2026-11-01T12:00:00.123Z").
std::string now_rfc3339();

}  // namespace cyclo::service
