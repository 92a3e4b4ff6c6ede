// scene: the scene model the renderer consumes. It knows nothing of SDL (common/scene/loader.hpp
// builds it from a .pov file; tests build it in code). Units: lengths in scene units, radiance in
// W m^-2 sr^-1 per RGB channel, radiant intensity in W sr^-1.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/camera/camera.hpp"
#include "common/math.hpp"
#include "common/scene/albedo_texture.hpp"
#include "common/scene/error.hpp"
#include "common/shapes/csg.hpp"
#include "common/shapes/plane.hpp"
#include "common/shapes/primitive.hpp"

namespace ris {

// A surface's scattering and emission (DESIGN.md, "Meaning"; docs/povray-semantics.md § 7).
// The lobes add up, as in POV-Ray; keeping their sum <= 1 is the scene's business.
struct Material {
  Rgb albedo{0.0f};          // Lambertian reflectance rho = pigment x diffuse (POV default diffuse 0.6)
  float phong_ks = 0.0f;     // modified Phong: f = phong_ks (n+2)/(2 pi) cos^n(alpha), alpha to the mirror dir
  float phong_n = 40.0f;     // phong_size n (POV default 40)
  Rgb mirror{0.0f};          // `reflection R`: a perfect mirror of reflectance R (the maximum R of {min, max})
  bool mirror_fresnel = false;  // `reflection { ... fresnel }`: the mirror is weighted by dielectric Fresnel
  bool dielectric = false;   // smooth dielectric: a transmitting pigment (filter/transmit > 0)
  Rgb transmission{0.0f};    // its transmittance tint: filter x pigment + transmit
  float ior = 1.0f;          // interior { ior } (POV default 1: no bending)
  Rgb emission{0.0f};        // emitted radiance Le = pigment x emission (both sides unless one_sided)
  bool one_sided = false;    // emits only on the side of the geometric normal (ris.inc RectLight)
  int texture = -1;          // index into Scene::textures: the albedo varies over the surface (then
                             // `albedo` is its mean; World::intersect gives the hit the local one)

  bool is_emitter() const { return max_component(emission) > 0.0f; }
  bool is_glossy() const { return phong_ks > 0.0f; }
  bool is_specular() const { return max_component(mirror) > 0.0f || dielectric; }
};

// An affine object-to-world transform and its inverse (normals go through the inverse transpose).
struct Xform {
  Mat4 to_world{1.0f};
  Mat4 to_object{1.0f};
};

// Fields every shape of the scene has, beside its geometry (common/shapes/).
struct ShapeBase {
  int material = 0;        // index into Scene::materials
  int motion = -1;         // index into Scene::motions; -1: static, geometry in world space
  int light = -1;          // index into Scene::area_lights when this shape is an emitter's geometry
  bool no_shadow = false;  // POV no_shadow (looks_like geometry): casts no shadow
  int looks_like_of = -1;  // index into Scene::pov_lights when this is that light's looks_like geometry:
                           // the light_source already lights the scene (docs/povray-semantics.md
                           // § 3)
  bool has_xform = false;  // when true the geometry is in object space, placed by xform
  // The placement, shared (a shape without one, such as every mesh triangle, pays one pointer).
  std::shared_ptr<const Xform> xform;
  // A CSG operand's surface: only the part inside clip->region is there (common/shapes/csg.hpp).
  std::shared_ptr<const Clip> clip;

