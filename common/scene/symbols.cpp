// symbols: identifiers and what they hold, with POV-Ray 3.7's scoping: #local declares in the
// innermost file or macro, #declare changes the identifier where it is visible (a macro's local, a
// parameter, the caller's identifier passed to it) or else declares a global; arrays, macro calls
// (the body replayed with its parameters bound, an identifier passed by reference as in POV-Ray)
// and user functions (the body parsed with its parameters bound).
#include <algorithm>
#include <cmath>

#include "common/scene/parser_impl.hpp"

namespace ris::sdl {

namespace {
double need_float_value(const Expr& e, const char* what) {
  Value v = evaluate(e, 0.0);
  if (!v.is_float()) throw SceneError(e.pos, std::string(what) + " must be a float");
  return v[0];
}
}  // namespace

SymbolPtr Parser::lookup_ptr(const std::string& name) const {
  for (auto f = frames_.rbegin(); f != frames_.rend(); ++f) {
    auto it = f->locals.find(name);
    if (it != f->locals.end()) return it->second;
  }
  auto it = globals_.find(name);
  return it == globals_.end() ? nullptr : it->second;
}

const Symbol* Parser::lookup(const std::string& name) const { return lookup_ptr(name).get(); }

void Parser::declare(const std::string& name, Symbol s, bool local, const SourcePos& pos) {
  if (is_reserved(name)) fail(pos, "'" + name + "' is a reserved word and cannot be declared");
  checked_.reset();
  // #local in the main file is the same as #declare (POV-Ray 3.3.2.2.2).
  if (local && frames_.size() > 1) {
    SymbolPtr& slot = frames_.back().locals[name];
    if (slot) *slot = std::move(s);
    else slot = std::make_shared<Symbol>(std::move(s));
    return;
  }
  if (SymbolPtr existing = lookup_ptr(name)) {
    *existing = std::move(s);
    return;
  }
  globals_[name] = std::make_shared<Symbol>(std::move(s));
}

SymbolPtr* Parser::element_slot(const Token& name, const SymbolPtr& array) {
  ArrayData& a = *array->array;
  size_t index = 0;
  for (size_t d = 0; d < a.dims.size(); ++d) {
    expect_punct("[", ("for the " + std::to_string(a.dims.size()) + " subscripts of '" + name.text + "'").c_str());
    SourcePos pos = peek().pos;
    double v = parse_float("an array subscript");
    if (v != std::floor(v) || v < 0 || v >= static_cast<double>(a.dims[d]))
      fail(pos, "subscript " + std::to_string(v) + " of '" + name.text + "' is outside [0, " +
                    std::to_string(a.dims[d]) + ")");
    expect_punct("]", "after the subscript");
    index = index * static_cast<size_t>(a.dims[d]) + static_cast<size_t>(v);
  }
  if (peek_raw().is_punct("[")) fail(peek_raw().pos, "'" + name.text + "' has only " + std::to_string(a.dims.size()) + " dimension(s)");
  return &a.items[index];
}

const Symbol* Parser::take_symbol_if(const std::function<bool(const Symbol&)>& wanted) {
  const Token& t = peek();
  if (t.kind != Token::Kind::Ident) return nullptr;
  SymbolPtr s = lookup_ptr(t.text);
  if (!s) return nullptr;
  if (s->kind != Symbol::Kind::Array || !peek2().is_punct("[")) {
    if (!wanted(*s)) return nullptr;
    const Token used = take();
    if (!s->deprecated.empty()) warn_once("deprecated " + used.text, used.pos, "'" + used.text + "': " + s->deprecated);
    return s.get();
  }
  // An array element: read its subscripts, and put them back when it is not wanted here.
  const size_t depth = frames_.size(), at = frames_.back().i, pinned = frames_.back().pinned;
  frames_.back().pinned = std::min(pinned, at);
  Token name = take();
  SymbolPtr* slot = element_slot(name, s);
  if (!*slot) fail(name.pos, "this element of '" + name.text + "' has not been assigned");
  if (frames_.size() >= depth) frames_[depth - 1].pinned = pinned;
  if (wanted(**slot)) return slot->get();
  if (frames_.size() != depth) fail(name.pos, "an array subscript ends outside the file or macro it starts in");
  frames_.back().i = at;
  checked_.reset();
  return nullptr;
}

bool Parser::defined(const Token& name) {
  SymbolPtr s = lookup_ptr(name.text);
  if (!peek_raw().is_punct("[")) return s != nullptr;
  if (!s || s->kind != Symbol::Kind::Array) fail(name.pos, "'" + name.text + "' is not an array");
  return *element_slot(name, s) != nullptr;
}

// array[N1][N2]... [ { items } ]
Symbol Parser::parse_array_declare(const Token& kw) {
  Symbol s;
  s.kind = Symbol::Kind::Array;
  s.array = std::make_shared<ArrayData>();
  long total = 1;
  // Raw: a directive right after `array[N]` (no ';' follows an array) runs after the declaration.
  while (peek_raw().is_punct("[")) {
    take();
    long n = parse_count("an array size", 1, kMaxArrayItems);
    expect_punct("]", "after the array size");
    total *= n;
    if (total > kMaxArrayItems) fail(kw.pos, "the array has more than 2^24 elements");
    s.array->dims.push_back(n);
  }
  if (s.array->dims.empty()) fail(kw.pos, "expected [size] after array");
  s.array->items.resize(static_cast<size_t>(total));
  if (peek_raw().is_punct("{")) parse_array_init(*s.array, 0, 0, kw.pos);
  return s;
}

void Parser::parse_array_init(ArrayData& a, size_t dim, size_t base, const SourcePos& pos) {
  Depth guard(*this, pos);
  expect_punct("{", "to open the array's items");
  size_t stride = 1;
  for (size_t d = dim + 1; d < a.dims.size(); ++d) stride *= static_cast<size_t>(a.dims[d]);
  for (long k = 0; k < a.dims[dim]; ++k) {
    if (k > 0) expect_punct(",", "between the array's items");
    if (peek().is_punct("}"))
      fail_here("the array needs " + std::to_string(a.dims[dim]) + " items here, " + std::to_string(k) + " given");
    const size_t at = base + static_cast<size_t>(k) * stride;
    if (dim + 1 < a.dims.size()) parse_array_init(a, dim + 1, at, pos);
    else a.items[at] = std::make_shared<Symbol>(parse_declare_rhs());
  }
  accept_punct(",");
  expect_punct("}", ("after the " + std::to_string(a.dims[dim]) + " items of the array").c_str());
}

// Name(Arg, ...): the arguments are read in the caller's scope, then the body runs in a frame of its
// own whose locals are the parameters.
void Parser::invoke_macro(const Token& name, const MacroDef& def) {
  const std::shared_ptr<const MacroDef> keep = lookup(name.text)->macro;  // the definition outlives the call
  expect_punct("(", ("after the macro " + def.name).c_str());
  std::map<std::string, SymbolPtr> params;
  for (size_t k = 0; k < def.params.size(); ++k) {
    if (k > 0 && !accept_punct(",")) {
      if (!peek().is_punct(")")) fail_here("expected ',' or ')' in the call of macro " + def.name + ", found " + describe(peek()));
    }
    const Token& t = peek();
    const bool empty = t.is_punct(",") || t.is_punct(")");
    const bool unset = t.kind == Token::Kind::Ident && !lookup(t.text) && !is_reserved(t.text) &&
                       (peek2().is_punct(",") || peek2().is_punct(")"));
    if (empty || unset) {
      if (!def.optional[k])
        fail(t.pos, "macro " + def.name + ": parameter " + def.params[k] + " is not optional and has no value");
      if (!empty) take();
      continue;
    }
    // An identifier alone is passed by reference: #declare on the parameter changes it (POV-Ray).
    if (t.kind == Token::Kind::Ident && (peek2().is_punct(",") || peek2().is_punct(")"))) {
      SymbolPtr s = lookup_ptr(t.text);
      if (s && s->kind != Symbol::Kind::Macro) {
        take();
        params[def.params[k]] = s;
        continue;
      }
    }
    params[def.params[k]] = std::make_shared<Symbol>(parse_declare_rhs());
  }
  if (!peek().is_punct(")"))
    fail_here("macro " + def.name + " takes " + std::to_string(def.params.size()) + " parameter(s); expected ')', found " +
              describe(peek()));
  take();
  replay(Frame::Kind::Macro, keep->body, std::move(params), keep->name, name.pos);
}

TokenRange record(Frame& f, size_t begin, size_t end) {
  TokenRange r;
  r.file = f.file;
  if (f.kind != Frame::Kind::File) {
    r.tokens = f.tokens;
    r.begin = begin;
    r.end = end;
    return r;
  }
  auto list = std::make_shared<std::vector<Token>>();
  list->reserve(end - begin);
  for (size_t k = begin; k < end; ++k) list->push_back(f.at(k));
  r.tokens = std::move(list);
  r.end = r.tokens->size();
  return r;
}

void Parser::replay(Frame::Kind kind, const TokenRange& range, std::map<std::string, SymbolPtr> locals,
                    const std::string& name, const SourcePos& pos) {
  Frame f;
  f.kind = kind;
  f.tokens = range.tokens;
  f.file = range.file;
  f.i = range.begin;
  f.end = range.end;
  f.locals = std::move(locals);
  f.name = name;
  push_frame(std::move(f), pos);
}

std::vector<std::pair<std::string, bool>> Parser::parse_parameter_names(const char* of, bool optional_allowed) {
  std::vector<std::pair<std::string, bool>> names;
  for (;;) {
    Token p = take_raw();
    if (p.is_punct(")")) return names;
    if (!names.empty()) {
      if (!p.is_punct(",")) fail(p.pos, std::string("expected ',' or ')' in the ") + of + "'s parameters, found " + describe(p));
      p = take_raw();
    }
    bool optional = false;
    if (optional_allowed && p.is_ident("optional")) {
      optional = true;
      p = take_raw();
    }
    if (p.kind != Token::Kind::Ident) fail(p.pos, "expected a parameter name, found " + describe(p));
    names.emplace_back(p.text, optional);
  }
}

// function [(P1, P2 ...)] { body }: the body's tokens are kept; a call parses them with the
// parameters bound.
Symbol Parser::parse_function_declare(const Token& kw) {
  auto f = std::make_shared<FunctionDef>();
  f->pos = kw.pos;
  if (accept_punct("(")) {
    for (const auto& [param, optional] : parse_parameter_names("function", false)) f->params.push_back(param);
  } else {
    f->params = {"x", "y", "z"};
  }
  expect_punct("{", "to open the function's body");
  Frame& fr = frames_.back();
  const size_t begin = fr.i, pinned = fr.pinned;
  fr.pinned = std::min(pinned, begin);
  const Token& first = peek_raw();
  if (first.is_ident("transform")) {  // a vector function: the point (x, y, z) transformed
    take();
    f->transform = std::make_shared<Transforms>(parse_transform_block());
    expect_punct("}", "to close the function's body");
    fr.pinned = pinned;
    Symbol s;
    s.kind = Symbol::Kind::Function;
    s.function = f;
    return s;
  }
  if (first.is_ident("internal")) f->unsupported = "an internal function of POV-Ray";
  else if (first.is_ident("pattern") || first.is_ident("pigment") || first.is_ident("spline"))
    f->unsupported = "a function of a " + first.text;
  int level = 1;
  const size_t body_first = fr.i;
  for (; fr.before_end(fr.i); ++fr.i) {
    const Token& t = fr.at(fr.i);
    if (t.is_punct("{")) ++level;
    if (t.is_punct("}") && --level == 0) break;
  }
  count_steps(fr, body_first, fr.i);
  if (level != 0) fail(kw.pos, "the function's body has no closing '}' in this file");
  f->body = record(fr, begin, fr.i);
  fr.pinned = pinned;
  ++fr.i;
  checked_.reset();
  Symbol s;
  s.kind = Symbol::Kind::Function;
  s.function = f;
  return s;
}

ExprPtr Parser::call_function(const Token& name, const FunctionDef& def) {
  const std::shared_ptr<const FunctionDef> keep = lookup(name.text)->function;
  expect_punct("(", ("after the function " + name.text).c_str());
  std::map<std::string, SymbolPtr> params;
  for (size_t k = 0; k < def.params.size(); ++k) {
    if (k > 0) expect_punct(",", ("between the arguments of " + name.text).c_str());
    Symbol s;
    s.expr = parse_full_expr();
    params[def.params[k]] = std::make_shared<Symbol>(std::move(s));
  }
  if (!peek().is_punct(")"))
    fail_here(name.text + " takes " + std::to_string(def.params.size()) + " argument(s); expected ')', found " +
              describe(peek()));
  take();
  if (!keep->unsupported.empty())
    fail(name.pos, "'" + name.text + "' is " + keep->unsupported + ", which ris does not evaluate");
  if (keep->transform) {
    DVec3 p;
    for (int k = 0; k < 3; ++k) p[k] = need_float_value(*params[def.params[k]]->expr, "a transform function's argument");
    const DVec3 q = DVec3(compose(*keep->transform, 0.0) * glm::dvec4(p, 1.0));
    Value v;
    v.size = 3;
    for (int k = 0; k < 3; ++k) v.v[k] = q[k];
    return make_constant(v, name.pos);
  }
  const size_t depth = frames_.size();
  replay(Frame::Kind::Function, keep->body, std::move(params), name.text, name.pos);
  ExprPtr e = parse_full_expr();
  if (peek_raw().kind != Token::Kind::End) fail(peek_raw().pos, "unexpected " + describe(peek_raw()) + " in the body of " + name.text);
  frames_.resize(depth);
  checked_.reset();
  return e;
}

}  // namespace ris::sdl
