// Points drawn uniformly on a sphere with a fixed seed, with their exact outward normals: the spheres the
// tests and the benchmarks map onto.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_PROGRAMS_SPHERE_SAMPLES_H
#define DIRFIELD_PROGRAMS_SPHERE_SAMPLES_H

#include <cmath>
#include <random>
#include <utility>
#include <vector>

namespace dirfield_programs {

/// n points uniformly distributed on the sphere of radius r around c (normalized Gaussian triples from a
/// 64-bit Mersenne twister seeded with `seed`), each with its outward unit normal.
template <class Point, class Vector>
std::vector<std::pair<Point, Vector>> sphere_samples(std::size_t n, unsigned seed, double r, const Point& c) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss;
  std::vector<std::pair<Point, Vector>> out;
  out.reserve(n);
  while (out.size() < n) {
    const Vector d(gauss(rng), gauss(rng), gauss(rng));
    const double length = std::sqrt(d.squared_length());
    if (length < 1e-9) continue;
    out.emplace_back(c + d * (r / length), d / length);
  }
  return out;
}

}  // namespace dirfield_programs

#endif  // DIRFIELD_PROGRAMS_SPHERE_SAMPLES_H
