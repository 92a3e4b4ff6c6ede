// json: a small streaming JSON writer for the stats files. Keys and values are written in call
// order; commas and indentation are automatic. Strings are escaped (RFC 8259); a non-finite number
// is written as null (JSON has no NaN or Infinity). Doubles use the shortest text that reads back
// to the same value.
//
//   JsonWriter j;
//   j.begin_object(); j.key("spp").value(64); j.key("mean").begin_array(); ...; j.end_array(); j.end_object();
//   std::string text = j.str();
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace ris {

class JsonWriter {
 public:
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(std::string_view name);  // inside an object, before each value
  JsonWriter& value(std::string_view s);
  JsonWriter& value(const char* s) { return value(std::string_view(s)); }
  JsonWriter& value(double x);
  JsonWriter& value(int64_t x);
  JsonWriter& value(uint64_t x);
  JsonWriter& value(int x) { return value(static_cast<int64_t>(x)); }
  JsonWriter& value(unsigned x) { return value(static_cast<uint64_t>(x)); }
  JsonWriter& value(bool b);
  JsonWriter& null();
  // An already formatted JSON value (e.g. a chapter's own object), inserted verbatim.
  JsonWriter& raw(std::string_view json);

  // The text so far, with a final newline once every object and array is closed.
  std::string str() const;

 private:
  void before_value();
  void newline();
  void close(char bracket);
  std::string out_;
  std::vector<bool> first_;  // per open container: no element written yet
  bool after_key_ = false;
};

// A string as a JSON string literal, quotes included.
std::string json_quote(std::string_view s);

}  // namespace ris
