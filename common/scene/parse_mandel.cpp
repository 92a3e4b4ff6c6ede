// parse_mandel: mandel's own modifiers (POV-Ray 3.7's parstxtr.cpp): exterior TYPE, FACTOR and
// interior TYPE, FACTOR choose the value outside and inside the set (common/scene/patterns/mandel.cpp).
// POV-Ray 3.7.0 accepts the types 0-6 (exterior) and 0-6 (interior). `exponent 2` is the default;
// the higher exponents (POV-Ray's mandel3, mandel4, mandelx) are outside the subset.
#include "common/scene/parser_impl.hpp"

namespace ris::sdl {

void Parser::parse_mandel_modifier(patterns::ScalarPattern& s, const Token& k) {
  const SourcePos at = peek().pos;
  if (k.text == "exponent") {
    if (parse_float("mandel's exponent") != 2.0) fail(at, "mandel exponents other than 2 are outside the ris subset");
    return;
  }
  const bool exterior = k.text == "exterior";
  const int type = static_cast<int>(parse_count(exterior ? "mandel's exterior type" : "mandel's interior type", 0, 6));
  skip_comma();
  const double factor = parse_float(exterior ? "mandel's exterior factor" : "mandel's interior factor");
  (exterior ? s.exterior_type : s.interior_type) = type;
  (exterior ? s.exterior_factor : s.interior_factor) = factor;
}

}  // namespace ris::sdl
