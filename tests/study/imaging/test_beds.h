// Known beds for the imaging tests: a dense 2D random sequential packing of discs against the
// front plate of a quasi-2D drum (the layer the camera sees), over the lower half of the drum,
// with a second, sparser layer a few mm behind it that shows through the gaps and is partly
// hidden by the front beads. Big d ~ U[1.6, 2.0] mm, small d ~ U[0.8, 0.9] mm (paper, Table 2).
// The small-bead probability falls with the distance from the drum centre (a small-rich core, as
// in radial segregation) so the mixing index is not trivial.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

namespace drumseg::imaging::testing {

struct TestBed {
  double drumRadius_m = 0.1;
  double drumLength_m = 0.01;
  std::vector<Eigen::Vector3d> position_m;
  std::vector<double> diameter_m;
  std::vector<std::uint8_t> isSmall;
  int frontCount = 0;  // the first frontCount beads touch the front plate (or, the nearFraction
                       // of them, sit within nearGapMax_m of it)
};

struct TestBedOptions {
  double drumRadius_m = 0.1;
  double drumLength_m = 0.01;
  double fillTop_m = 0.0;          // beds fill the drum below y = fillTop_m
  double pSmallCore = 0.95;        // small-bead probability at the centre ...
  double pSmallWall = 0.55;        // ... and at the wall (linear in between)
  int frontAttempts = 400000;      // random sequential insertion tries, front layer
  int backAttempts = 60000;        // ... back layer
  double nearFraction = 0.0;       // share of front beads set back from the plate by ...
  double nearGapMin_m = 0.12e-3;   // ... this much up to ... (off the 0.1 mm surface layer,
  double nearGapMax_m = 0.25e-3;   // ... this much             still seen by the camera)
  double backGapMin_m = 0.5e-3;    // back-layer beads' front this far behind the plate ...
  double backGapMax_m = 3.0e-3;    // ... up to this
  std::uint64_t seed = 7;
};

// Random sequential insertion of non-overlapping discs in the circle of radius R - d/2, below
// fillTop_m. Returns indices accepted; a uniform grid of cell 2 mm keeps the overlap test local.
inline void insertLayer(TestBed& bed, const TestBedOptions& o, int attempts, bool frontLayer,
                        std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double R = o.drumRadius_m, cell = 2.0e-3;
  const int n = static_cast<int>(std::ceil(2 * R / cell)) + 2;
  std::vector<std::vector<int>> grid(static_cast<std::size_t>(n) * n);
  auto cellOf = [&](double v) { return std::clamp(static_cast<int>((v + R) / cell), 0, n - 1); };
  std::vector<int> layer;
  for (int a = 0; a < attempts; ++a) {
    const double x = R * (2 * unit(rng) - 1), y = -R + (o.fillTop_m + R) * unit(rng);
    const double rho = std::hypot(x, y) / R;
    const double pSmall = o.pSmallCore + (o.pSmallWall - o.pSmallCore) * std::min(rho, 1.0);
    const bool small = unit(rng) < pSmall;
    const double d = small ? 0.8e-3 + 0.1e-3 * unit(rng) : 1.6e-3 + 0.4e-3 * unit(rng);
    if (std::hypot(x, y) > R - 0.5 * d) continue;
    const int cx = cellOf(x), cy = cellOf(y);
    bool free = true;
    for (int gy = std::max(0, cy - 1); gy <= std::min(n - 1, cy + 1) && free; ++gy) {
      for (int gx = std::max(0, cx - 1); gx <= std::min(n - 1, cx + 1) && free; ++gx) {
        for (int j : grid[static_cast<std::size_t>(gy) * n + gx]) {
          const double reach = 0.5 * (d + bed.diameter_m[j]);
          if (std::hypot(x - bed.position_m[j].x(), y - bed.position_m[j].y()) < reach) {
            free = false;
            break;
          }
        }
      }
    }
    if (!free) continue;
    const double plate = 0.5 * o.drumLength_m;
    // Front beads touch the plate (a contact overlap of up to 10 um); back beads sit deeper.
    double gap = frontLayer ? -1e-5 * unit(rng)
                            : o.backGapMin_m + (o.backGapMax_m - o.backGapMin_m) * unit(rng);
    if (frontLayer && o.nearFraction > 0 && unit(rng) < o.nearFraction) {
      gap = o.nearGapMin_m + (o.nearGapMax_m - o.nearGapMin_m) * unit(rng);
    }
    bed.position_m.emplace_back(x, y, plate - gap - 0.5 * d);
    bed.diameter_m.push_back(d);
    bed.isSmall.push_back(small ? 1 : 0);
    grid[static_cast<std::size_t>(cy) * n + cx].push_back(static_cast<int>(bed.diameter_m.size()) - 1);
  }
}

inline TestBed makeTestBed(const TestBedOptions& o = {}) {
  TestBed bed;
  bed.drumRadius_m = o.drumRadius_m;
  bed.drumLength_m = o.drumLength_m;
  std::mt19937_64 rng(o.seed);
  insertLayer(bed, o, o.frontAttempts, true, rng);
  bed.frontCount = static_cast<int>(bed.diameter_m.size());
  // The back layer is packed on its own (it may overlap the front beads in projection).
  TestBed back;
  insertLayer(back, o, o.backAttempts, false, rng);
  bed.position_m.insert(bed.position_m.end(), back.position_m.begin(), back.position_m.end());
  bed.diameter_m.insert(bed.diameter_m.end(), back.diameter_m.begin(), back.diameter_m.end());
  bed.isSmall.insert(bed.isSmall.end(), back.isSmall.begin(), back.isSmall.end());
  return bed;
}

}  // namespace drumseg::imaging::testing
