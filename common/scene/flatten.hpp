// flatten: the SDL object tree to the scene model, as POV-Ray means it. Transforms compose from the
// leaf outwards; union and object textures go to children that have none; looks_like geometry sits
// at the light's location and casts no shadow. Internal to common/scene: the loader (loader.cpp)
// walks the tree with one Flattener, whose work is split by what it makes, one file each:
//   flatten.cpp            the walk, placement over the shutter (what moves), warnings
//   flatten_materials.cpp  textures to interned materials
//   flatten_shapes.cpp     sphere, box, plane, disc, cone and cylinder
//   flatten_csg.cpp        intersection, difference, merge: clipped leaves (common/shapes/csg.hpp)
//   flatten_meshes.cpp     triangle, smooth_triangle, mesh, mesh2, polygon
//   flatten_lights.cpp     POV light_source (and looks_like), ris.inc RectLight/SphereLight/PointLight
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/scene/narrow.hpp"
#include "common/scene/precision.hpp"
#include "common/scene/scene.hpp"
#include "common/scene/sdl_tree.hpp"

namespace ris::flatten {

using Chain = std::vector<sdl::NodePtr>;  // root first; each node's transforms act after its children's

// The object-to-world matrix of a chain of nodes at shutter time t.
sdl::DMat4 chain_matrix(const Chain& chain, double t);

// The float vector of a placed point or vector (sdl::narrow: FloatOverflow beyond float's range).
inline Vec3 f3(const sdl::DVec3& v, const char* what = "a coordinate after the transforms") {
  return sdl::narrow3(v.x, v.y, v.z, what);
}
// The float matrix of a placement (FloatOverflow when an entry is beyond float's range).
Mat4 f4x4(const sdl::DMat4& m);
// `translate v` as if written at pos (looks_like's move to its light, the loader's shift to
// Scene::origin).
sdl::TransformOp translation(const sdl::DVec3& v, const sdl::SourcePos& pos);
inline sdl::DVec3 point(const sdl::DMat4& m, const sdl::DVec3& p) {
  return sdl::DVec3(m * glm::dvec4(p, 1.0));
}
inline sdl::DVec3 vector(const sdl::DMat4& m, const sdl::DVec3& v) {
  return sdl::DVec3(m * glm::dvec4(v, 0.0));
}
// A normal under m: by the inverse transpose, normalised.
sdl::DVec3 normal(const sdl::DMat4& m, const sdl::DVec3& n);
Xform xform_of(const sdl::DMat4& m);
// A quartic or quadric node's coefficients, shared by its surface and its inside test.
inline Quartic quartic_of(const sdl::Node& n) {
  auto c = std::make_shared<QuarticCoefficients>();
  std::copy(n.coefficients.begin(), n.coefficients.end(), c->begin());
  return Quartic{std::move(c)};
}
// A similarity (rotation, uniform scale, translation): spheres and discs stay spheres and discs.
bool similarity(const sdl::DMat4& m, double& scale);

class Flattener {
 public:
  Flattener(Scene& s, const sdl::ParsedScene& p);

  // Flattens node n under `chain` into the scene (flatten.cpp).
  // A value beyond float's range (sdl::narrow) is a SceneError at the innermost object.
  void node(const sdl::NodePtr& n, Chain chain, const sdl::Texture* inherited,
            const sdl::Texture* override_tex, const sdl::Interior* interior, bool no_shadow);

  // The extent, in double, of every finite shape placed so far (RectLight and SphereLight
  // geometry included, moving shapes at shutter time 0), in the coordinates the chains place them
  // in: what rebase_origin decides from.
  const DBox& content() const { return content_; }
  // A pigment (a tree of patterns) to Scene::textures, leaves scaled by diffuse; to_pattern maps the
  // point it is evaluated at into the pigment's space. Returns the root's index.
  // over_layer: the pigment is a layer over another (layered textures), so its filter and transmit
  // let the layer under it show (AlbedoTexture::through); elsewhere they are an error.
  int compile_texture(const sdl::Pigment& pig, double diffuse, const sdl::DMat4& to_pattern,
                      const sdl::SourcePos& at, bool over_layer = false);

