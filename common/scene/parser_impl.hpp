// parser_impl: the parser's state, shared by parser.cpp (tokens, statements, #declare, camera,
// global_settings), directives.cpp (#if #while #for #switch #macro and the step budget),
// symbols.cpp (identifiers, arrays, macro and function calls), parse_strings.cpp (string
// expressions), parse_expr.cpp (expressions, colours), parse_objects.cpp (objects, lights) and
// parse_texture.cpp (texture, pigment, finish, interior). Internal header.
#pragma once

#include <deque>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <map>
#include <optional>
#include <stdexcept>

#include "common/scene/lexer.hpp"
#include "common/scene/parser.hpp"

namespace ris::sdl {

using TokenList = std::shared_ptr<const std::vector<Token>>;
struct Symbol;
using SymbolPtr = std::shared_ptr<Symbol>;

// array[n1][n2]... : elements in row-major order, null until assigned.
struct ArrayData {
  std::vector<long> dims;
  std::vector<SymbolPtr> items;
};

// Tokens kept to be replayed later (a macro's body, a function's), from the file that wrote them.
struct TokenRange {
  TokenList tokens;
  std::shared_ptr<const SourceFile> file;
  size_t begin = 0, end = 0;  // the first token and the one after the last
};

// #macro Name(P1, optional P2) body #end: the body is replayed at each call.
struct MacroDef {
  std::string name;
  std::vector<std::string> params;
  std::vector<bool> optional;
  TokenRange body;  // up to its #end
  SourcePos pos;
};

// function(P...) { expression }: evaluated by parsing the body with the parameters bound. A
// function of another kind (internal(N), pattern, pigment) is kept so that it can be declared;
// calling it is an error that names it.
struct FunctionDef {
  std::vector<std::string> params;  // x, y, z when none are named
  TokenRange body;                  // between the braces
  std::string unsupported;          // why it cannot be evaluated ("" when it can)
  std::shared_ptr<const Transforms> transform;  // function { transform { } }: the point it maps to
  SourcePos pos;
};

// What a #declare'd identifier holds.
struct Symbol {
  enum class Kind {
    Value, String, Object, Texture, Pigment, ColorMap, Material, Finish, Interior, Camera, Transform,
    Macro, Function, Array, Sky, Other  // Other: declared kinds ris reads but never uses (fog, media ...)
  };
  Kind kind = Kind::Value;
  ExprPtr expr;  // Value: float, vector or colour (a 5-vector)
  bool is_color = false;
  std::string text;  // String: its value; Other: the keyword it was declared with
  NodePtr node;
  Texture texture;             // Texture; Material (when material_texture)
  bool material_texture = false, material_interior = false;
  Pigment pigment;
  std::vector<std::pair<double, Pigment>> color_map;  // ColorMap: colour_map { } or pigment_map { }
  Finish finish;
  Interior interior;           // Interior; Material (when material_interior)
  std::shared_ptr<const CameraSpec> camera;
  std::shared_ptr<const Transforms> transform;
  std::shared_ptr<ArrayData> array;
  std::shared_ptr<const MacroDef> macro;
  std::shared_ptr<const FunctionDef> function;
  std::shared_ptr<const Sky> sky;  // Sky: a declared sky_sphere
  std::string deprecated;  // #declare deprecated [once] "message" X = ...: warned where X is used
};

// One open #if, #while, #for or #switch of a frame.
struct Cond {
  enum class Kind { If, Else, While, For, Switch, Macro };  // Macro: only while its body is skipped
  Kind kind = Kind::If;
  bool case_true = false;  // Switch: a #case or #range matched and its tokens are being parsed
  size_t loop_start = 0;   // While: the token after #while; For: the token after its ( ... )
  double switch_value = 0.0;
  std::string var;         // For: the loop variable, its end and step
  double for_end = 0.0, for_step = 1.0;
  SourcePos pos;           // the directive
};

// Tokens being read: a file, a macro body being replayed, or a function body being evaluated.
// Positions are absolute token indices of the frame (i the next one). A file's tokens are made by its
// lexer as they are asked for, in a window that drops the tokens behind the reading point, so the
// memory of a parse does not grow with the length of a file; the window keeps what may be read again:
// every token from the start of an open #while or #for (its #end returns there) and from `pinned` (a
// macro's or function's body being recorded, array subscripts read ahead). A macro's or function's
// body is recorded as its own token list, which every call replays.
struct Frame {
  enum class Kind { File, Macro, Function };
  static constexpr size_t kOpen = std::numeric_limits<size_t>::max();
  Kind kind = Kind::File;
  TokenList tokens;  // Macro, Function: the recorded body
  size_t i = 0, end = kOpen;  // done when i reaches end (a file's End token; kOpen until it is lexed)
  size_t pinned = kOpen;      // File: tokens from here on stay in the window
  size_t read_to = 0;         // File: every token before this one has been read at least once
  bool repeated = false;      // File: included inside a loop or a macro, so perhaps read again and again
  std::unique_ptr<Lexer> lexer;  // File
  std::deque<Token> window;      // File: window[k] is token base + k
  size_t base = 0;
  std::shared_ptr<const SourceFile> file;
  std::map<std::string, SymbolPtr> locals;
  std::vector<Cond> conds;
  std::string name;  // Macro: the macro

