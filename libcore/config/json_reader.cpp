// SPDX-License-Identifier: Apache-2.0
#include "config/json_reader.hpp"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace torsion::config {

using nlohmann::json;

const json ObjectReader::kEmptyObject = json::object();

void Problems::add(std::string pointer, std::string message) {
  list_.push_back({std::move(pointer), std::move(message)});
}

std::string Problems::format(std::string_view source) const {
  std::string out;
  for (const auto& p : list_) {
    out += source;
    out += ": ";
    out += p.pointer.empty() ? std::string("(document)") : p.pointer;
    out += ": ";
    out += p.message;
    out += '\n';
  }
  return out;
}

std::string describe(std::string_view source, const Problem& p) {
  std::string out(source);
  out += ": ";
  if (!p.pointer.empty()) out += p.pointer + ": ";
  return out + p.message;
}

void Problems::throw_if_any(std::string_view source) const {
  if (!list_.empty()) throw ConfigError(std::string(source), list_);
}

namespace {
std::string join_problems(const std::string& source, const std::vector<Problem>& problems) {
  Problems p;
  for (const auto& x : problems) p.add(x.pointer, x.message);
  std::string text = p.format(source);
  if (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

std::string format_number(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}
}  // namespace

ConfigError::ConfigError(std::string source, std::vector<Problem> problems)
    : std::runtime_error(join_problems(source, problems)),
      source_(std::move(source)),
      problems_(std::move(problems)) {}

bool Range::contains(double v) const noexcept {
  if (std::isnan(v)) return false;
  if (min_exclusive ? !(v > min) : !(v >= min)) return false;
  if (max_exclusive ? !(v < max) : !(v <= max)) return false;
  return true;
}

std::string Range::describe() const {
  const bool has_min = std::isfinite(min);
  const bool has_max = std::isfinite(max);
  if (has_min && has_max) {
    return std::string("in ") + (min_exclusive ? "(" : "[") + format_number(min) + ", " +
           format_number(max) + (max_exclusive ? ")" : "]");
  }
  if (has_min) return (min_exclusive ? "> " : ">= ") + format_number(min);
  if (has_max) return (max_exclusive ? "< " : "<= ") + format_number(max);
  return "finite";
}

std::string pointer_token(std::string_view key) {
  std::string out;
  out.reserve(key.size());
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

std::string describe_value(const json& value) {
  std::string text = value.dump(-1, ' ', false, json::error_handler_t::replace);
  if (text.size() > 40) {
    std::size_t cut = 37;
    // Never split a UTF-8 sequence: step back over continuation bytes (10xxxxxx).
    while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0u) == 0x80u) --cut;
    text = text.substr(0, cut) + "...";
  }
  return std::string(value.type_name()) + " " + text;
}

namespace {

// Deeper than any torsion document needs (the deepest nests 6 levels). Every later walk over a
// value (dump, compare, destroy) recurses once per level, so a document nested 60,000 levels deep
// would overflow the stack far from here; it is refused as it is parsed.
constexpr int kMaxDepth = 128;

struct TooDeep {};

}  // namespace

json parse_document(std::string_view text, Problems& problems) {
  try {
    const json::parser_callback_t depth_guard = [](int depth, json::parse_event_t event, json&) {
      if (depth > kMaxDepth && (event == json::parse_event_t::object_start || event == json::parse_event_t::array_start))
        throw TooDeep{};
      return true;
    };
    return json::parse(text.begin(), text.end(), depth_guard);
  } catch (const TooDeep&) {
    problems.add("", "not valid JSON here: nested more than " + std::to_string(kMaxDepth) + " levels deep");
    return nullptr;
  } catch (const json::exception& e) {
    // parse_error for syntax; out_of_range for numbers no double can hold (e.g. 1e400).
    problems.add("", std::string("not valid JSON: ") + e.what());
    return nullptr;
  }
}

// Largest file load_document reads; torsion documents are kilobytes, so this only stops runaways.
constexpr std::size_t kMaxDocumentBytes = std::size_t{64} << 20;

json load_document(const std::string& path, Problems& problems) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    problems.add("", "cannot open file '" + path + "': " + std::strerror(errno));
    return nullptr;
  }
  // Read at most one byte past the cap, so that /dev/zero or a runaway file is refused quickly.
  std::string text;
  std::array<char, 65536> chunk{};
  while (text.size() <= kMaxDocumentBytes && in.read(chunk.data(), chunk.size()).gcount() > 0)
    text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
  if (in.bad()) {
    problems.add("", "cannot read file '" + path + "'");
    return nullptr;
  }
  if (text.size() > kMaxDocumentBytes) {
    problems.add("", "file '" + path + "' is larger than " + std::to_string(kMaxDocumentBytes >> 20) +
                         " MiB; no torsion JSON document is that big");
    return nullptr;
  }
  return parse_document(text, problems);
}