 private:
  void place(const sdl::NodePtr& n, Chain chain, const sdl::Texture* inherited,
             const sdl::Texture* override_tex, const sdl::Interior* interior, bool no_shadow);

  // flatten_materials.cpp
  sdl::Texture resolve_texture(const sdl::NodePtr& n, const sdl::Texture* inherited,
                               const sdl::Texture* override_tex);
  // A pigment pattern becomes an albedo texture placed by the chain (the object's space at clock 0).
  int layered_material_of(const sdl::Texture& t, const sdl::Interior* in, const sdl::Node* n, const Chain* chain);
  int material_of(const sdl::Texture* tex, const sdl::Interior* in, const sdl::Node* n = nullptr,
                  const Chain* chain = nullptr);
  int intern(const Material& m);

  // Evaluates a leaf's placement at every probe time: static when all are exactly equal.
  // Every probe's matrix must fit in float (f4x4), as the motion evaluates it per ray in float.
  template <class Local>
  bool moves(const Chain& chain, Local local, sdl::DMat4& at0) {
    at0 = chain_matrix(chain, 0.0) * local(0.0);
    bool moving = false;
    for (double t : sdl::shutter_probe_times()) {
      const sdl::DMat4 m = chain_matrix(chain, t) * local(t);
      f4x4(m);
      if (m != at0) moving = true;
    }
    return moving;
  }

  template <class Local>
  int add_motion(const Chain& chain, Local local) {
    s_.motions.push_back([chain, local](float t) { return Mat4(chain_matrix(chain, t) * local(t)); });
    return static_cast<int>(s_.motions.size()) - 1;
  }

  // Shapes placed by the same chain of transforms (a moving union's children) share one motion.
  int chain_motion(const Chain& chain);

  // flatten_shapes.cpp
  void shape(const sdl::Node& n, const Chain& chain, int material, bool no_shadow);

  // flatten_csg.cpp: intersection, difference and merge as clipped leaf surfaces
  // (common/shapes/csg.hpp). While a CSG's operand is placed, clip_ holds the regions its leaves
  // must lie in and flip_ whether their normals are reversed.
  void csg(const sdl::NodePtr& n, const Chain& chain, const sdl::Texture* inherited, const sdl::Interior* interior,
           bool no_shadow);
  // The solid of an operand for inside tests, placed by chain + n at clock 0; nullopt for a light
  // (no part of a solid); a SceneError for a shape without an inside.
  std::optional<Solid> solid_of(const sdl::NodePtr& n, Chain chain) const;
  std::shared_ptr<const Clip> current_clip() const;
  std::vector<Solid> clip_;
  bool flip_ = false;
  // Records the box [lo, hi] (object space) placed by m in content_.
  void record(const sdl::DMat4& m, const sdl::DVec3& lo, const sdl::DVec3& hi);

  // flatten_meshes.cpp. vertex_placement: the matrix that places the vertices, or the identity
  // when the chain moves (then base.motion is set and the vertices stay in object space); at0:
  // the placement at shutter time 0 either way.
  sdl::DMat4 vertex_placement(const Chain& chain, ShapeBase& base, sdl::DMat4* at0);
  void triangles(const sdl::Node& n, const Chain& chain, ShapeBase base);
  void polygon(const sdl::Node& n, const Chain& chain, ShapeBase base);

  // flatten_lights.cpp
  sdl::DMat4 static_matrix(const sdl::Node& n, const Chain& chain, const char* what);
  void light(const sdl::Node& n, const Chain& chain, const sdl::Texture* inherited,
             const sdl::Interior* interior);
  void ris_light(const sdl::Node& n, const Chain& chain);

  void warn(const sdl::Node& n, const std::string& m);
  bool albedo_clamp_warned_ = false;  // a pattern's albedo above 1 was clamped (warned once)

  Scene& s_;
  const sdl::ParsedScene& p_;
  std::map<std::vector<float>, int> index_;
  std::map<std::vector<const sdl::Node*>, int> chain_motions_;
  int looks_like_of_ = -1;  // the light whose looks_like is being flattened
  DBox content_;
};

}  // namespace ris::flatten
