// The drum's walls behind one interface: the cylinder and the two faceplates, one rigid body
// turning about +z (a wall's velocity at a contact point c is Omega x c). Each wall is a shape
// type with touches() (the fast path's test), contact() (overlap and normal) and overlap()
// (energy), and its sliding and rolling friction; the wall kernel (wall_kernel.h) visits them in order, and wall w
// keeps its contact history in slot w of the particle's wall histories. A new wall shape is one
// new file beside cylinder_wall.h and faceplate_wall.h, and one more entry in forEach.
#pragma once

#include <cmath>

#include "engine/cylinder_wall.h"
#include "engine/faceplate_wall.h"
#include "engine/params.h"

namespace drumseg {

inline constexpr int kWalls = 3;  // cylinder, back (z = -L/2), front (z = +L/2)
inline constexpr const char* kWallNames[kWalls] = {"cylinder", "back faceplate", "front faceplate"};

struct DrumWalls {
  CylinderWall cylinder;
  FaceplateWall<-1> back;
  FaceplateWall<1> front;

  explicit DrumWalls(const SimParams& p)
      : cylinder{p.drum.radius_m, p.material.muCylinder, p.material.rollingCylinder},
        back{0.5 * p.drum.length_m, p.material.muFaceplate, p.material.rollingFaceplate},
        front{0.5 * p.drum.length_m, p.material.muFaceplate, p.material.rollingFaceplate} {}

  // f(w, wall) for every wall in slot order.
  template <class F>
  void forEach(F&& f) const {
    f(0, cylinder);
    f(1, back);
    f(2, front);
  }

  // A centre outside the drum's cavity (health: the particle escaped).
  bool escaped(double x, double y, double z) const {
    const bool outside = x * x + y * y > cylinder.radius_m * cylinder.radius_m;
    const bool beyond = std::abs(z) > back.halfLength_m;
    return outside | beyond;
  }
  // Whether any wall may act on the sphere (escaped spheres take the full wall path, which
  // reports them).
  bool anyTouch(double x, double y, double z, double r) const {
    // Every test evaluated, no branch: most particles touch nothing.
    const bool out = escaped(x, y, z), cyl = cylinder.touches(x, y, z, r);
    const bool b = back.touches(x, y, z, r), f = front.touches(x, y, z, r);
    return out | cyl | b | f;
  }
};

}  // namespace drumseg
