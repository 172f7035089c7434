// Heat kernel diagonal by probing: Chebyshev approximation of the matrix exponential (Tal-Ezer &
// Kosloff 1984) applied to probing vectors built from a distance colouring (in the spirit of
// Tang & Saad 2012, "A probing method for computing the diagonal of a matrix inverse"), here for
// exp(−t M⁻¹L), whose entries decay like exp(−d²/4t).
#include "nrg/spectral/heat_kernel_diagonal.h"

#include "nrg/core/errors.h"
#include "nrg/mesh/geometry.h"
#include "nrg/mesh/point_kd_tree.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <Eigen/SparseCore>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <string>

namespace nrg {

namespace {

using detail::PositionCloud;
using detail::PositionTree;

/// Greedy colouring: vertices of one colour are more than `radius` apart.
std::vector<int> colourByDistance(const Positions& V, const PositionTree& tree, double radius, int& colours) {
  const auto n = static_cast<std::size_t>(V.rows());
  std::vector<int> colour(n, -1);
  std::vector<std::pair<std::size_t, double>> near;
  std::vector<int> usedStamp;
  colours = 0;
  for (std::size_t v = 0; v < n; ++v) {
    const double q[3] = {V(static_cast<Eigen::Index>(v), 0), V(static_cast<Eigen::Index>(v), 1),
                         V(static_cast<Eigen::Index>(v), 2)};
    near.clear();
    tree.radiusSearch(q, radius * radius, near, nanoflann::SearchParams(32, 0, false));
    for (const auto& [w, d2] : near) {
      const int c = colour[w];
      if (c >= 0) {
        if (static_cast<int>(usedStamp.size()) <= c) usedStamp.resize(static_cast<std::size_t>(c) + 1, -1);
        usedStamp[static_cast<std::size_t>(c)] = static_cast<int>(v);
      }
    }
    int c = 0;
    while (c < static_cast<int>(usedStamp.size()) && usedStamp[static_cast<std::size_t>(c)] == static_cast<int>(v)) ++c;
    colour[v] = c;
    colours = std::max(colours, c + 1);
  }
  return colour;
}

/// Chebyshev coefficients of exp(−β (y + 1)) on [−1, 1], truncated when they become negligible.
std::vector<double> chebyshevCoefficients(double beta, double tolerance, int maxDegree) {
  // Interpolation at N Chebyshev nodes; N grows until the tail is below the tolerance.
  for (int N = 32;; N *= 2) {
    std::vector<double> f(static_cast<std::size_t>(N)), c(static_cast<std::size_t>(N));
    for (int j = 0; j < N; ++j) {
      const double y = std::cos(std::numbers::pi * (j + 0.5) / N);
      f[static_cast<std::size_t>(j)] = std::exp(-beta * (y + 1));
    }
    for (int k = 0; k < N; ++k) {
      double s = 0;
      for (int j = 0; j < N; ++j) s += f[static_cast<std::size_t>(j)] * std::cos(std::numbers::pi * k * (j + 0.5) / N);
      c[static_cast<std::size_t>(k)] = (k == 0 ? 1.0 : 2.0) * s / N;
    }
    const double scale = std::abs(c[0]) + 1e-300;
    int last = N - 1;
    while (last > 0 && std::abs(c[static_cast<std::size_t>(last)]) < tolerance * scale) --last;
    if (last < N - 8 || N >= maxDegree) {
      c.resize(static_cast<std::size_t>(std::min(last + 1, maxDegree)));
      return c;
    }
  }
}

}  // namespace

HeatKernelDiagonal computeHeatKernelDiagonal(const Mesh& mesh, const std::vector<double>& times,
                                             const HeatKernelDiagonalOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!(o.separation > 0) || o.blockColumns < 1 || o.maxDegree < 8) {
    throw InvalidInputError("heat kernel diagonal: need separation > 0, blockColumns ≥ 1, maxDegree ≥ 8");
  }
  const Eigen::Index n = mesh.numVertices();
  const Eigen::VectorXd mass = vertexAreas(mesh);
  Eigen::SparseMatrix<double, Eigen::RowMajor> A = cotanLaplacian(mesh, o.laplacian);
  A = mass.cwiseInverse().asDiagonal() * A;  // M⁻¹L: similar to a symmetric PSD matrix
  double lambdaMax = 0;
  for (Eigen::Index i = 0; i < A.outerSize(); ++i) {
    double row = 0;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(A, i); it; ++it) row += std::abs(it.value());
    lambdaMax = std::max(lambdaMax, row);
  }
  // B = (2/λmax) A − I maps the spectrum into [−1, 1].
  Eigen::SparseMatrix<double, Eigen::RowMajor> B = (2.0 / lambdaMax) * A;
  Eigen::SparseMatrix<double, Eigen::RowMajor> I(n, n);
  I.setIdentity();
  B -= I;

  const PositionCloud cloud{mesh.V()};
  PositionTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();

  const double edge = meanEdgeLength(mesh);
  HeatKernelDiagonal out;
  out.lambdaMax = lambdaMax;
  out.values.resize(n, static_cast<Eigen::Index>(times.size()));
  for (std::size_t ti = 0; ti < times.size(); ++ti) {
    const double t = times[ti];
    if (!(t > 0) || !std::isfinite(t))
      throw InvalidInputError("heat kernel times must be positive, got " + std::to_string(t));
    const std::vector<double> c = chebyshevCoefficients(0.5 * t * lambdaMax, o.tolerance, o.maxDegree);
    int colours = 0;
    // Below the edge length the discrete kernel decays per ring, not per distance: keep at least
    // `separation` edges between probes.
    const double reach = std::max(std::sqrt(4 * t), edge);
    const std::vector<int> colour = colourByDistance(mesh.V(), tree, o.separation * reach, colours);
    std::vector<std::vector<int>> members(static_cast<std::size_t>(colours));
    for (Eigen::Index v = 0; v < n; ++v)
      members[static_cast<std::size_t>(colour[static_cast<std::size_t>(v)])].push_back(static_cast<int>(v));
    const int blocks = (colours + o.blockColumns - 1) / o.blockColumns;
    Eigen::VectorXd diag(n);
    auto runBlock = [&](int b) {
      const int first = b * o.blockColumns, count = std::min(o.blockColumns, colours - first);
      Eigen::MatrixXd Tprev = Eigen::MatrixXd::Zero(n, count);
      for (int k = 0; k < count; ++k) {
        for (const int v : members[static_cast<std::size_t>(first + k)]) Tprev(v, k) = 1.0;
      }
      Eigen::MatrixXd U = c[0] * Tprev;
      if (c.size() > 1) {
        Eigen::MatrixXd Tcur = B * Tprev;
        U += c[1] * Tcur;
        for (std::size_t k = 2; k < c.size(); ++k) {
          Eigen::MatrixXd Tnext = 2.0 * (B * Tcur) - Tprev;
          U += c[k] * Tnext;
          Tprev.swap(Tcur);
          Tcur.swap(Tnext);
        }
      }
      for (int k = 0; k < count; ++k) {
        for (const int v : members[static_cast<std::size_t>(first + k)]) diag[v] = U(v, k);
      }
    };
    auto parallel = [&] { tbb::parallel_for(0, blocks, runBlock); };
    if (o.threads > 0) {
      tbb::task_arena arena(o.threads);
      arena.execute(parallel);
    } else {
      parallel();
    }
    // k_t(x, x) = exp(−t M⁻¹L)(x, x) / M_x.
    out.values.col(static_cast<Eigen::Index>(ti)) = diag.cwiseQuotient(mass);
    out.info.push_back({t, static_cast<int>(c.size()) - 1, colours});
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace nrg
