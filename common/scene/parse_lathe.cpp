// parse_lathe: lathe { [linear_spline|quadratic_spline|cubic_spline|bezier_spline] N, <P1>, ...,
// <PN> [sturm] } (POV-Ray 3.7 reference 3.4.2.1.6; docs/povray-shapes.md § 2). The points are
// read as POV-Ray 3.7's Parse_Lathe reads them (x the radius, y the height; a point other than the
// first and the last with x < 0 is its error "Incorrect point in lathe") and made into the curve
// of common/shapes/lathe.hpp at once, so too few points are refused at the keyword.
#include <stdexcept>

#include "common/scene/parser_impl.hpp"
#include "common/shapes/lathe.hpp"

namespace ris::sdl {

void Parser::parse_lathe_body(Node& n) {
  n.kind = Node::Kind::Lathe;
  const SourcePos at = n.pos;
  SplineKind spline = SplineKind::Linear;
  for (;;) {
    if (accept_ident("linear_spline")) spline = SplineKind::Linear;
    else if (accept_ident("quadratic_spline")) spline = SplineKind::Quadratic;
    else if (accept_ident("cubic_spline")) spline = SplineKind::Cubic;
    else if (accept_ident("bezier_spline")) spline = SplineKind::Bezier;
    else break;
  }
  const long count = parse_count("the number of lathe points", 1, kMaxItems);
  std::vector<glm::dvec2> points;
  for (long k = 0; k < count; ++k) {
    skip_comma();
    if (peek().is_punct("}"))
      fail_here("lathe: " + std::to_string(count) + " points announced, " + std::to_string(k) + " given");
    const SourcePos pos = peek().pos;
    Value v = eval_static(parse_expr(), "a lathe point");
    if (v.size > 2) fail(pos, "a lathe point is a 2-vector <radius, height>, not a " + std::to_string(v.size) + "-vector");
    v = v.promoted(2);
    if (k > 0 && k + 1 < count && v[0] < 0.0)
      fail(pos, "a lathe point other than the first and the last has a negative radius (POV-Ray: \"Incorrect point in lathe\")");
    points.emplace_back(v[0], v[1]);
  }
  skip_comma();
  auto lathe = std::make_shared<Lathe>();
  try {
    lathe->curve = std::make_shared<LatheCurve>(lathe_curve(spline, points));
  } catch (const std::invalid_argument& e) {
    fail(at, e.what());
  }
  n.lathe = lathe;
}

}  // namespace ris::sdl
