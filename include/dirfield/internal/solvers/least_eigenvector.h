// Internal: the smoothest field of a component with no constraint and no guide. Its quadratic energy has the
// zero minimizer; over fields of a fixed total size, x^H D x = the component's total weight, the minimizer is
// the eigenvector of the least eigenvalue of A x = lambda D x (Knoeppel, Crane, Pinkall, Schroeder,
// "Globally optimal direction fields", 2013), and its Rayleigh quotient is the smoothness energy's lower bound
// over unit fields. Found by inverse iteration, nested over the multigrid hierarchy: the coarsest level from a
// fixed start with its direct solver, each finer level from the prolonged vector with conjugate gradients
// preconditioned by the V-cycle. The systems are solved shifted, A + shift D, which is positive definite
// even where a parallel field exists (a flat piece: eigenvalue 0) and leaves the eigenvectors as they are.
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_LEAST_EIGENVECTOR_H
#define DIRFIELD_INTERNAL_LEAST_EIGENVECTOR_H

#include <dirfield/internal/solvers/Smoothness_system.h>

#include <cmath>
#include <functional>
#include <vector>

namespace dirfield {
namespace internal {

/// The shift of the inverse iteration's systems, relative to D: above the rounding of the single-precision
/// coefficients, far below the least eigenvalue of any component that is not flat.
constexpr double eigen_shift = 1e-6;

/// The inverse iteration's steps on each level finer than the coarsest: the prolonged eigenvector carries the
/// smooth part (the coarsest level's is converged), and each step damps the rest by the ratio of the least
/// eigenvalue to the larger ones.
constexpr std::size_t fine_steps = 8;

/// Scales each component's part of x (its free vertices) to x^H D x = the component's total weight D, and
/// returns the Rayleigh quotient x^H A x / x^H D x of all free vertices together.
template <class ConcurrencyTag>
double normalize_components(const Smoothness_system& s, Complex_array& x) {
  std::vector<double> norm(s.components(), 0.), weight(s.components(), 0.);
  for (std::size_t v = 0; v != s.size(); ++v) {
    if (!s.is_free(v)) continue;
    const double d = s.unshifted_diagonal(v);
    norm[s.component(v)] += d * std::norm(x[v]);
    weight[s.component(v)] += d;
  }
  double total = 0;
  for (std::size_t c = 0; c != norm.size(); ++c) {
    norm[c] = norm[c] > 0 ? std::sqrt(weight[c] / norm[c]) : 0.;
    total += weight[c];
  }
  for_each_index<ConcurrencyTag>(s.size(), [&](std::size_t v) {
    if (s.is_free(v)) x[v] *= norm[s.component(v)];
  });
  return total > 0 ? s.template quadratic_form<ConcurrencyTag>(x) / total - eigen_shift : 0.;
}

/// Inverse iteration on system s from x: each step solves (A + shift D) y = D x by `solve(s, y)` (y holds a
/// guess on entry), until the Rayleigh quotient settles (relative change at most `settled`) or after
/// `maximum_steps`, or when `solve` returns false (cancelled: returns false). `steps` counts the solves.
template <class ConcurrencyTag, class Solve>
bool inverse_iteration(Smoothness_system& s, Complex_array& x, double settled, std::size_t maximum_steps,
                       const Solve& solve, std::size_t& steps) {
  double quotient = normalize_components<ConcurrencyTag>(s, x);
  Complex_array y;
  for (std::size_t step = 0; step != maximum_steps; ++step) {
    for (std::size_t v = 0; v != s.size(); ++v) s.set_rhs(v, s.is_free(v) ? s.unshifted_diagonal(v) * x[v] : Complex(0, 0));
    y = x;
    for (Complex& c : y) c /= quotient + eigen_shift;
    ++steps;
    if (!solve(s, y)) return false;
    x.swap(y);
    const double next = normalize_components<ConcurrencyTag>(s, x);
    const bool done = std::abs(next - quotient) <= settled * std::abs(next);
    quotient = next;
    if (done) break;
  }
  return true;
}

/// The least eigenvectors on every component of systems[0] with no anchor (zero elsewhere) into x; the
/// systems are turned over to those components (`free_unanchored`). `keep_going` is asked during the finest
/// level's solves; returns false if it stopped them. `iterations` gets the finest level's conjugate-gradient
/// iterations, `coarse_iterations` the coarser levels'.
template <class ConcurrencyTag>
bool least_eigenvectors(std::vector<Smoothness_system>& systems, const std::vector<Level_transfer>& transfers,
                        double tolerance, std::size_t maximum_iterations, const std::function<bool(double)>& keep_going,
                        Complex_array& x, std::size_t& iterations, std::size_t& coarse_iterations) {
  for (Smoothness_system& s : systems) s.free_unanchored(eigen_shift);
  const Direct_solver coarsest(systems.back());
  std::vector<double> scale(systems.size(), 1.);
  const Multigrid multigrid(systems, transfers, scale, coarsest);
  std::size_t steps = 0;
  // A fixed start with no symmetry of its own: angles spread by the golden ratio.
  x.assign(systems.back().size(), Complex(0, 0));
  for (std::size_t v = 0; v != x.size(); ++v) x[v] = std::polar(1., 2 * M_PI * std::fmod(double(v) * 0.6180339887498949, 1.));
  inverse_iteration<ConcurrencyTag>(systems.back(), x, 1e-9, 1000, [&](const Smoothness_system&, Complex_array& y) {
    coarsest.solve(systems.back().rhs_values(), y);
    return true;
  }, steps);
  for (std::size_t l = systems.size() - 1; l-- > 0;) {
    Smoothness_system& s = systems[l];
    scale[l + 1] = coarse_form_scale<ConcurrencyTag>(s, systems[l + 1], transfers[l], x);
    Complex_array fine(s.size(), Complex(0, 0));
    transfers[l].template prolong_add<ConcurrencyTag>(x, fine);
    x = std::move(fine);
    bool cancelled = false;
    const auto solve = [&](const Smoothness_system& system, Complex_array& y) {
      double residual = 0;
      const std::function<bool(double)> going = l == 0 ? [&](double progress) {
        cancelled = cancelled || (keep_going && !keep_going(progress));
        return !cancelled;
      } : std::function<bool(double)>();
      (l == 0 ? iterations : coarse_iterations) += conjugate_gradients<ConcurrencyTag>(
          system, y, [&](const Complex_array& r, Complex_array& z) { multigrid.template v_cycle<ConcurrencyTag>(l, r, z); },
          tolerance, maximum_iterations, residual, going);
      return !cancelled;
    };
    if (!inverse_iteration<ConcurrencyTag>(s, x, 1e-4, fine_steps, solve, steps)) return false;
  }
  return true;
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_LEAST_EIGENVECTOR_H
