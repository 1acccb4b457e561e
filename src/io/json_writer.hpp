#pragma once
// A minimal JSON object writer for summary.json (flat values, string and integer lists).
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace ksph {

class JsonObject {
 public:
  void add(const std::string& key, const std::string& value) {
    items_.push_back(quote(key) + ": " + quote(value));
  }
  void add(const std::string& key, const char* value) { add(key, std::string(value)); }
  void add(const std::string& key, double value) {
    char buf[64];
    if (std::isfinite(value))
      std::snprintf(buf, sizeof buf, "%.10g", value);
    else
      std::snprintf(buf, sizeof buf, "null");
    items_.push_back(quote(key) + ": " + buf);
  }
  void add(const std::string& key, long value) {
    items_.push_back(quote(key) + ": " + std::to_string(value));
  }
  void add(const std::string& key, int value) { add(key, static_cast<long>(value)); }
  void add(const std::string& key, bool value) {
    items_.push_back(quote(key) + ": " + (value ? "true" : "false"));
  }
  void add(const std::string& key, const std::vector<std::string>& list) {
    std::string s = "[";
    for (std::size_t k = 0; k < list.size(); ++k) s += (k ? ", " : "") + quote(list[k]);
    items_.push_back(quote(key) + ": " + s + "]");
  }
  void add(const std::string& key, const std::vector<long>& list) {
    std::string s = "[";
    for (std::size_t k = 0; k < list.size(); ++k) s += (k ? ", " : "") + std::to_string(list[k]);
    items_.push_back(quote(key) + ": " + s + "]");
  }
  void add(const std::string& key, const std::vector<double>& list) {
    std::string s = "[";
    for (std::size_t k = 0; k < list.size(); ++k) {
      char buf[64];
      std::snprintf(buf, sizeof buf, std::isfinite(list[k]) ? "%.10g" : "null", list[k]);
      s += (k ? ", " : "") + std::string(buf);
    }
    items_.push_back(quote(key) + ": " + s + "]");
  }
  void add_object(const std::string& key, const JsonObject& o) {
    items_.push_back(quote(key) + ": " + o.str(2));
  }
  std::string str(int indent = 0) const {
    const std::string pad(indent + 2, ' '), end(indent, ' ');
    std::string s = "{\n";
    for (std::size_t k = 0; k < items_.size(); ++k)
      s += pad + items_[k] + (k + 1 < items_.size() ? ",\n" : "\n");
    return s + end + "}";
  }

 private:
  static std::string quote(const std::string& v) {
    std::string s = "\"";
    for (char c : v) {
      if (c == '"' || c == '\\')
        s += '\\', s += c;
      else if (c == '\n')
        s += "\\n";
      else if (static_cast<unsigned char>(c) < 0x20)
        s += ' ';
      else
        s += c;
    }
    return s + "\"";
  }
  std::vector<std::string> items_;
};

}  // namespace ksph
