// stderr_csv: experiment (d) of the lecture's slide 7 ("standard deviation plotted over average
// distance to light source"). Per pixel, the film's Welford statistics give the standard
// deviation of one pixel sample and the standard error of the pixel's mean; the point the pixel's
// centre ray sees gives the average distance to the lights,
//     d(x) = (1 / sum_l A_l) sum_l integral over light l of |x - y| dA(y),
// by an 8 x 8 midpoint rule in each light's area parameterisation (sample_light_area is uniform by
// area, so the midpoints of its unit square are equal-area cells). Delta lights have no area and
// are left out. One CSV row per pixel whose centre ray hits a surface; `emitter` is 1 when that
// surface emits (pixels that see a light directly carry the pixel integral's variance of the
// light's silhouette, which no direct-light strategy changes: the report can mask them), `glossy`
// when it has a Phong lobe (the report's errors on Veach's plates alone); x is the world x of the
// point seen (Veach's plates run along x, each light over its own range of x: the report's strips).
#pragma once

#include <cmath>
#include <sstream>
#include <string>

#include "common/camera/camera.hpp"
#include "common/image/film.hpp"
#include "common/lights/lights.hpp"
#include "common/world.hpp"

namespace ris::ch07 {

// The area-weighted mean distance from x to the points of every area light; NaN without one.
inline double average_light_distance(const Lights& lights, const Vec3& x) {
  constexpr int kGrid = 8;
  double sum = 0, area = 0;
  for (size_t i = 0; i < lights.size(); ++i) {
    const Light& l = lights.light(static_cast<int>(i));
    if (l.is_delta() || !(l.area > 0.0f)) continue;
    double d = 0;
    for (int a = 0; a < kGrid; ++a)
      for (int b = 0; b < kGrid; ++b) {
        const ShapeSample s = sample_light_area(l, Vec2((a + 0.5f) / kGrid, (b + 0.5f) / kGrid));
        d += glm::length(DVec3(s.p) - DVec3(x));
      }
    sum += l.area * d / (kGrid * kGrid);
    area += l.area;
  }
  return area > 0 ? sum / area : std::nan("");
}

// The CSV text: px,py,distance,mean,std_dev,std_error,emitter,glossy,x (channel averages of the
// pixel statistics).
inline std::string stderr_csv(const Film& film, const World& world, const Lights& lights,
                              const CameraDesc& camera) {
  std::ostringstream csv;
  csv.precision(9);
  csv << "px,py,distance,mean,std_dev,std_error,emitter,glossy,x\n";
  for (int py = 0; py < film.height(); ++py)
    for (int px = 0; px < film.width(); ++px) {
      const Ray ray = generate_ray(camera, film.width(), film.height(), Vec2(px + 0.5f, py + 0.5f),
                                   Vec2(0.5f), 0.0f);
      SurfaceHit hit;
      if (!world.intersect(ray, &hit)) continue;
      const Welford<DVec3>& s = film.pixel(px, py).stats;
      const DVec3 var = s.variance(), var_mean = s.variance_of_mean();
      csv << px << ',' << py << ',' << average_light_distance(lights, hit.hit.p) << ','
          << (s.mean.x + s.mean.y + s.mean.z) / 3 << ',' << std::sqrt((var.x + var.y + var.z) / 3)
          << ',' << std::sqrt((var_mean.x + var_mean.y + var_mean.z) / 3) << ','
          << (hit.material->is_emitter() ? 1 : 0) << ',' << (hit.material->is_glossy() ? 1 : 0)
          << ',' << hit.hit.p.x << '\n';
    }
  return csv.str();
}

}  // namespace ris::ch07
