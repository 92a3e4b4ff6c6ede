// Camera rays along triangle edges and through shared vertices never leak (Woop et al. 2013,
// docs/analytic-oracles.md § D.3). The rays come from common/camera's generate_ray and are
// traced through the World (BVH and watertight triangles) of a mesh2 scene loaded from SDL:
//  - an orthographic camera whose pixel centres fall exactly (in float) on the vertices, the
//    horizontal and vertical edges and the diagonals of a triangulated grid: every pixel hits;
//  - perspective cameras inside a closed, randomly perturbed triangulated cube, aimed through the
//    film projections of every vertex and of points along every edge: a ray from inside a closed
//    mesh must hit it, whichever triangle takes the edge;
//  - perspective cameras inside a closed room of POV polygons with two rotated boxes (the Cornell
//    box closed, which World compiles into fans and 12-triangle boxes), aimed through the corners
//    and edges of every wall and block: every ray hits, and no nearer than its target allows.
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/camera/camera.hpp"
#include "common/rng.hpp"
#include "common/scene/loader.hpp"
#include "common/world.hpp"

using namespace ris;

namespace {

std::string vec(const Vec3& v) {
  char text[160];
  std::snprintf(text, sizeof text, "<%.9g, %.9g, %.9g>", v.x, v.y, v.z);
  return text;
}

// mesh2 SDL for the given vertices and faces.
std::string mesh2(const std::vector<Vec3>& v, const std::vector<std::array<int, 3>>& f) {
  std::string s = "#version 3.7;\nmesh2 {\n  vertex_vectors { " + std::to_string(v.size());
  for (const Vec3& p : v) s += ",\n    " + vec(p);
  s += " }\n  face_indices { " + std::to_string(f.size());
  for (const auto& t : f) s += ",\n    <" + std::to_string(t[0]) + ", " + std::to_string(t[1]) + ", " + std::to_string(t[2]) + ">";
  return s + " }\n  pigment { rgb 0.5 }\n}\n";
}

// An n x n grid of cells in the square [x0, x0 + n h]^2 of the plane z = 0; the cells are split by
// alternating diagonals, so vertices are shared by 6 or 3 triangles (a fan of each kind).
void grid(int n, float x0, float h, std::vector<Vec3>* v, std::vector<std::array<int, 3>>* f) {
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) v->push_back(Vec3(x0 + i * h, x0 + j * h, 0.0f));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      if ((i + j) % 2 == 0) f->insert(f->end(), {{a, b, d}, {a, d, c}});
      else f->insert(f->end(), {{a, b, c}, {b, d, c}});
    }
}

}  // namespace

TEST_CASE("orthographic camera rays exactly on grid edges and vertices all hit", "[stability]") {
  // 64 x 64 pixels over [-1, 1]^2: pixel centres at -1 + (2i + 1)/64. Grid vertices every 2 pixels
  // on pixel centres (spacing 1/16): each cell's diagonal passes through a pixel centre too.
  const int w = 64;
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> f;
  const float x0 = -1.0f + 1.0f / 64.0f;  // the first pixel centre, a grid vertex
  grid(34, x0 - 1.0f / 16.0f, 1.0f / 16.0f, &v, &f);
  const Scene scene = load_scene_from_string(mesh2(v, f), "grid.pov");
  const World world(scene, 1);
  const CameraDesc cam = make_orthographic_camera(Vec3(0, 0, -5), Vec3(0, 0, 1), Vec3(2, 0, 0), Vec3(0, 2, 0));
  int rays = 0, misses = 0, on_vertex = 0;
  // Pixel centres, pixel corners and the midpoints of pixel edges: 4 * 64^2 film positions.
  for (int j = 0; j < 2 * w; ++j)
    for (int i = 0; i < 2 * w; ++i) {
      const Vec2 film(0.5f * i + 0.5f, 0.5f * j + 0.5f);
      if (film.x >= w || film.y >= w) continue;
      const Ray ray = generate_ray(cam, w, w, film, Vec2(0.5f), 0.0f);
      SurfaceHit h;
      ++rays;
      if (!world.intersect(ray, &h)) ++misses;
      else CHECK(h.hit.t == Approx(5.0f).epsilon(1e-6));
      const float gx = (ray.origin.x - x0) * 16.0f, gy = (ray.origin.y - x0) * 16.0f;
      on_vertex += gx == std::floor(gx) && gy == std::floor(gy);
    }
  INFO(rays << " rays, " << on_vertex << " of them exactly through a grid vertex");
  CHECK(on_vertex == 32 * 32);
  CHECK(misses == 0);
}

