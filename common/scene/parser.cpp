// parser: tokens (with the directives and macro calls peek() runs), statements, #declare and
// #include. The camera, sky_sphere, background and global_settings: parse_settings.cpp.
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "common/scene/camera_build.hpp"
#include "common/scene/colors.hpp"
#include "common/scene/parser_impl.hpp"

namespace ris::sdl {

namespace {
const std::set<std::string>& object_keywords() {
  static const std::set<std::string> k = {"sphere", "box", "plane", "disc", "triangle", "smooth_triangle",
                                          "polygon", "mesh", "mesh2", "union", "object", "light_source", "text", "cylinder", "cone", "torus", "quartic", "quadric", "prism", "lathe", "superellipsoid",
                                          "intersection", "difference", "merge"};
  return k;
}

// The file's bytes into *text in one allocation (no stream buffer copies: a mesh's text is large).
bool read_whole_file(const std::string& path, std::string* text) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return false;
  const std::streamoff size = in.tellg();
  if (size < 0) return false;
  text->resize(static_cast<size_t>(size));
  in.seekg(0);
  in.read(text->data(), size);
  return in.gcount() == size;
}

// What a file that is not a regular file is, for messages.
std::string file_kind(const std::filesystem::file_status& st) {
  namespace fs = std::filesystem;
  if (fs::is_character_file(st)) return "a character device";
  if (fs::is_block_file(st)) return "a block device";
  if (fs::is_fifo(st)) return "a FIFO";
  if (fs::is_socket(st)) return "a socket";
  return "a special file";
}

}  // namespace

bool is_reserved(const std::string& w) {
  static const std::set<std::string> k = {
      "x", "y", "z", "pi", "clock", "image_width", "image_height", "true", "false", "on", "off", "yes", "no",
      "rgb", "rgbf", "rgbt", "rgbft", "srgb", "color", "colour", "red", "green", "blue", "filter", "transmit",
      "camera", "global_settings", "texture", "pigment", "finish", "interior", "translate", "rotate", "scale",
      "matrix", "transform", "inverse", "t", "u", "v", "tau", "version", "now", "clock_on", "clock_delta",
      "initial_clock", "final_clock", "frame_number", "initial_frame", "final_frame", "srgbf", "srgbt", "srgbft",
      "array", "function", "concat", "str", "vstr", "chr", "substr", "strupr", "strlwr", "datetime", "strlen",
      "strcmp", "val", "asc", "file_exists", "defined", "dimensions", "dimension_size", "seed", "rand",
      "min_extent", "max_extent", "inside", "trace", "vturbulence"};
  Builtin f;
  int n;
  return k.count(w) || object_keywords().count(w) || unsupported_reason(w) || find_builtin(w, f, n);
}

// Constructs POV-Ray has and the subset leaves out: named in the error rather than "unknown".
const char* unsupported_reason(const std::string& w) {
  static const std::map<std::string, const char*> k = {
      {"fog", "fog is outside the ris subset"},
      {"media", "media is outside the ris subset"},
      {"rainbow", "rainbow is outside the ris subset"},
      {"photons", "photons are outside the ris subset"},
  };
  if (const char* why = unsupported_object(w)) return why;
  auto it = k.find(w);
  return it == k.end() ? nullptr : it->second;
}

bool is_object_keyword(const std::string& w) { return object_keywords().count(w) > 0; }

// ---- tokens -----------------------------------------------------------------------------------

namespace {
const Token& end_token() {
  static const Token kEnd;
  return kEnd;
}
}  // namespace

// The current token as written: a frame that is done is left (an include file at its end, a macro
// at its #end, as POV-Ray returns from it), a function body ends in an End token of its own.
const Token& Parser::peek_raw() {
  for (;;) {
    Frame& f = frames_.back();
    if (f.before_end(f.i)) return f.at(f.i);
    if (f.kind == Frame::Kind::Function || frames_.size() == 1) {
      frame_done(f);
      return f.kind == Frame::Kind::Function ? end_token() : f.at(f.end);
    }
    frame_done(f);
    frames_.pop_back();
    checked_.reset();
  }
}

const Token& Parser::peek() {
  for (;;) {
    const Token& t = peek_raw();
    const std::pair<size_t, size_t> here{frames_.size(), frames_.back().i};
    if (checked_ == here) return t;
    if (t.kind == Token::Kind::Directive) {
      Token d = take_raw();
      directive(d);
      continue;
    }
    if (t.kind == Token::Kind::Ident) {
      if (const Symbol* s = lookup(t.text); s && s->kind == Symbol::Kind::Macro) {
        Token name = take_raw();
        invoke_macro(name, *s->macro);
        continue;
      }
    }
    checked_ = here;
    return t;
  }
}