  // Places the shape by x (has_xform = true).
  void set_xform(const Xform& x) {
    has_xform = true;
    xform = std::make_shared<const Xform>(x);
  }
  void set_xform(const Mat4& to_world, const Mat4& to_object) { set_xform(Xform{to_world, to_object}); }
  // The placement, the identity when has_xform is false.
  const Xform& placement() const {
    static const Xform kIdentity;
    return has_xform && xform ? *xform : kIdentity;
  }
};

// The shapes of a scene: the geometry types of common/shapes/ with the fields above. Static shapes
// are in world space (a sphere or disc under a non-uniform scale, a rotated box keep has_xform);
// a moving shape is in object space and placed at time t by Scene::motions[motion](t).
struct SceneSphere : ShapeBase {
  Sphere geom;
};
// One triangle (triangle, smooth_triangle, mesh, mesh2; a ris.inc RectLight as two).
struct SceneTriangle : ShapeBase {
  Triangle geom{};
  std::array<Vec3, 3> n{};  // per-vertex unit shading normals, when has_normals
  bool has_normals = false;
};
struct SceneBox : ShapeBase {  // axis-aligned in its own space
  Box geom;
};
struct SceneDisc : ShapeBase {
  Disc geom;
};
// POV-Ray cone and cylinder (common/shapes/cone.hpp), never an emitter.
struct SceneCone : ShapeBase {
  Cone geom;
};
// POV-Ray torus (common/shapes/torus.hpp), in its own space, never an emitter.
struct SceneTorus : ShapeBase {
  Torus geom;
};
// POV-Ray quartic and quadric (common/shapes/quartic.hpp), in its own space, always clipped.
struct SceneQuartic : ShapeBase {
  Quartic geom;
};
// POV-Ray prism (common/shapes/prism.hpp), in its own space, never an emitter.
struct ScenePrism : ShapeBase {
  Prism geom;
};
// POV-Ray lathe (common/shapes/lathe.hpp), in its own space, never an emitter.
struct SceneLathe : ShapeBase {
  Lathe geom;
};
// POV-Ray polygon: loops in one plane, filled by the even-odd rule (geom), and the loops as parsed.
struct ScenePolygon : ShapeBase {
  Polygon geom;
  std::vector<std::vector<Vec3>> loops;  // each loop without its repeated closing point
};
// Infinite plane dot(n, p) = distance (POV `plane { N, d }` with N normalised).
struct ScenePlane : ShapeBase {
  Plane geom;
};

// POV-Ray light_source, POV-Ray's meaning (docs/povray-semantics.md § 1, § 3): irradiance at normal
// incidence E = pi x color x fade(d) x spot; a delta light (or POV's grid of delta lightlets).
struct PovLight {
  enum class Kind { Point, Spot, Parallel };
  Kind kind = Kind::Point;
  Vec3 position{0.0f};
  Rgb color{1.0f};
  Vec3 point_at{0.0f, 0.0f, 1.0f};  // spot and parallel: the light shines from position towards point_at
  float radius_deg = 30.0f;         // spotlight: full intensity inside this half angle
  float falloff_deg = 45.0f;        // spotlight: zero outside this half angle (cubic spline between)
  float tightness = 0.0f;           // spotlight: extra factor cos(angle)^tightness
  float fade_distance = 0.0f;       // fading applies when fade_power > 0 and fade_distance > 0
  float fade_power = 0.0f;
  bool shadowless = false;
  // area_light <axis1>, <axis2>, size1, size2: size1 x size2 lightlets, each of colour color/(n1 n2).
  bool area = false;
  Vec3 axis1{0.0f}, axis2{0.0f};
  int size1 = 1, size2 = 1;
  bool jitter = false, circular = false, orient = false, area_illumination = false;
  int adaptive = -1;                // -1: not given (POV samples the full grid)

  // POV-Ray's fade factor 2 / (1 + (d/fade_distance)^fade_power), 1 when fading is off.
  float fade(float distance) const;
  // Spotlight factor for a unit direction from the light towards the lit point (1 for other kinds).
  float spot(const Vec3& dir_from_light) const;
  // Lightlet (i, j) of the area grid as lit point `receiver` sees it: axis * (i/(n-1) - 0.5), plus
  // the jitter offsets (in cells, each in [-0.5, 0.5)) when `jitter`; the centre for a 1 x 1 grid.
  // `circular` squashes the square grid into the inscribed disc, `orient` turns that disc to face
  // the receiver (POV-Ray 3.7, Trace::ComputeFullAreaDiffuseLight; scene.cpp says how).
  Vec3 lightlet(int i, int j, float jitter_i, float jitter_j, const Vec3& receiver) const;
};

// ris.inc physically based lights (DESIGN.md). Each has geometry in the shape lists (flagged with
// `light`), with a black (non-reflecting) emitting material.
struct SceneAreaLight {
  enum class Kind { Rect, Sphere };
  Kind kind = Kind::Rect;
  // Rect: a one-sided Lambertian parallelogram centred at center with full edges edge1, edge2,
  // emitting radiance le on the side of cross(edge1, edge2); geometry = Scene::triangles[first], [first+1].
  Vec3 center{0.0f};
  Vec3 edge1{1.0f, 0.0f, 0.0f}, edge2{0.0f, 0.0f, 1.0f};
  // Sphere: a Lambertian sphere of radiance le; geometry = Scene::spheres[first].
  float radius = 1.0f;
  Rgb le{0.0f};
  int first = -1;
};

// ris.inc PointLight: isotropic, radiant intensity I (W/sr), inverse-square falloff.
struct ScenePointLight {
  Vec3 position{0.0f};
  Rgb intensity{0.0f};
};

// Which kind of shape, and which one: how a list of emitters points into the shape lists.
struct ShapeRef {
  enum class Kind { Sphere, Triangle, Box, Disc, Polygon, Cone, Torus, Quartic, Prism, Lathe, Plane };  // Plane last (Lights)
  Kind kind = Kind::Sphere;
  int index = 0;
};

// What a scene calls for (DESIGN.md, "Effects"): a chapter samples only these dimensions.
struct Effects {
  bool depth_of_field = false;     // camera aperture > 0
  bool motion_blur = false;        // a shape or the camera moves over the shutter
  bool area_lights = false;        // ris.inc RectLight/SphereLight, or a POV area_light grid
  bool point_lights = false;       // POV light_source without area_light, or ris.inc PointLight
  bool emissive_surfaces = false;  // SDL surfaces with emission > 0 (not ris.inc light geometry)
  bool glossy = false;             // some material has a Phong lobe
  bool specular = false;           // some material is a mirror or glass
  bool textures = false;           // some material's albedo varies over its surface (a pigment pattern)
  bool environment = false;        // background / sky_sphere: radiance from every open direction

