// The drum's cylinder wall as a wall shape (see drum_walls.h): the inside of a cylinder of
// radius R about the z axis. A particle touches it when its centre is farther than R - r from
// the axis; the normal points from the wall into the particle, towards the axis.
#pragma once

#include <cmath>

#include "engine/wall_contact.h"

namespace drumseg {

struct CylinderWall {
  double radius_m;
  double mu;      // particle-cylinder friction
  double muRoll;  // particle-cylinder rolling friction (a law with rolling)

  // Whether the sphere at (x, y, z) with radius r touches the wall (the fast path's test).
  bool touches(double x, double y, double, double r) const {
    const double inner = radius_m - r;
    return x * x + y * y > inner * inner;
  }
  // Overlap and normal of a touching sphere.
  WallContact contact(double x, double y, double, double r) const {
    const double rho = std::sqrt(x * x + y * y);
    return {r + rho - radius_m, -x / rho, -y / rho, 0.0};
  }
  // Overlap for the energy (<= 0: no contact).
  double overlap(double x, double y, double, double r) const { return r + std::sqrt(x * x + y * y) - radius_m; }
};

}  // namespace drumseg
