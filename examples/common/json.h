// The JSON the programs write: the command-line program's reports and the benchmarks' lines. A flat
// object, field by field; strings escaped, non-finite numbers as null (JSON has no NaN).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_PROGRAMS_JSON_H
#define DIRFIELD_PROGRAMS_JSON_H

#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

namespace dirfield_programs {

/// `s` as a JSON string literal.
inline std::string json_string(const std::string& s) {
  std::ostringstream out;
  out << '"';
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') out << '\\' << c;
    else if (c < 0x20) out << "\\u" << std::hex << std::setw(4) << std::setfill('0') << int(c) << std::dec;
    else out << c;
  }
  out << '"';
  return out.str();
}

/// A flat JSON object written field by field, numbers with `precision` significant digits.
class Json {
 public:
  explicit Json(int precision = 6) : precision_(precision) {}
  Json& field(const std::string& name, double value) {
    if (!std::isfinite(value)) return raw(name, "null");
    std::ostringstream s;
    s << std::setprecision(precision_) << value;
    return raw(name, s.str());
  }
  Json& field(const std::string& name, const std::string& value) { return raw(name, json_string(value)); }
  Json& field(const std::string& name, const char* value) { return field(name, std::string(value)); }
  /// A value already in JSON (a nested object, an array, true).
  Json& raw(const std::string& name, const std::string& value) {
    fields_.push_back(json_string(name) + ": " + value);
    return *this;
  }
  /// On one line, or one field per line (`multiline`).
  std::string str(bool multiline = false) const {
    std::string out = "{";
    for (std::size_t i = 0; i != fields_.size(); ++i)
      out += (i ? (multiline ? ",\n  " : ", ") : (multiline ? "\n  " : "")) + fields_[i];
    return out + (multiline ? "\n}" : "}");
  }

 private:
  int precision_;
  std::vector<std::string> fields_;
};

}  // namespace dirfield_programs

#endif  // DIRFIELD_PROGRAMS_JSON_H
