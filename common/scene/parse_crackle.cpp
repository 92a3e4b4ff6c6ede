// parse_crackle: crackle's own modifiers (POV-Ray 3.7's parstxtr.cpp): form <f1, f2, f3> (the
// weights of the three nearest distances), metric M (read as a vector, its x used, as POV-Ray does
// for old scenes), offset O and solid (common/scene/patterns/crackle.cpp).
#include "common/scene/parser_impl.hpp"

namespace ris::sdl {

void Parser::parse_crackle_modifier(patterns::ScalarPattern& s, const Token& k) {
  if (k.text == "form") {
    s.crackle_form = parse_vec3("crackle's form");
  } else if (k.text == "metric") {
    const SourcePos at = peek().pos;
    s.crackle_metric = parse_vec3("crackle's metric").x;
    if (!(s.crackle_metric > 0.0)) fail(at, "crackle's metric must be positive");
  } else if (k.text == "offset") {
    s.crackle_offset = parse_float("crackle's offset");
  } else {
    s.crackle_solid = true;
  }
}

}  // namespace ris::sdl