const Token& Parser::peek2() {
  peek();
  Frame& f = frames_.back();
  return f.before_end(f.i + 1) ? f.at(f.i + 1) : end_token();
}

Token Parser::take() {
  Token t = peek();
  if (t.kind != Token::Kind::End) {
    Frame& f = frames_.back();
    count_steps(f, f.i, f.i + 1);
    ++f.i;
  }
  return t;
}

Token Parser::take_raw() {
  Token t = peek_raw();
  if (t.kind != Token::Kind::End) {
    Frame& f = frames_.back();
    count_steps(f, f.i, f.i + 1);
    ++f.i;
  }
  return t;
}

void Parser::untake() {
  --frames_.back().i;
  checked_.reset();
}

bool Parser::take_plain_vector3(DVec3* v) {
  if (!peek().is_punct("<")) return false;
  Frame& f = frames_.back();
  double x[3];
  // Only in a file, when nothing after the '<' has been made into tokens yet (the lexer stands right
  // after it); a recorded macro body reads its vectors as expressions.
  if (!f.lexer_at_next() || !f.lexer->plain_vector3(x)) return false;
  count_steps(f, f.i, f.i + 1);
  ++f.i;
  *v = DVec3(x[0], x[1], x[2]);
  return true;
}

void Parser::count_steps(Frame& f, size_t from, size_t to) {
  if (f.kind != Frame::Kind::File || f.repeated) return step(to - from);
  if (from < f.read_to) step(std::min(to, f.read_to) - from);
  f.read_to = std::max(f.read_to, to);
}

void Parser::step(std::uint64_t n) {
  steps_ += n;
  if (steps_ <= options_.max_steps) return;
  // Said at the innermost open loop, where a runaway parse usually is.
  SourcePos at = peek_raw().pos;
  std::string where;
  for (auto f = frames_.rbegin(); f != frames_.rend() && where.empty(); ++f)
    for (auto c = f->conds.rbegin(); c != f->conds.rend(); ++c)
      if (c->kind == Cond::Kind::While || c->kind == Cond::Kind::For) {
        at = c->pos;
        where = c->kind == Cond::Kind::While ? ", inside this #while loop" : ", inside this #for loop";
        break;
      }
  fail(at, "the scene reads more than " + std::to_string(options_.max_steps) +
               " tokens (counting those that loops and macros repeat and #if skips)" + where +
               ": a loop that never ends?");
}

Token Parser::expect_punct(const char* p, const char* context) {
  if (!peek().is_punct(p)) fail_here(std::string("expected '") + p + "' " + context + ", found " + describe(peek()));
  return take();
}

Token Parser::expect_ident(const char* context) {
  if (peek().kind != Token::Kind::Ident) fail_here(std::string("expected ") + context + ", found " + describe(peek()));
  return take();
}

bool Parser::accept_punct(const char* p) {
  if (!peek().is_punct(p)) return false;
  take();
  return true;
}

bool Parser::accept_ident(const char* w) {
  if (!peek().is_ident(w)) return false;
  take();
  return true;
}

void Parser::fail(const SourcePos& pos, const std::string& message) const { throw SceneError(pos, message); }

void Parser::warn(const SourcePos& pos, const std::string& message) {
  std::string where = pos.file ? pos.file->path : std::string("<scene>");
  out_.warnings.push_back(where + ":" + std::to_string(pos.line) + ":" + std::to_string(pos.col) + ": warning: " + message);
}

void Parser::warn_once(const std::string& feature, const SourcePos& pos, const std::string& message) {
  for (const std::string& w : warned_)
    if (w == feature) return;
  warned_.push_back(feature);
  warn(pos, message);
}

void Parser::count(const std::string& keyword) {
  for (auto& [k, n] : out_.counts)
    if (k == keyword) {
      ++n;
      return;
    }
  out_.counts.emplace_back(keyword, 1);
}

Parser::Depth::Depth(Parser& parser, const SourcePos& pos) : p(parser) {
  if (++p.depth_ > kMaxNesting) {
    --p.depth_;
    throw SceneError(pos, "nesting deeper than " + std::to_string(kMaxNesting) + " levels");
  }
}

