// sdl_tree: what the parser builds before the scene model exists. Objects form a tree of immutable
// nodes (a #declare'd object is shared by every `object { IDENT }` that uses it); transforms keep
// their expressions, so a transform through `clock` can be evaluated at any shutter time.
// Everything other than transforms, sphere centres and radii, and the camera is a constant: the
// parser checks that it does not change over the shutter.
#pragma once

#include <glm/glm.hpp>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/scene/expr.hpp"
#include "common/scene/image_map.hpp"
#include "common/scene/patterns/scalar_pattern.hpp"

namespace ris {
struct Prism;  // common/shapes/prism.hpp
struct Lathe;  // common/shapes/lathe.hpp
}  // namespace ris

namespace ris::sdl {

using Color5 = std::array<double, 5>;  // r, g, b, filter, transmit
using DVec3 = glm::dvec3;
using DMat4 = glm::dmat4;

// translate/rotate/scale <v> or matrix <12 numbers>, in the order written (POV-Ray 3.4.7), or a
// transform { } block (its operations composed, inverted when it says `inverse`).
struct TransformOp;
using Transforms = std::vector<TransformOp>;
struct TransformOp {
  enum class Kind { Translate, Rotate, Scale, Matrix, Block };
  Kind kind = Kind::Translate;
  std::vector<ExprPtr> args;  // one vector, or the 12 matrix entries
  std::shared_ptr<const Transforms> block;  // Block: the operations
  bool inverse = false;                     // Block: the inverse of their composition
  SourcePos pos;
};

// The matrix of one operation at clock t (column vectors). Rotate: degrees, x then y then z.
// Matrix: POV's row-vector layout p' = p M3 + m[9..11]. Throws on a singular result (scale 0).
DMat4 transform_matrix(const TransformOp& op, double t);
// All operations composed: the first written is applied first.
DMat4 compose(const Transforms& ops, double t);
bool uses_clock(const Transforms& ops);

// finish {} (POV-Ray 3.4.6.3) with POV's defaults.
struct Finish {
  double diffuse = 0.6;
  double brilliance = 1.0;
  double phong = 0.0;
  double phong_size = 40.0;
  double specular = 0.0;
  Color5 reflection_min{}, reflection_max{};  // `reflection R` sets both
  bool fresnel = false;
  double reflection_falloff = 1.0;
  Color5 emission{};
  bool metallic = false;
  bool conserve_energy = false;
};

// pigment { }: a solid colour, or a pattern of colours evaluated at the surface point (POV-Ray
// 3.4.6.1, 3.4.9). A pattern ris does not evaluate (agate, marble, ...) may be declared (the include
// files declare many); using it on an object is the error `unsupported` says, at unsupported_pos.
struct Pattern;
struct Pigment {
  Color5 color{};  // the solid colour; for a pattern its mean over the pattern's cell
  std::shared_ptr<const Pattern> pattern;  // null: solid
  std::string unsupported;
  SourcePos unsupported_pos;
};

// A pattern of pigments in its own space (after `transforms`, which are in object space):
//   checker   unit cubes alternating entries[0] and entries[1] (floor(x) + floor(y) + floor(z) odd)
//   hexagon   hexagonal columns along y, three entries (POV-Ray's tiling, side 1/sqrt 3 ... 3.4.9)
//   brick     bricks of brick_size with mortar between: entries[0] mortar, entries[1] brick
//   mapped    a continuous pattern's value (gradient, wood, bozo, ...: `scalar`) looked up in the
//             colour or pigment map (`map`)
//   average   the weighted mean of the pigment map's entries (keys are the weights)
//   image_map an image laid onto the pattern's space (`image`, common/scene/image_map.hpp)
// `scalar` also holds the turbulence every kind is warped by.
struct Pattern {
  enum class Kind { Checker, Hexagon, Brick, Mapped, Average, ImageMap };
  Kind kind = Kind::Checker;
  std::vector<Pigment> entries;                  // checker, hexagon, brick
  std::vector<std::pair<double, Pigment>> map;   // mapped, average: colour_map / pigment_map, keys ascending
  patterns::ScalarPattern scalar;
  DVec3 brick_size{8.0, 3.0, 4.5};
  double mortar = 0.5;
  std::shared_ptr<const ImageMap> image;  // image_map
  Transforms transforms;
};

struct Texture {
  std::optional<Pigment> pigment;
  std::optional<Finish> finish;
  std::vector<Texture> below;  // layered textures (texture { } texture { }): the layers under this one, bottom first
};

struct Interior {
  double ior = 1.0;
};

// light_source { location, colour, modifiers } with values resolved (POV-Ray 3.4.4.1).
struct LightSpec {
  enum class Kind { Point, Spot, Parallel };
  Kind kind = Kind::Point;
  DVec3 location{0.0};
  Color5 color{};
  DVec3 point_at{0.0, 0.0, 1.0};
  double radius = 30.0, falloff = 45.0, tightness = 0.0;
  double fade_distance = 0.0, fade_power = 0.0;
  bool shadowless = false;
  bool area = false;
  DVec3 axis1{0.0}, axis2{0.0};
  int size1 = 1, size2 = 1;
  bool jitter = false, circular = false, orient = false, area_illumination = false;
  int adaptive = -1;
};

struct MeshFace {
  std::array<int, 3> v{};
  std::array<int, 3> n{-1, -1, -1};  // -1: no shading normals
  int texture = -1;                   // index into Node::mesh_textures, -1: the mesh's texture
};

struct Node;
using NodePtr = std::shared_ptr<const Node>;

struct Node {
  enum class Kind {
    Sphere, Box, Plane, Disc, Triangle, SmoothTriangle, Polygon, Mesh, Cone, Torus, Quartic, Prism, Lathe,  // shapes (Cone: cone, cylinder)
    Union, Reference, Light,                                             // structure
    Intersection, Difference, Merge,                                     // CSG (common/shapes/csg.hpp)
    RectLight, SphereLight, PointLight,                                  // ris.inc, native
    Unsupported  // an object outside the subset: it may be declared, never placed (unsupported says why)
  };
  Kind kind = Kind::Sphere;
  std::string keyword;  // as written: "mesh2", "object", "RectLight" ...
  SourcePos pos;

