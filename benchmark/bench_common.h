// What the benchmark programs share: timing, peak memory, inputs, and JSON output. Benchmarks print JSON
// on stdout and are never part of ctest; scripts/bench.sh runs them.
#ifndef DIRFIELD_BENCH_COMMON_H
#define DIRFIELD_BENCH_COMMON_H

#include <dirfield/internal/kernel.h>

#include <json.h>

#include <CGAL/IO/read_points.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace bench {

using Point = dirfield::internal::Point;

/// n uniform random points on the unit sphere (seeded).
inline std::vector<Point> sphere(std::size_t n, unsigned seed = 1) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::vector<Point> out(n);
  for (Point& p : out) {
    double x = g(rng), y = g(rng), z = g(rng), r = std::sqrt(x * x + y * y + z * z);
    p = Point(x / r, y / r, z / r);
  }
  return out;
}

inline std::vector<Point> read(const std::string& file) {
  std::vector<Point> out;
  if (!CGAL::IO::read_points(file, std::back_inserter(out))) throw std::runtime_error("cannot read " + file);
  return out;
}

/// The process's peak resident memory (VmHWM) in bytes; `reset_peak()` restarts it at the current size.
inline double peak_bytes() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) * 1024;
  return 0;
}
inline double current_bytes() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) * 1024;
  return 0;
}
/// Returns freed heap memory to the system first, so that a stage reusing it still shows its own peak.
inline void reset_peak() {
  malloc_trim(0);
  std::ofstream("/proc/self/clear_refs") << "5";
}

/// Reads a benchmark's options: calls `handle(option, next)` for each, where `next()` returns the option's
/// value (the following argument); `handle` returns false for an option it does not know.
inline void parse_options(int argc, char** argv,
                          const std::function<bool(const std::string&, const std::function<std::string()>&)>& handle) {
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    const std::function<std::string()> next = [&]() -> std::string {
      if (a + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++a];
    };
    if (!handle(arg, next)) throw std::invalid_argument("unknown option " + arg);
  }
}

/// Runs `f` `repeats` times; returns the median time in seconds and the largest rise of peak memory (and
/// that peak itself, the process's resident size).
struct Measure {
  double seconds = 0, min_seconds = 0, peak_rise_bytes = 0, peak_bytes = 0;
};
inline Measure measure(int repeats, const std::function<void()>& f) {
  std::vector<double> times;
  Measure m;
  for (int r = 0; r != repeats; ++r) {
    reset_peak();
    const double before = current_bytes();
    const auto start = std::chrono::steady_clock::now();
    f();
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    const double peak = peak_bytes();
    m.peak_rise_bytes = std::max(m.peak_rise_bytes, peak - before);
    m.peak_bytes = std::max(m.peak_bytes, peak);
  }
  std::sort(times.begin(), times.end());
  m.seconds = times[times.size() / 2];
  m.min_seconds = times.front();
  return m;
}

using Json = dirfield_programs::Json;

/// CGAL's plain k-nearest query for every point (a Kd_tree over the points, queries in input order, one
/// thread): the cost unit that stays comparable across machines. The median of three runs: one run alone
/// varies by several percent from one to the next.
inline double plain_knn_seconds(const std::vector<Point>& points, unsigned k) {
  using Traits = CGAL::Search_traits_3<dirfield::internal::Work_kernel>;
  using Knn = CGAL::Orthogonal_k_neighbor_search<Traits>;
  return measure(3, [&] {
           typename Knn::Tree tree(points.begin(), points.end());
           tree.build();
           double checksum = 0;
           for (const auto& p : points) {
             Knn search(tree, p, k + 1);
             for (const auto& r : search) checksum += r.second;
           }
           if (checksum < 0) std::cout << "";  // keeps the queries
         })
      .seconds;
}

inline std::string machine() {
  std::ifstream cpu("/proc/cpuinfo");
  std::string model;
  for (std::string line; std::getline(cpu, line);)
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  return model;
}

}  // namespace bench

#endif  // DIRFIELD_BENCH_COMMON_H