void Parser::push_frame(Frame f, const SourcePos& pos) {
  if (static_cast<int>(frames_.size()) >= kMaxFrames)
    fail(pos, "more than " + std::to_string(kMaxFrames) + " files, macro and function calls open at once "
                                                          "(a recursion that never ends?)");
  frames_.push_back(std::move(f));
  checked_.reset();
}

// ---- #declare, #include, #default ------------------------------------------------------------

void Parser::parse_declare(const Token& d) {
  const bool local = d.text == "local";
  Token name = take_raw();
  // POV-Ray 3.7: #declare deprecated [once] "message" X = ... marks X, its uses get the message.
  std::string deprecated;
  if (name.is_ident("deprecated") && !peek_raw().is_punct("=")) {
    if (peek_raw().is_ident("once")) take_raw();
    deprecated = parse_string("the deprecation message");
    if (deprecated.empty()) deprecated = "deprecated";
    name = take_raw();
  }
  if (name.kind != Token::Kind::Ident) fail(name.pos, "expected an identifier to declare, found " + describe(name));
  SymbolPtr* slot = nullptr;
  if (peek_raw().is_punct("[")) {
    SymbolPtr array = lookup_ptr(name.text);
    if (!array || array->kind != Symbol::Kind::Array) fail(name.pos, "'" + name.text + "' is not an array");
    slot = element_slot(name, array);
  }
  expect_punct("=", "after the identifier");
  Symbol s = parse_declare_rhs();
  // The ';' is looked for as written: a directive right after the value runs after the declaration.
  if (peek_raw().is_punct(";")) take_raw();
  else if (s.kind == Symbol::Kind::Value || s.kind == Symbol::Kind::String)
    warn(peek_raw().pos, "missing ';' after the #declare of a float, vector, colour or string");
  s.deprecated = std::move(deprecated);
  if (slot) *slot = std::make_shared<Symbol>(std::move(s));
  else declare(name.text, std::move(s), local, name.pos);
  checked_.reset();
}

Symbol Parser::parse_declare_rhs() {
  Symbol s;
  if (at_string_start()) {
    s.kind = Symbol::Kind::String;
    s.text = parse_string("a string");
    return s;
  }
  const Token& t = peek();
  if (t.kind == Token::Kind::Ident) {
    const std::string w = t.text;
    if (w == "texture" || w == "pigment" || w == "finish" || w == "interior" || w == "camera" || w == "transform") {
      Token kw = take();
      if (w == "texture") {
        s.kind = Symbol::Kind::Texture;
        s.texture = parse_texture_body();
        // Layered textures (texture { } texture { } ...), as on an object.
        while (peek_raw().is_ident("texture")) {  // raw: a directive after the value runs after the #declare
          take();
          s.texture = layered(std::move(s.texture), parse_texture_body());
        }
      }
      if (w == "pigment") s.kind = Symbol::Kind::Pigment, s.pigment = parse_pigment_body();
      if (w == "finish") s.kind = Symbol::Kind::Finish, s.finish = parse_finish_body();
      if (w == "interior") s.kind = Symbol::Kind::Interior, s.interior = parse_interior_body();
      if (w == "camera") s.kind = Symbol::Kind::Camera, s.camera = std::make_shared<CameraSpec>(parse_camera_spec(kw));
      if (w == "transform") s.kind = Symbol::Kind::Transform, s.transform = std::make_shared<Transforms>(parse_transform_block());
      return s;
    }
    if (w == "material") {
      take();
      std::optional<Texture> texture;
      std::optional<Interior> interior;
      parse_material_body(texture, interior, nullptr);
      s.kind = Symbol::Kind::Material;
      s.material_texture = texture.has_value();
      s.material_interior = interior.has_value();
      if (texture) s.texture = *texture;
      if (interior) s.interior = *interior;
      return s;
    }
    if (w == "color_map" || w == "colour_map" || w == "pigment_map") {
      take();
      s.kind = Symbol::Kind::ColorMap;
      s.color_map = parse_color_map_body(w == "pigment_map");
      return s;
    }
    if (w == "sky_sphere") {
      s.kind = Symbol::Kind::Sky;
      s.sky = std::make_shared<const Sky>(parse_sky_body(take()));
      return s;
    }
    if (w == "fog") {
      const Token kw = take();
      skip_block(kw.pos);
      s.kind = Symbol::Kind::Other;
      s.text = "fog";
      return s;
    }
    if (w == "array") return parse_array_declare(take());
    if (w == "function") return parse_function_declare(take());
    if (at_object_start()) {
      s.kind = Symbol::Kind::Object;
      s.node = parse_object();
      return s;
    }
    // #declare B = A copies any kind (an array as a whole, as POV-Ray copies it); a value starts an
    // expression, read below.
    // (A function followed by '(' is a call: a value.)
    const bool call = peek2().is_punct("(");
    if (const Symbol* other = take_symbol_if([call](const Symbol& x) {
          return x.kind != Symbol::Kind::Value && !(x.kind == Symbol::Kind::Function && call);
        })) {
      Symbol copy = *other;
      if (copy.array) copy.array = std::make_shared<ArrayData>(*copy.array);
      return copy;
    }
  }
  s.kind = Symbol::Kind::Value;
  s.expr = parse_expr();
  s.is_color = evaluate(*s.expr, 0.0).size == 5;
  return s;
}

