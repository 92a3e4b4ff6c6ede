// parse_prism: prism { [linear_sweep|conic_sweep] [linear_spline|quadratic_spline|cubic_spline|
// bezier_spline] H1, H2, N, <P1>, ..., <PN> [open] [sturm] } (POV-Ray 3.7 reference 3.4.2.1.11;
// docs/povray-shapes.md § 1). The heights are sorted; the points are read as POV-Ray's
// Parse_Prism reads them and made into the curve of common/shapes/prism.hpp at once, so a prism
// whose points do not close is refused at its keyword (POV-Ray closes an open linear prism with
// its first point, with a warning, as ris does; it leaves out any other open prism with a
// warning, which ris refuses rather than render the scene without it).
#include <stdexcept>

#include "common/scene/parser_impl.hpp"
#include "common/shapes/prism.hpp"

namespace ris::sdl {

void Parser::parse_prism_body(Node& n) {
  n.kind = Node::Kind::Prism;
  const SourcePos at = n.pos;
  SplineKind spline = SplineKind::Linear;
  bool conic = false;
  for (;;) {
    if (accept_ident("linear_sweep")) conic = false;
    else if (accept_ident("conic_sweep")) conic = true;
    else if (accept_ident("linear_spline")) spline = SplineKind::Linear;
    else if (accept_ident("quadratic_spline")) spline = SplineKind::Quadratic;
    else if (accept_ident("cubic_spline")) spline = SplineKind::Cubic;
    else if (accept_ident("bezier_spline")) spline = SplineKind::Bezier;
    else break;
  }
  double h1 = parse_float("the prism's first height");
  skip_comma();
  double h2 = parse_float("the prism's second height");
  skip_comma();
  if (h1 > h2) std::swap(h1, h2);
  if (!(h1 < h2)) fail(at, "a prism of zero height (its two heights are equal)");
  const long count = parse_count("the number of prism points", 1, kMaxItems);
  std::vector<glm::dvec2> points;
  for (long k = 0; k < count; ++k) {
    skip_comma();
    if (peek().is_punct("}"))
      fail_here("prism: " + std::to_string(count) + " points announced, " + std::to_string(k) + " given");
    const SourcePos pos = peek().pos;
    Value v = eval_static(parse_expr(), "a prism point");
    if (v.size > 2) fail(pos, "a prism point is a 2-vector <x, z>, not a " + std::to_string(v.size) + "-vector");
    v = v.promoted(2);
    points.emplace_back(v[0], v[1]);
  }
  skip_comma();
  if (accept_ident("open")) n.open = true;
  auto prism = std::make_shared<Prism>();
  try {
    prism->curve = std::make_shared<PrismCurve>(prism_curve(spline, points));
  } catch (const std::invalid_argument& e) {
    fail(at, e.what());
  }
  if (prism->curve->closing_point_added)
    warn(at, "a linear prism that is not closed: closed with its first point, as POV-Ray does");
  prism->height1 = h1;
  prism->height2 = h2;
  prism->conic = conic;
  n.prism = prism;
}

}  // namespace ris::sdl
