// loader: a .pov file to the scene model: parse it (parser.hpp), flatten the object tree
// (flatten.hpp), build the camera and decide whether it moves over the shutter, collect the
// emitters and analyse the effects.
#include "common/scene/loader.hpp"

#include "common/scene/camera_build.hpp"
#include "common/scene/flatten.hpp"
#include "common/scene/parser.hpp"
#include "common/scene/precision.hpp"

namespace ris {

using namespace sdl;

namespace {
template <class Shapes>
void collect_emitters(const Scene& s, const Shapes& shapes, ShapeRef::Kind kind, std::vector<ShapeRef>& out) {
  for (size_t i = 0; i < shapes.size(); ++i)
    if (s.materials[shapes[i].material].is_emitter()) out.push_back(ShapeRef{kind, static_cast<int>(i)});
}

bool same_camera(const CameraDesc& a, const CameraDesc& b) {
  return a.location == b.location && a.direction == b.direction && a.right == b.right && a.up == b.up &&
         a.aperture == b.aperture && a.focal_distance == b.focal_distance && a.projection == b.projection;
}

// The scene with every position taken relative to `origin` (precision.hpp): a root node translates
// the whole object tree by -origin, and the camera's location is shifted the same way, in double.
// `content` (if given) receives the extent of the shapes and lights in SDL coordinates.
Scene flatten_scene(const ParsedScene& p, const LoadOptions& o, const DVec3& origin, DBox* content = nullptr) {
  Scene s;
  s.origin = origin;
  s.image_width = o.image_width;
  s.image_height = o.image_height;
  s.max_trace_level = p.max_trace_level;
  if (p.environment) {
    const Color5& c = p.environment->color;
    s.environment = sdl::narrow3(c[0], c[1], c[2], "the environment radiance");
    s.environment_pos = p.environment->pos;
  }
  s.adc_bailout = static_cast<float>(p.adc_bailout);  // parsed within float's range
  s.warnings = p.warnings;
  s.object_counts = p.counts;
  flatten::Flattener f(s, p);
  flatten::Chain root;
  if (origin != DVec3(0.0)) {
    auto shift = std::make_shared<Node>();
    shift->kind = Node::Kind::Union;
    shift->transforms.push_back(flatten::translation(-origin, SourcePos{}));
    root.push_back(shift);
  }
  for (const auto& n : p.objects) f.node(n, root, nullptr, nullptr, nullptr, false);
  if (p.environment && p.environment->pigment) {
    const Sky& sky = *p.environment;
    if (uses_clock(sky.transforms))
      throw SceneError(sky.pos, "a sky_sphere transform through clock is outside the ris subset (the sky would move)");
    s.environment_texture = f.compile_texture(*sky.pigment, 1.0, glm::inverse(compose(sky.transforms, 0.0)), sky.pos);
  }
  if (content) *content = f.content();
  if (p.camera) {
    CameraSpec spec = *p.camera;
    s.camera = build_camera(spec, 0.0, nullptr, origin);
    s.camera_pos = spec.pos;
    bool moving = false;
    for (double t : shutter_probe_times())
      if (!same_camera(build_camera(spec, t, nullptr, origin), s.camera)) moving = true;
    if (moving) s.camera_at = [spec, origin](float t) { return build_camera(spec, t, nullptr, origin); };
  } else {
    s.warnings.push_back("warning: the scene has no camera: POV-Ray's default camera is used");
  }
  collect_emitters(s, s.spheres, ShapeRef::Kind::Sphere, s.emitters);
  collect_emitters(s, s.triangles, ShapeRef::Kind::Triangle, s.emitters);
  collect_emitters(s, s.boxes, ShapeRef::Kind::Box, s.emitters);
  collect_emitters(s, s.discs, ShapeRef::Kind::Disc, s.emitters);
  collect_emitters(s, s.polygons, ShapeRef::Kind::Polygon, s.emitters);
  collect_emitters(s, s.planes, ShapeRef::Kind::Plane, s.emitters);
  s.effects = analyse_effects(s);
  return s;
}

// Flattened around the SDL origin first; a scene far from it (by the extent in double the first
// pass recorded) is flattened again around an origin near it (rebase_origin), then checked for
// what float still cannot hold (precision_warnings).
Scene build(const ParsedScene& p, const LoadOptions& o, const std::string& file) {
  DBox content;
  Scene s = flatten_scene(p, o, DVec3(0.0), &content);
  if (const DVec3 origin = rebase_origin(content); origin != DVec3(0.0)) s = flatten_scene(p, o, origin);
  for (std::string& w : precision_warnings(s, file)) s.warnings.push_back(std::move(w));
  return s;
}

ParseOptions parse_options(const LoadOptions& o) {
  ParseOptions p;
  p.image_width = o.image_width;
  p.image_height = o.image_height;
  p.include_dirs = o.include_dirs;
  p.max_steps = o.max_steps;
  p.max_file_mib = o.max_file_mib;
  return p;
}
}  // namespace

Scene load_scene(const std::string& path, const LoadOptions& options) {
  return build(parse_file(path, parse_options(options)), options, path);
}

Scene load_scene_from_string(const std::string& text, const std::string& name, const LoadOptions& options) {
  return build(parse_text(text, name, parse_options(options)), options, name);
}

}  // namespace ris