  ExprPtr center, radius;      // sphere (symbolic, may move)
  std::vector<DVec3> points;   // box corners; plane normal; disc centre, normal; triangle/polygon points;
                               // RectLight centre, edge1, edge2; SphereLight centre; PointLight position
  std::vector<double> coefficients;  // quartic, quadric: the 35 in POV-Ray's order
  std::shared_ptr<const Prism> prism;  // prism: its curve, heights and sweep (parse_prism.cpp)
  std::shared_ptr<const Lathe> lathe;  // lathe: its curve (parse_lathe.cpp)
  std::vector<DVec3> normals;  // smooth_triangle normals; mesh normals
  double a = 0.0, b = 0.0;     // plane offset; disc radius, hole radius; SphereLight radius;
                               // cone base and cap radius (points: base, cap); torus major, minor radius
  bool open = false;           // cone, cylinder: without end discs; prism: without caps
  Color5 color{};              // ris.inc light radiance / intensity
  std::vector<MeshFace> faces;
  std::vector<Texture> mesh_textures;
  std::shared_ptr<const LightSpec> light;
  NodePtr looks_like;

  std::vector<NodePtr> children;  // union members; the referenced node of `object { IDENT }`
  Transforms transforms;
  std::optional<Texture> texture;
  bool texture_keyword = false;  // a `texture { }` was written in this node's modifiers
  std::optional<Interior> interior;
  bool no_shadow = false;
  std::vector<NodePtr> clipped_by;  // clipped_by { solids }: only the surface inside all of them
  bool inverse = false;  // POV-Ray's inverse: inside and outside exchanged, the normals reversed
  std::uint64_t shapes = 0;  // primitives this node expands to (saturating): bounds the flattening
  // Why this object (or one inside it) cannot be rendered, and where: a scene may declare such an
  // object (the standard include files declare many), placing it is the error.
  std::string unsupported;
  SourcePos unsupported_pos;
};

// The most primitives a scene may expand to (object references can double it at each level).
inline constexpr std::uint64_t kMaxShapes = 1u << 24;

// camera { ... }: items kept in order with their expressions; built by build_camera at any time.
struct CameraItem {
  std::string keyword;  // location look_at up right direction sky angle aperture focal_point blur_samples
  ExprPtr value;
  SourcePos pos;
};
struct CameraSpec {
  bool orthographic = false;
  std::vector<CameraItem> items;
  Transforms transforms;
  SourcePos pos;
};

// sky_sphere { pigment { } transforms }: the radiance of the sky in direction d is the pigment at
// the point d of the unit sphere, turned by the transforms (POV-Ray 3.4.4.1). A background or a
// constant sky has no pigment pattern: `color` alone.
struct Sky {
  Color5 color{};                          // the constant colour, or the pattern's mean
  std::shared_ptr<const Pigment> pigment;  // null: constant
  Transforms transforms;
  SourcePos pos;
};

struct ParsedScene {
  std::vector<NodePtr> objects;  // top-level objects and lights, in file order
  std::optional<CameraSpec> camera;
  int max_trace_level = 5;
  double adc_bailout = 1.0 / 255.0;
  Finish default_finish;                  // #default { finish { } }, else POV-Ray's defaults
  std::optional<Pigment> default_pigment;  // #default pigment; POV-Ray's default is black
  std::optional<Sky> environment;          // background / sky_sphere: the radiance of the sky
  std::vector<std::string> warnings;
  std::vector<std::pair<std::string, int>> counts;  // keyword -> how many were written
};

}  // namespace ris::sdl
