// parse_torus: torus { major, minor [sturm] } (POV-Ray 3.7 reference 3.4.2.1.13): the tube of
// radius minor about the circle of radius major in the xz plane, centred at the origin. `sturm`
// (POV-Ray's choice of root solver) is read with the other object modifiers; ris has one solver.
#include "common/scene/parser_impl.hpp"

namespace ris::sdl {

void Parser::parse_torus_body(Node& n) {
  n.kind = Node::Kind::Torus;
  const SourcePos major_at = peek().pos;
  n.a = parse_float("the torus major radius");
  skip_comma();
  const SourcePos minor_at = peek().pos;
  n.b = parse_float("the torus minor radius");
  if (!(n.b > 0.0)) fail(minor_at, "the torus minor radius must be positive");
  if (!(n.a >= 0.0)) fail(major_at, "the torus major radius must not be negative");
}

}  // namespace ris::sdl
