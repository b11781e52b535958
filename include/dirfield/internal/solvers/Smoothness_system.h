// Internal: the quadratic smoothness problem of `smoothest_field` and its solvers.
//
// `Smoothness_system`: Q's Hermitian system A z = b over one level's free vertices (see smoothest_field.h),
// stored as one complex coefficient w_vw r_vw per graph edge (8 bytes) and the diagonal; products are
// matrix-free over the graph's arrays. Every sum is taken per block of fixed size and the blocks added in
// order, so results do not depend on the thread count.
//
// `Level_transfer`: prolongation P from the next coarser level (a chosen vertex takes its coarse value, any
// other the mean of its chosen neighbors' values, weighted and transported by the same coefficients) and
// restriction P^H, written as a gather over each chosen vertex's neighbors so that it runs in parallel.
//
// `Multigrid`: a symmetric V-cycle (two damped Jacobi sweeps before and after, restriction P^H, prolongation
// P), used as the preconditioner of conjugate gradients. Each coarser level's own system stands for the
// Galerkin product P^H A P, scaled to agree with it on the prolonged coarse solution. The coarsest level is
// solved directly (Eigen's sparse LDLT, complex Hermitian).
//
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DIRFIELD_INTERNAL_SMOOTHNESS_SYSTEM_H
#define DIRFIELD_INTERNAL_SMOOTHNESS_SYSTEM_H

#include <dirfield/Direction_field.h>
#include <dirfield/Guide.h>
#include <dirfield/Neighborhood_graph.h>
#include <dirfield/internal/field/Edge_weights.h>
#include <dirfield/internal/field/Field_hierarchy.h>
#include <dirfield/internal/field/direction_estimate.h>
#include <dirfield/internal/parallel.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <memory>
#include <vector>

namespace dirfield {
namespace internal {

using Complex = std::complex<double>;
using Complex_array = std::vector<Complex>;
inline Complex to_complex(const Planar& z) { return {z.x, z.y}; }
inline Planar to_planar(const Complex& z) { return {z.real(), z.imag()}; }

class Smoothness_system {
 public:
  template <class ConcurrencyTag>
  static Smoothness_system build(const Neighborhood_graph& graph, const Direction_field& field, double min_cos,
                                 const Guide* guide, double guide_weight, ConcurrencyTag) {
    using Vertex = Neighborhood_graph::Vertex;
    Smoothness_system s;
    s.graph_ = &graph;
    const std::size_t n = graph.number_of_vertices();
    const int N = field.symmetry();
    const Edge_weights weights = edge_weights<ConcurrencyTag>(graph, field, graph.radius(), min_cos);
    s.coefficient_.resize(graph.number_of_edges());
    s.diagonal_.assign(n, 0.);
    s.fixed_.assign(n, Complex(0, 0));
    s.state_.assign(n, unknown);
    s.rhs_.assign(n, Complex(0, 0));
    Estimate_options options{N, true, false};
    options.guide = guide;
    options.guide_weight = guide_weight;
    for_each_index<ConcurrencyTag>(n, [&](std::size_t i) {
      const auto v = Vertex(i);
      const Frame frame(field.normal(v));
      std::size_t e = graph.first_edge(v);
      double sum = 0;
      for (const Vertex w : graph.neighbors(v)) {
        const double weight = weights.weight[e];
        const Planar r = weight > 0 ? transport_rotation(frame, field.normal(w), N) : Planar{};
        s.coefficient_[e++] = std::complex<float>(float(r.x * weight), float(r.y * weight));
        sum += weight;
      }
      s.diagonal_[v] = sum;
      if (field.is_constrained(v) && field.is_directed(v)) {
        s.state_[v] = fixed;
        s.fixed_[v] = to_complex(power(frame.coordinates(field.direction(v)), N));
      } else if (const Vector g = guide_at(field, options, v); g != CGAL::NULL_VECTOR) {
        const double a = guide_weight * guide->confidence_of(v) * sum;
        if (a > 0) {
          s.diagonal_[v] += a;
          s.rhs_[v] = a * to_complex(power(Frame(field.normal(v)).coordinates(g), N));
        }
      }
    });
    s.mark_anchored_components();
    for_each_index<ConcurrencyTag>(n, [&](std::size_t v) {
      if (s.state_[v] != free) return;
      std::size_t e = graph.first_edge(Vertex(v));
      for (const Vertex w : graph.neighbors(Vertex(v))) {
        if (s.state_[w] == fixed) s.rhs_[v] += Complex(s.coefficient_[e]) * s.fixed_[w];
        ++e;
      }
    });
    return s;
  }