  static Frame of_file(std::shared_ptr<const SourceFile> f) {
    Frame r;
    r.lexer = std::make_unique<Lexer>(f);
    r.file = std::move(f);
    return r;
  }
  // Token k (k <= end; a file's last one is its End token).
  const Token& at(size_t k) {
    if (kind != Kind::File) return (*tokens)[k];
    while (end == kOpen && base + window.size() <= k) {
      drop_behind();
      window.push_back(lexer->next());
      if (window.back().kind == Token::Kind::End) end = base + window.size() - 1;
    }
    // Reading a dropped token again would be a fault of the window's bookkeeping, never of the scene.
    if (k < base) throw std::logic_error("the token window no longer holds a token read again");
    return window[std::min(k, end) - base];
  }
  bool before_end(size_t k) {
    if (kind == Kind::File && end == kOpen) at(k);
    return k < end;
  }
  // A file's lexer stands right after token i (nothing after it has been made into tokens yet) and
  // no token from here on will be read again (no open loop, nothing pinned): the text after token i
  // may be read without making tokens.
  bool lexer_at_next() const {
    if (kind != Kind::File || end != kOpen || base + window.size() != i + 1 || pinned != kOpen) return false;
    for (const Cond& c : conds)
      if (c.kind == Cond::Kind::While || c.kind == Cond::Kind::For) return false;
    return true;
  }

 private:
  void drop_behind() {
    size_t keep = std::min(i, pinned);
    for (const Cond& c : conds)
      if (c.kind == Cond::Kind::While || c.kind == Cond::Kind::For) keep = std::min(keep, c.loop_start);
    // A few tokens behind the reading point stay: a reference from peek() outlives a take() or two,
    // and untake() steps back.
    if (keep < base + 64) return;
    const size_t drop = keep - 8 - base;
    window.erase(window.begin(), window.begin() + static_cast<std::ptrdiff_t>(drop));
    base += drop;
  }
};

// The tokens [begin, end) of frame f as a range to replay: a file's copied out of its window, a
// recorded body's shared.
TokenRange record(Frame& f, size_t begin, size_t end);

inline constexpr int kMaxFrames = 512;  // files, macro calls and function calls open at once
inline constexpr long kMaxArrayItems = 1L << 24;
inline constexpr size_t kMaxStringValue = 1u << 20;  // a string built by concat, substr ...

// parse_texture.cpp: a texture's transforms move every layer's pattern; `top` layered over `under`.
void move_texture(Texture& t, const Transforms& moved);
Pigment map_colours(const Pigment& p, const std::function<void(Color5&)>& f);  // f on every colour of the tree
Texture layered(Texture under, Texture top);
bool is_continuous_pattern(const std::string& w);  // parse_patterns.cpp: gradient, wood, bozo, ...
Color5 sampled_map_mean(const Pattern& p);         // a mapped pattern's mean colour over its values

class Parser {
 public:
  explicit Parser(const ParseOptions& options) : options_(options) {}
  ParsedScene run(std::shared_ptr<const SourceFile> file);