std::filesystem::path Parser::find_input_file(const std::vector<std::string>& names, const SourcePos& pos,
                                              const std::string& what, std::string* not_a_file) {
  namespace fs = std::filesystem;
  std::vector<fs::path> dirs = {pos.file ? fs::path(pos.file->path).parent_path() : fs::path()};
  for (const auto& dir : include_search_dirs(options_)) dirs.emplace_back(dir);
  for (const fs::path& dir : dirs)
    for (const std::string& name : names) {
      const fs::path p = dir / name;
      std::error_code ec;
      const fs::file_status st = fs::status(p, ec);
      if (!fs::exists(st)) continue;
      // Never opened: a device such as /dev/zero has no end, a FIFO blocks.
      if (!fs::is_regular_file(st)) {
        if (not_a_file->empty())
          *not_a_file = p.string() + (fs::is_directory(st) ? " is a directory" : " is " + file_kind(st));
        continue;
      }
      if (fs::file_size(p, ec) > (options_.max_file_mib << 20))
        fail(pos, file_size_message(what + " " + p.string(), options_.max_file_mib));
      return p;
    }
  return {};
}

void Parser::include_file(const std::string& name, const SourcePos& pos) {
  namespace fs = std::filesystem;
  if (name == "ris.inc") {
    // Known natively: RectLight, SphereLight, PointLight. scenes/ris.inc is for POV-Ray; its macro
    // bodies are never read.
    ris_inc_ = true;
    return;
  }
  int includes = 0;
  for (const Frame& f : frames_) includes += f.kind == Frame::Kind::File;
  if (includes > kMaxIncludeDepth)
    fail(pos, "#include nested deeper than " + std::to_string(kMaxIncludeDepth) + " files");
  std::string not_a_file;
  if (const fs::path p = find_input_file({name}, pos, "include file", &not_a_file); !p.empty()) {
    auto file = std::make_shared<SourceFile>();
    if (!read_whole_file(p.string(), &file->text)) fail(pos, "cannot read include file " + p.string());
    file->path = p.lexically_normal().string();
    std::string where = (pos.file ? pos.file->path : std::string("<scene>")) + ":" + std::to_string(pos.line);
    file->included_from.push_back(where);
    if (pos.file)
      file->included_from.insert(file->included_from.end(), pos.file->included_from.begin(),
                                 pos.file->included_from.end());
    Frame f = Frame::of_file(file);
    for (const Frame& open : frames_) {
      f.repeated = f.repeated || open.kind != Frame::Kind::File || open.repeated;
      for (const Cond& c : open.conds) f.repeated = f.repeated || c.kind == Cond::Kind::While || c.kind == Cond::Kind::For;
    }
    push_frame(std::move(f), pos);
    return;
  }
  if (name == "colors.inc") {
    // POV-Ray's colors.inc is not installed: its colours are built in.
    for (const auto& c : colors_inc_table()) {
      Symbol s;
      Value v;
      v.size = 5;
      for (int i = 0; i < 5; ++i) v.v[i] = c.rgbft[i];
      s.expr = make_constant(v, pos);
      s.is_color = true;
      globals_[std::string(c.name)] = std::make_shared<Symbol>(std::move(s));
    }
    return;
  }
  if (!not_a_file.empty()) fail(pos, "include file " + not_a_file + ", not a file to read");
  fail(pos, "include file \"" + name + "\" not found (searched beside the including file, in --include dirs and "
                                       "in POV-Ray's include folder; ris.inc is built in)");
}

// ---- statements -------------------------------------------------------------------------------

