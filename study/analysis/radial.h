// Radial segregation: small-particle volume fraction against the distance from the drum axis,
// and one signed number for core (small inside) versus reverse (small at the periphery)
// segregation.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace drumseg::analysis {

struct RadialParams {
  int bins = 10;              // annuli of equal width from r = 0 to R, >= 1
  double minOccupancy = 10.0; // annuli with fewer equivalent small particles are NaN, >= 0
};

// Index (a Gini/Lorenz-type number): sort the beads by r; G(r) is the share of all bead volume
// within r and F(r) the share of the small-bead volume within r. Then
//   coreSegregation = 2 * integral_0^1 (F - G) dG / (1 - abar),
// which is +1 for a pure small core inside a pure big shell (F = min(G / abar, 1)), -1 for the
// exact reverse, small beads at the periphery (F = max(0, (G - 1 + abar) / abar)), and ~0 for a
// random mix (F = G). Equivalently, (2 P(r_small < r_bead) - 1) / (1 - abar) with the
// probability over volume elements. Radius from the drum axis: for the half-filled drum the
// centre of the bed's circulation lies near the middle of the free surface, i.e. the axis.
struct RadialSegregation {
  std::vector<double> rInner_m, rOuter_m;  // annulus edges
  std::vector<double> smallFraction;       // small volume fraction per annulus (NaN: sparse)
  std::vector<double> equivalents;         // equivalent small particles per annulus
  double overallSmallFraction = 0;         // abar over all beads
  double medianRadius_m = 0;               // radius holding half of the bead volume
  double coreSegregation = 0;              // in [-1, 1], see above; NaN for one species
};

// Radius from the drum centre (the origin) in the cross-section. Throws std::invalid_argument
// for mismatched sizes or parameters out of range.
RadialSegregation radialSegregation(std::span<const Eigen::Vector2d> xy,
                                    std::span<const double> diameter_m,
                                    std::span<const std::uint8_t> isSmall, double drumRadius_m,
                                    double dSmallRef_m, const RadialParams& params = {});

}  // namespace drumseg::analysis
