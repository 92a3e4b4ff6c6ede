// parse_expr: expressions (manual 3.3.1.5: + - * /, unary, parentheses, functions, vectors,
// components, and inside parentheses relations, & | and ?:) and colours (3.3.1.7), with the checks
// that turn a clock-dependent value into an error where only a constant is allowed.
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "common/scene/parser_impl.hpp"

namespace ris::sdl {

namespace {
double srgb_to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
}  // namespace

// ---- expressions ------------------------------------------------------------------------------

namespace {
int member_index(const std::string& m) {
  static const std::map<std::string, int> k = {{"x", 0}, {"u", 0}, {"red", 0},    {"y", 1},        {"v", 1},
                                               {"green", 1}, {"z", 2}, {"blue", 2}, {"filter", 3},   {"f", 3},
                                               {"transmit", 4}, {"t", 4}};
  auto it = k.find(m);
  return it == k.end() ? -1 : it->second;
}
}  // namespace

ExprPtr Parser::parse_expr() {
  Depth guard(*this, peek().pos);
  // term := unary { (*|/) unary }. The operators are looked for as written (peek_raw): a directive
  // after a complete expression runs after what the expression is part of (a #declare).
  auto term = [&] {
    auto unary = [&](auto& self) -> ExprPtr {
      const Token& t = peek();
      if (t.is_punct("-") || t.is_punct("+") || t.is_punct("!")) {
        Token op = take();
        Depth inner(*this, op.pos);
        return make_unary(op.text[0], self(self), op.pos);
      }
      ExprPtr e = parse_primary(take());
      while (peek_raw().is_punct(".")) {
        Token dot = take_raw();
        Token m = take_raw();
        if (m.kind != Token::Kind::Ident)
          fail(m.pos, "expected a component name after '.' (x, y, z, red, green, blue, filter, transmit), found " +
                          describe(m));
        int k = member_index(m.text);
        if (k < 0) fail(m.pos, "unknown component '." + m.text + "'");
        e = make_member(e, k, dot.pos);
      }
      return e;
    };
    ExprPtr a = unary(unary);
    while (peek_raw().is_punct("*") || peek_raw().is_punct("/")) {
      Token op = take_raw();
      a = make_binary(op.text[0], a, unary(unary), op.pos);
    }
    return a;
  };
  ExprPtr a = term();
  while (peek_raw().is_punct("+") || peek_raw().is_punct("-")) {
    Token op = take_raw();
    a = make_binary(op.text[0], a, term(), op.pos);
  }
  return a;
}

// A primary expression starting at tok (already taken).
ExprPtr Parser::parse_primary(const Token& tok) {
  const SourcePos& pos = tok.pos;
  if (tok.kind == Token::Kind::Number) return make_constant(Value::scalar(tok.number), pos);
  if (tok.is_punct("<")) {
    Depth inner(*this, pos);
    std::vector<ExprPtr> c{parse_expr()};
    // The commas are optional, as POV-Ray's Parse_Comma makes them: <A B C> is <A, B, C>.
    while (accept_punct(",") || (c.size() < 5 && at_float_start() && !peek().is_punct("-") && !peek().is_punct("+")))
      c.push_back(parse_expr());
    if (!peek().is_punct(">")) fail_here("expected ',' or '>' in a vector, found " + describe(peek()));
    take();
    if (c.size() < 2 || c.size() > 5) fail(pos, "a vector has 2 to 5 components, not " + std::to_string(c.size()));
    return make_vector(std::move(c), pos);
  }
  if (tok.is_punct("(")) {
    ExprPtr e = parse_full_expr();
    expect_punct(")", "to close '('");
    return e;
  }
  if (tok.kind != Token::Kind::Ident) fail(pos, "expected an expression, found " + describe(tok));
  const std::string& w = tok.text;
  // In a function's body its parameters (x, y, z by default) come before the built-in names.
  if (frames_.back().kind == Frame::Kind::Function)
    if (auto it = frames_.back().locals.find(w); it != frames_.back().locals.end()) return it->second->expr;
  if (w == "x" || w == "y" || w == "z" || w == "t" || w == "u" || w == "v") {
    Value v;
    v.size = w == "u" || w == "v" ? 2 : w == "t" ? 4 : 3;
    v.v[w == "x" || w == "u" ? 0 : w == "y" || w == "v" ? 1 : w == "z" ? 2 : 3] = 1.0;
    return make_constant(v, pos);
  }
  if (w == "pi") return make_constant(Value::scalar(3.14159265358979323846), pos);
  if (w == "tau") return make_constant(Value::scalar(2 * 3.14159265358979323846), pos);
  if (w == "clock") return make_clock(pos);
  if (w == "image_width" || w == "image_height")
    return make_constant(Value::scalar(w == "image_width" ? options_.image_width : options_.image_height), pos);
  // One frame of the shutter interval [0, 1]: clock_on is true, clock_delta 1, frame 0 of 0..0.
  if (w == "clock_on") return make_constant(Value::scalar(1.0), pos);
  if (w == "clock_delta" || w == "final_clock") return make_constant(Value::scalar(1.0), pos);
  if (w == "initial_clock" || w == "frame_number" || w == "initial_frame" || w == "final_frame")
    return make_constant(Value::scalar(0.0), pos);
  if (w == "version") return make_constant(Value::scalar(version_), pos);
  if (w == "now") fail(pos, "'now' (the time of the render) would make the image depend on when it is rendered");
  if (w == "true" || w == "yes" || w == "on" || w == "false" || w == "no" || w == "off")
    return make_constant(Value::scalar(w == "true" || w == "yes" || w == "on" ? 1.0 : 0.0), pos);
  if (w == "rgb" || w == "rgbf" || w == "rgbt" || w == "rgbft" || w == "srgb" || w == "srgbf" || w == "srgbt" ||
      w == "srgbft" || w == "color" || w == "colour") {
    untake();  // parse_color reads the keyword itself (no frame boundary inside a token)
    return parse_color();
  }
  if (ExprPtr e = parse_builtin_call(tok)) return e;
  if (SymbolPtr s = lookup_ptr(w)) {
    if (s->kind == Symbol::Kind::Value) return s->expr;
    if (s->kind == Symbol::Kind::Function) return call_function(tok, *s->function);
    if (s->kind == Symbol::Kind::Array) {
      SymbolPtr* slot = element_slot(tok, s);
      if (!*slot) fail(pos, "this element of '" + w + "' has not been assigned");
      if ((*slot)->kind != Symbol::Kind::Value) fail(pos, "this element of '" + w + "' is not a number, vector or colour");
      return (*slot)->expr;
    }
    fail(pos, "'" + w + "' is not a number, vector or colour here");
  }
  if (const char* why = unsupported_reason(w)) fail(pos, why);
  if (w == "RectLight" || w == "SphereLight" || w == "PointLight") fail(pos, "'" + w + "' is an object, not a value");
  fail(pos, "undeclared identifier '" + w + "'");
}

// Built-in functions with float results: the numeric ones of expr.hpp, and those that read
// strings, identifiers or random streams. Null when tok names none of them.
ExprPtr Parser::parse_builtin_call(const Token& tok) {
  const std::string& w = tok.text;
  const SourcePos& pos = tok.pos;
  Builtin f;
  int arity;
  if (find_builtin(w, f, arity)) {
    expect_punct("(", ("after " + w).c_str());
    std::vector<ExprPtr> args{parse_full_expr()};
    while (accept_punct(",")) args.push_back(parse_full_expr());
    expect_punct(")", ("to close " + w + "(").c_str());
    int n = static_cast<int>(args.size());
    bool ok = arity >= 0 ? n == arity : arity == -1 ? n >= 2 : (n == 3 || n == 4);
    if (!ok)
      fail(pos, w + " takes " + (arity >= 0 ? std::to_string(arity) : arity == -1 ? std::string("two or more") : std::string("three or four")) +
                    " argument(s), not " + std::to_string(n));
    return make_call(f, std::move(args), pos);
  }
  auto number = [&](double v) { return make_constant(Value::scalar(v), pos); };
  if (w == "strlen" || w == "val" || w == "asc" || w == "file_exists" || w == "strcmp") {
    expect_punct("(", ("after " + w).c_str());
    std::string a = parse_string(w.c_str(), w == "file_exists");
    double r = 0;
    if (w == "strcmp") {
      expect_punct(",", "in strcmp(A, B)");
      const int c = a.compare(parse_string("strcmp"));
      r = c < 0 ? -1 : c > 0 ? 1 : 0;
    } else if (w == "strlen") {
      r = static_cast<double>(a.size());
    } else if (w == "asc") {
      r = a.empty() ? 0 : static_cast<unsigned char>(a[0]);
    } else if (w == "val") {
      r = std::strtod(a.c_str(), nullptr);
      if (!std::isfinite(r)) fail(pos, "val(\"" + a + "\") is not a finite number");
    } else {
      namespace fs = std::filesystem;
      std::error_code ec;
      fs::path here = pos.file ? fs::path(pos.file->path).parent_path() : fs::path();
      r = fs::is_regular_file(here / a, ec);
      for (const auto& dir : include_search_dirs(options_)) r = r || fs::is_regular_file(fs::path(dir) / a, ec);
    }
    expect_punct(")", ("to close " + w + "(").c_str());
    return number(r);
  }
  if (w == "defined") {
    expect_punct("(", "after defined");
    Token name = take_raw();
    if (name.kind != Token::Kind::Ident) fail(name.pos, "expected an identifier in defined( )");
    const bool d = defined(name);
    expect_punct(")", "to close defined(");
    return number(d ? 1 : 0);
  }
  if (w == "dimensions" || w == "dimension_size") {
    expect_punct("(", ("after " + w).c_str());
    Token name = expect_ident("an array");
    const Symbol* s = lookup(name.text);
    if (!s || s->kind != Symbol::Kind::Array) fail(name.pos, "'" + name.text + "' is not an array");
    double r = static_cast<double>(s->array->dims.size());
    if (w == "dimension_size") {
      expect_punct(",", "in dimension_size(A, N)");
      long d = parse_count("the dimension", 1, static_cast<long>(s->array->dims.size()));
      r = static_cast<double>(s->array->dims[static_cast<size_t>(d - 1)]);
    }
    expect_punct(")", ("to close " + w + "(").c_str());
    return number(r);
  }
  if (w == "seed") {  // seed(N): a new random stream, POV-Ray's generator
    SourcePos at = peek().pos;
    expect_punct("(", "after seed");
    double v = parse_float("seed");
    expect_punct(")", "to close seed(");
    if (rand_streams_.size() >= static_cast<size_t>(kMaxArrayItems)) fail(at, "too many random streams");
    rand_streams_.push_back(static_cast<unsigned>(static_cast<long long>(v)));
    return number(static_cast<double>(rand_streams_.size() - 1));
  }
  if (w == "rand") {  // rand(S): the next number in [0, 1] of stream S (next = next * 1812433253 + 12345)
    expect_punct("(", "after rand");
    SourcePos at = peek().pos;
    double v = parse_float("rand");
    expect_punct(")", "to close rand(");
    if (v != std::floor(v) || v < 0 || v >= static_cast<double>(rand_streams_.size()))
      fail(at, "rand needs a stream made by seed()");
    unsigned& next = rand_streams_[static_cast<size_t>(v)];
    next = next * 1812433253u + 12345u;
    return number(static_cast<double>(next) / 4294967295.0);
  }
  if (w == "min_extent" || w == "max_extent") return parse_extent(tok);
  if (w == "inside" || w == "trace" || w == "vturbulence")
    fail(pos, w + "() is outside the ris subset");
  return nullptr;
}

// Relations, logic and ?: exist only inside parentheses (manual 3.3.1.5.3), so '>' closes vectors.
ExprPtr Parser::parse_full_expr() {
  Depth guard(*this, peek().pos);
  auto relation = [&] {
    ExprPtr a = parse_expr();
    static const std::map<std::string, char> kOps = {{"<", '<'}, {">", '>'}, {"<=", 'L'},
                                                      {">=", 'G'}, {"=", '='}, {"!=", 'N'}};
    if (peek_raw().kind == Token::Kind::Punct) {
      auto it = kOps.find(peek_raw().text);
      if (it != kOps.end()) {
        Token op = take_raw();
        a = make_binary(it->second, a, parse_expr(), op.pos);
      }
    }
    return a;
  };
  ExprPtr a = relation();
  while (peek_raw().is_punct("&") || peek_raw().is_punct("|")) {
    Token op = take_raw();
    a = make_binary(op.text[0], a, relation(), op.pos);
  }
  if (peek_raw().is_punct("?")) {
    Token q = take_raw();
    ExprPtr yes = parse_full_expr();
    expect_punct(":", "in '? :'");
    ExprPtr no = parse_full_expr();
    a = make_select(a, yes, no, q.pos);
  }
  return a;
}

// color := [color|colour] ( rgb|rgbf|rgbt|rgbft|srgb|srgbf|srgbt|srgbft expr | expr )
//          { red|green|blue|filter|transmit f }
// A bare float fills all five channels (manual 3.3.1.7.6: `color 0.4` also sets filter and transmit).
ExprPtr Parser::parse_color() {
  Depth guard(*this, peek().pos);
  SourcePos pos = peek().pos;
  bool keyword = accept_ident("color") || accept_ident("colour");
  Color5 c{};
  const Token& t = peek();
  auto is_channel = [](const Token& k) {
    return k.is_ident("red") || k.is_ident("green") || k.is_ident("blue") || k.is_ident("filter") ||
           k.is_ident("transmit");
  };
  static const std::map<std::string, int> kKinds = {{"rgb", 3},  {"rgbf", 4},  {"rgbt", 4},  {"rgbft", 5},
                                                    {"srgb", 3}, {"srgbf", 4}, {"srgbt", 4}, {"srgbft", 5}};
  if (t.kind == Token::Kind::Ident && kKinds.count(t.text)) {
    std::string kind = take().text;
    const int n = kKinds.at(kind);
    const bool srgb = kind[0] == 's';
    const char last = kind.back();
    ExprPtr e = parse_expr();
    Value v = eval_static(e, "a colour");
    if (v.is_float()) v = v.promoted(n);
    for (int i = 0; i < 3; ++i) c[i] = srgb ? srgb_to_linear(v[i]) : v[i];
    if (n == 4 && last == 'f') c[3] = v[3];
    if (n == 4 && last == 't') c[4] = v[3];
    if (n == 5) c[3] = v[3], c[4] = v[4];
  } else if (!(keyword && is_channel(t))) {
    Value v = eval_static(parse_expr(), "a colour").promoted(5);
    for (int i = 0; i < 5; ++i) c[i] = v[i];
  }
  // The channels after a colour are looked for as written, like an expression's operators.
  while (is_channel(peek_raw())) {
    std::string ch = take_raw().text;
    double v = parse_float("a colour channel");
    c[ch == "red" ? 0 : ch == "green" ? 1 : ch == "blue" ? 2 : ch == "filter" ? 3 : 4] = v;
  }
  Value v;
  v.size = 5;
  for (int i = 0; i < 5; ++i) v.v[i] = c[i];
  return make_constant(v, pos);
}

Value Parser::eval_static(const ExprPtr& e, const char* what) {
  Value v0 = evaluate(*e, 0.0);
  if (e->uses_clock)
    for (double t : shutter_probe_times())
      if (!(evaluate(*e, t) == v0))
        fail(e->pos, std::string(what) + " changes with clock; only transforms, sphere centres and radii, and the "
                                          "camera may move over the shutter");
  return v0;
}

namespace {
// What a value's text is in a message: "1e+39", "-0.5".
std::string value_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}
}  // namespace

