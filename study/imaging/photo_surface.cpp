#include "study/imaging/photo_surface.h"

#include <vector>

namespace drumseg::imaging {

analysis::ReposeResult photoFreeSurface(std::span<const Detection> detections,
                                        const DrumCircle& drum, const ImageMixingOptions& mixing) {
  const std::vector<Eigen::Vector2d> xy = detectionsToMetres(detections, drum, mixing.drumRadius_m);
  std::vector<double> diameter;
  diameter.reserve(detections.size());
  for (const Detection& d : detections) {
    diameter.push_back(d.beadClass == BeadClass::Small ? mixing.smallDiameter_m : mixing.bigDiameter_m);
  }
  return analysis::reposeAngle(xy, diameter, mixing.drumRadius_m,
                               analysis::reposeParamsForFrontLayer(mixing.drumRadius_m,
                                                                   mixing.bigDiameter_m));
}

}  // namespace drumseg::imaging