  // The names in DESIGN.md's order, e.g. {"area_lights", "glossy"}.
  std::vector<std::string> names() const;
  bool operator==(const Effects&) const = default;
};

struct Scene {
  std::vector<Material> materials;  // materials[0] is POV-Ray's default (black pigment, diffuse 0.6)
  std::vector<AlbedoTexture> textures;  // the trees of Material::texture (common/scene/albedo_texture.hpp)
  std::vector<SceneSphere> spheres;
  std::vector<SceneTriangle> triangles;
  std::vector<SceneBox> boxes;
  std::vector<SceneDisc> discs;
  std::vector<ScenePolygon> polygons;
  std::vector<SceneCone> cones;
  std::vector<SceneTorus> tori;
  std::vector<SceneQuartic> quartics;
  std::vector<ScenePrism> prisms;
  std::vector<SceneLathe> lathes;
  std::vector<ScenePlane> planes;
  // Object to world at shutter time t in [0, 1], re-evaluating the SDL expressions with clock = t
  // (ris::Motion of common/shapes/primitive.hpp). It may throw SceneError if an expression fails
  // at that t; the loader has already evaluated it at the probe times without error.
  std::vector<Motion> motions;

  std::vector<PovLight> pov_lights;
  std::vector<SceneAreaLight> area_lights;
  std::vector<ScenePointLight> point_lights;
  std::vector<ShapeRef> emitters;  // every shape with an emitting material (area-light geometry included)
  // The radiance of the directions in which no surface is (POV-Ray's background / sky_sphere): an
  // environment emitter, found by rays that escape, never sampled as a light. `environment` is its
  // radiance when constant, else the mean of its pattern; environment_texture (-1: constant) is the
  // Scene::textures tree of a sky_sphere pattern, evaluated at the unit direction.
  Rgb environment{0.0f};
  int environment_texture = -1;
  sdl::SourcePos environment_pos;  // where the scene set it
  // The environment's radiance arriving along -direction (direction: unit, pointing to the sky).
  Rgb environment_radiance(const Vec3& direction) const;

  // The SDL point that the model's (0, 0, 0) stands for: every position of the model is the SDL's
  // minus origin, taken in double before the narrowing to float (common/scene/precision.hpp). It is
  // (0, 0, 0) unless the scene lies far from the SDL origin.
  DVec3 origin{0.0};
  CameraDesc camera;                          // at clock = 0
  std::function<CameraDesc(float)> camera_at; // empty when the camera is static over the shutter

  int image_width = 320, image_height = 240;  // what image_width/image_height evaluated to
  int max_trace_level = 5;                    // global_settings (POV-Ray default 5)
  float adc_bailout = 1.0f / 255.0f;
  Effects effects;                            // filled by analyse_effects (load_scene does it)
  std::vector<std::string> warnings;          // "FILE:LINE:COL: warning: ..." for what was ignored

  // Counts of what the SDL said, by keyword (sphere, mesh2, union, light_source, RectLight ...).
  std::vector<std::pair<std::string, int>> object_counts;
  // Where the scene file wrote the camera, each POV light_source and each plane (parallel to
  // pov_lights and planes; no file for a scene built in code), for errors about the scene as a
  // whole that a chapter finds ("FILE:LINE:COL: error: ...", SceneError of scene/error.hpp).
  sdl::SourcePos camera_pos;
  std::vector<sdl::SourcePos> pov_light_pos, plane_pos;

  CameraDesc camera_at_time(float t) const { return camera_at ? camera_at(t) : camera; }
};

// Effect analysis: exactly DESIGN.md's rules, from the model alone (so hand-built scenes get it too).
Effects analyse_effects(const Scene& scene);

}  // namespace ris
