// Private helpers of study/analysis: argument checks that throw std::invalid_argument naming
// the argument, its value and the allowed range.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace drumseg::analysis::detail {

// The reference diameter of the indices, in the study's words (beads.small.d_min_m .. d_max_m).
inline constexpr const char* kSmallReferenceName =
    "the mean small-bead diameter (m, between beads.small.d_min_m and beads.small.d_max_m)";

inline std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

inline void requirePositive(const char* where, const char* name, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string(where) + ": " + name + " = " + num(v) +
                                ", must be finite and > 0");
  }
}

inline void requireNonNegative(const char* where, const char* name, double v) {
  if (!(v >= 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string(where) + ": " + name + " = " + num(v) +
                                ", must be finite and >= 0");
  }
}

inline void requireInRange(const char* where, const char* name, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi)) {
    throw std::invalid_argument(std::string(where) + ": " + name + " = " + num(v) +
                                ", allowed range [" + num(lo) + ", " + num(hi) + "]");
  }
}

inline void requireSameSize(const char* where, const char* name, std::size_t n,
                            std::size_t expected) {
  if (n != expected) {
    throw std::invalid_argument(std::string(where) + ": " + name + " has " + std::to_string(n) +
                                " entries, expected " + std::to_string(expected) +
                                " (one per particle)");
  }
}

}  // namespace drumseg::analysis::detail