  const Neighborhood_graph& graph() const { return *graph_; }
  std::size_t size() const { return diagonal_.size(); }
  std::size_t free_count() const { return std::size_t(std::count(state_.begin(), state_.end(), free)); }
  std::size_t unanchored_components() const { return unanchored_components_; }
  /// The component (over edges of nonzero weight) of vertex v, numbered from 0.
  std::uint32_t component(std::size_t v) const { return component_[v]; }
  std::size_t components() const { return components_; }

  /// Turns the system over to the components with no anchor, for their least eigenvectors: their vertices
  /// become free with the diagonal D raised to (1 + shift) D, so that A + shift D is positive definite even
  /// where a parallel field exists (a plane); every other vertex is fixed at zero, as is a vertex with no
  /// weight at all (an isolated point: nothing to solve). The right-hand side is zero until `set_rhs`.
  void free_unanchored(double shift) {
    for (std::size_t v = 0; v != size(); ++v) {
      rhs_[v] = Complex(0, 0);
      fixed_[v] = Complex(0, 0);
      if (state_[v] == unanchored && diagonal_[v] > 0) {
        state_[v] = free;
        diagonal_[v] *= 1 + shift;
      } else {
        state_[v] = fixed;
      }
    }
    shift_ = shift;
  }
  /// D_v without the shift of `free_unanchored`.
  double unshifted_diagonal(std::size_t v) const { return diagonal_[v] / (1 + shift_); }
  void set_rhs(std::size_t v, const Complex& b) { rhs_[v] = b; }
  bool is_free(std::size_t v) const { return state_[v] == free; }
  bool is_fixed(std::size_t v) const { return state_[v] == fixed; }
  const Complex& fixed_value(std::size_t v) const { return fixed_[v]; }
  double diagonal(std::size_t v) const { return diagonal_[v]; }
  const Complex& rhs(std::size_t v) const { return rhs_[v]; }
  const Complex_array& rhs_values() const { return rhs_; }
  Complex coefficient(std::size_t e) const { return Complex(coefficient_[e]); }

  /// (A x)_v for a free v (only x's free entries count).
  Complex row_product(const Complex_array& x, std::size_t v) const {
    Complex sum(0, 0);
    std::size_t e = graph_->first_edge(Neighborhood_graph::Vertex(v));
    for (const auto w : graph_->neighbors(Neighborhood_graph::Vertex(v))) {
      if (state_[w] == free) sum += Complex(coefficient_[e]) * x[w];
      ++e;
    }
    return diagonal_[v] * x[v] - sum;
  }
  /// y = A x on the free vertices, zero elsewhere.
  template <class ConcurrencyTag>
  void multiply(const Complex_array& x, Complex_array& y) const {
    y.resize(size());
    for_each_index<ConcurrencyTag>(size(), [&](std::size_t v) { y[v] = is_free(v) ? row_product(x, v) : Complex(0, 0); });
  }
  /// x^H A x over the free entries.
  template <class ConcurrencyTag>
  double quadratic_form(const Complex_array& x) const {
    return block_sum<ConcurrencyTag>(size(), [&](std::size_t v) {
      return is_free(v) ? (std::conj(x[v]) * row_product(x, v)).real() : 0.;
    });
  }

  /// The smoothness terms of Q at x (free and fixed vertices), divided by their total weight: for unit values,
  /// `smoothness_energy`.
  template <class ConcurrencyTag>
  double normalized_energy(const Complex_array& x) const {
    double total_weight = 0;
    const double misfit = block_sum<ConcurrencyTag>(size(), [&](std::size_t v) {
      if (state_[v] == unanchored) return 0.;
      double m = 0;
      std::size_t e = graph_->first_edge(Neighborhood_graph::Vertex(v));
      for (const auto u : graph_->neighbors(Neighborhood_graph::Vertex(v))) {
        const Complex c(coefficient_[e++]);
        if (state_[u] != unanchored)
          m += 0.5 * std::abs(c) * (std::norm(x[v]) + std::norm(x[u])) - (std::conj(x[v]) * c * x[u]).real();
      }
      return m;
    });
    total_weight = block_sum<ConcurrencyTag>(size(), [&](std::size_t v) {
      if (state_[v] == unanchored) return 0.;
      double w = 0;
      std::size_t e = graph_->first_edge(Neighborhood_graph::Vertex(v));
      for (const auto u : graph_->neighbors(Neighborhood_graph::Vertex(v))) {
        const double c = std::abs(Complex(coefficient_[e++]));
        if (state_[u] != unanchored) w += c;
      }
      return w;
    });
    return total_weight > 0 ? misfit / total_weight : 0;
  }

