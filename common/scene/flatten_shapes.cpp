// flatten_shapes: sphere, box, plane and disc placed in the world. A static placement is baked in
// where the shape stays itself (a similarity for spheres and discs, axis-aligned for boxes), kept
// as an Xform otherwise; a moving one gets a Motion evaluated per ray time.
#include "common/scene/flatten.hpp"

namespace ris::flatten {

using namespace sdl;

void Flattener::shape(const Node& n, const Chain& chain, int material, bool no_shadow) {
  ShapeBase base;
  base.material = material;
  base.no_shadow = no_shadow;
  base.looks_like_of = looks_like_of_;
  base.clip = current_clip();
  if (base.clip && s_.materials[material].is_emitter())
    throw SceneError(n.pos, "an emitting operand of intersection, difference or merge is outside the ris subset "
                            "(light sampling takes whole shapes)");
  auto identity = [](double) { return DMat4(1.0); };
  switch (n.kind) {
    case Node::Kind::Sphere: {
      ExprPtr c = n.center, r = n.radius;
      SourcePos pos = n.pos;
      auto local = [c, r, pos](double t) {
        Value cv = evaluate(*c, t), rv = evaluate(*r, t);
        if (cv.size > 3) throw SceneError(pos, "sphere centre must be a 3-vector");
        if (!rv.is_float() || !(rv[0] > 0.0)) throw SceneError(pos, "sphere radius must be a positive float");
        cv = cv.promoted(3);
        DMat4 m(rv[0]);
        m[3] = glm::dvec4(cv[0], cv[1], cv[2], 1.0);
        return m;
      };
      DMat4 m;
      SceneSphere sp;
      static_cast<ShapeBase&>(sp) = base;
      double scale;
      const bool moving = moves(chain, local, m);
      record(m, DVec3(-1.0), DVec3(1.0));  // the unit sphere under m: centre and radius in m
      if (moving) {
        sp.motion = add_motion(chain, local);
      } else if (similarity(m, scale)) {
        sp.geom.center = f3(point(m, DVec3(0.0)));
        sp.geom.radius = narrow(scale, "the radius after the transforms");
      } else {
        sp.set_xform(xform_of(m));
      }
      s_.spheres.push_back(sp);
      return;
    }
    case Node::Kind::Box: {
      DMat4 m;
      SceneBox b;
      static_cast<ShapeBase&>(b) = base;
      DVec3 lo = glm::min(n.points[0], n.points[1]), hi = glm::max(n.points[0], n.points[1]);
      bool moving = moves(chain, identity, m);
      record(m, lo, hi);
      bool axis_aligned = m[0][1] == 0 && m[0][2] == 0 && m[1][0] == 0 && m[1][2] == 0 && m[2][0] == 0 && m[2][1] == 0;
      if (moving) {
        b.motion = chain_motion(chain);
      } else if (axis_aligned) {
        DVec3 a = point(m, lo), c = point(m, hi);
        lo = glm::min(a, c), hi = glm::max(a, c);
      } else {
        b.set_xform(xform_of(m));
      }
      b.geom.lo = f3(lo);
      b.geom.hi = f3(hi);
      s_.boxes.push_back(b);
      return;
    }
    case Node::Kind::Plane: {
      if (base.clip) {
        const Aabb region = base.clip->region.bounds();
        if (!(std::isfinite(region.lo.x) && std::isfinite(region.lo.y) && std::isfinite(region.lo.z) &&
              std::isfinite(region.hi.x) && std::isfinite(region.hi.y) && std::isfinite(region.hi.z)))
          throw SceneError(n.pos, "a plane in intersection, difference or merge must be cut by a bounded operand "
                                  "(sphere, box, cylinder, cone) in ris");
      }
      DMat4 m;
      ScenePlane pl;
      static_cast<ShapeBase&>(pl) = base;
      DVec3 nrm = glm::normalize(n.points[0]);
      if (moves(chain, identity, m)) {
        pl.motion = chain_motion(chain);
        pl.geom.n = f3(nrm);
        pl.geom.distance = narrow(n.a, "the plane offset");
      } else {
        DVec3 wn = normal(m, nrm), wp = point(m, nrm * n.a);
        pl.geom.n = f3(wn);
        pl.geom.distance = narrow(glm::dot(wn, wp), "the plane offset after the transforms");
      }
      s_.planes.push_back(pl);
      s_.plane_pos.push_back(n.pos);
      return;
    }
    case Node::Kind::Disc: {
      if (!(n.a > 0.0)) throw SceneError(n.pos, "disc radius must be positive");
      DMat4 m;
      SceneDisc d;
      static_cast<ShapeBase&>(d) = base;
      double scale;
      d.geom.center = f3(n.points[0]);
      d.geom.n = f3(glm::normalize(n.points[1]));
      d.geom.radius = narrow(n.a, "the disc radius");
      d.geom.hole = narrow(n.b, "the hole radius");
      const bool moving = moves(chain, identity, m);
      record(m, n.points[0] - DVec3(n.a), n.points[0] + DVec3(n.a));
      if (moving) {
        d.motion = chain_motion(chain);
      } else if (similarity(m, scale)) {
        d.geom.center = f3(point(m, n.points[0]));
        d.geom.n = f3(normal(m, n.points[1]));
        d.geom.radius = narrow(n.a * scale, "the radius after the transforms");
        d.geom.hole = narrow(n.b * scale, "the hole radius after the transforms");
      } else {
        d.set_xform(xform_of(m));
      }
      s_.discs.push_back(d);
      return;
    }
    case Node::Kind::Cone: {
      if (s_.materials[material].is_emitter())
        throw SceneError(n.pos, "an emitting " + n.keyword + " is outside the ris subset (no light sampling for it)");
      DMat4 m;
      SceneCone c;
      static_cast<ShapeBase&>(c) = base;
      double scale;
      c.geom.open = n.open;
      const bool moving = moves(chain, identity, m);
      const double r = std::max(n.a, n.b);
      record(m, glm::min(n.points[0], n.points[1]) - DVec3(r), glm::max(n.points[0], n.points[1]) + DVec3(r));
      DVec3 base_point = n.points[0], cap_point = n.points[1];
      double radius_scale = 1.0;
      if (moving) {
        c.motion = chain_motion(chain);
      } else if (similarity(m, scale)) {
        base_point = point(m, base_point);
        cap_point = point(m, cap_point);
        radius_scale = scale;
      } else {
        c.set_xform(xform_of(m));
      }
      c.geom.base = f3(base_point);
      c.geom.cap = f3(cap_point);
      c.geom.base_radius = narrow(n.a * radius_scale, "the base radius");
      c.geom.cap_radius = narrow(n.b * radius_scale, "the cap radius");
      s_.cones.push_back(c);
      return;
    }
    case Node::Kind::Torus: {
      if (s_.materials[material].is_emitter())
        throw SceneError(n.pos, "an emitting torus is outside the ris subset (no light sampling for it)");
      DMat4 m;
      SceneTorus t;
      static_cast<ShapeBase&>(t) = base;
      t.geom = Torus{narrow(n.a, "the torus major radius"), narrow(n.b, "the torus minor radius")};
      const DVec3 h(n.a + n.b, n.b, n.a + n.b);
      if (moves(chain, identity, m))
        t.motion = chain_motion(chain);
      else
        t.set_xform(xform_of(m));
      record(m, -h, h);
      s_.tori.push_back(t);
      return;
    }
    case Node::Kind::Prism: {
      if (s_.materials[material].is_emitter())
        throw SceneError(n.pos, "an emitting prism is outside the ris subset (no light sampling for it)");
      DMat4 m;
      ScenePrism p;
      static_cast<ShapeBase&>(p) = base;
      p.geom = *n.prism;
      p.geom.open = n.open;
      if (moves(chain, identity, m))
        p.motion = chain_motion(chain);
      else
        p.set_xform(xform_of(m));
      const Aabb b = p.geom.bounds();
      record(m, DVec3(b.lo), DVec3(b.hi));
      s_.prisms.push_back(p);
      return;
    }
    case Node::Kind::Lathe: {
      if (s_.materials[material].is_emitter())
        throw SceneError(n.pos, "an emitting lathe is outside the ris subset (no light sampling for it)");
      DMat4 m;
      SceneLathe l;
      static_cast<ShapeBase&>(l) = base;
      l.geom = *n.lathe;
      if (moves(chain, identity, m))
        l.motion = chain_motion(chain);
      else
        l.set_xform(xform_of(m));
      const Aabb b = l.geom.bounds();
      record(m, DVec3(b.lo), DVec3(b.hi));
      s_.lathes.push_back(l);
      return;
    }
    case Node::Kind::Quartic: {
      if (s_.materials[material].is_emitter())
        throw SceneError(n.pos, "an emitting " + n.keyword + " is outside the ris subset (no light sampling for it)");
      const Aabb region = base.clip ? base.clip->region.bounds() : Aabb{Vec3(-kInfinity), Vec3(kInfinity)};
      if (!(std::isfinite(region.lo.x) && std::isfinite(region.lo.y) && std::isfinite(region.lo.z) &&
            std::isfinite(region.hi.x) && std::isfinite(region.hi.y) && std::isfinite(region.hi.z)))
        throw SceneError(n.pos, "an unbounded " + n.keyword + " needs bounded_by, clipped_by or a bounded "
                                "CSG operand beside it (sphere, box, cylinder, cone, torus) in ris");
      DMat4 m;
      SceneQuartic q;
      static_cast<ShapeBase&>(q) = base;
      q.geom = quartic_of(n);
      if (moves(chain, identity, m))
        q.motion = chain_motion(chain);
      else
        q.set_xform(xform_of(m));
      s_.quartics.push_back(q);
      return;
    }
    case Node::Kind::Polygon: polygon(n, chain, base); return;
    default: triangles(n, chain, base); return;
  }
}

}  // namespace ris::flatten
