// What the POV-Ray imaging tests share: the skip where povray is absent, and the small bed at the
// paper's scale that PovrayPhoto.RecognitionOnASmallBed measured its bounds on.
#pragma once

#include <gtest/gtest.h>

#include "render/povray_render.h"
#include "study/imaging/povray_photo.h"
#include "tests/study/imaging/test_beds.h"

#define REQUIRE_POVRAY()                                                                    \
  if (!drumseg::render::povrayAvailable()) {                                                \
    GTEST_SKIP() << "povray is not installed (Debian: apt-get install povray, or "          \
                    ".setup/deps.sh test)";                                                 \
  }

namespace drumseg::imaging::testing {

// A 60 mm drum filled to 4 mm below its centre (test_beds.h), at rest: 107 big and 1070 small
// beads visible at 5.76 px/mm.
inline BedFrame smallPovrayBed() {
  TestBedOptions bo;
  bo.drumRadius_m = 0.03;
  bo.fillTop_m = -0.004;
  bo.frontAttempts = 30000;
  bo.backAttempts = 6000;
  const TestBed bed = makeTestBed(bo);
  BedFrame frame;
  frame.drumRadius_m = bed.drumRadius_m;
  frame.drumLength_m = bed.drumLength_m;
  frame.position_m = bed.position_m;
  frame.diameter_m = bed.diameter_m;
  frame.isSmall = bed.isSmall;
  return frame;
}

}  // namespace drumseg::imaging::testing