 private:
  enum State : std::uint8_t { unknown, free, fixed, unanchored };

  /// Unknown vertices in a component (over edges of nonzero weight) with a fixed vertex or a guide term
  /// become free, the others unanchored.
  void mark_anchored_components() {
    const std::size_t n = size();
    std::vector<std::uint32_t> queue;
    std::vector<std::uint8_t> seen(n, 0);
    component_.assign(n, 0);
    for (std::size_t seed = 0; seed != n; ++seed) {
      if (seen[seed]) continue;
      queue.assign(1, std::uint32_t(seed));
      seen[seed] = 1;
      bool anchored = false;
      for (std::size_t head = 0; head != queue.size(); ++head) {
        const auto v = queue[head];
        anchored = anchored || state_[v] == fixed || rhs_[v] != Complex(0, 0);
        std::size_t e = graph_->first_edge(v);
        for (const auto w : graph_->neighbors(v))
          if (coefficient_[e++] != std::complex<float>(0, 0) && !seen[w]) {
            seen[w] = 1;
            queue.push_back(w);
          }
      }
      if (!anchored) ++unanchored_components_;
      for (const auto v : queue) {
        if (state_[v] == unknown) state_[v] = anchored ? free : unanchored;
        component_[v] = std::uint32_t(components_);
      }
      ++components_;
    }
  }

  const Neighborhood_graph* graph_ = nullptr;
  Large_vector<std::complex<float>> coefficient_;  // per edge: w_vw r_vw
  std::vector<double> diagonal_;
  Complex_array fixed_, rhs_;
  std::vector<State> state_;
  std::vector<std::uint32_t> component_;
  std::size_t unanchored_components_ = 0, components_ = 0;
  double shift_ = 0;
};

class Level_transfer {
 public:
  template <class ConcurrencyTag>
  Level_transfer(const Smoothness_system& fine, const Coarse_level& coarse, ConcurrencyTag)
      : fine_(&fine), coarse_(&coarse), inverse_sum_(fine.size(), 0.) {
    const Neighborhood_graph& graph = fine.graph();
    for_each_index<ConcurrencyTag>(fine.size(), [&](std::size_t v) {
      if (coarse.coarse_of[v] != not_chosen) return;
      double sum = 0;
      std::size_t e = graph.first_edge(Neighborhood_graph::Vertex(v));
      for (const auto w : graph.neighbors(Neighborhood_graph::Vertex(v))) {
        if (coarse.coarse_of[w] != not_chosen) sum += std::abs(fine.coefficient(e));
        ++e;
      }
      if (sum > 0) inverse_sum_[v] = 1 / sum;
    });
  }

  /// fine += P coarse, on the fine level's free vertices.
  template <class ConcurrencyTag>
  void prolong_add(const Complex_array& coarse, Complex_array& fine) const {
    const Neighborhood_graph& graph = fine_->graph();
    for_each_index<ConcurrencyTag>(fine_->size(), [&](std::size_t v) {
      if (!fine_->is_free(v)) return;
      if (const auto c = coarse_->coarse_of[v]; c != not_chosen) {
        fine[v] += coarse[c];
        return;
      }
      Complex sum(0, 0);
      std::size_t e = graph.first_edge(Neighborhood_graph::Vertex(v));
      for (const auto w : graph.neighbors(Neighborhood_graph::Vertex(v))) {
        if (const auto c = coarse_->coarse_of[w]; c != not_chosen) sum += fine_->coefficient(e) * coarse[c];
        ++e;
      }
      fine[v] += sum * inverse_sum_[v];
    });
  }

  /// coarse = P^H fine (fine's free entries), zero at the coarse level's vertices that are not free.
  template <class ConcurrencyTag>
  void restrict_to(const Complex_array& fine, const Smoothness_system& coarse_system, Complex_array& coarse) const {
    const Neighborhood_graph& graph = fine_->graph();
    coarse.resize(coarse_->finer_vertex.size());
    for_each_index<ConcurrencyTag>(coarse.size(), [&](std::size_t c) {
      if (!coarse_system.is_free(c)) {
        coarse[c] = 0;
        return;
      }
      const auto u = coarse_->finer_vertex[c];
      Complex sum = fine_->is_free(u) ? fine[u] : Complex(0, 0);
      std::size_t e = graph.first_edge(u);
      for (const auto v : graph.neighbors(u)) {
        // P_vu = c_vu / S_v, so conj(P_vu) = c_uv / S_v (the coefficients are Hermitian).
        if (fine_->is_free(v) && coarse_->coarse_of[v] == not_chosen)
          sum += fine_->coefficient(e) * fine[v] * inverse_sum_[v];
        ++e;
      }
      coarse[c] = sum;
    });
  }

