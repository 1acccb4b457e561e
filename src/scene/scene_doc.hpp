#pragma once
// A scene file as parsed TOML, read through typed getters that check types and
// ranges and remember every key they were asked for. After the scene is built,
// check_all_used() rejects any key nobody asked for (a typo), suggesting the
// nearest known key. Every error names file, line, key and what was expected.
//
// The TOML library stays inside scene_doc.cpp (compiled host-only: nvcc's
// front end cannot digest toml++), so this header declares only.
#include <initializer_list>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "scene/scene_error.hpp"

namespace ksph {

class SceneDoc {
 public:
  SceneDoc();
  static SceneDoc from_file(const std::string& path);
  static SceneDoc from_string(const std::string& text, const std::string& name);

  const std::string& file() const;
  const std::string& text() const;

  // --set KEY=VALUE: VALUE is a TOML value (1.5, true, "x", [1, 2]); a bare word is taken as a string.
  void set(const std::string& assignment);
  // The --set assignments applied, in order (a snapshot keeps them for restart).
  const std::vector<std::string>& assignments() const;

  bool has(const std::string& key);
  double get_double(const std::string& key, double fallback);
  double require_double(const std::string& key);
  // A number with lo < x (or lo <= x when inclusive) and x < hi.
  double get_double_in(const std::string& key, double fallback, double lo, double hi,
                       bool inclusive_lo = false);
  long get_int(const std::string& key, long fallback, long lo = std::numeric_limits<long>::min());
  bool get_bool(const std::string& key, bool fallback);
  std::string get_string(const std::string& key, const std::string& fallback);
  std::string get_choice(const std::string& key, const std::string& fallback,
                         std::initializer_list<const char*> choices);
  std::string get_choice(const std::string& key, const std::string& fallback,
                         const std::vector<std::string>& choices);
  std::vector<double> get_doubles(const std::string& key, const std::vector<double>& fallback);
  std::vector<std::string> get_strings(const std::string& key, const std::vector<std::string>& fallback);

  // Rejects every key in the file that no getter asked for.
  void check_all_used() const;

  [[noreturn]] void fail_value(const std::string& key, const std::string& expected, double got) const;
  // "file:line: key 'k': why", for a key given where it has no effect.
  [[noreturn]] void fail_key(const std::string& key, const std::string& why) const;
  // "file:line: " for a key ("file: (--set) " when --set gave it).
  std::string where(const std::string& key) const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace ksph
