// flatten: the walk over the SDL tree (unions and object references hand their texture, interior and
// no_shadow down; leaves become shapes, lights or light geometry), the placement helpers, and the
// motions shared by shapes under one moving chain of transforms.
#include "common/scene/flatten.hpp"

#include <cmath>

namespace ris::flatten {

using namespace sdl;

DMat4 chain_matrix(const Chain& chain, double t) {
  DMat4 m(1.0);
  for (const auto& n : chain) m = m * compose(n->transforms, t);
  return m;
}

DVec3 normal(const DMat4& m, const DVec3& n) {
  glm::dmat3 it = glm::transpose(glm::inverse(glm::dmat3(m)));
  return glm::normalize(it * n);
}

Mat4 f4x4(const DMat4& m) {
  Mat4 r;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) r[j][i] = narrow(m[j][i], "an entry of the object's transform matrix");
  return r;
}

TransformOp translation(const DVec3& v, const SourcePos& pos) {
  TransformOp op;
  op.kind = TransformOp::Kind::Translate;
  op.pos = pos;
  Value value;
  value.size = 3;
  for (int k = 0; k < 3; ++k) value.v[k] = v[k];
  op.args.push_back(make_constant(value, pos));
  return op;
}

Xform xform_of(const DMat4& m) { return Xform{f4x4(m), f4x4(glm::inverse(m))}; }

bool similarity(const DMat4& m, double& scale) {
  DVec3 c0(m[0]), c1(m[1]), c2(m[2]);
  double l0 = glm::dot(c0, c0), l1 = glm::dot(c1, c1), l2 = glm::dot(c2, c2);
  double tol = 1e-12 * l0;  // relative: rounding of rotation matrices, independent of scene scale
  bool ok = std::abs(l0 - l1) <= tol && std::abs(l0 - l2) <= tol && std::abs(glm::dot(c0, c1)) <= tol &&
            std::abs(glm::dot(c0, c2)) <= tol && std::abs(glm::dot(c1, c2)) <= tol;
  scale = std::sqrt(l0);
  return ok;
}

Flattener::Flattener(Scene& s, const ParsedScene& p) : s_(s), p_(p) {
  s_.materials.push_back(Material{});  // materials[0]: the default texture
  material_of(nullptr, nullptr);  // interned first: materials[0]
}

void Flattener::node(const NodePtr& n, Chain chain, const Texture* inherited, const Texture* override_tex,
                     const Interior* interior, bool no_shadow) {
  try {
    place(n, std::move(chain), inherited, override_tex, interior, no_shadow);
  } catch (const FloatOverflow& o) {
    throw float_overflow_error(n->pos, o);  // at the innermost object (the catch nearest the throw)
  }
}

void Flattener::place(const NodePtr& n, Chain chain, const Texture* inherited, const Texture* override_tex,
                      const Interior* interior, bool no_shadow) {
  chain.push_back(n);
  no_shadow = no_shadow || n->no_shadow;
  const Interior* in = n->interior ? &*n->interior : interior;
  struct Flip {  // inverse reverses the normals of everything below it
    bool& flip;
    const bool saved;
    ~Flip() { flip = saved; }
  } restore{flip_, flip_};
  if (n->inverse) flip_ = !flip_;
  // clipped_by: the surfaces below keep only their points inside every clipping solid, which
  // moves with the object (POV-Ray 3.4.7.1).
  struct Unclip {
    std::vector<Solid>& clip;
    const size_t kept;
    ~Unclip() { clip.resize(kept); }
  } unclip{clip_, clip_.size()};
  if (!n->clipped_by.empty()) {
    DMat4 at0;
    if (moves(chain, [](double) { return DMat4(1.0); }, at0))
      throw SceneError(n->pos, "clipped_by on a moving object is outside the ris subset (the clip is placed once)");
    for (const auto& c : n->clipped_by)
      if (std::optional<Solid> s = solid_of(c, chain)) clip_.push_back(std::move(*s));
  }
  switch (n->kind) {
    case Node::Kind::Intersection:
    case Node::Kind::Difference:
    case Node::Kind::Merge: csg(n, chain, n->texture ? &*n->texture : inherited, in, no_shadow); return;
    case Node::Kind::Union:
      for (const auto& c : n->children)
        node(c, chain, n->texture ? &*n->texture : inherited, nullptr, in, no_shadow);
      return;
    case Node::Kind::Reference: {
      const Texture* tex = n->texture ? &*n->texture : inherited;
      const Texture* over = n->texture ? &*n->texture : override_tex;
      node(n->children.at(0), chain, tex, over, in, no_shadow);
      return;
    }
    case Node::Kind::Light: light(*n, chain, inherited, interior); return;
    case Node::Kind::RectLight:
    case Node::Kind::SphereLight:
    case Node::Kind::PointLight: ris_light(*n, chain); return;
    default: break;
  }
  Texture tex = resolve_texture(n, inherited, override_tex);
  int material = material_of(&tex, in, n.get(), &chain);
  shape(*n, chain, material, no_shadow);
}

void Flattener::record(const DMat4& m, const DVec3& lo, const DVec3& hi) {
  for (int k = 0; k < 8; ++k)
    content_.extend(point(m, DVec3(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z)));
}

// Shapes placed by the same chain of transforms (a moving union's children) share one motion.
int Flattener::chain_motion(const Chain& chain) {
  std::vector<const Node*> key;
  for (const auto& n : chain)
    if (!n->transforms.empty()) key.push_back(n.get());  // nodes without transforms place nothing
  auto it = chain_motions_.find(key);
  if (it != chain_motions_.end()) return it->second;
  int id = add_motion(chain, [](double) { return DMat4(1.0); });
  chain_motions_[key] = id;
  return id;
}

void Flattener::warn(const Node& n, const std::string& m) {
  std::string where = n.pos.file ? n.pos.file->path : std::string("<scene>");
  s_.warnings.push_back(where + ":" + std::to_string(n.pos.line) + ":" + std::to_string(n.pos.col) + ": warning: " + m);
}

}  // namespace ris::flatten