  // ---- tokens (parser.cpp). peek() runs the directives and macro calls it meets, so the grammar
  // never sees them; peek_raw() does not (the lookahead after a complete expression, as POV-Ray's
  // parser reads it, so that `#declare A = 1 #declare B = A;` declares A first).
  const Token& peek();
  const Token& peek_raw();
  const Token& peek2();  // the token after peek() in the same frame
  Token take();
  Token take_raw();
  void untake();         // puts the token take() returned last back (in the same frame)
  // A plain vector literal <x, y, z> (Lexer::plain_vector3) at peek(), read without tokens or
  // expression nodes: true with its value in *v; false (nothing read) for anything else.
  bool take_plain_vector3(DVec3* v);
  Token expect_punct(const char* p, const char* context);
  Token expect_ident(const char* context);
  bool accept_punct(const char* p);
  bool accept_ident(const char* w);
  void skip_comma() { accept_punct(","); }
  [[noreturn]] void fail(const SourcePos& pos, const std::string& message) const;
  [[noreturn]] void fail_here(const std::string& message) { fail(peek().pos, message); }
  void warn(const SourcePos& pos, const std::string& message);
  void warn_once(const std::string& feature, const SourcePos& pos, const std::string& message);
  void count(const std::string& keyword);
  // The tokens [from, to) of f are read: those read before (a loop's later rounds) and those of a
  // recorded body count against the step budget (kMaxSteps); a file's tokens read the first time
  // are bounded by its size.
  void count_steps(Frame& f, size_t from, size_t to);
  void step(std::uint64_t n);

  // ---- nesting guard: every recursive production holds one
  struct Depth {
    Parser& p;
    Depth(Parser& parser, const SourcePos& pos);
    ~Depth() { --p.depth_; }
  };

  // ---- directives (directives.cpp)
  void directive(const Token& hash);  // the directive at `hash` (already taken)
  void directive_if(const Token& d);
  void directive_else(const Token& d);
  void directive_end(const Token& d);
  void directive_loop(const Token& d);
  void directive_switch(const Token& d);
  void directive_break(const Token& d);
  void directive_macro(const Token& d);
  void directive_message(const Token& d);
  void directive_file(const Token& d);
  // Skips raw tokens of the current frame up to the next directive (at the same nesting) whose name
  // is in `stops`; leaves it unread. Errors at `from` if the frame ends first.
  void skip_to(std::initializer_list<const char*> stops, const Cond& from);
  bool parse_condition(const char* what);  // ( float ): POV-Ray's |x| > 1e-10 is true
  double parse_paren_float(const char* what);
  void frame_done(const Frame& f);  // checks that every #if ... of the frame has its #end

  // ---- symbols (symbols.cpp)
  const Symbol* lookup(const std::string& name) const;
  SymbolPtr lookup_ptr(const std::string& name) const;
  void declare(const std::string& name, Symbol s, bool local, const SourcePos& pos);
  // An identifier with its array subscripts; the array element it names (null if unset).
  SymbolPtr* element_slot(const Token& name, const SymbolPtr& array);
  // The symbol that the stream names (IDENT, IDENT[i]...) when `wanted` accepts it, taken; or null
  // and nothing taken.
  const Symbol* take_symbol_if(const std::function<bool(const Symbol&)>& wanted);
  const Symbol* take_symbol_of(Symbol::Kind kind) {
    return take_symbol_if([kind](const Symbol& s) { return s.kind == kind; });
  }
  Symbol parse_array_declare(const Token& kw);
  void parse_array_init(ArrayData& a, size_t dim, size_t base, const SourcePos& pos);
  void invoke_macro(const Token& name, const MacroDef& m);
  // Parameter names after '(' up to ')': `optional` before a name when allowed (macros).
  std::vector<std::pair<std::string, bool>> parse_parameter_names(const char* of, bool optional_allowed);
  // Opens a frame that replays `range` with `locals` bound (a macro call, a function's body).
  void replay(Frame::Kind kind, const TokenRange& range, std::map<std::string, SymbolPtr> locals,
              const std::string& name, const SourcePos& pos);
  ExprPtr call_function(const Token& name, const FunctionDef& f);
  Symbol parse_function_declare(const Token& kw);
  bool defined(const Token& name);  // #ifdef / defined(): the identifier or array element is set

