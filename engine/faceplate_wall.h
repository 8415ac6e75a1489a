// A faceplate as a wall shape (see drum_walls.h): the plane z = -L/2 (back, Side = -1) or
// z = +L/2 (front, Side = +1), the particles on the drum's side of it. The normal points from
// the plate into the particle, towards the drum's middle.
#pragma once

#include "engine/wall_contact.h"

namespace drumseg {

template <int Side>
struct FaceplateWall {
  static_assert(Side == -1 || Side == 1);
  double halfLength_m;  // L/2
  double mu;            // particle-faceplate friction
  double muRoll;        // particle-faceplate rolling friction (a law with rolling)

  // r - (distance of the centre from the plate): r - (z + L/2) at the back, r - (L/2 - z) at
  // the front (the first engine's expressions, so the bits stay).
  double overlap(double, double, double z, double r) const {
    if constexpr (Side < 0) return r - (z + halfLength_m);
    else return r - (halfLength_m - z);
  }
  bool touches(double x, double y, double z, double r) const { return overlap(x, y, z, r) > 0.0; }
  WallContact contact(double x, double y, double z, double r) const {
    return {overlap(x, y, z, r), 0.0, 0.0, Side < 0 ? 1.0 : -1.0};
  }
};

}  // namespace drumseg