ObjectReader::ObjectReader(const json& value, std::string pointer, Problems& problems)
    : pointer_(std::move(pointer)), problems_(problems) {
  if (value.is_object()) {
    object_ = &value;
  } else {
    problems_.add(pointer_, "expected an object, got " + describe_value(value));
  }
}

std::string ObjectReader::pointer_of(std::string_view key) const {
  return pointer_ + "/" + pointer_token(key);
}

bool ObjectReader::has(std::string_view key) const {
  return object_ != nullptr && object_->contains(key);
}

const json* ObjectReader::raw(std::string_view key) {
  if (object_ == nullptr) return nullptr;
  auto it = object_->find(key);
  if (it == object_->end()) return nullptr;
  seen_.emplace(key);
  return &*it;
}

const json* ObjectReader::lookup(std::string_view key, bool required, const char* expected) {
  if (object_ == nullptr) return nullptr;
  const json* v = raw(key);
  if (v == nullptr && required) {
    problems_.add(pointer_of(key), std::string("missing required key (expected ") + expected + ")");
  }
  return v;
}

bool ObjectReader::read_number(std::string_view key, bool required, Range range, bool integral,
                               double& value) {
  const char* expected = integral ? "an integer" : "a number";
  const json* v = lookup(key, required, expected);
  if (v == nullptr) return false;
  if (!v->is_number()) {
    problems_.add(pointer_of(key), std::string("expected ") + expected + " " + range.describe() +
                                       ", got " + describe_value(*v));
    return false;
  }
  const double d = v->get<double>();
  if (integral && !(v->is_number_integer() || v->is_number_unsigned()) &&
      (!std::isfinite(d) || d != std::floor(d))) {
    problems_.add(pointer_of(key), std::string("expected an integer, got ") + describe_value(*v));
    return false;
  }
  if (!range.contains(d)) {
    problems_.add(pointer_of(key), std::string("expected ") + expected + " " + range.describe() +
                                       ", got " + format_number(d));
    return false;
  }
  value = d;
  return true;
}

void ObjectReader::optional(std::string_view key, double& out, Range range) {
  double v = 0;
  if (read_number(key, false, range, false, v)) out = v;
}
void ObjectReader::required(std::string_view key, double& out, Range range) {
  double v = 0;
  if (read_number(key, true, range, false, v)) out = v;
}

namespace {
Range clip(Range r, double lo, double hi) {
  if (r.min < lo) { r.min = lo; r.min_exclusive = false; }
  if (r.max > hi) { r.max = hi; r.max_exclusive = false; }
  return r;
}
}  // namespace

void ObjectReader::optional(std::string_view key, std::int64_t& out, Range range) {
  double v = 0;
  if (read_number(key, false, clip(range, -9.007199254740992e15, 9.007199254740992e15), true, v))
    out = static_cast<std::int64_t>(v);
}
void ObjectReader::required(std::string_view key, std::int64_t& out, Range range) {
  double v = 0;
  if (read_number(key, true, clip(range, -9.007199254740992e15, 9.007199254740992e15), true, v))
    out = static_cast<std::int64_t>(v);
}
void ObjectReader::optional(std::string_view key, int& out, Range range) {
  double v = 0;
  if (read_number(key, false, clip(range, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()),
                  true, v))
    out = static_cast<int>(v);
}
void ObjectReader::required(std::string_view key, int& out, Range range) {
  double v = 0;
  if (read_number(key, true, clip(range, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()),
                  true, v))
    out = static_cast<int>(v);
}
void ObjectReader::optional(std::string_view key, std::uint32_t& out, Range range) {
  double v = 0;
  if (read_number(key, false, clip(range, 0, 4294967295.0), true, v)) out = static_cast<std::uint32_t>(v);
}
void ObjectReader::optional(std::string_view key, std::size_t& out, Range range) {
  double v = 0;
  if (read_number(key, false, clip(range, 0, 9.007199254740992e15), true, v)) out = static_cast<std::size_t>(v);
}