void Parser::parse_statement() {
  const Token& t = peek();
  if (t.is_ident("camera")) {
    Token kw = take();
    if (out_.camera) warn(kw.pos, "more than one camera in the scene: the last one is used (as POV-Ray)");
    out_.camera = parse_camera_spec(kw);
    std::vector<std::string> warnings;  // about the camera the scene uses, once
    build_camera(*out_.camera, 0.0, &warnings);
    for (const std::string& w : warnings) warn(kw.pos, w);
    count("camera");
  } else if (t.is_ident("global_settings")) {
    take();
    parse_global_settings();
  } else if (t.is_ident("background") || t.is_ident("sky_sphere") || t.is_ident("fog")) {
    parse_environment(take());
  } else if (t.is_ident("default") || t.is_ident("declare") || t.is_ident("local")) {
    // POV-Ray still reads these without their '#' (and warns that they should have one).
    Token d = take();
    warn(d.pos, "'" + d.text + "' without '#': write #" + d.text);
    directive(d);
  } else if (at_object_start()) {
    SourcePos pos = peek().pos;
    NodePtr n = parse_object();
    if (!n->unsupported.empty()) {
      const SourcePos& at = n->unsupported_pos;
      const bool elsewhere = at.file != pos.file || at.line != pos.line;
      fail(at, n->unsupported + (elsewhere ? " (in the " + n->keyword + " placed at " +
                                                 (pos.file ? pos.file->path : std::string("<scene>")) + ":" +
                                                 std::to_string(pos.line) + ")"
                                           : std::string()));
    }
    out_.objects.push_back(std::move(n));
    total_shapes_ += out_.objects.back()->shapes;
    if (total_shapes_ > kMaxShapes) fail(pos, "the scene expands to more than 2^24 primitives");
  } else if (t.kind == Token::Kind::Ident) {
    if (const char* why = unsupported_reason(t.text)) fail_here(why);
    if (const Symbol* s = lookup(t.text); s && s->kind == Symbol::Kind::Object)
      fail_here("a declared object is placed with object { " + t.text + " }");
    if (lookup(t.text)) fail_here("'" + t.text + "' cannot stand alone here");
    fail_here("unknown keyword or undeclared identifier '" + t.text + "'");
  } else {
    fail_here("expected a statement (object, camera, light_source, #declare ...), found " + describe(t));
  }
}

ParsedScene Parser::run(std::shared_ptr<const SourceFile> file) {
  frames_.push_back(Frame::of_file(file));
  while (peek().kind != Token::Kind::End) parse_statement();
  if (!version_seen_)
    warn(SourcePos{file, 1, 1}, "no #version: POV-Ray renders this file with legacy gamma (write #version 3.7;)");
  out_.default_finish = default_finish_;
  out_.default_pigment = default_pigment_;
  return std::move(out_);
}

std::string file_size_message(const std::string& what, size_t limit_mib) {
  return what + " is larger than the limit of " + std::to_string(limit_mib) +
         " MiB (a guard against runaway input: --max-scene-size MIB lifts it)";
}

ParsedScene parse_text(const std::string& text, const std::string& name, const ParseOptions& options) {
  auto file = std::make_shared<SourceFile>();
  file->path = name;
  file->text = text;
  return Parser(options).run(file);
}

ParsedScene parse_file(const std::string& path, const ParseOptions& options) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(st)) throw SceneError(path, 0, 0, "no such scene file");
  if (std::filesystem::is_directory(st))
    throw SceneError(path, 0, 0, "is a directory, not a readable scene file");
  if (!std::filesystem::is_regular_file(st))
    throw SceneError(path, 0, 0, "not a readable scene file (" + file_kind(st) + ", not a regular file)");
  if (std::filesystem::file_size(path, ec) > (options.max_file_mib << 20) && !ec)
    throw SceneError(path, 0, 0, file_size_message("scene file", options.max_file_mib));
  auto file = std::make_shared<SourceFile>();
  file->path = path;
  if (!read_whole_file(path, &file->text))
    throw SceneError(path, 0, 0, std::string("cannot read scene file: ") + std::strerror(errno));
  return Parser(options).run(file);
}

std::vector<std::string> include_search_dirs(const ParseOptions& o) {
  std::vector<std::string> dirs = o.include_dirs;
  if (o.povray_includes)
    for (const char* d : {"/usr/share/povray-3.7/include", "/usr/local/share/povray-3.7/include"})
      if (std::error_code ec; std::filesystem::is_directory(d, ec)) dirs.emplace_back(d);
  return dirs;
}

}  // namespace ris::sdl