  // ---- strings (parse_strings.cpp)
  bool at_string_start();
  // A string expression; a file name's literal keeps its backslashes (POV-Ray 3.7's rule for paths).
  std::string parse_string(const char* what, bool file_name = false);
  std::string format_float(double v, int width, int precision) const;

  // ---- expressions (parse_expr.cpp)
  ExprPtr parse_expr();          // + - * / unary, primaries, vectors, colours
  ExprPtr parse_full_expr();     // inside ( ): also relations, & | and ?:
  ExprPtr parse_primary(const Token& tok);
  ExprPtr parse_builtin_call(const Token& tok);
  ExprPtr parse_extent(const Token& tok);  // parse_extent.cpp: min_extent(OBJ), max_extent(OBJ)
  ExprPtr parse_color();         // a colour (5-vector) with POV's colour keywords
  Value eval_static(const ExprPtr& e, const char* what);  // constant over the shutter, or an error
  double parse_float(const char* what);         // within float's range (|x| <= FLT_MAX)
  double parse_non_negative(const char* what);  // the same, and >= 0
  DVec3 parse_vec3(const char* what);            // a position or direction: narrowed once placed
  Color5 parse_color_value(const char* what);    // every channel in [0, FLT_MAX]
  Color5 parse_ignored_color(const char* what);  // read and dropped (ambient): any value
  long parse_count(const char* what, long min, long max);
  bool parse_optional_bool();  // after a flag keyword: an optional on/off/true/false/number
  bool at_float_start();       // the next token can start a float (an optional value follows)

  // ---- objects (parse_objects.cpp)
  bool at_object_start();
  NodePtr parse_object();
  NodePtr parse_unsupported_object(const Token& kw, const char* why);
  NodePtr parse_skipped_text(const Token& kw);
  void parse_torus_body(Node& n);  // parse_torus.cpp
  void parse_prism_body(Node& n);  // parse_prism.cpp
  void parse_lathe_body(Node& n);  // parse_lathe.cpp
  void parse_quartic_body(Node& n, const std::string& keyword);  // parse_quartic.cpp
  void parse_superellipsoid_body(Node& n);  // parse_superellipsoid.cpp
  bool parse_modifier(Node& n);  // false if the next token is not an object modifier
  void parse_modifiers(Node& n);  // up to the closing '}' (not consumed)
  bool parse_transform(Transforms& ops);
  Transforms parse_transform_block();  // transform { ... } after the keyword
  // material { [IDENT] texture { } interior { } }; transforms only where an object is (null: none).
  void parse_material_body(std::optional<Texture>& texture, std::optional<Interior>& interior,
                           Transforms* transforms);
  Texture parse_texture_body();  // parse_texture.cpp, with the three below
  Pigment parse_pigment_body();  // parse_pigment.cpp, with the two below
  bool parse_pattern(Pigment& p, const Token& kw);  // the pattern named by kw (taken): false if none
  // ordered: a map (keys in any order, searched as POV-Ray does); else average's weights: >= 0, not all 0
  std::vector<std::pair<double, Pigment>> parse_color_map_body(bool pigments, bool ordered = true);
  // parse_patterns.cpp: a continuous pattern's parameters after its keyword (and POV-Ray's default
  // map, which a colour_map replaces), and the modifiers of a pattern's value (false: none of them).
  void parse_continuous_pattern(Pattern& pat, const Token& kw);
  bool parse_pattern_modifier(Pattern& pat, const Token& k);
  void parse_crackle_modifier(patterns::ScalarPattern& s, const Token& k);  // parse_crackle.cpp: form, metric, offset, solid
  void parse_mandel_modifier(patterns::ScalarPattern& s, const Token& k);   // parse_mandel.cpp: exterior, interior, exponent
  void parse_image_map(Pattern& pat);  // parse_image_map.cpp: the body after the keyword
  Texture parse_texture_checker(const Token& kw);  // parse_texture.cpp: texture { checker texture { } texture { } }
  Finish parse_finish_body();
  Interior parse_interior_body();
  NodePtr parse_light_source(const Token& kw);
  enum class PhotonsIn { Global, Light, Object };
  void parse_photons(const Token& kw, PhotonsIn where);  // parse_photons.cpp: read, checked, skipped
  NodePtr parse_ris_light(const Token& kw);

