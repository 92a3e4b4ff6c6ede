// parse_quartic: quartic { <a0, ..., a34> [sturm] } and quadric { <A, B, C>, <D, E, F>, <G, H, I>,
// J } (POV-Ray 3.7 reference 3.4.2.1.9 and 3.4.2.3.3), both read as the 35 coefficients of
// common/shapes/quartic.hpp in POV-Ray's order. A quartic is unbounded in POV-Ray (its bounding
// box is infinite); its bounded_by object, which POV-Ray only tests a ray against first, becomes a
// clip in ris (parse_objects.cpp): the same image wherever the bound holds what is visible, as
// POV-Ray asks of it.
#include "common/scene/parser_impl.hpp"
#include "common/shapes/quartic.hpp"

namespace ris::sdl {

void Parser::parse_quartic_body(Node& n, const std::string& keyword) {
  n.kind = Node::Kind::Quartic;
  if (keyword == "quadric") {
    const DVec3 abc = parse_vec3("the quadric's x^2, y^2, z^2 coefficients");
    skip_comma();
    const DVec3 def = parse_vec3("the quadric's xy, xz, yz coefficients");
    skip_comma();
    const DVec3 ghi = parse_vec3("the quadric's x, y, z coefficients");
    skip_comma();
    const double j = parse_float("the quadric's constant");
    const QuarticCoefficients c = quadric_coefficients(abc, def, ghi, j);
    n.coefficients.assign(c.begin(), c.end());
    return;
  }
  const SourcePos at = peek().pos;
  expect_punct("<", "to open the quartic's 35 coefficients");
  for (int i = 0; i < kQuarticTerms; ++i) {
    if (i > 0) skip_comma();
    if (peek().is_punct(">")) fail(at, "a quartic has 35 coefficients, not " + std::to_string(i));
    n.coefficients.push_back(parse_float("a quartic coefficient"));
  }
  skip_comma();
  if (!peek().is_punct(">")) fail(at, "a quartic has 35 coefficients, not more");
  take();
}

}  // namespace ris::sdl
