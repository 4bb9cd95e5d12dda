// SPDX-License-Identifier: Apache-2.0
#include "output.hpp"

#include <charconv>

#include "time_arg.hpp"

namespace torsion::tools::trend {
namespace {

using daemon::history::FieldValue;

constexpr std::size_t kTimeField = 1;  // t_ns: "time" follows it

void append_number(std::string& s, std::int64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

void append_number(std::string& s, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

void append_json_string(std::string& s, std::string_view text) {
  s += '"';
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      s += '\\';
      s += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      s += esc;
    } else {
      s += c;
    }
  }
  s += '"';
}

void append_csv_text(std::string& s, std::string_view text) {
  if (text.find_first_of(",\"\n") == std::string_view::npos) {
    s += text;
    return;
  }
  s += '"';
  for (const char c : text) s += c == '"' ? std::string("\"\"") : std::string(1, c);
  s += '"';
}

void append_value(std::string& s, const FieldValue& v, Format format) {
  switch (v.kind) {
    case FieldValue::Kind::null: break;
    case FieldValue::Kind::integer: append_number(s, v.integer); break;
    case FieldValue::Kind::real: append_number(s, v.real); break;
    case FieldValue::Kind::text:
      if (format == Format::json) append_json_string(s, v.text);
      else append_csv_text(s, v.text);
      break;
  }
}

void json_key(std::string& s, std::string_view key) {
  s += s.size() > 1 ? ",\"" : "\"";
  s += key;
  s += "\":";
}

}  // namespace

RowWriter::RowWriter(std::FILE* out, Format format, const std::vector<std::string>& fields)
    : out_(out), format_(format), fields_(fields) {}

void RowWriter::header() {
  if (format_ != Format::csv) return;
  std::string h;
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    h += (i == 0 ? "" : ",") + fields_[i];
    if (i == kTimeField) h += ",time";
  }
  std::fprintf(out_, "%s\n", h.c_str());
}

void RowWriter::row(std::span<const FieldValue> values) {
  line_.clear();
  if (format_ == Format::json) line_ += '{';
  for (std::size_t i = 0; i < values.size() && i < fields_.size(); ++i) {
    if (format_ == Format::json) {
      if (values[i].kind == FieldValue::Kind::null) continue;
      json_key(line_, fields_[i]);
    } else if (i > 0) {
      line_ += ',';
    }
    append_value(line_, values[i], format_);
    if (i == kTimeField) {
      if (format_ == Format::json) json_key(line_, "time");
      else line_ += ',';
      const std::string t = format_time(values[i].integer);
      if (format_ == Format::json) append_json_string(line_, t);
      else line_ += t;
    }
  }
  if (format_ == Format::json) line_ += '}';
  line_ += '\n';
  std::fwrite(line_.data(), 1, line_.size(), out_);
}

namespace {

std::string json_event(const daemon::history::TrendEvent& e) {
  std::string s = "{\"t_ns\":";
  append_number(s, e.t_ns);
  json_key(s, "time");
  append_json_string(s, format_time(e.t_ns));
  for (const auto& [key, text] : {std::pair{"channel", &e.channel}, {"kind", &e.kind}, {"previous", &e.previous},
                                  {"state", &e.state}}) {
    if (text->empty()) continue;
    json_key(s, key);
    append_json_string(s, *text);
  }
  if (e.confidence) {
    json_key(s, "confidence");
    append_number(s, *e.confidence);
  }
  json_key(s, "window_index");
  append_number(s, e.window_index);
  json_key(s, "reason");
  append_json_string(s, e.reason);
  return s + "}\n";
}

std::string csv_event(const daemon::history::TrendEvent& e) {
  std::string s;
  append_number(s, e.t_ns);
  s += "," + format_time(e.t_ns) + "," + e.channel + "," + e.kind + "," + e.previous + "," + e.state + ",";
  if (e.confidence) append_number(s, *e.confidence);
  s += ",";
  append_number(s, e.window_index);
  s += ",";
  append_csv_text(s, e.reason);
  return s + "\n";
}

}  // namespace

void write_events(std::FILE* out, Format format, const std::vector<daemon::history::TrendEvent>& events) {
  if (format == Format::csv) std::fprintf(out, "t_ns,time,channel,kind,previous,state,confidence,window_index,reason\n");
  for (const auto& e : events) {
    const std::string line = format == Format::json ? json_event(e) : csv_event(e);
    std::fwrite(line.data(), 1, line.size(), out);
  }
}

}  // namespace torsion::tools::trend
