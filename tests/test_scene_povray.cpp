// The camera basis against POV-Ray itself: POV-Ray renders a tiny emissive marker through a camera
// and the marker's image centroid must be where our CameraDesc projects the marker's centre
// (dir = D + (u/W - 0.5) R + (0.5 - v/H) U, docs/povray-semantics.md § 5). Covers look_at, angle,
// sky, a view direction parallel to sky, a negative (left-handed) right, up length, camera
// transforms and the orthographic camera.
// The tolerance is half a pixel: one sample per pixel centre (-A) quantises a ~3 pixel wide disc.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "common/scene/loader.hpp"

using namespace ris;

namespace {
constexpr int kW = 160, kH = 120;

// Reads a binary PPM (P6, 8 bit) and returns the intensity-weighted centroid of the lit pixels,
// in continuous pixel coordinates (pixel centres at +0.5).
bool marker_centroid(const std::string& path, double& u, double& v) {
  std::ifstream in(path, std::ios::binary);
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  size_t i = 0;
  std::vector<std::string> header;
  while (header.size() < 4 && i < data.size()) {
    while (i < data.size() && std::isspace(static_cast<unsigned char>(data[i]))) ++i;
    if (i < data.size() && data[i] == '#') {
      while (i < data.size() && data[i] != '\n') ++i;
      continue;
    }
    size_t j = i;
    while (j < data.size() && !std::isspace(static_cast<unsigned char>(data[j]))) ++j;
    header.push_back(data.substr(i, j - i));
    i = j;
  }
  ++i;
  if (header.size() < 4 || header[0] != "P6" || std::stoi(header[1]) != kW || std::stoi(header[2]) != kH) return false;
  if (data.size() < i + 3u * kW * kH) return false;
  double sum = 0, su = 0, sv = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      double r = static_cast<unsigned char>(data[i + 3 * (y * kW + x)]);
      if (r < 20) continue;
      sum += r, su += r * (x + 0.5), sv += r * (y + 0.5);
    }
  if (sum == 0) return false;
  u = su / sum, v = sv / sum;
  return true;
}

void check_against_povray(const std::string& name, const std::string& camera, const Vec3& marker) {
  namespace fs = std::filesystem;
  fs::path dir = fs::path(RIS_TEST_OUTPUT_DIR) / "scene_povray";
  fs::create_directories(dir);
  fs::path pov = dir / (name + ".pov"), ppm = dir / (name + ".ppm");
  std::ostringstream scene;
  scene << "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\n" << camera << "\nsphere { <" << marker.x << ", "
        << marker.y << ", " << marker.z << ">, 0.03 pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 1 } }\n";
  std::ofstream(pov) << scene.str();
  std::string cmd = "povray -D -V +W" + std::to_string(kW) + " +H" + std::to_string(kH) + " -A +FP +O" + ppm.string() +
                    " " + pov.string() + " > " + (dir / (name + ".log")).string() + " 2>&1";
  fs::remove(ppm);
  int status = std::system(cmd.c_str());
  REQUIRE(status == 0);
  double pu = 0, pv = 0;
  REQUIRE(marker_centroid(ppm.string(), pu, pv));

  LoadOptions o;
  o.image_width = kW;
  o.image_height = kH;
  CameraDesc c = load_scene(pov.string(), o).camera;
  glm::dmat3 m{glm::dvec3(c.direction), glm::dvec3(c.right), glm::dvec3(c.up)};  // p - loc = a D + b R + c U
  glm::dvec3 k = glm::inverse(m) * (glm::dvec3(marker) - glm::dvec3(c.location));
  bool ortho = c.projection == CameraDesc::Projection::Orthographic;  // parallel rays along D
  double u = ((ortho ? k.y : k.y / k.x) + 0.5) * kW, v = (0.5 - (ortho ? k.z : k.z / k.x)) * kH;
  INFO(name << ": POV-Ray centroid (" << pu << ", " << pv << "), ours (" << u << ", " << v << ")");
  CHECK(std::abs(u - pu) < 0.5);
  CHECK(std::abs(v - pv) < 0.5);
}
}  // namespace

TEST_CASE("camera basis matches POV-Ray renders", "[povray]") {
  check_against_povray("look_at", "camera { location <0, 1, -4> look_at <0, 0.5, 0> right x*image_width/image_height angle 60 }",
                       Vec3(0.7f, 1.1f, 0.3f));
  check_against_povray("left_handed_sky",
                       "camera { location <3, 2, -4> up y*1.2 right -x*1.5 sky <0.2, 1, 0> look_at <0, 0.5, 0> angle 50 }",
                       Vec3(0.6f, 1.1f, 0.4f));
  check_against_povray("transformed", "camera { location <0, 0, -5> look_at 0 angle 45 rotate <10, 30, 0> translate <1, 0, 0> }",
                       Vec3(0.2f, -0.4f, 0.5f));
  check_against_povray("default", "camera { location <0.3, 0.2, -3> }", Vec3(0.5f, 0.4f, 0.0f));
  // Looking straight down the sky: POV-Ray keeps the given right and takes up = direction x right.
  check_against_povray("parallel_to_sky", "camera { location <0, 5, 0> right x*image_width/image_height look_at 0 angle 50 }",
                       Vec3(0.8f, 0.0f, 0.5f));
  check_against_povray("orthographic", "camera { orthographic location <0, 0, -5> right 4*x up 3*y look_at 0 }",
                       Vec3(-0.9f, 0.7f, 0.2f));
  check_against_povray("orthographic_angle", "camera { orthographic location <1, 2, -5> look_at <0, 0.5, 0> angle 40 }",
                       Vec3(0.7f, 0.9f, 0.1f));
}
