// Synthetic beds for the analysis tests: known geometry, fixed seeds.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

namespace drumseg::analysis::test {

constexpr double kPi = 3.14159265358979323846;

struct Bed {
  std::vector<Eigen::Vector2d> xy;
  std::vector<double> diameter_m;
  std::vector<std::uint8_t> isSmall;
  void add(const Eigen::Vector2d& p, double d, bool small) {
    xy.push_back(p);
    diameter_m.push_back(d);
    isSmall.push_back(small ? 1 : 0);
  }
};

// n points uniform in the part of the disc of radius rMax below the line through (0, offset_m)
// at angle angle_deg (rising towards +x). Returned as centres only.
inline std::vector<Eigen::Vector2d> pointsBelowLine(int n, double rMax_m, double angle_deg,
                                                    double offset_m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-rMax_m, rMax_m);
  const double slope = std::tan(angle_deg * kPi / 180.0);
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(n);
  while (static_cast<int>(pts.size()) < n) {
    const Eigen::Vector2d p(u(rng), u(rng));
    if (p.squaredNorm() <= rMax_m * rMax_m && p.y() <= slope * p.x() + offset_m) pts.push_back(p);
  }
  return pts;
}

}  // namespace drumseg::analysis::test
