// sample: a point drawn on a shape, with its density in the measure the name says.
#pragma once

#include "common/math.hpp"

namespace ris {

struct ShapeSample {
  Vec3 p{0.0f};               // the point on the surface
  Vec3 n{0.0f, 0.0f, 1.0f};   // unit geometric normal there
  float pdf = 0.0f;           // pdf_area (per m^2) or pdf_sa (per sr), as the sampler's name says
};

}  // namespace ris
