// SceneDoc over toml++. Host code only (compiled with --host-only under nvcc_wrapper).
#include "scene/scene_doc.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

namespace ksph {

struct SceneDoc::Impl {
  std::string file, text;
  toml::table root;
  std::set<std::string> known;
  std::set<std::string> overridden;
  std::vector<std::string> assignments;

  const toml::node* node(const std::string& key) const { return root.at_path(key).node(); }
  const toml::node* lookup(const std::string& key) {
    known.insert(key);
    return node(key);
  }
  std::string where(const std::string& key, const toml::node* n) const {
    if (overridden.count(key)) return file + ": (--set) ";
    if (n && n->source().begin.line > 0) return file + ":" + std::to_string(n->source().begin.line) + ": ";
    return file + ": ";
  }
  [[noreturn]] void fail(const std::string& key, const toml::node& n, const std::string& expected) const {
    std::ostringstream got;
    n.visit([&](auto&& v) { got << v; });
    throw SceneError(where(key, &n) + "key '" + key + "': expected " + expected + ", got " +
                     std::string(toml::impl::node_type_friendly_names[static_cast<int>(n.type())]) + " " +
                     got.str());
  }
  [[noreturn]] void missing(const std::string& key, const std::string& expected) const {
    throw SceneError(file + ": key '" + key + "' is required (" + expected + ")");
  }
  static std::size_t distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      cur[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j)
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      std::swap(prev, cur);
    }
    return prev[b.size()];
  }
  template <class Names>
  static std::string suggestion(const std::string& got, const Names& names) {
    std::string best;
    std::size_t best_d = std::string::npos;
    for (const auto& c : names) {
      const std::size_t d = distance(got, c);
      if (d < best_d) best_d = d, best = c;
    }
    if (best.empty() || best_d > std::max<std::size_t>(2, got.size() / 3)) return "";
    return "; did you mean '" + best + "'?";
  }
  static void merge(toml::table& into, const toml::table& from) {
    for (auto&& [k, v] : from) {
      if (v.is_table() && into.contains(k) && into[k].is_table()) {
        merge(*into[k].as_table(), *v.as_table());
      } else {
        into.insert_or_assign(k, v);
      }
    }
  }
  void check_table(const toml::table& t, const std::string& prefix) const {
    for (auto&& [k, v] : t) {
      const std::string path = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (known.count(path)) continue;
      if (v.is_table()) {
        const bool any_known_below = std::any_of(
            known.begin(), known.end(), [&](const std::string& s) { return s.rfind(path + ".", 0) == 0; });
        if (any_known_below) {
          check_table(*v.as_table(), path);
          continue;
        }
      }
      const int line = k.source().begin.line > 0 ? static_cast<int>(k.source().begin.line)
                                                 : static_cast<int>(v.source().begin.line);
      const std::string loc =
          overridden.count(path) ? file + ": (--set) " : file + ":" + std::to_string(line) + ": ";
      throw SceneError(loc + "unknown key '" + path + "'" + suggestion(path, known));
    }
  }
};

static std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

SceneDoc::SceneDoc() : impl_(std::make_shared<Impl>()) {}

SceneDoc SceneDoc::from_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path + ": cannot open the scene file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return from_string(ss.str(), path);
}

SceneDoc SceneDoc::from_string(const std::string& text, const std::string& name) {
  SceneDoc doc;
  doc.impl_->file = name;
  doc.impl_->text = text;
  if (text.find('\0') != std::string::npos)
    throw SceneError(name + ": not a text file (it contains NUL bytes); a scene is a TOML file");
  try {
    doc.impl_->root = toml::parse(std::string_view(text), std::string_view(name));
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << name << ":" << e.source().begin.line << ": TOML syntax error: " << e.description();
    throw SceneError(msg.str());
  }
  return doc;
}

const std::string& SceneDoc::file() const { return impl_->file; }
const std::string& SceneDoc::text() const { return impl_->text; }
const std::vector<std::string>& SceneDoc::assignments() const { return impl_->assignments; }

void SceneDoc::set(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SceneError("--set " + assignment + ": expected KEY=VALUE, e.g. --set initial.n_left=800");
  const std::string key = trim(assignment.substr(0, eq)), value = trim(assignment.substr(eq + 1));
  toml::table parsed;
  try {
    parsed = toml::parse(std::string_view(key + " = " + value), std::string_view("--set"));
  } catch (const toml::parse_error&) {
    try {
      parsed = toml::parse(std::string_view(key + " = \"" + value + "\""), std::string_view("--set"));
    } catch (const toml::parse_error& e) {
      throw SceneError("--set " + assignment + ": " + std::string(e.description()));
    }
  }
  Impl::merge(impl_->root, parsed);
  impl_->overridden.insert(key);
  impl_->assignments.push_back(assignment);
}