 private:
  const Smoothness_system* fine_;
  const Coarse_level* coarse_;
  std::vector<double> inverse_sum_;
};

/// The factor by which the coarse system's quadratic form is to be scaled to stand for P^H A P: the two forms
/// compared on `coarse_values` (its free part) and its prolongation; 1 where either vanishes.
template <class ConcurrencyTag>
double coarse_form_scale(const Smoothness_system& fine, const Smoothness_system& coarse, const Level_transfer& transfer,
                         const Complex_array& coarse_values) {
  Complex_array free_part(coarse_values.size()), prolonged(fine.size(), Complex(0, 0));
  for (std::size_t v = 0; v != coarse_values.size(); ++v) free_part[v] = coarse.is_free(v) ? coarse_values[v] : Complex(0, 0);
  transfer.template prolong_add<ConcurrencyTag>(free_part, prolonged);
  const double coarse_form = coarse.template quadratic_form<ConcurrencyTag>(free_part);
  const double fine_form = fine.template quadratic_form<ConcurrencyTag>(prolonged);
  return coarse_form > 0 && fine_form > 0 ? fine_form / coarse_form : 1.;
}

/// A direct solver for one system's free vertices (Eigen's SimplicialLDLT on the Hermitian matrix).
class Direct_solver {
 public:
  explicit Direct_solver(const Smoothness_system& s) : index_(s.size(), -1) {
    Eigen::Index unknowns = 0;
    for (std::size_t v = 0; v != s.size(); ++v)
      if (s.is_free(v)) index_[v] = unknowns++;
    std::vector<Eigen::Triplet<Complex>> entries;
    const Neighborhood_graph& graph = s.graph();
    for (std::size_t v = 0; v != s.size(); ++v) {
      if (!s.is_free(v)) continue;
      entries.emplace_back(index_[v], index_[v], Complex(s.diagonal(v), 0));
      std::size_t e = graph.first_edge(Neighborhood_graph::Vertex(v));
      for (const auto w : graph.neighbors(Neighborhood_graph::Vertex(v))) {
        if (s.is_free(w) && index_[w] > index_[v]) entries.emplace_back(index_[w], index_[v], -std::conj(s.coefficient(e)));
        ++e;
      }
    }
    unknowns_ = unknowns;
    if (unknowns == 0) return;
    Eigen::SparseMatrix<Complex> matrix(unknowns, unknowns);
    matrix.setFromTriplets(entries.begin(), entries.end());
    solver_ = std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<Complex>, Eigen::Lower>>(matrix);
    if (solver_->info() != Eigen::Success) throw Invalid_input("smoothest field: the coarsest system could not be factored");
  }
  /// x = A^-1 r on the free vertices (zero elsewhere).
  void solve(const Complex_array& r, Complex_array& x) const {
    x.assign(index_.size(), Complex(0, 0));
    if (unknowns_ == 0) return;
    Eigen::VectorXcd b(unknowns_);
    for (std::size_t v = 0; v != index_.size(); ++v)
      if (index_[v] >= 0) b[index_[v]] = r[v];
    const Eigen::VectorXcd y = solver_->solve(b);
    for (std::size_t v = 0; v != index_.size(); ++v)
      if (index_[v] >= 0) x[v] = y[index_[v]];
  }

 private:
  std::vector<Eigen::Index> index_;
  Eigen::Index unknowns_ = 0;
  std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<Complex>, Eigen::Lower>> solver_;
};

/// The V-cycle over systems[first..], transfers[l] between systems[l] and systems[l + 1].
class Multigrid {
 public:
  Multigrid(const std::vector<Smoothness_system>& systems, const std::vector<Level_transfer>& transfers,
            const std::vector<double>& scale, const Direct_solver& coarsest)
      : systems_(systems), transfers_(transfers), scale_(scale), coarsest_(coarsest), scratch_(systems.size()) {}

