// The Python module: running a long library call. The GIL is released while the library works; its
// progress callbacks take the GIL back to let Python handle signals (Ctrl-C raises KeyboardInterrupt) and
// to call the user's progress function; `threads` limits TBB for the call.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_PYTHON_CALL_H
#define DIRFIELD_PYTHON_CALL_H

#include <pybind11/pybind11.h>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/global_control.h>
#endif

#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace dirfield_python {

namespace py = pybind11;

/// One call into the library on behalf of Python.
class Long_call {
 public:
  /// \param progress None, or a callable `progress(step, fraction)`; an exception it raises stops the call
  ///   and propagates \param threads the most threads to use, 0 for all cores
  Long_call(py::object progress, long threads) : progress_(std::move(progress)) {
    if (threads < 0) throw py::value_error("threads: expected 0 (all cores) or a positive count, got " + std::to_string(threads));
#ifdef CGAL_LINKED_WITH_TBB
    if (threads > 0)
      limit_ = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
#endif
  }

  /// The library's `callback`: the step's progress in [0, 1]; false once Python has an exception to raise.
  std::function<bool(double)> progress() {
    return [this](double fraction) {
      py::gil_scoped_acquire gil;
      return poll(fraction);
    };
  }

  /// The library's `stage_callback`: names the step for the progress function, and stops the call between
  /// steps once Python has an exception to raise.
  std::function<void(const std::string&)> stage() {
    return [this](const std::string& name) {
      py::gil_scoped_acquire gil;
      step_ = name;
      if (!poll(0)) throw Stopped();
    };
  }

  /// Runs `f` without the GIL and returns what it returns; raises the exception Python has pending
  /// (KeyboardInterrupt, or the progress function's) if there is one when `f` ends or stops.
  template <class F>
  auto run(F&& f) -> decltype(f()) {
    std::optional<decltype(f())> value;
    try {
      py::gil_scoped_release release;
      value.emplace(f());
    } catch (const Stopped&) {
    }
    if (error_) {
      const py::error_already_set error = *error_;
      error_.reset();
      throw error;
    }
    return std::move(*value);
  }

 private:
  struct Stopped {};

  /// With the GIL held: runs Python's signal handlers and the user's progress function.
  bool poll(double fraction) {
    if (error_) return false;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!progress_.is_none()) progress_(step_, fraction);
    } catch (py::error_already_set& e) {
      error_.emplace(std::move(e));
      return false;
    }
    return true;
  }

  py::object progress_;
  std::string step_;
  std::optional<py::error_already_set> error_;
#ifdef CGAL_LINKED_WITH_TBB
  std::unique_ptr<tbb::global_control> limit_;
#endif
};

}  // namespace dirfield_python

#endif  // DIRFIELD_PYTHON_CALL_H
