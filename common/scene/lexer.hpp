// lexer: POV-Ray SDL text to tokens with source positions (POV-Ray 3.7 manual 3.3.1.2-4).
// Identifiers [A-Za-z_][A-Za-z0-9_]* (keywords are identifiers the parser recognises), numbers
// 1, 1., .5, 1e-3, strings "...", directives #word, and punctuation. Comments // and /* */, which
// nest as in POV-Ray. Every limit is bounded so that no input can exhaust memory or hang.
#pragma once

#include <string>
#include <vector>

#include "common/scene/error.hpp"

namespace ris::sdl {

inline constexpr size_t kMaxTokenLength = 256;        // identifiers and numbers; longer is an error
inline constexpr size_t kMaxStringLength = 4096;      // string literals (file names)
inline constexpr size_t kMaxFileBytes = 64u << 20;    // one source file
inline constexpr size_t kMaxTokensPerFile = 16u << 20;

struct Token {
  enum class Kind { End, Number, Ident, String, Directive, Punct };
  Kind kind = Kind::End;
  std::string text;     // identifier, directive name without '#', string contents, or punctuation
  double number = 0.0;  // Kind::Number: the value, always finite
  SourcePos pos;

  bool is(Kind k, const char* s) const { return kind == k && text == s; }
  bool is_punct(const char* s) const { return is(Kind::Punct, s); }
  bool is_ident(const char* s) const { return is(Kind::Ident, s); }
};

// Tokenises a whole file; the last token is Kind::End. Throws SceneError on bad input.
std::vector<Token> tokenize(const std::shared_ptr<const SourceFile>& file);

// A readable description of a token for messages: `'{'`, `identifier 'Foo'`, `end of file`.
std::string describe(const Token& t);

}  // namespace ris::sdl