// Every float item ends up in the scene model as a float (narrow.hpp): beyond float's range is an
// error here, at the value, rather than an inf later.
double Parser::parse_float(const char* what) {
  SourcePos pos = peek().pos;
  Value v = eval_static(parse_expr(), what);
  if (!v.is_float()) fail(pos, std::string(what) + " must be a float, not a " + std::to_string(v.size) + "-vector");
  if (!(std::abs(v[0]) <= static_cast<double>(FLT_MAX)))
    fail(pos, std::string(what) + " is " + value_text(v[0]) + ", beyond the float range of the renderer (|x| <= 3.4e38)");
  return v[0];
}

double Parser::parse_non_negative(const char* what) {
  SourcePos pos = peek().pos;
  double v = parse_float(what);
  if (v < 0.0) fail(pos, std::string(what) + " must not be negative, not " + value_text(v));
  return v;
}

DVec3 Parser::parse_vec3(const char* what) {
  DVec3 plain;
  if (take_plain_vector3(&plain)) return plain;  // a mesh's vertices and indices, mostly
  SourcePos pos = peek().pos;
  Value v = eval_static(parse_expr(), what);
  if (v.size > 3) fail(pos, std::string(what) + " must be a 3-vector, not a " + std::to_string(v.size) + "-vector");
  v = v.promoted(3);
  return {v[0], v[1], v[2]};
}