bool SceneDoc::has(const std::string& key) { return impl_->lookup(key) != nullptr; }

double SceneDoc::get_double(const std::string& key, double fallback) {
  const toml::node* n = impl_->lookup(key);
  if (!n) return fallback;
  if (auto v = n->value<double>()) return *v;  // integers convert
  impl_->fail(key, *n, "a number");
}

double SceneDoc::require_double(const std::string& key) {
  if (!impl_->lookup(key)) impl_->missing(key, "a number");
  return get_double(key, 0.0);
}

double SceneDoc::get_double_in(const std::string& key, double fallback, double lo, double hi,
                               bool inclusive_lo) {
  const double x = get_double(key, fallback);
  const bool ok = (inclusive_lo ? x >= lo : x > lo) && x < hi && x == x;
  if (!ok) {
    std::ostringstream want;
    want << "a number " << (inclusive_lo ? ">= " : "> ") << lo;
    if (hi < 1e300) want << " and < " << hi;
    fail_value(key, want.str(), x);
  }
  return x;
}

long SceneDoc::get_int(const std::string& key, long fallback, long lo) {
  const toml::node* n = impl_->lookup(key);
  if (!n) return fallback;
  const auto v = n->value_exact<int64_t>();
  if (!v) impl_->fail(key, *n, "an integer");
  if (*v < lo) fail_value(key, "an integer >= " + std::to_string(lo), static_cast<double>(*v));
  return static_cast<long>(*v);
}

bool SceneDoc::get_bool(const std::string& key, bool fallback) {
  const toml::node* n = impl_->lookup(key);
  if (!n) return fallback;
  if (auto v = n->value_exact<bool>()) return *v;
  impl_->fail(key, *n, "true or false");
}

std::string SceneDoc::get_string(const std::string& key, const std::string& fallback) {
  const toml::node* n = impl_->lookup(key);
  if (!n) return fallback;
  if (auto v = n->value_exact<std::string>()) return *v;
  impl_->fail(key, *n, "a string");
}

std::string SceneDoc::get_choice(const std::string& key, const std::string& fallback,
                                 std::initializer_list<const char*> choices) {
  return get_choice(key, fallback, std::vector<std::string>(choices.begin(), choices.end()));
}

std::string SceneDoc::get_choice(const std::string& key, const std::string& fallback,
                                 const std::vector<std::string>& choices) {
  const std::string v = get_string(key, fallback);
  for (const auto& c : choices)
    if (v == c) return v;
  std::string list;
  for (const auto& c : choices) list += std::string(list.empty() ? "" : ", ") + "\"" + c + "\"";
  throw SceneError(impl_->where(key, impl_->node(key)) + "key '" + key + "': expected one of " + list +
                   ", got \"" + v + "\"" + Impl::suggestion(v, choices));
}

std::vector<double> SceneDoc::get_doubles(const std::string& key, const std::vector<double>& fallback) {
  const toml::node* n = impl_->lookup(key);
  if (!n) return fallback;
  if (auto v = n->value<double>()) return {*v};
  const toml::array* arr = n->as_array();
  if (!arr) impl_->fail(key, *n, "a number or an array of numbers");
  std::vector<double> out;
  for (const auto& e : *arr) {
    auto v = e.value<double>();
    if (!v) impl_->fail(key, e, "an array of numbers");
    out.push_back(*v);
  }
  return out;
}

std::vector<std::string> SceneDoc::get_strings(const std::string& key,
                                               const std::vector<std::string>& fallback) {
  const toml::node* n = impl_->lookup(key);
  if (!n) return fallback;
  if (auto v = n->value_exact<std::string>()) return {*v};
  const toml::array* arr = n->as_array();
  if (!arr) impl_->fail(key, *n, "a string or an array of strings");
  std::vector<std::string> out;
  for (const auto& e : *arr) {
    auto v = e.value_exact<std::string>();
    if (!v) impl_->fail(key, e, "an array of strings");
    out.push_back(*v);
  }
  return out;
}

void SceneDoc::check_all_used() const { impl_->check_table(impl_->root, ""); }

void SceneDoc::fail_value(const std::string& key, const std::string& expected, double got) const {
  std::ostringstream msg;
  msg << impl_->where(key, impl_->node(key)) << "key '" << key << "': expected " << expected << ", got "
      << got;
  throw SceneError(msg.str());
}

void SceneDoc::fail_key(const std::string& key, const std::string& why) const {
  throw SceneError(impl_->where(key, impl_->node(key)) + "key '" + key + "': " + why);
}

std::string SceneDoc::where(const std::string& key) const { return impl_->where(key, impl_->node(key)); }

}  // namespace ksph
