// The dirfield command-line program: what every sub-command shares. Argument parsing with one-line usage
// errors (exit code 2), the JSON report, the thread limit and reading the input point set.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_CLI_H
#define DIRFIELD_CLI_H

#include <dirfield/IO/read_points.h>
#include <dirfield/internal/Atomic_file.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/property_map.h>

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace cli {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;

/// A mistake in the command line: reported with the command's usage, exit code 2.
struct Usage_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Option {
  std::string name;       ///< without the leading "--"
  std::string value_name; ///< empty for a flag
  std::string help;
  bool repeatable = false;
};

/// What a sub-command accepts. --help, --report FILE and --threads N are added to every command.
struct Command {
  std::string name;
  std::vector<std::string> positionals;  ///< names, all required
  std::string summary;
  std::vector<Option> options;
  int (*run)(const struct Arguments&);
};

/// A parsed command line.
struct Arguments {
  const Command* command = nullptr;
  std::vector<std::string> positional;
  std::map<std::string, std::vector<std::string>> values;

  bool has(const std::string& name) const { return values.count(name) != 0; }
  /// The value of a single-valued option, or `fallback`.
  std::string text(const std::string& name, const std::string& fallback = "") const;
  /// Every value of a repeatable option, in order.
  std::vector<std::string> all(const std::string& name) const;
  long integer(const std::string& name, long fallback, long min, long max) const;
  double real(const std::string& name, double fallback, double min, double max) const;
};

/// Parses argv[first..] for `command`; throws Usage_error.
Arguments parse(const Command& command, int argc, char** argv, int first);
std::string usage(const Command& command);

/// Parses a number; `what` names it in the error ("--k").
long parse_integer(const std::string& what, const std::string& text, long min, long max);
double parse_real(const std::string& what, const std::string& text, double min, double max);

/// Ctrl-C stopped the command (exit code 130; the output file is not written).
struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted") {}
};

/// From now on, the first Ctrl-C (SIGINT) or SIGTERM asks the running command to stop: the library's
/// callbacks return false and the next stage throws Interrupted. A second one ends the program at once.
void catch_interrupts();
/// Whether Ctrl-C was pressed.
bool interrupted();

/// Prints "dirfield: warning: MESSAGE" on its own line of stderr (a reported fallback; the command goes on).
void warn(const std::string& message);

/// Stage timings and counts, written as JSON to --report FILE when the command succeeds. When stderr is a
/// terminal, the current stage is shown there, with a progress bar where the library reports progress.
class Report {
 public:
  Report() = default;
  Report(const Report&) = delete;
  Report& operator=(const Report&) = delete;
  ~Report();  ///< clears the status line (an error message follows on a clean line)
  void count(const std::string& name, double value) { numbers_.emplace_back(name, value); }
  void text(const std::string& name, const std::string& value) { texts_.emplace_back(name, value); }
  /// Starts timing a stage; it ends at the next `stage()` or `end_stage()`. Throws Interrupted after Ctrl-C.
  void stage(const std::string& name);
  void end_stage();
  /// The library's `callback` for the current stage: draws the bar, and returns false after Ctrl-C.
  std::function<bool(double)> progress();
  void write(const std::string& filename);

 private:
  std::vector<std::pair<std::string, double>> numbers_, stages_;
  std::vector<std::pair<std::string, std::string>> texts_;
  std::string current_;
  std::chrono::steady_clock::time_point start_;
  int shown_percent_ = -1;  ///< on the terminal's status line; -1: no bar yet
};

class Thread_limit;

/// Ends a command: counts the points and threads, and writes the report if --report was given.
void finish(Report& report, const Arguments& args, const Thread_limit& threads, std::size_t points);

/// Limits the number of threads for the command's lifetime (--threads N; 0 means all cores).
class Thread_limit {
 public:
  explicit Thread_limit(long threads);
  ~Thread_limit();
  int threads() const { return threads_; }

 private:
  std::shared_ptr<void> control_;
  int threads_;
};

/// An input point set with its normals (if the file has them), as index-addressed vectors.
struct Point_cloud {
  std::string filename;
  dirfield::Large_vector<Point> points;  // (huge pages: cheap to touch first)
  dirfield::Large_vector<Vector> normals;
  bool has_normals = false;
  dirfield::Large_vector<std::size_t> indices;  ///< 0..n-1: the range handed to dirfield's functions

  auto point_map() const { return CGAL::make_property_map(points.data()); }
  auto normal_map() { return CGAL::make_property_map(normals.data()); }
};

Point_cloud read_point_cloud(const std::string& filename);

/// Runs `f`; an `Invalid_input` or `Resource_error` it throws is reported with the input file's name.
template <class F>
auto about_input(const Point_cloud& cloud, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const dirfield::Invalid_input& e) {
    throw dirfield::Invalid_input(cloud.filename + ": " + e.what());
  } catch (const dirfield::Resource_error& e) {
    throw dirfield::Resource_error(cloud.filename + ": " + e.what());
  }
}

}  // namespace cli

#endif  // DIRFIELD_CLI_H
