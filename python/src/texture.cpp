// The Python module: texture synthesis on a field's points (synthesize_texture.h), from an exemplar given as
// a file (PNG or GIMP pattern) or as an (H, W, 3) uint8 array.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#include "bindings.h"
#include "call.h"
#include "common.h"

#include <dirfield/IO/read_exemplar.h>
#include <dirfield/synthesize_texture.h>

#include <cstring>
#include <optional>
#include <string>

namespace dirfield_python {
namespace {

/// A texture on a field's points, with the field's graph vertex of each input point (the arrays are in
/// input order).
struct Texture {
  dirfield::Texture_result result;
  std::vector<Field::Vertex> vertex;

  std::size_t size() const { return vertex.size(); }
};

/// The exemplar: read from a file, or copied from an (H, W, 3) uint8 array.
dirfield::IO::Image exemplar_of(const py::object& exemplar) {
  if (py::isinstance<py::str>(exemplar)) {
    const std::string path = py::cast<std::string>(exemplar);
    py::gil_scoped_release release;
    return dirfield::IO::read_exemplar(path);
  }
  const auto array = py::cast<py::array>(exemplar);
  if (!array.dtype().is(py::dtype::of<std::uint8_t>()) || array.ndim() != 3 || array.shape(2) != 3 ||
      array.shape(0) < 1 || array.shape(1) < 1)
    throw py::value_error("exemplar: expected a file name or an (H, W, 3) uint8 array");
  const auto pixels = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(array);
  dirfield::IO::Image image(int(array.shape(1)), int(array.shape(0)));
  std::memcpy(image.rgb.data(), pixels.data(), image.rgb.size());
  return image;
}

struct Texture_arguments {
  int neighborhood = 7, texture_direction = 0;
  std::optional<double> texel;
  std::string search;
  std::optional<int> refinement_passes;
  unsigned random_seed = 0;
};

Texture synthesize_texture(const Field& field, const py::object& exemplar, const Texture_arguments& a, long threads,
                           const py::object& progress) {
  const dirfield::IO::Image image = exemplar_of(exemplar);
  if (a.neighborhood < 3 || a.neighborhood > 31 || a.neighborhood % 2 == 0)
    throw py::value_error("neighborhood: expected an odd size from 3 to 31, got " + std::to_string(a.neighborhood));
  require_positive(a.texel, "texel");
  if (a.refinement_passes && *a.refinement_passes < 0) throw py::value_error("refinement_passes: expected a count");
  Long_call call(progress, threads);
  const auto np = params::texture_neighborhood(a.neighborhood)
                      .texel_spacing(a.texel.value_or(0))  // 0: the library's default
                      .texture_direction(a.texture_direction)
                      .texture_search(choice<dirfield::Texture_search>(
                          "search", a.search,
                          {{"accelerated", dirfield::Texture_search::accelerated}, {"exhaustive", dirfield::Texture_search::exhaustive}}))
                      .random_seed(a.random_seed)
                      .callback(call.progress());
  Texture out;
  out.result = call.run([&] {
    return a.refinement_passes
               ? dirfield::synthesize_texture(field.run.graph, field.run.field, image, np.refinement_passes(*a.refinement_passes))
               : dirfield::synthesize_texture(field.run.graph, field.run.field, image, np);
  });
  for (std::size_t i = 0; i != field.size(); ++i) out.vertex.push_back(field.vertex(i));
  return out;
}

}  // namespace

void bind_texture(py::module_& m) {
  py::class_<Texture>(m, "Texture", "A texture synthesized on a field's points (see synthesize_texture).")
      .def("__len__", &Texture::size)
      .def_property_readonly(
          "colors",
          [](const Texture& t) {
            py::array_t<std::uint8_t> out({py::ssize_t(t.size()), py::ssize_t(3)});
            std::uint8_t* rgb = out.mutable_data();
            for (std::size_t i = 0; i != t.size(); ++i) std::memcpy(rgb + 3 * i, t.result.color[t.vertex[i]].data(), 3);
            return out;
          },
          "(N, 3) uint8: per input point its color, red green blue")
      .def_property_readonly(
          "source", [](const Texture& t) { return column_array<std::int64_t>(t.size(), [&](std::size_t i) { return t.result.source[t.vertex[i]]; }); },
          "(N,) int64: per input point the exemplar pixel its color comes from, y * width + x")
      .def_property_readonly(
          "axes", [](const Texture& t) { return rows_array(t.size(), [&](std::size_t i) { return t.result.axis[t.vertex[i]]; }); },
          "(N, 3) float64: per input point the unit tangent x axis of its grid (the field's direction)")
      .def_property_readonly(
          "matching_error",
          [](const Texture& t) { return column_array<float>(t.size(), [&](std::size_t i) { return t.result.matching_error[t.vertex[i]]; }); },
          "(N,) float32: the matching error of each point's final choice")
      .def_property_readonly("mean_matching_error", [](const Texture& t) { return t.result.mean_matching_error(); },
                             "the mean of matching_error")
      .def_property_readonly("texel_spacing", [](const Texture& t) { return t.result.texel_spacing; },
                             "the spacing of the grid cells used, in the points' length unit")
      .def_property_readonly("passes", [](const Texture& t) { return t.result.passes; }, "1 plus the refinement passes");

  m.def(
      "synthesize_texture",
      [](const Field& field, const py::object& exemplar, int neighborhood, std::optional<double> texel,
         int texture_direction, const std::string& search, std::optional<int> refinement_passes, unsigned random_seed,
         long threads, const py::object& progress) {
        return synthesize_texture(field, exemplar, {neighborhood, texture_direction, texel, search, refinement_passes, random_seed},
                                  threads, progress);
      },
      "field"_a, "exemplar"_a, py::kw_only(), "neighborhood"_a = 7, "texel"_a = py::none(), "texture_direction"_a = 0,
      "search"_a = "accelerated", "refinement_passes"_a = py::none(), "random_seed"_a = 0, "threads"_a = 0,
      "progress"_a = py::none(),
      "Texture synthesis on the field's points (Wei and Levoy's, on the surface): every point is colored from the\n"
      "exemplar by matching N x N grids in the tangent planes, their x axes along the field, against its windows.\n\n"
      "exemplar: a PNG or GIMP .pat file name, or an (H, W, 3) uint8 array. neighborhood: N, odd, 3 to 31.\n"
      "texel: the grid's spacing, the texture's scale on the surface (None: 2 average spacings).\n"
      "texture_direction: which of the field's symmetry directions the x axis follows. search: 'accelerated'\n"
      "(k-coherence candidates, a PCA search where none fits, refinement passes) or 'exhaustive' (the\n"
      "paper's: every window, one pass). refinement_passes: passes after the first (None: 2, or 0 exhaustive).\n"
      "random_seed: for the seeds of the texture. threads, progress: as in direction_field.\n"
      "Returns a Texture: colors (N, 3) uint8 per input point, source pixels, grid axes, matching errors.");
}

}  // namespace dirfield_python