  /// e = M^-1 r at `level`.
  template <class ConcurrencyTag>
  void v_cycle(std::size_t level, const Complex_array& r, Complex_array& e) const {
    const Smoothness_system& s = systems_[level];
    if (level + 1 == systems_.size()) {
      coarsest_.solve(r, e);
      return;
    }
    Scratch& t = scratch_[level];
    const double omega = 0.6;
    e.assign(s.size(), Complex(0, 0));
    for_each_index<ConcurrencyTag>(s.size(), [&](std::size_t v) {
      if (s.is_free(v)) e[v] = omega * r[v] / s.diagonal(v);
    });
    auto sweep = [&] {  // e += omega D^-1 (r - A e)
      s.template multiply<ConcurrencyTag>(e, t.product);
      for_each_index<ConcurrencyTag>(s.size(), [&](std::size_t v) {
        if (s.is_free(v)) e[v] += omega * (r[v] - t.product[v]) / s.diagonal(v);
      });
    };
    sweep();
    s.template multiply<ConcurrencyTag>(e, t.product);
    t.residual.resize(s.size());
    for_each_index<ConcurrencyTag>(s.size(), [&](std::size_t v) { t.residual[v] = r[v] - t.product[v]; });
    transfers_[level].template restrict_to<ConcurrencyTag>(t.residual, systems_[level + 1], t.coarse_residual);
    v_cycle<ConcurrencyTag>(level + 1, t.coarse_residual, t.coarse_correction);
    for (Complex& c : t.coarse_correction) c /= scale_[level + 1];
    transfers_[level].template prolong_add<ConcurrencyTag>(t.coarse_correction, e);
    sweep();
    sweep();
  }

 private:
  struct Scratch {
    Complex_array product, residual, coarse_residual, coarse_correction;
  };
  const std::vector<Smoothness_system>& systems_;
  const std::vector<Level_transfer>& transfers_;
  const std::vector<double>& scale_;
  const Direct_solver& coarsest_;
  mutable std::vector<Scratch> scratch_;
};

/// Preconditioned conjugate gradients on s from the guess x (its entries that are not free are set to the
/// fixed values or zero); `precondition(r, z)` sets z = M^-1 r. Returns the iterations; `residual` gets
/// |b - A x| / |b|. `keep_going` (if set) is called after each iteration with the progress towards the
/// tolerance (in the logarithm of the residual); it stops the iteration by returning false.
template <class ConcurrencyTag, class Precondition>
std::size_t conjugate_gradients(const Smoothness_system& s, Complex_array& x, const Precondition& precondition,
                                double tolerance, std::size_t maximum_iterations, double& residual,
                                const std::function<bool(double)>& keep_going = {}) {
  const std::size_t n = s.size();
  for (std::size_t v = 0; v != n; ++v)
    if (!s.is_free(v)) x[v] = s.is_fixed(v) ? s.fixed_value(v) : Complex(0, 0);
  Complex_array r(n), z(n), p(n), q(n);
  for_each_index<ConcurrencyTag>(n, [&](std::size_t v) { r[v] = s.is_free(v) ? s.rhs(v) - s.row_product(x, v) : Complex(0, 0); });
  const double b_norm = std::sqrt(block_sum<ConcurrencyTag>(n, [&](std::size_t v) { return s.is_free(v) ? std::norm(s.rhs(v)) : 0.; }));
  if (!(b_norm > 0)) {  // nothing pulls the free vertices away from zero: the minimizer is 0
    for (std::size_t v = 0; v != n; ++v)
      if (s.is_free(v)) x[v] = 0;
    residual = 0;
    return 0;
  }
  auto norm_of = [&](const Complex_array& a) { return std::sqrt(block_sum<ConcurrencyTag>(n, [&](std::size_t v) { return std::norm(a[v]); })); };
  auto dot = [&](const Complex_array& a, const Complex_array& b) {
    return block_sum<ConcurrencyTag>(n, [&](std::size_t v) { return (std::conj(a[v]) * b[v]).real(); });
  };
  residual = norm_of(r) / b_norm;
  if (residual <= tolerance) return 0;
  precondition(r, z);
  p = z;
  double rz = dot(r, z);
  std::size_t iteration = 0;
  while (iteration < maximum_iterations) {
    ++iteration;
    s.template multiply<ConcurrencyTag>(p, q);
    const double pq = dot(p, q);
    if (!(pq > 0)) break;
    const double alpha = rz / pq;
    for_each_index<ConcurrencyTag>(n, [&](std::size_t v) {
      if (!s.is_free(v)) return;
      x[v] += alpha * p[v];
      r[v] -= alpha * q[v];
    });
    residual = norm_of(r) / b_norm;
    if (residual <= tolerance) break;
    if (keep_going && !keep_going(std::clamp(std::log(residual) / std::log(tolerance), 0., 1.))) break;
    precondition(r, z);
    const double rz_next = dot(r, z);
    const double beta = rz_next / rz;
    rz = rz_next;
    for_each_index<ConcurrencyTag>(n, [&](std::size_t v) { p[v] = s.is_free(v) ? z[v] + beta * p[v] : Complex(0, 0); });
  }
  return iteration;
}

}  // namespace internal
}  // namespace dirfield

#endif  // DIRFIELD_INTERNAL_SMOOTHNESS_SYSTEM_H