TEST_CASE("perspective camera rays through the vertices and edges of a closed mesh never leak", "[stability]") {
  // A cube [-1, 1]^3, 8 x 8 cells per face, every vertex moved at random by up to 0.3 cells.
  const int n = 8;
  Pcg32 rng(31, 7);
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> f;
  std::vector<int> index;  // shared vertices: one index per lattice point on the cube's surface
  auto lattice = [&](int i, int j, int k) -> int {
    const int id = (i * (n + 1) + j) * (n + 1) + k;
    if (index.empty()) index.assign((n + 1) * (n + 1) * (n + 1), -1);
    if (index[id] < 0) {
      index[id] = static_cast<int>(v.size());
      const Vec3 jitter = 0.3f * (2.0f / n) * Vec3(rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f);
      v.push_back(Vec3(-1.0f + 2.0f * i / n, -1.0f + 2.0f * j / n, -1.0f + 2.0f * k / n) + jitter);
    }
    return index[id];
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side : {0, n})
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          auto at = [&](int p, int q) {
            int c[3];
            c[axis] = side, c[(axis + 1) % 3] = p, c[(axis + 2) % 3] = q;
            return lattice(c[0], c[1], c[2]);
          };
          const int p00 = at(a, b), p10 = at(a + 1, b), p01 = at(a, b + 1), p11 = at(a + 1, b + 1);
          if ((a + b) % 2 == 0) f.insert(f.end(), {{p00, p10, p11}, {p00, p11, p01}});
          else f.insert(f.end(), {{p00, p10, p01}, {p10, p11, p01}});
        }
  const Scene scene = load_scene_from_string(mesh2(v, f), "cube.pov");
  const World world(scene, 1);
  const int w = 64, h = 48;
  int rays = 0, misses = 0;
  const Vec3 looks[] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int trial = 0; trial < 3; ++trial) {
    const Vec3 eye = 0.4f * Vec3(rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f);
    for (const Vec3& look : looks) {
      const Vec3 sky = std::abs(look.y) > 0.5f ? Vec3(0, 0, 1) : Vec3(0, 1, 0);
      const CameraDesc cam = make_look_at_camera(eye, eye + look, sky, 100.0f, float(w) / h);
      auto trace = [&](const Vec3& target) {
        Vec2 film;
        if (!project_to_film(cam, w, h, target, &film)) return;
        ++rays;
        SurfaceHit hit;
        if (!world.intersect(generate_ray(cam, w, h, film, Vec2(0.5f), 0.0f), &hit)) ++misses;
      };
      for (const Vec3& p : v) trace(p);
      for (const auto& t : f)
        for (int e = 0; e < 3; ++e)
          for (float s : {0.5f, 0.25f, 1.0f / 3.0f, rng.next_float()}) trace(v[t[e]] + s * (v[t[(e + 1) % 3]] - v[t[e]]));
    }
  }
  INFO(rays << " camera rays through vertices and edges");
  CHECK(rays > 10000);
  CHECK(misses == 0);
}

