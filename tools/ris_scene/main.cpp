// ris_scene: what the parser understood of a scene: counts per object kind, triangles, lights,
// materials, the camera, the effects and the warnings. `--json` prints the same as one JSON object
// with the keys objects, triangles, lights, camera, effects, warnings (and shapes, materials: one
// object per material with its physical parameters).
// Exit 0 when the scene loads; 2 on a bad command line or a bad scene (the error on stderr).
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include "common/scene/loader.hpp"

namespace {
std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\', out += c;
    else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else out += c;
  }
  return out + "\"";
}

std::string vec(const ris::Vec3& v) {
  std::ostringstream o;
  o.precision(9);
  o << "[" << v.x << ", " << v.y << ", " << v.z << "]";
  return o.str();
}

std::string dvec(const ris::DVec3& v) {
  std::ostringstream o;
  o.precision(17);
  o << "[" << v.x << ", " << v.y << ", " << v.z << "]";
  return o.str();
}

std::string material_json(const ris::Material& m) {
  std::ostringstream o;
  o.precision(9);
  o << "{\"albedo\": " << vec(m.albedo) << ", \"phong_ks\": " << m.phong_ks << ", \"phong_n\": " << m.phong_n
    << ", \"mirror\": " << vec(m.mirror) << ", \"mirror_fresnel\": " << (m.mirror_fresnel ? "true" : "false")
    << ", \"dielectric\": " << (m.dielectric ? "true" : "false") << ", \"transmission\": " << vec(m.transmission)
    << ", \"ior\": " << m.ior << ", \"emission\": " << vec(m.emission)
    << ", \"one_sided\": " << (m.one_sided ? "true" : "false") << "}";
  return o.str();
}

void usage(std::ostream& o) {
  o << "usage: ris_scene [--json] [--include DIR]... [--size WxH] [--max-scene-size MIB] SCENE.pov\n";
}
}  // namespace

int main(int argc, char** argv) {
  bool json = false;
  std::string path;
  ris::LoadOptions options;
  // A bad command line: "ris_scene: error: ..." and the usage on stderr, exit 2.
  auto bad = [](const std::string& message) {
    std::cerr << "ris_scene: error: " << message << "\n";
    usage(std::cerr);
    return 2;
  };
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--json") json = true;
    else if (a == "--help") return usage(std::cout), 0;
    else if (a == "--include") {
      if (i + 1 >= argc) return bad("--include needs a directory");
      options.include_dirs.push_back(argv[++i]);
    } else if (a == "--max-scene-size") {
      unsigned long mib = 0;
      if (i + 1 >= argc || std::sscanf(argv[++i], "%lu", &mib) != 1 || mib < 1 || mib > (1ul << 20))
        return bad("--max-scene-size needs a whole number of MiB in [1, 1048576]");
      options.max_file_mib = mib;
    } else if (a == "--size") {
      if (i + 1 >= argc || std::sscanf(argv[++i], "%dx%d", &options.image_width, &options.image_height) != 2 ||
          options.image_width <= 0 || options.image_height <= 0)
        return bad("--size needs WxH with positive W and H");
    } else if (!a.empty() && a[0] == '-') return bad("unknown option " + a);
    else if (path.empty()) path = a;
    else return bad("more than one scene given: " + a);
  }
  if (path.empty()) return bad("no scene given");

  ris::Scene s;
  try {
    s = ris::load_scene(path, options);
  } catch (const ris::SceneError& e) {
    std::cerr << ris::format_scene_error(e);
    return 2;
  }
  const ris::CameraDesc& c = s.camera;
  bool ortho = c.projection == ris::CameraDesc::Projection::Orthographic;
  std::ostringstream o;
  if (json) {
    o << "{\n  \"scene\": " << json_string(path) << ",\n  \"objects\": {";
    for (size_t i = 0; i < s.object_counts.size(); ++i)
      o << (i ? ", " : "") << json_string(s.object_counts[i].first) << ": " << s.object_counts[i].second;
    o << "},\n  \"shapes\": {\"spheres\": " << s.spheres.size() << ", \"triangles\": " << s.triangles.size()
      << ", \"boxes\": " << s.boxes.size() << ", \"discs\": " << s.discs.size() << ", \"polygons\": "
      << s.polygons.size() << ", \"cones\": " << s.cones.size() << ", \"tori\": " << s.tori.size() << ", \"quartics\": " << s.quartics.size() << ", \"prisms\": " << s.prisms.size() << ", \"lathes\": " << s.lathes.size() << ", \"planes\": " << s.planes.size() << ", \"moving\": " << s.motions.size() << "},\n";
    o << "  \"triangles\": " << s.triangles.size() << ",\n  \"materials\": [";
    for (size_t i = 0; i < s.materials.size(); ++i) o << (i ? ",\n    " : "\n    ") << material_json(s.materials[i]);
    o << "\n  ],\n";
    o << "  \"lights\": {\"light_source\": " << s.pov_lights.size() << ", \"area_lights\": " << s.area_lights.size()
      << ", \"point_lights\": " << s.point_lights.size() << ", \"emissive_shapes\": " << s.emitters.size() << "},\n";
    o << "  \"camera\": {\"projection\": \"" << (ortho ? "orthographic" : "perspective") << "\", \"location\": "
      << vec(c.location) << ", \"direction\": " << vec(c.direction) << ", \"right\": " << vec(c.right)
      << ", \"up\": " << vec(c.up) << ", \"aperture\": " << c.aperture << ", \"focal_distance\": " << c.focal_distance
      << ", \"moves\": " << (s.camera_at ? "true" : "false") << "},\n  \"origin\": " << dvec(s.origin)
      << ",\n  \"effects\": [";
    auto names = s.effects.names();
    for (size_t i = 0; i < names.size(); ++i) o << (i ? ", " : "") << json_string(names[i]);
    o << "],\n  \"warnings\": [";
    for (size_t i = 0; i < s.warnings.size(); ++i) o << (i ? ",\n    " : "\n    ") << json_string(s.warnings[i]);
    o << (s.warnings.empty() ? "" : "\n  ") << "]\n}\n";
  } else {
    o << path << "\nobjects:";
    for (const auto& [k, n] : s.object_counts) o << " " << k << "=" << n;
    o << "\nshapes: " << s.spheres.size() << " spheres, " << s.triangles.size() << " triangles, " << s.boxes.size()
      << " boxes, " << s.discs.size() << " discs, " << s.polygons.size() << " polygons, " << s.cones.size()
      << " cones, " << s.tori.size() << " tori, " << s.quartics.size() << " quartics, " << s.prisms.size() << " prisms, " << s.lathes.size() << " lathes, " << s.planes.size()
      << " planes (" << s.motions.size() << " moving)\n";
    o << "materials: " << s.materials.size() << "\nlights: " << s.pov_lights.size() << " light_source, "
      << s.area_lights.size() << " area (RectLight/SphereLight), " << s.point_lights.size() << " PointLight, "
      << s.emitters.size() << " emissive shapes\n";
    o << "camera: " << (ortho ? "orthographic" : "perspective") << " location " << vec(c.location) << " direction "
      << vec(c.direction) << " right " << vec(c.right) << " up " << vec(c.up) << " aperture " << c.aperture
      << " focal_distance " << c.focal_distance << (s.camera_at ? " (moves)" : "") << "\neffects:";
    for (const auto& e : s.effects.names()) o << " " << e;
    o << "\n";
    for (const auto& w : s.warnings) o << w << "\n";
  }
  std::cout << o.str();
  return 0;
}
