// SPDX-License-Identifier: Apache-2.0
#pragma once
// Typed, error-collecting reading of JSON configuration.
//
// Every part of torsion that takes JSON (the daemon config, the gearbox file, plugin options,
// signal sidecars) reads it through ObjectReader so that all problems of a document are found in
// one pass and each names its JSON pointer (RFC 6901, e.g. `/sources/0/sample_rate_hz`) and what
// was expected. Reading never throws on bad content: problems are appended to a Problems list and
// the output keeps its default. Callers throw ConfigError once, at the end, if the list is not empty.
//
// Keys named `comment` or ending in `_comment` are documentation and accepted anywhere (string or
// array of strings). Any other key that the reader was not asked about is reported by finish().

#include <cstdint>
#include <initializer_list>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace torsion::config {

struct Problem {
  std::string pointer;  // JSON pointer of the offending value ("" is the document root)
  std::string message;  // what is wrong and what was expected
};

class Problems {
 public:
  void add(std::string pointer, std::string message);
  [[nodiscard]] bool empty() const noexcept { return list_.empty(); }
  [[nodiscard]] std::size_t size() const noexcept { return list_.size(); }
  [[nodiscard]] const std::vector<Problem>& list() const noexcept { return list_; }
  // One line per problem: "<source>: <pointer>: <message>".
  [[nodiscard]] std::string format(std::string_view source) const;
  // Throws ConfigError when any problem was recorded.
  void throw_if_any(std::string_view source) const;

 private:
  std::vector<Problem> list_;
};

// One problem as a line: "<source>: <pointer>: <message>", or "<source>: <message>" for one about
// the whole document (empty pointer: the file cannot be opened, is not JSON, ...), so that no
// message shows an empty "path: : " component.
[[nodiscard]] std::string describe(std::string_view source, const Problem& p);

class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string source, std::vector<Problem> problems);
  [[nodiscard]] const std::vector<Problem>& problems() const noexcept { return problems_; }
  [[nodiscard]] const std::string& source() const noexcept { return source_; }

 private:
  std::string source_;
  std::vector<Problem> problems_;
};

// Numeric bounds. Defaults are unbounded.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;

  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }
  [[nodiscard]] bool contains(double v) const noexcept;
  [[nodiscard]] std::string describe() const;  // e.g. "> 0", "in [1, 64]"
};

// Escapes one reference token for a JSON pointer (~ → ~0, / → ~1).
std::string pointer_token(std::string_view key);

// Parses text as JSON; a syntax error becomes a Problem at "" with line/column. Returns null then.
nlohmann::json parse_document(std::string_view text, Problems& problems);
// Reads and parses a file; unreadable files become a Problem. Returns null on failure.
nlohmann::json load_document(const std::string& path, Problems& problems);

class ObjectReader {
 public:
  // `value` must outlive the reader. A value that is not an object is reported once and every
  // later lookup quietly finds nothing.
  ObjectReader(const nlohmann::json& value, std::string pointer, Problems& problems);

  [[nodiscard]] const std::string& pointer() const noexcept { return pointer_; }
  [[nodiscard]] std::string pointer_of(std::string_view key) const;
  [[nodiscard]] bool has(std::string_view key) const;
  [[nodiscard]] bool valid() const noexcept { return object_ != nullptr; }
  [[nodiscard]] Problems& problems() noexcept { return problems_; }
  // The raw value of a key (marks it read), or nullptr when absent.
  const nlohmann::json* raw(std::string_view key);

  // Optional keys keep `out` unchanged when absent; required keys report "missing required key".
  void optional(std::string_view key, double& out, Range range = {});
  void required(std::string_view key, double& out, Range range = {});
  void optional(std::string_view key, std::int64_t& out, Range range = {});
  void required(std::string_view key, std::int64_t& out, Range range = {});
  void optional(std::string_view key, int& out, Range range = {});
  void required(std::string_view key, int& out, Range range = {});
  void optional(std::string_view key, std::uint32_t& out, Range range = {});
  void optional(std::string_view key, std::size_t& out, Range range = {});
  void optional(std::string_view key, bool& out);
  void optional(std::string_view key, std::string& out);
  void required(std::string_view key, std::string& out);
  void optional(std::string_view key, std::vector<double>& out, Range element_range = {});

  // A string from a fixed set, mapped to an enum value.
  template <class E>
  void optional_enum(std::string_view key, E& out,
                     std::initializer_list<std::pair<std::string_view, E>> choices);
  template <class E>
  void required_enum(std::string_view key, E& out,
                     std::initializer_list<std::pair<std::string_view, E>> choices);

  // A nested object. Absent optional objects yield a reader over an empty object, so defaults stay.
  ObjectReader object(std::string_view key, bool required = false);
  // A nested array; returns nullptr (and reports, if required) when absent or not an array.
  const nlohmann::json* array(std::string_view key, bool required = false);

  // Reports every key present in the object that nothing asked for. Call once, after reading.
  void finish();

  void report(std::string_view key, std::string message);  // a semantic problem at a key
  void report_here(std::string message);                    // a problem at this object

 private:
  const nlohmann::json* lookup(std::string_view key, bool required, const char* expected);
  bool read_number(std::string_view key, bool required, Range range, bool integral, double& value);
  bool enum_lookup_(std::string_view key, bool required, const std::string** text);
  void report_choices_(std::string_view key, const std::string& got, const std::vector<std::string_view>& names);

  const nlohmann::json* object_ = nullptr;
  std::string pointer_;
  Problems& problems_;
  std::set<std::string, std::less<>> seen_;
  static const nlohmann::json kEmptyObject;
};

// A short, readable rendering of a JSON value's type and value for messages.
std::string describe_value(const nlohmann::json& value);

template <class E>
void ObjectReader::optional_enum(std::string_view key, E& out,
                                 std::initializer_list<std::pair<std::string_view, E>> choices) {
  const std::string* text = nullptr;
  if (!enum_lookup_(key, false, &text)) return;
  std::vector<std::string_view> names;
  for (const auto& [name, value] : choices) {
    if (name == *text) { out = value; return; }
    names.push_back(name);
  }
  report_choices_(key, *text, names);
}

template <class E>
void ObjectReader::required_enum(std::string_view key, E& out,
                                 std::initializer_list<std::pair<std::string_view, E>> choices) {
  const std::string* text = nullptr;
  if (!enum_lookup_(key, true, &text)) return;
  std::vector<std::string_view> names;
  for (const auto& [name, value] : choices) {
    if (name == *text) { out = value; return; }
    names.push_back(name);
  }
  report_choices_(key, *text, names);
}

}  // namespace torsion::config
