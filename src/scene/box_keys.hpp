#pragma once
// [box] lo, hi and boundary (per axis, or one value for every axis).
#include <array>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "scene/scene_doc.hpp"

namespace ksph {

template <int Dim>
std::array<double, Dim> read_axes(SceneDoc& doc, const std::string& key,
                                  const std::array<double, Dim>& fallback) {
  std::vector<double> def(fallback.begin(), fallback.end());
  const auto v = doc.get_doubles(key, def);
  std::array<double, Dim> out{};
  if (v.size() == 1) {
    out.fill(v[0]);
  } else if (v.size() == static_cast<std::size_t>(Dim)) {
    for (int d = 0; d < Dim; ++d) out[d] = v[d];
  } else {
    doc.fail_value(key, "one number or " + std::to_string(Dim) + " (one per axis); count given", v.size());
  }
  return out;
}

template <int Dim>
Box<Dim> read_box(SceneDoc& doc, const std::array<double, Dim>& lo, const std::array<double, Dim>& hi,
                  const std::vector<std::string>& boundary) {
  const auto l = read_axes<Dim>(doc, "box.lo", lo), h = read_axes<Dim>(doc, "box.hi", hi);
  auto b = doc.get_strings("box.boundary", boundary);
  if (b.size() == 1) b.resize(Dim, b[0]);
  if (b.size() != static_cast<std::size_t>(Dim))
    doc.fail_value("box.boundary", "one boundary or one per axis; count given", b.size());
  Box<Dim> box;
  for (int d = 0; d < Dim; ++d) {
    if (!(h[d] > l[d]))
      doc.fail_value("box.hi", "hi > lo on every axis (box extent > 0); extent", h[d] - l[d]);
    if (b[d] != "periodic" && b[d] != "wall" && b[d] != "open")
      throw SceneError(doc.where("box.boundary") +
                       "key 'box.boundary': expected \"periodic\", \"wall\" or \"open\", got \"" + b[d] +
                       "\"");
    box.lo[d] = l[d];
    box.extent[d] = h[d] - l[d];
    box.periodic[d] = b[d] == "periodic";
    box.wall[d] = b[d] == "wall";
  }
  return box;
}

}  // namespace ksph
