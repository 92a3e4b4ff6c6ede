// parse_transform: translate, rotate, scale, matrix and transform { ... } (POV-Ray 3.7's
// transformations; grammar in docs/povray-semantics.md § 8).
#include <algorithm>
#include <cmath>

#include "common/scene/parser_impl.hpp"

namespace ris::sdl {

bool Parser::parse_transform(Transforms& ops) {
  const Token& t = peek();
  TransformOp op;
  if (t.is_ident("translate")) op.kind = TransformOp::Kind::Translate;
  else if (t.is_ident("rotate")) op.kind = TransformOp::Kind::Rotate;
  else if (t.is_ident("scale")) op.kind = TransformOp::Kind::Scale;
  else if (t.is_ident("matrix")) op.kind = TransformOp::Kind::Matrix;
  else if (t.is_ident("transform")) {
    op.pos = take().pos;
    op.kind = TransformOp::Kind::Block;
    if (peek().is_punct("{")) {
      op.block = std::make_shared<Transforms>(parse_transform_block());
    } else if (const Symbol* s = take_symbol_of(Symbol::Kind::Transform)) {
      op.block = s->transform;
    } else {
      fail_here("expected a declared transform or '{' after transform, found " + describe(peek()));
    }
    ops.push_back(std::move(op));
    return true;
  } else {
    return false;
  }
  op.pos = take().pos;
  if (op.kind == TransformOp::Kind::Matrix) {
    expect_punct("<", "after matrix");
    for (int k = 0; k < 12; ++k) {
      if (k > 0) expect_punct(",", "between the 12 matrix entries");
      op.args.push_back(parse_expr());
    }
    expect_punct(">", "after the 12 matrix entries");
  } else {
    op.args.push_back(parse_expr());
  }
  transform_matrix(op, 0.0);  // reports bad arguments (scale 0, a 5-vector) where they are written
  ops.push_back(std::move(op));
  return true;
}

// transform { [IDENT] { translate | rotate | scale | matrix | transform | IDENT } [inverse] }
Transforms Parser::parse_transform_block() {
  Depth guard(*this, peek().pos);
  expect_punct("{", "after transform");
  Transforms ops;
  bool inverse = false;
  for (;;) {
    if (accept_punct("}")) break;
    if (accept_ident("inverse")) {
      inverse = true;
      continue;
    }
    if (parse_transform(ops)) continue;
    if (const Symbol* s = take_symbol_of(Symbol::Kind::Transform)) {
      TransformOp op;
      op.kind = TransformOp::Kind::Block;
      op.block = s->transform;
      ops.push_back(std::move(op));
      continue;
    }
    fail_here("expected translate, rotate, scale, matrix, a declared transform or inverse in transform { }, found " +
              describe(peek()));
  }
  if (!inverse) return ops;
  TransformOp op;
  op.kind = TransformOp::Kind::Block;
  op.block = std::make_shared<Transforms>(std::move(ops));
  op.inverse = true;
  transform_matrix(op, 0.0);
  return {op};
}

}  // namespace ris::sdl
