// flatten_materials: an object's texture (its own, inherited from a union or object, or modified by
// object { Declared pigment { } }) to a material of the scene, each distinct material stored once.
#include "common/scene/flatten.hpp"

#include <algorithm>

#include "common/scene/material_build.hpp"

namespace ris::flatten {

using namespace sdl;

Texture Flattener::resolve_texture(const NodePtr& n, const Texture* inherited, const Texture* override_tex) {
  Texture t = n->texture ? *n->texture : (inherited ? *inherited : Texture{});
  if (n->texture && override_tex) {  // object { Declared pigment { } }: modifies the object's texture
    if (override_tex->pigment) t.pigment = override_tex->pigment;
    if (override_tex->finish) t.finish = override_tex->finish;
  }
  return t;
}

int Flattener::material_of(const Texture* tex, const Interior* in, const Node* n, const Chain* chain) {
  const Texture t = tex ? *tex : Texture{};
  if (!t.below.empty()) return layered_material_of(t, in, n, chain);
  const Pigment* pig = t.pigment ? &*t.pigment : (p_.default_pigment ? &*p_.default_pigment : nullptr);
  if (pig && !pig->unsupported.empty()) throw SceneError(pig->unsupported_pos, pig->unsupported);
  Material m = build_material(t, in, p_.default_finish, p_.default_pigment);
  if (pig && pig->pattern) {
    const SourcePos& at = n ? n->pos : pig->unsupported_pos;
    const Finish& f = t.finish ? *t.finish : p_.default_finish;
    if (f.emission[0] > 0.0 || f.emission[1] > 0.0 || f.emission[2] > 0.0)
      throw SceneError(at, "a pigment pattern on an emitting finish is outside the ris subset (emission is uniform)");
    DMat4 object(1.0);
    if (chain && moves(*chain, [](double) { return DMat4(1.0); }, object))
      throw SceneError(at, "a pigment pattern on a moving object is outside the ris subset");
    m.texture = compile_texture(*pig, f.diffuse, glm::inverse(object), at);
  }
  return intern(m);
}

// Layered textures: one texture of layers, bottom first, each with its own pigment and finish's
// diffuse. A layer's filter f and transmit t show the layers under it: albedo = c d (1 - f - t) +
// (f c + t) x the albedo under it (POV-Ray's layering, per colour). The bottom layer is opaque; the
// material keeps the top layer's lobes and the layers' mean albedo.
int Flattener::layered_material_of(const Texture& t, const Interior* in, const Node* n, const Chain* chain) {
  std::vector<const Texture*> layers;
  for (const Texture& l : t.below) layers.push_back(&l);
  layers.push_back(&t);
  const SourcePos at = n ? n->pos : SourcePos{};
  DMat4 object(1.0);
  if (chain && moves(*chain, [](double) { return DMat4(1.0); }, object))
    throw SceneError(at, "a layered texture on a moving object is outside the ris subset");
  AlbedoTexture node;
  node.kind = AlbedoTexture::Kind::Layered;
  DVec3 mean(0.0);
  for (size_t i = 0; i < layers.size(); ++i) {
    const Texture& l = *layers[i];
    const Pigment* pig = l.pigment ? &*l.pigment : (p_.default_pigment ? &*p_.default_pigment : nullptr);
    if (pig && !pig->unsupported.empty()) throw SceneError(pig->unsupported_pos, pig->unsupported);
    const Finish& f = l.finish ? *l.finish : p_.default_finish;
    if (f.emission[0] > 0.0 || f.emission[1] > 0.0 || f.emission[2] > 0.0)
      throw SceneError(at, "a layered texture with an emitting finish is outside the ris subset (emission is uniform)");
    const Pigment black;
    const Pigment& used = pig ? *pig : black;
    node.children.push_back(compile_texture(used, f.diffuse, glm::inverse(object), at, i > 0));
    const Color5& c = used.color;  // the layer's mean colour
    const DVec3 rgb(c[0], c[1], c[2]);
    mean = rgb * f.diffuse * std::max(0.0, 1.0 - c[3] - c[4]) + (c[3] * rgb + DVec3(c[4])) * mean;
  }
  s_.textures.push_back(node);
  Texture top = t;
  top.below.clear();
  top.pigment = Pigment{};
  Material m = build_material(top, in, p_.default_finish, p_.default_pigment);
  m.albedo = glm::min(f3(mean, "the albedo (pigment x diffuse)"), Rgb(1.0f));
  m.texture = static_cast<int>(s_.textures.size()) - 1;
  return intern(m);
}

// One node of Scene::textures per pigment of the tree; a leaf's albedo is its colour x diffuse.
int Flattener::compile_texture(const Pigment& pig, double diffuse, const DMat4& to_pattern, const SourcePos& at,
                               bool over_layer) {
  AlbedoTexture node;
  if (!pig.pattern) {
    const double filter = pig.color[3], transmit = pig.color[4];
    if ((filter > 0.0 || transmit > 0.0) && !over_layer)
      throw SceneError(at, "a pigment pattern with filter or transmit is outside the ris subset (a pattern is opaque)");
    const DVec3 rgb(pig.color[0], pig.color[1], pig.color[2]);
    node.albedo = f3(rgb * diffuse * std::max(0.0, 1.0 - filter - transmit), "the albedo (pigment x diffuse)");
    node.through = f3(filter * rgb + DVec3(transmit), "the filter x pigment + transmit");
    // An albedo above 1 reflects more than arrives: a map's colour x diffuse is clamped to [0, 1].
    if (glm::any(glm::greaterThan(node.albedo, Rgb(1.0f)))) {
      node.albedo = glm::min(node.albedo, Rgb(1.0f));
      if (!albedo_clamp_warned_) {
        albedo_clamp_warned_ = true;
        const std::string where = at.file ? at.file->path : std::string("<scene>");
        s_.warnings.push_back(where + ":" + std::to_string(at.line) + ":" + std::to_string(at.col) +
                              ": warning: a pattern's colour x diffuse exceeds 1 (no physical albedo): clamped to 1");
      }
    }
  } else {
    const Pattern& p = *pig.pattern;
    if (uses_clock(p.transforms))
      throw SceneError(at, "a pigment transform through clock is outside the ris subset (the pattern would move)");
    node.to_pattern = f4x4(glm::inverse(compose(p.transforms, 0.0)) * to_pattern);
    node.scalar = p.scalar;
    node.brick_size = f3(p.brick_size);
    node.mortar = narrow(p.mortar, "mortar");
    switch (p.kind) {
      case Pattern::Kind::Checker: node.kind = AlbedoTexture::Kind::Checker; break;
      case Pattern::Kind::Hexagon: node.kind = AlbedoTexture::Kind::Hexagon; break;
      case Pattern::Kind::Brick: node.kind = AlbedoTexture::Kind::Brick; break;
      case Pattern::Kind::Mapped: node.kind = AlbedoTexture::Kind::Mapped; break;
      case Pattern::Kind::Average: node.kind = AlbedoTexture::Kind::Average; break;
      case Pattern::Kind::ImageMap: node.kind = AlbedoTexture::Kind::ImageMap; break;
    }
    if (p.kind == Pattern::Kind::ImageMap) {
      if (!over_layer && image_map_transparent(*p.image))
        throw SceneError(at, "an image_map with filter, transmit, alpha or once is outside the ris subset "
                             "(a pattern is opaque) unless it is layered over another texture");
      node.image = p.image;
      node.diffuse = narrow(diffuse, "diffuse");
    }
    double total_weight = 0.0;
    for (const auto& e : p.map) total_weight += e.first;
    for (const Pigment& e : p.entries) node.children.push_back(compile_texture(e, diffuse, DMat4(1.0), at, over_layer));
    for (const auto& [key, e] : p.map) {
      node.keys.push_back(narrow(p.kind == Pattern::Kind::Average ? key / total_weight : key, "a map key"));
      node.children.push_back(compile_texture(e, diffuse, DMat4(1.0), at, over_layer));
    }
  }
  s_.textures.push_back(node);
  return static_cast<int>(s_.textures.size()) - 1;
}

int Flattener::intern(const Material& m) {
  std::vector<float> key = material_key(m);
  auto it = index_.find(key);
  if (it != index_.end()) return it->second;
  int id = static_cast<int>(s_.materials.size());
  if (index_.empty()) id = 0, s_.materials[0] = m;
  else s_.materials.push_back(m);
  index_[key] = id;
  return id;
}

}  // namespace ris::flatten
