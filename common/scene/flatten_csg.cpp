// flatten_csg: intersection, difference and merge (common/shapes/csg.hpp). Each operand's leaves
// are placed as usual with the regions they must lie in: the other operands' solids, or their
// complements; a subtracted operand's normals are reversed. Static only: a CSG under a transform
// through clock is refused (the regions are placed once).
#include "common/scene/flatten.hpp"

namespace ris::flatten {

using namespace sdl;

namespace {
Solid complement(Solid s) {
  s.inverse = !s.inverse;
  return s;
}
}  // namespace

std::optional<Solid> Flattener::solid_of(const NodePtr& n, Chain chain) const {
  chain.push_back(n);
  Solid s;
  s.inverse = n->inverse;
  auto leaf = [&](Solid::Kind kind) {
    s.kind = kind;
    s.object_to_world = chain_matrix(chain, 0.0);
    s.world_to_object = glm::inverse(s.object_to_world);
  };
  switch (n->kind) {
    case Node::Kind::Sphere: {
      const Value c = evaluate(*n->center, 0.0).promoted(3), r = evaluate(*n->radius, 0.0);
      leaf(Solid::Kind::Sphere);
      s.sphere = Sphere{Vec3(f3(DVec3(c[0], c[1], c[2]))), narrow(r[0], "the sphere radius")};
      break;
    }
    case Node::Kind::Box:
      leaf(Solid::Kind::Box);
      s.box = Box{f3(glm::min(n->points[0], n->points[1])), f3(glm::max(n->points[0], n->points[1]))};
      break;
    case Node::Kind::Cone:
      leaf(Solid::Kind::Cone);
      s.cone = Cone{f3(n->points[0]), f3(n->points[1]), narrow(n->a, "the base radius"), narrow(n->b, "the cap radius"),
                    n->open};
      break;
    case Node::Kind::Torus:
      leaf(Solid::Kind::Torus);
      s.torus = Torus{narrow(n->a, "the torus major radius"), narrow(n->b, "the torus minor radius")};
      break;
    case Node::Kind::Quartic:
      leaf(Solid::Kind::Quartic);
      s.quartic = quartic_of(*n);
      break;
    case Node::Kind::Prism:
      leaf(Solid::Kind::Prism);
      s.prism = *n->prism;
      break;
    case Node::Kind::Lathe:
      leaf(Solid::Kind::Lathe);
      s.lathe = *n->lathe;
      break;
    case Node::Kind::Plane:
      leaf(Solid::Kind::Plane);
      s.plane = Plane{f3(glm::normalize(n->points[0])), narrow(n->a, "the plane offset")};
      break;
    case Node::Kind::Light: return std::nullopt;
    case Node::Kind::Union:
    case Node::Kind::Merge:
    case Node::Kind::Reference:
    case Node::Kind::Intersection:
    case Node::Kind::Difference:
      s.kind = n->kind == Node::Kind::Intersection ? Solid::Kind::Intersection
               : n->kind == Node::Kind::Difference ? Solid::Kind::Difference
                                                   : Solid::Kind::Union;
      for (const auto& c : n->children)
        if (std::optional<Solid> cs = solid_of(c, chain)) s.children.push_back(std::move(*cs));
      break;
    default:
      throw SceneError(n->pos, "a " + n->keyword +
                                   " has no inside: it cannot be an operand of intersection, difference or merge "
                                   "(sphere, box, cylinder, cone, torus, quartic, quadric, prism, lathe, plane and CSG of them can)");
  }
  return s;
}

std::shared_ptr<const Clip> Flattener::current_clip() const {
  if (clip_.empty()) return nullptr;
  auto c = std::make_shared<Clip>();
  c->region.kind = Solid::Kind::Intersection;
  c->region.children = clip_;
  c->flip = flip_;
  return c;
}

void Flattener::csg(const NodePtr& n, const Chain& chain, const Texture* inherited, const Interior* interior,
                    bool no_shadow) {
  DMat4 at0;
  if (moves(chain, [](double) { return DMat4(1.0); }, at0))
    throw SceneError(n->pos, "a moving " + n->keyword + " is outside the ris subset (CSG is placed once)");
  std::vector<std::optional<Solid>> solids;  // each operand under the chain that ends in n
  for (const auto& c : n->children) solids.push_back(solid_of(c, chain));
  for (size_t i = 0; i < n->children.size(); ++i) {
    const size_t kept = clip_.size();
    const bool flip = flip_;
    const bool subtracted = n->kind == Node::Kind::Difference && i > 0;
    for (size_t j = 0; j < solids.size(); ++j) {
      if (j == i || !solids[j]) continue;
      const bool inside = n->kind == Node::Kind::Intersection || (n->kind == Node::Kind::Difference && j == 0);
      clip_.push_back(inside ? *solids[j] : complement(*solids[j]));
    }
    if (subtracted) flip_ = !flip_;
    node(n->children[i], chain, inherited, nullptr, interior, no_shadow);
    flip_ = flip;
    clip_.resize(kept);
  }
}

}  // namespace ris::flatten
