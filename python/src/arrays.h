// The Python module: numpy arrays in and out. Points and vectors come in as (N, 3) float64 or float32
// arrays of any memory layout and are read in place through a strided property map; results go out as new
// arrays that own their memory.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_PYTHON_ARRAYS_H
#define DIRFIELD_PYTHON_ARRAYS_H

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <dirfield/types.h>

#include <boost/property_map/property_map.hpp>

#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace dirfield_python {

namespace py = pybind11;
using namespace pybind11::literals;

/// An (N, 3) array of float64 or float32, checked, read in place (any strides): row i is (get(i, 0),
/// get(i, 1), get(i, 2)). Other array-likes (lists) are converted to float64 first; a numpy array of another
/// dtype is refused rather than silently converted.
class Rows3 {
 public:
  /// Checks `object` (shape, dtype, finite values) and keeps a reference to it; `name` is the argument's
  /// name in the messages. \throws py::value_error naming the first bad row.
  Rows3(const py::handle& object, const std::string& name) {
    if (py::isinstance<py::array>(object)) {
      array_ = py::reinterpret_borrow<py::array>(object);
    } else {  // a list or another array-like: converted once to float64
      try {
        array_ = py::module_::import("numpy").attr("asarray")(object, "dtype"_a = "float64");
      } catch (py::error_already_set&) {
        throw py::value_error(name + ": expected an array of shape (N, 3), got " +
                              std::string(py::str(py::type::handle_of(object).attr("__name__"))));
      }
    }
    if (array_.ndim() != 2 || array_.shape(1) != 3)
      throw py::value_error(name + ": expected shape (N, 3), got " + shape_text());
    if (array_.dtype().is(py::dtype::of<double>()))
      is_float_ = false;
    else if (array_.dtype().is(py::dtype::of<float>()))
      is_float_ = true;
    else
      throw py::value_error(name + ": expected dtype float64 or float32, got " + std::string(py::str(array_.dtype())));
    data_ = static_cast<const char*>(array_.data());
    row_stride_ = array_.strides(0);
    column_stride_ = array_.strides(1);
    for (std::size_t i = 0; i != size(); ++i)
      for (int j = 0; j != 3; ++j)
        if (!std::isfinite(get(i, j)))
          throw py::value_error(name + ": row " + std::to_string(i) + " has a value that is not finite");
  }

  std::size_t size() const { return std::size_t(array_.shape(0)); }
  double get(std::size_t i, int j) const {
    const char* at = data_ + py::ssize_t(i) * row_stride_ + j * column_stride_;
    return is_float_ ? double(*reinterpret_cast<const float*>(at)) : *reinterpret_cast<const double*>(at);
  }
  dirfield::Point point(std::size_t i) const { return {get(i, 0), get(i, 1), get(i, 2)}; }
  dirfield::Vector vector(std::size_t i) const { return {get(i, 0), get(i, 1), get(i, 2)}; }

 private:
  std::string shape_text() const {
    std::string text = "(";
    for (py::ssize_t d = 0; d != array_.ndim(); ++d) text += (d ? ", " : "") + std::to_string(array_.shape(d));
    return text + (array_.ndim() == 1 ? ",)" : ")");
  }

  py::array array_;
  const char* data_ = nullptr;
  py::ssize_t row_stride_ = 0, column_stride_ = 0;
  bool is_float_ = false;
};

/// A readable point map over the rows of a `Rows3`, keyed by row index (a PointMap of dirfield's concepts).
struct Row_point_map {
  using key_type = std::size_t;
  using value_type = dirfield::Point;
  using reference = dirfield::Point;
  using category = boost::readable_property_map_tag;
  const Rows3* rows = nullptr;
  friend dirfield::Point get(const Row_point_map& map, std::size_t i) { return map.rows->point(i); }
};

/// 0, 1, ..., n - 1: the range dirfield's functions iterate, each element a row index.
inline std::vector<std::size_t> row_indices(std::size_t n) {
  std::vector<std::size_t> indices(n);
  for (std::size_t i = 0; i != n; ++i) indices[i] = i;
  return indices;
}

/// A new array of the given shape that owns `values` (moved in, no copy).
template <class T>
py::array_t<T> owning_array(std::vector<T>&& values, std::vector<py::ssize_t> shape) {
  auto* owned = new std::vector<T>(std::move(values));
  py::capsule release(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(std::move(shape), owned->data(), release);
}

/// An (n, 3) float64 array with row i = f(i) (a `dirfield::Vector` or `dirfield::Point`).
template <class F>
py::array_t<double> rows_array(std::size_t n, F&& f) {
  py::array_t<double> out({py::ssize_t(n), py::ssize_t(3)});
  double* values = out.mutable_data();
  for (std::size_t i = 0; i != n; ++i) {
    const auto v = f(i);
    values[3 * i] = v.x();
    values[3 * i + 1] = v.y();
    values[3 * i + 2] = v.z();
  }
  return out;
}

/// A length-n array with entry i = f(i).
template <class T, class F>
py::array_t<T> column_array(std::size_t n, F&& f) {
  py::array_t<T> out{static_cast<py::ssize_t>(n)};
  T* values = out.mutable_data();
  for (std::size_t i = 0; i != n; ++i) values[i] = T(f(i));
  return out;
}

}  // namespace dirfield_python

#endif  // DIRFIELD_PYTHON_ARRAYS_H