// Colours are radiance, albedo, reflectance or transmittance: negative channels have no physical
// meaning (and would make light selection by power and the estimators' weights negative), so they
// are refused, although POV-Ray accepts them (a "negative light" darkens); DESIGN.md, Scenes.
Color5 Parser::parse_color_value(const char* what) {
  SourcePos pos = peek().pos;
  Value v = eval_static(parse_color(), what);
  static const char* const kChannel[] = {"red", "green", "blue", "filter", "transmit"};
  for (int i = 0; i < 5; ++i) {
    if (!(std::abs(v[i]) <= static_cast<double>(FLT_MAX)))
      fail(pos, std::string(what) + ": " + kChannel[i] + " is " + value_text(v[i]) +
                    ", beyond the float range of the renderer (|x| <= 3.4e38)");
    if (v[i] < 0.0)
      fail(pos, std::string(what) + ": " + kChannel[i] + " is " + value_text(v[i]) +
                    "; negative colours are refused (no physical meaning; POV-Ray accepts them)");
  }
  return {v[0], v[1], v[2], v[3], v[4]};
}

Color5 Parser::parse_ignored_color(const char* what) {
  Value v = eval_static(parse_color(), what);
  return {v[0], v[1], v[2], v[3], v[4]};
}

long Parser::parse_count(const char* what, long min, long max) {
  SourcePos pos = peek().pos;
  double v = parse_float(what);
  if (v != std::floor(v) || v < static_cast<double>(min) || v > static_cast<double>(max))
    fail(pos, std::string(what) + " must be a whole number in [" + std::to_string(min) + ", " + std::to_string(max) +
                  "], not " + std::to_string(v));
  return static_cast<long>(v);
}

bool Parser::parse_optional_bool() { return at_float_start() ? parse_float("a boolean") != 0.0 : true; }

bool Parser::at_float_start() {
  const Token& t = peek();
  if (t.kind == Token::Kind::Number) return true;
  if (t.kind == Token::Kind::Punct) return t.text == "(" || t.text == "-" || t.text == "+" || t.text == "!";
  if (t.kind != Token::Kind::Ident) return false;
  const std::string& w = t.text;
  if (const Symbol* s = lookup(w))
    return s->kind == Symbol::Kind::Value || s->kind == Symbol::Kind::Function || s->kind == Symbol::Kind::Array;
  static const std::set<std::string> k = {"on", "off", "true", "false", "yes", "no", "pi", "tau", "clock",
                                          "version", "image_width", "image_height", "clock_delta", "clock_on",
                                          "strlen", "strcmp", "val", "asc", "file_exists", "defined",
                                          "dimensions", "dimension_size", "seed", "rand"};
  Builtin f;
  int n;
  return k.count(w) > 0 || find_builtin(w, f, n);
}

}  // namespace ris::sdl
