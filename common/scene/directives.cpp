// directives: POV-Ray 3.7's language directives, run by the token layer (Parser::peek) wherever they
// are written, as POV-Ray's tokenizer runs them: #version #declare #local #include #default #undef,
// #if #ifdef #ifndef #elseif #else #end, #while, #for, #switch #case #range #break, #macro, #debug
// #warning #error, and #fopen #write #fclose (written output is dropped).
//
// Conditionals and loops keep a stack of open blocks per frame (Cond): a false branch is skipped
// token by token up to the #else/#elseif/#end at its own nesting, a loop returns to its condition at
// its #end. Every token read or skipped again (a loop's later rounds, a macro's or function's
// recorded body) counts against the step budget (kMaxSteps), so a loop that never ends stops with an
// error at the loop; a file's tokens read once are bounded by its size (--max-scene-size).
#include <algorithm>
#include <cmath>

#include "common/scene/parser_impl.hpp"

namespace ris::sdl {

namespace {
// POV-Ray's EPSILON for #if and #case: a condition is true when |x| > 1e-10.
constexpr double kCondEpsilon = 1e-10;

bool opens_block(const std::string& w) {
  return w == "if" || w == "ifdef" || w == "ifndef" || w == "while" || w == "for" || w == "switch" || w == "macro";
}

const char* cond_name(const Cond& c) {
  switch (c.kind) {
    case Cond::Kind::If: return "#if";
    case Cond::Kind::Else: return "#else";
    case Cond::Kind::While: return "#while";
    case Cond::Kind::For: return "#for";
    case Cond::Kind::Switch: return "#switch";
    case Cond::Kind::Macro: return "#macro";
  }
  return "#if";
}
}  // namespace

void Parser::frame_done(const Frame& f) {
  if (f.conds.empty()) return;
  const Cond& c = f.conds.back();
  fail(c.pos, std::string(cond_name(c)) + " has no #end before the end of the " +
                  (f.kind == Frame::Kind::Macro ? "macro " + f.name : std::string("file")));
}

void Parser::skip_to(std::initializer_list<const char*> stops, const Cond& from) {
  Frame& f = frames_.back();
  int depth = 0;
  const size_t first = f.i;
  for (; f.before_end(f.i); ++f.i) {
    const Token& t = f.at(f.i);
    if (t.kind != Token::Kind::Directive) continue;
    if (depth == 0)
      for (const char* s : stops)
        if (t.text == s) {
          count_steps(f, first, f.i);
          checked_.reset();
          return;
        }
    if (opens_block(t.text)) ++depth;
    else if (t.text == "end") --depth;
  }
  count_steps(f, first, f.i);
  fail(from.pos, std::string(cond_name(from)) + " has no #end before the end of the " +
                     (f.kind == Frame::Kind::Macro ? "macro " + f.name : std::string("file")));
}

// ( F ) of a directive. A condition that depends on clock is decided at clock = 0 (the first
// instant of the shutter, and POV-Ray's clock for a still image) for the whole render, with a warning.
double Parser::parse_paren_float(const char* what) {
  expect_punct("(", (std::string("after ") + what).c_str());
  SourcePos pos = peek().pos;
  ExprPtr e = parse_full_expr();
  if (e->uses_clock)
    warn_once("directive clock", pos, std::string(what) + " depends on clock: it is decided at clock = 0 for the "
                                                          "whole shutter");
  Value v = evaluate(*e, 0.0);
  if (!v.is_float()) fail(pos, std::string(what) + " needs a float, not a " + std::to_string(v.size) + "-vector");
  expect_punct(")", (std::string("to close ") + what + " (").c_str());
  return v[0];
}

bool Parser::parse_condition(const char* what) { return std::abs(parse_paren_float(what)) > kCondEpsilon; }

void Parser::directive(const Token& d) {
  const std::string& w = d.text;
  if (w == "version") {
    SourcePos pos = peek().pos;
    double v = parse_float("#version");
    if (!(v >= 1.0 && v <= 3.8)) fail(pos, "#version " + std::to_string(v) + " is not a POV-Ray version");
    version_ = v;
    if (frames_.size() == 1) {
      version_seen_ = true;
      if (v < 3.7) warn(d.pos, "#version below 3.7: POV-Ray switches to legacy gamma; ris reads it as 3.7");
    }
    if (peek_raw().is_punct(";")) take_raw();
  } else if (w == "declare" || w == "local") {
    parse_declare(d);
  } else if (w == "include") {
    SourcePos pos = peek().pos;
    include_file(parse_string("the #include file name", true), pos);
  } else if (w == "default") {
    expect_punct("{", "after #default");
    for (;;) {
      Token k = take();
      if (k.is_punct("}")) break;
      if (k.is_ident("finish")) {
        default_finish_ = parse_finish_body();
      } else if (k.is_ident("pigment")) {
        default_pigment_ = parse_pigment_body();
      } else if (k.is_ident("texture")) {
        Texture t = parse_texture_body();
        if (t.finish) default_finish_ = *t.finish;
        if (t.pigment) default_pigment_ = t.pigment;
      } else if (k.is_ident("normal")) {
        skip_block(k.pos);
        warn_once("normal", k.pos, "normal { } (bump mapping) skipped: ris shades with the true surface normal");
      } else {
        fail(k.pos, "#default takes finish, pigment or texture, not " + describe(k));
      }
    }
  } else if (w == "undef") {
    Token name = take_raw();
    if (name.kind != Token::Kind::Ident) fail(name.pos, "expected an identifier after #undef, found " + describe(name));
    bool found = false;
    for (auto f = frames_.rbegin(); f != frames_.rend() && !found; ++f) found = f->locals.erase(name.text) > 0;
    if (!found && !globals_.erase(name.text)) warn(name.pos, "#undef of '" + name.text + "', which is not declared");
    checked_.reset();
  } else if (w == "if" || w == "ifdef" || w == "ifndef") {
    directive_if(d);
  } else if (w == "else" || w == "elseif") {
    directive_else(d);
  } else if (w == "end") {
    directive_end(d);
  } else if (w == "while" || w == "for") {
    directive_loop(d);
  } else if (w == "switch") {
    directive_switch(d);
  } else if (w == "case" || w == "range") {
    // Met while parsing: the case before it matched and had no #break, so parsing falls through.
    auto& conds = frames_.back().conds;
    if (conds.empty() || conds.back().kind != Cond::Kind::Switch) fail(d.pos, "#" + w + " outside #switch");
    if (w == "case") parse_paren_float("#case");
    else {
      expect_punct("(", "after #range");
      parse_float("#range");
      skip_comma();
      parse_float("#range");
      expect_punct(")", "to close #range (");
    }
  } else if (w == "break") {
    directive_break(d);
  } else if (w == "macro") {
    directive_macro(d);
  } else if (w == "debug" || w == "warning" || w == "error" || w == "render" || w == "statistics") {
    directive_message(d);
  } else if (w == "fopen" || w == "fclose" || w == "write" || w == "read") {
    directive_file(d);
  } else {
    fail(d.pos, "unknown directive #" + w);
  }
}

// #if (F), #ifdef (IDENT), #ifndef (IDENT); a false condition skips to the #else, a true #elseif
// or the #end.
void Parser::directive_if(const Token& d) {
  Cond c;
  c.kind = Cond::Kind::If;
  c.pos = d.pos;
  bool value;
  if (d.text == "if") {
    value = parse_condition("#if");
  } else {
    expect_punct("(", ("after #" + d.text).c_str());
    Token name = take_raw();
    if (name.kind != Token::Kind::Ident) fail(name.pos, "expected an identifier in #" + d.text + " ( )");
    value = defined(name);
    expect_punct(")", ("to close #" + d.text + " (").c_str());
    if (d.text == "ifndef") value = !value;
  }
  frames_.back().conds.push_back(c);
  while (!value) {
    skip_to({"else", "elseif", "end"}, frames_.back().conds.back());
    Token t = take_raw();
    if (t.text == "else") {
      frames_.back().conds.back().kind = Cond::Kind::Else;
      return;
    }
    if (t.text == "end") {
      frames_.back().conds.pop_back();
      return;
    }
    value = parse_condition("#elseif");
  }
}

// #else or #elseif met while parsing: the branch before it was taken, so the rest is skipped (in a
// #switch, #else is where a matched case falls through).
void Parser::directive_else(const Token& d) {
  auto& conds = frames_.back().conds;
  if (conds.empty()) fail(d.pos, "#" + d.text + " without #if");
  Cond& c = conds.back();
  if (c.kind == Cond::Kind::Switch && d.text == "else") return;
  if (c.kind != Cond::Kind::If) fail(d.pos, "#" + d.text + " does not belong to an #if here (it follows " +
                                                cond_name(c) + ")");
  skip_to({"end"}, c);
  take_raw();
  frames_.back().conds.pop_back();
}

void Parser::directive_end(const Token& d) {
  if (frames_.back().conds.empty()) fail(d.pos, "#end without #if, #while, #for, #switch or #macro");
  Cond c = frames_.back().conds.back();
  if (c.kind == Cond::Kind::While) {
    const size_t after = frames_.back().i;
    frames_.back().i = c.loop_start;
    checked_.reset();
    if (parse_condition("#while")) return;
    frames_.back().i = after;
  } else if (c.kind == Cond::Kind::For) {
    SymbolPtr var = lookup_ptr(c.var);
    Value v = var && var->kind == Symbol::Kind::Value ? evaluate(*var->expr, 0.0) : Value::scalar(0.0);
    if (!var || var->kind != Symbol::Kind::Value || !v.is_float())
      fail(d.pos, "the #for loop variable '" + c.var + "' must stay a float during the loop");
    const double next = v[0] + c.for_step;
    var->expr = make_constant(Value::scalar(next), c.pos);
    var->is_color = false;
    if ((c.for_step > 0 && next <= c.for_end + kCondEpsilon) || (c.for_step < 0 && next >= c.for_end - kCondEpsilon)) {
      frames_.back().i = c.loop_start;
      checked_.reset();
      return;
    }
  }
  frames_.back().conds.pop_back();
  checked_.reset();
}

// #while (F) ... #end; #for (IDENT, Start, End [, Step]) ... #end.
void Parser::directive_loop(const Token& d) {
  Cond c;
  c.pos = d.pos;
  bool run;
  if (d.text == "while") {
    c.kind = Cond::Kind::While;
    Frame& f = frames_.back();
    c.loop_start = f.i;
    const size_t pinned = f.pinned;
    f.pinned = std::min(pinned, c.loop_start);  // the condition is read again at the #end
    run = parse_condition("#while");
    f.pinned = pinned;
  } else {
    c.kind = Cond::Kind::For;
    expect_punct("(", "after #for");
    Token var = take_raw();
    if (var.kind != Token::Kind::Ident) fail(var.pos, "expected the #for loop variable, found " + describe(var));
    if (is_reserved(var.text)) fail(var.pos, "'" + var.text + "' is a reserved word and cannot be a #for variable");
    expect_punct(",", "after the #for variable");
    const double start = parse_float("the #for start");
    expect_punct(",", "after the #for start");
    c.for_end = parse_float("the #for end");
    if (accept_punct(",")) {
      SourcePos pos = peek().pos;
      c.for_step = parse_float("the #for step");
      if (std::abs(c.for_step) < kCondEpsilon) fail(pos, "the #for step must not be 0");
    }
    expect_punct(")", "to close #for (");
    c.var = var.text;
    Symbol s;
    s.expr = make_constant(Value::scalar(start), var.pos);
    declare(var.text, std::move(s), true, var.pos);
    c.loop_start = frames_.back().i;
    run = (c.for_step > 0 && start <= c.for_end + kCondEpsilon) || (c.for_step < 0 && start >= c.for_end - kCondEpsilon);
  }
  frames_.back().conds.push_back(c);
  if (!run) {
    skip_to({"end"}, c);
    take_raw();
    frames_.back().conds.pop_back();
  }
}

// #switch (F) { #case (F) | #range (Lo, Hi) | #else } ... #end: parsing starts at the first clause
// that matches and runs to #break or #end (through the clauses after it, as POV-Ray falls through).
void Parser::directive_switch(const Token& d) {
  Cond c;
  c.kind = Cond::Kind::Switch;
  c.pos = d.pos;
  c.switch_value = parse_paren_float("#switch");
  frames_.back().conds.push_back(c);
  const Token& first = peek_raw();
  if (first.kind != Token::Kind::Directive || (first.text != "case" && first.text != "range"))
    fail(first.pos, "#switch must be followed by #case or #range, not " + describe(first));
  for (;;) {
    Token t = take_raw();
    const double v = frames_.back().conds.back().switch_value;
    if (t.text == "case") {
      if (std::abs(parse_paren_float("#case") - v) < kCondEpsilon) break;
    } else if (t.text == "range") {
      expect_punct("(", "after #range");
      const double lo = parse_float("#range");
      skip_comma();
      const double hi = parse_float("#range");
      expect_punct(")", "to close #range (");
      if (v >= lo && v <= hi) break;
    } else if (t.text == "else") {
      break;
    } else {  // #end
      frames_.back().conds.pop_back();
      return;
    }
    skip_to({"case", "range", "else", "end"}, frames_.back().conds.back());
  }
  frames_.back().conds.back().case_true = true;
}

// #break leaves the innermost matched #case, #while or #for (the #if blocks inside it too), or
// else returns from the macro being run.
void Parser::directive_break(const Token& d) {
  auto& conds = frames_.back().conds;
  size_t k = conds.size();
  while (k > 0 && conds[k - 1].kind != Cond::Kind::While && conds[k - 1].kind != Cond::Kind::For &&
         !(conds[k - 1].kind == Cond::Kind::Switch && conds[k - 1].case_true))
    --k;
  if (k == 0) {
    if (frames_.back().kind != Frame::Kind::Macro) fail(d.pos, "#break outside #switch, #while, #for or a macro");
    frames_.back().conds.clear();
    frames_.back().i = frames_.back().end;
    checked_.reset();
    return;
  }
  for (size_t open = conds.size(); open >= k; --open) {
    skip_to({"end"}, frames_.back().conds.back());
    take_raw();
    frames_.back().conds.pop_back();
  }
  checked_.reset();
}

// #macro Name(P1, optional P2 ...) body #end: the body's tokens are kept and replayed at each call.
void Parser::directive_macro(const Token& d) {
  auto m = std::make_shared<MacroDef>();
  Token name = take_raw();
  if (name.kind != Token::Kind::Ident) fail(name.pos, "expected the macro's name after #macro, found " + describe(name));
  if (is_reserved(name.text)) fail(name.pos, "'" + name.text + "' is a reserved word and cannot name a macro");
  m->name = name.text;
  m->pos = name.pos;
  if (!take_raw().is_punct("(")) fail(name.pos, "expected '(' after the macro's name");
  for (const auto& [param, optional] : parse_parameter_names("macro", true)) {
    m->params.push_back(param);
    m->optional.push_back(optional);
  }
  Frame& f = frames_.back();
  const size_t begin = f.i, pinned = f.pinned;
  f.pinned = std::min(pinned, begin);
  Cond c;
  c.kind = Cond::Kind::Macro;
  c.pos = d.pos;
  skip_to({"end"}, c);
  m->body = record(f, begin, f.i);
  f.pinned = pinned;
  take_raw();
  Symbol s;
  s.kind = Symbol::Kind::Macro;
  s.macro = m;
  globals_[m->name] = std::make_shared<Symbol>(std::move(s));  // macros are global, as in POV-Ray
  checked_.reset();
}

// #debug, #warning, #error STRING. #debug output is dropped; #warning is a warning; #error stops the
// parse with its message.
void Parser::directive_message(const Token& d) {
  std::string text = parse_string(("#" + d.text).c_str());
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  if (d.text == "warning") warn(d.pos, "#warning: " + text);
  if (d.text == "error") fail(d.pos, "#error: " + text);
}

// #fopen ID "file" write|append, #write (ID, items...), #fclose ID: a scene's own output files are not
// written (a renderer writes only its images and stats); #read and reading files are refused.
void Parser::directive_file(const Token& d) {
  if (d.text == "read") fail(d.pos, "#read (data files) is outside the ris subset");
  if (d.text == "fclose") {
    take_raw();
    return;
  }
  if (d.text == "fopen") {
    Token id = take_raw();
    if (id.kind != Token::Kind::Ident) fail(id.pos, "expected a file identifier after #fopen");
    parse_string("the #fopen file name", true);
    Token mode = expect_ident("read, write or append");
    if (mode.text == "read") fail(mode.pos, "#fopen ... read (data files) is outside the ris subset");
    if (mode.text != "write" && mode.text != "append") fail(mode.pos, "expected read, write or append");
    Symbol s;
    s.kind = Symbol::Kind::Other;
    s.text = "file";
    declare(id.text, std::move(s), false, id.pos);
    warn_once("#write", d.pos, "#fopen/#write: the scene's own output file is not written");
    return;
  }
  expect_punct("(", "after #write");
  take_raw();  // the file identifier
  // POV-Ray reads the items up to ')' with or without the commas between them.
  for (accept_punct(","); !peek().is_punct(")"); accept_punct(",")) {
    if (peek().kind == Token::Kind::End) fail(d.pos, "unterminated #write: missing ')'");
    if (at_string_start()) parse_string("#write");
    else parse_expr();
  }
  expect_punct(")", "to close #write (");
}

}  // namespace ris::sdl
