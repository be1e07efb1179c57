#include "cyclo/service/ids.h"

#include <array>
#include <chrono>
#include <cstdint>
#include <ctime>
#include <mutex>
#include <random>

namespace cyclo::service {
namespace {

constexpr char kAlphabet[] = "0123456789ABCDEFGHJKMNPQRSTVWXYZ";

}  // namespace

std::string new_ulid() {
  static std::mutex mu;
  static std::mt19937_64 rng{std::random_device{}()};
  static std::uint64_t last_ms = 0;
  static std::array<std::uint8_t, 10> last_rand{};
  std::lock_guard lock(mu);
  const auto ms = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
  if (ms == last_ms) {
    for (int i = 9; i >= 0 && ++last_rand[i] == 0; --i) {
    }
  } else {
    last_ms = ms;
    for (auto& b : last_rand) b = static_cast<std::uint8_t>(rng());
  }
  // 128 bits: 48 time + 80 random, written as 26 base32 digits (the first holds 3 bits).
  std::array<std::uint8_t, 16> bytes{};
  for (int i = 0; i < 6; ++i) bytes[i] = static_cast<std::uint8_t>(ms >> (8 * (5 - i)));
  for (int i = 0; i < 10; ++i) bytes[6 + i] = last_rand[i];
  std::string out(26, '0');
  for (int d = 0; d < 26; ++d) {
    const int bit = 128 - 5 * (26 - d);  // index of the digit's first bit, may be negative for d = 0
    int v = 0;
    for (int k = 0; k < 5; ++k) {
      const int b = bit + k;
      v <<= 1;
      if (b >= 0) v |= (bytes[b / 8] >> (7 - b % 8)) & 1;
    }
    out[d] = kAlphabet[v];
  }
  return out;
}

bool is_ulid(std::string_view s) {
  if (s.size() != 26) return false;
  if (s[0] > '7') return false;  // the first digit holds only 3 bits
  for (char c : s) {
    if (!((c >= '0' && c <= '9') || (c >= 'A' && c <= 'Z'))) return false;
    if (c == 'I' || c == 'L' || c == 'O' || c == 'U') return false;
  }
  return true;
}

std::string now_rfc3339() {
  const auto now = std::chrono::system_clock::now();
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count();
  const std::time_t t = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms % 1000));
  return buf;
}

}  // namespace cyclo::service