void ObjectReader::optional(std::string_view key, bool& out) {
  const json* v = lookup(key, false, "a boolean");
  if (v == nullptr) return;
  if (!v->is_boolean()) {
    problems_.add(pointer_of(key), "expected a boolean, got " + describe_value(*v));
    return;
  }
  out = v->get<bool>();
}

void ObjectReader::optional(std::string_view key, std::string& out) {
  const json* v = lookup(key, false, "a string");
  if (v == nullptr) return;
  if (!v->is_string()) {
    problems_.add(pointer_of(key), "expected a string, got " + describe_value(*v));
    return;
  }
  out = v->get<std::string>();
}

void ObjectReader::required(std::string_view key, std::string& out) {
  const json* v = lookup(key, true, "a string");
  if (v == nullptr) return;
  if (!v->is_string()) {
    problems_.add(pointer_of(key), "expected a string, got " + describe_value(*v));
    return;
  }
  out = v->get<std::string>();
}

void ObjectReader::optional(std::string_view key, std::vector<double>& out, Range element_range) {
  const json* v = lookup(key, false, "an array of numbers");
  if (v == nullptr) return;
  if (!v->is_array()) {
    problems_.add(pointer_of(key), "expected an array of numbers, got " + describe_value(*v));
    return;
  }
  std::vector<double> values;
  bool ok = true;
  for (std::size_t i = 0; i < v->size(); ++i) {
    const json& e = (*v)[i];
    const std::string where = pointer_of(key) + "/" + std::to_string(i);
    if (!e.is_number()) {
      problems_.add(where, "expected a number " + element_range.describe() + ", got " + describe_value(e));
      ok = false;
    } else if (!element_range.contains(e.get<double>())) {
      problems_.add(where, "expected a number " + element_range.describe() + ", got " +
                               format_number(e.get<double>()));
      ok = false;
    } else {
      values.push_back(e.get<double>());
    }
  }
  if (ok) out = std::move(values);
}

bool ObjectReader::enum_lookup_(std::string_view key, bool required, const std::string** text) {
  const json* v = lookup(key, required, "a string");
  if (v == nullptr) return false;
  if (!v->is_string()) {
    problems_.add(pointer_of(key), "expected a string, got " + describe_value(*v));
    return false;
  }
  *text = v->get_ptr<const std::string*>();
  return true;
}

void ObjectReader::report_choices_(std::string_view key, const std::string& got,
                                   const std::vector<std::string_view>& names) {
  std::string list;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) list += ", ";
    list += '"';
    list += names[i];
    list += '"';
  }
  problems_.add(pointer_of(key), "expected one of " + list + ", got \"" + got + "\"");
}

ObjectReader ObjectReader::object(std::string_view key, bool required) {
  const json* v = lookup(key, required, "an object");
  if (v == nullptr) return ObjectReader(kEmptyObject, pointer_of(key), problems_);
  return ObjectReader(*v, pointer_of(key), problems_);
}

const json* ObjectReader::array(std::string_view key, bool required) {
  const json* v = lookup(key, required, "an array");
  if (v == nullptr) return nullptr;
  if (!v->is_array()) {
    problems_.add(pointer_of(key), "expected an array, got " + describe_value(*v));
    return nullptr;
  }
  return v;
}

namespace {
bool is_comment_key(std::string_view key) {
  constexpr std::string_view kSuffix = "_comment";
  return key == "comment" ||
         (key.size() > kSuffix.size() && key.substr(key.size() - kSuffix.size()) == kSuffix);
}
bool is_comment_value(const json& v) {
  if (v.is_string()) return true;
  if (!v.is_array()) return false;
  for (const auto& e : v)
    if (!e.is_string()) return false;
  return true;
}
}  // namespace

void ObjectReader::finish() {
  if (object_ == nullptr) return;
  for (auto it = object_->begin(); it != object_->end(); ++it) {
    if (seen_.count(it.key()) != 0) continue;
    if (is_comment_key(it.key())) {
      if (!is_comment_value(it.value()))
        problems_.add(pointer_of(it.key()), "a comment must be a string or an array of strings");
      continue;
    }
    problems_.add(pointer_of(it.key()), "unknown key");
  }
}

void ObjectReader::report(std::string_view key, std::string message) {
  problems_.add(pointer_of(key), std::move(message));
}

void ObjectReader::report_here(std::string message) { problems_.add(pointer_, std::move(message)); }

}  // namespace torsion::config