TEST_CASE("camera rays through the corners and edges of a polygon room and rotated boxes never leak", "[stability]") {
  // cornell_box.pov with its front wall closed: every wall a polygon, the blocks rotated boxes.
  const std::string sdl =
      "#version 3.7;\n"
      "#declare W = texture { pigment { rgb 0.7 } }\n"
      "polygon { 5, <-1, 0, -1>, <1, 0, -1>, <1, 0, 1>, <-1, 0, 1>, <-1, 0, -1> texture { W } }\n"
      "polygon { 5, <-1, 2, -1>, <1, 2, -1>, <1, 2, 1>, <-1, 2, 1>, <-1, 2, -1> texture { W } }\n"
      "polygon { 5, <-1, 0, 1>, <1, 0, 1>, <1, 2, 1>, <-1, 2, 1>, <-1, 0, 1> texture { W } }\n"
      "polygon { 5, <-1, 0, -1>, <1, 0, -1>, <1, 2, -1>, <-1, 2, -1>, <-1, 0, -1> texture { W } }\n"
      "polygon { 5, <-1, 0, -1>, <-1, 0, 1>, <-1, 2, 1>, <-1, 2, -1>, <-1, 0, -1> texture { W } }\n"
      "polygon { 5, <1, 0, -1>, <1, 0, 1>, <1, 2, 1>, <1, 2, -1>, <1, 0, -1> texture { W } }\n"
      "box { <-0.3, 0, -0.3>, <0.3, 1.2, 0.3> rotate y*20 translate <-0.35, 0, 0.35> texture { W } }\n"
      "box { <-0.3, 0, -0.3>, <0.3, 0.6, 0.3> rotate -y*20 translate <0.4, 0, -0.3> texture { W } }\n";
  const Scene scene = load_scene_from_string(sdl, "closed_cornell.pov");
  const World world(scene, 1);
  REQUIRE(world.bvh().triangle_count() == 6 * 2 + 2 * 12);  // all of it compiled to triangles
  // The seams: every wall's corners and points along its edges, the boxes' corners and edges.
  std::vector<Vec3> seams;
  Pcg32 rng(37, 7);
  auto edges = [&](const std::vector<Vec3>& loop) {
    for (size_t i = 0; i < loop.size(); ++i) {
      const Vec3 a = loop[i], b = loop[(i + 1) % loop.size()];
      seams.push_back(a);
      for (float s : {0.5f, 0.25f, 1.0f / 3.0f, rng.next_float(), rng.next_float()}) seams.push_back(a + s * (b - a));
    }
  };
  for (const ScenePolygon& p : scene.polygons) edges(p.geom.outlines()[0]);
  const size_t room_seams = seams.size();
  for (const SceneBox& b : scene.boxes) {
    auto corner = [&](int i) {
      const Vec3 lo = b.geom.lo, hi = b.geom.hi;
      return Vec3(b.placement().to_world * glm::vec4(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z, 1.0f));
    };
    for (const auto& face : {std::array<int, 4>{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}})
      edges({corner(face[0]), corner(face[1]), corner(face[2]), corner(face[3])});
  }
  const int w = 64, h = 48;
  int rays = 0, misses = 0, too_far = 0;
  const Vec3 looks[] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int trial = 0; trial < 3; ++trial) {
    const Vec3 eye = Vec3(0.0f, 1.0f, -0.6f) + 0.3f * Vec3(rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f);
    for (const Vec3& look : looks) {
      const Vec3 sky = std::abs(look.y) > 0.5f ? Vec3(0, 0, 1) : Vec3(0, 1, 0);
      const CameraDesc cam = make_look_at_camera(eye, eye + look, sky, 100.0f, float(w) / h);
      for (size_t k = 0; k < seams.size(); ++k) {
        const Vec3& target = seams[k];
        Vec2 film;
        if (!project_to_film(cam, w, h, target, &film)) continue;
        ++rays;
        const Ray ray = generate_ray(cam, w, h, film, Vec2(0.5f), 0.0f);
        SurfaceHit hit;
        if (!world.intersect(ray, &hit)) {
          ++misses;
          continue;
        }
        // A room seam itself or something in front of it (a block), never beyond it (a ray
        // aimed at a block's outline may pass it by).
        if (k >= room_seams) continue;
        const float along = glm::length(target - ray.origin) / glm::length(ray.dir);
        if (hit.hit.t > along * (1.0f + 1e-4f)) ++too_far;
      }
    }
  }
  INFO(rays << " camera rays through corners and edges");
  CHECK(rays > 1000);
  CHECK(misses == 0);
  CHECK(too_far == 0);
}