  // ---- statements (parser.cpp)
  CameraSpec parse_camera_spec(const Token& kw);
  void parse_statement();
  void parse_declare(const Token& d);
  Symbol parse_declare_rhs();
  void include_file(const std::string& name, const SourcePos& pos);
  // An input file found as POV-Ray finds one: each of names in the folder of the file that names
  // it (pos's), then in each include_search_dirs folder. The first regular file, failing at pos
  // when it is over the size guard (`what`, "include file", names it); else empty, *not_a_file set
  // to the first that exists but is no file ("P is a directory") if it is still empty.
  std::filesystem::path find_input_file(const std::vector<std::string>& names, const SourcePos& pos,
                                        const std::string& what, std::string* not_a_file);
  void parse_global_settings();
  void parse_environment(const Token& kw);  // background, sky_sphere, fog (skipped)
  Sky parse_sky_body(const Token& kw);
  void skip_block(const SourcePos& pos);
  void push_frame(Frame f, const SourcePos& pos);

  const ParseOptions& options_;
  std::deque<Frame> frames_;  // a deque: a new frame never moves the others (tokens peek() returned stay)
  std::map<std::string, SymbolPtr> globals_;
  // The token peek() last found to be no directive or macro call: (frame count, index), or none.
  std::optional<std::pair<size_t, size_t>> checked_;
  std::uint64_t steps_ = 0;
  std::vector<unsigned> rand_streams_;  // seed() and rand(): POV-Ray's generator
  double version_ = 3.7;
  int depth_ = 0;
  std::uint64_t total_shapes_ = 0;
  bool ris_inc_ = false;
  bool version_seen_ = false;
  Finish default_finish_;
  std::optional<Pigment> default_pigment_;
  std::vector<std::string> warned_;  // features warned about once
  ParsedScene out_;
  std::map<std::pair<std::string, double>, std::shared_ptr<const ImageTexels>> images_;  // image_map files by path and gamma, decoded once
};

bool is_object_keyword(const std::string& w);
// A keyword, built-in function or constant: never declared by a scene.
bool is_reserved(const std::string& w);
// Why a POV-Ray keyword outside the subset is refused ("CSG difference is ..."), or null.
const char* unsupported_reason(const std::string& w);
// POV-Ray's objects outside the subset (CSG difference, cylinder ...): read, so that a scene may
// declare them, and refused where placed. Null for any other word.
const char* unsupported_object(const std::string& w);
// The shapes an object node stands for, as the scene-size guard counts them, at most kMaxShapes + 1:
// a CSG or reference its children's, a mesh its faces, a light one and its looks_like, anything
// else two (a RectLight's two triangles; one for every other shape).
std::uint64_t shape_count(const Node& n);
// The directories searched for #include after the including file's own (--include first, then
// POV-Ray's installed include folder when there is one).
std::vector<std::string> include_search_dirs(const ParseOptions& o);

}  // namespace ris::sdl
