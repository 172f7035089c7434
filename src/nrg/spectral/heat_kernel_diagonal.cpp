// Heat kernel diagonal without truncation, three ways:
// - the trapezoid rule of Cauchy's integral e^(−x) = (1/2πi) ∫ e^z / (z + x) dz on a parabolic
//   contour around the negative real axis (Weideman & Trefethen 2007, "Parabolic and hyperbolic
//   contours for computing the Bromwich integral"; Trefethen, Weideman & Schmelzer 2006, "Talbot
//   quadratures and rational approximations"), with the diagonals of the resolvents by selected
//   inversion (sparse_inverse_diagonal.cpp), as Lin, Lu, Ying & E (2009) do for Fermi functions;
// - Gauss quadrature by Lanczos per vertex (Golub & Meurant 1994, "Matrices, moments and
//   quadrature"; Golub & Strakoš 1994 for its stability in floating point): the diagonal entry
//   e_xᵀ f(S) e_x is a Riemann–Stieltjes integral of f against the spectral measure of e_x, and the
//   j-step Lanczos tridiagonal holds its j-point Gauss rule.
// - Chebyshev approximation of the matrix exponential (Tal-Ezer & Kosloff 1984) applied to probing
//   vectors built from a distance colouring (in the spirit of Tang & Saad 2012, "A probing method
//   for computing the diagonal of a matrix inverse"), here for exp(−t M⁻¹L), whose entries decay
//   like exp(−d²/4t).
#include "nrg/spectral/heat_kernel_diagonal.h"

#include "nrg/core/errors.h"
#include "nrg/core/parallel_for.h"
#include "nrg/core/thread_limit.h"
#include "nrg/mesh/geometry.h"
#include "nrg/mesh/point_kd_tree.h"
#include "nrg/spectral/sparse_inverse_diagonal.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_arena.h>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <string>

namespace nrg {

namespace {

/// The largest t λ_max the contour method accepts (see contourDiagonal). On a bumpy torus
/// (λ_max = 261) the error against 1/area was 7.8e-6 at 2.6e12, 1.3e-4 at 2.6e13 and 3.4e-2 at 2.6e15.
constexpr double kMaxContourStiffness = 1e12;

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

/// S = M^(−1/2) L M^(−1/2) by rows (symmetric; the diagonal entry first is not assumed).
struct SymmetricOperator {
  std::vector<int> start, column;
  std::vector<double> value;
};

SymmetricOperator symmetricHeatOperator(const Mesh& mesh, const Eigen::VectorXd& mass, const LaplacianOptions& lo) {
  Eigen::SparseMatrix<double, Eigen::RowMajor> L = cotanLaplacian(mesh, lo);
  L.makeCompressed();
  SymmetricOperator S;
  const auto n = static_cast<std::size_t>(L.rows());
  S.start.assign(n + 1, 0);
  S.column.reserve(static_cast<std::size_t>(L.nonZeros()));
  S.value.reserve(static_cast<std::size_t>(L.nonZeros()));
  Eigen::VectorXd inv = mass.cwiseSqrt().cwiseInverse();
  for (Eigen::Index i = 0; i < L.outerSize(); ++i) {
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(L, i); it; ++it) {
      if (it.value() == 0) continue;
      S.column.push_back(static_cast<int>(it.col()));
      S.value.push_back(it.value() * inv[i] * inv[it.col()]);
    }
    S.start[static_cast<std::size_t>(i) + 1] = static_cast<int>(S.column.size());
  }
  return S;
}

/// Per-thread Lanczos state in local numbering: the vertices reached so far get ids in order of
/// their ring, the rows of the active rings are copied in local ids, and the vectors are dense
/// over the local ids (contiguous, whatever the mesh's vertex order).
struct LanczosWork {
  std::vector<int> local;   // per mesh vertex: its local id, or -1
  std::vector<int> global;  // per local id: the mesh vertex
  std::vector<int> rowStart, column;
  std::vector<double> value;
  std::vector<double> prev, cur, next;
  std::vector<double> alpha, beta, rule;
  explicit LanczosWork(std::size_t n) : local(n, -1) {}
};

/// e_xᵀ exp(−t S) e_x for every time by the Gauss rule of Lanczos from e_x. Returns the steps.
int lanczosRule(const SymmetricOperator& S, int x, const std::vector<double>& times, double tolerance, int maxSteps,
                LanczosWork& w, double* out, bool& converged) {
  w.global.assign(1, x);
  w.local[static_cast<std::size_t>(x)] = 0;
  w.rowStart.assign(1, 0);
  w.column.clear();
  w.value.clear();
  w.prev.assign(1, 0.0);
  w.cur.assign(1, 1.0);
  w.next.assign(1, 0.0);
  w.alpha.clear();
  w.beta.clear();
  w.rule.assign(times.size(), 0.0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> tri;
  converged = false;
  int steps = 0;
  double betaPrev = 0;
  std::size_t active = 0;  // local ids below this have their rows
  // Activates the last ring numbered: numbers its neighbours (the next ring) and copies its rows.
  auto activate = [&] {
    const std::size_t reached = w.global.size();
    for (std::size_t k = active; k < reached; ++k) {
      const auto i = static_cast<std::size_t>(w.global[k]);
      for (int e = S.start[i]; e < S.start[i + 1]; ++e) {
        const auto j = static_cast<std::size_t>(S.column[static_cast<std::size_t>(e)]);
        if (w.local[j] < 0) {
          w.local[j] = static_cast<int>(w.global.size());
          w.global.push_back(static_cast<int>(j));
        }
        w.column.push_back(w.local[j]);
        w.value.push_back(S.value[static_cast<std::size_t>(e)]);
      }
      w.rowStart.push_back(static_cast<int>(w.column.size()));
    }
    active = reached;
  };
  activate();  // ring 0
  for (steps = 1; steps <= maxSteps; ++steps) {
    // cur lives on rings < steps: with the rows of ring `steps` active, next = S cur is exact, and
    // the rows only reach the ring after it, where cur is zero.
    activate();
    const std::size_t size = w.global.size();
    w.prev.resize(size, 0.0);
    w.cur.resize(size, 0.0);
    w.next.resize(size, 0.0);
    const double* cur = w.cur.data();
    double a = 0;
    for (std::size_t i = 0; i < active; ++i) {
      double y = 0;
      for (int e = w.rowStart[i]; e < w.rowStart[i + 1]; ++e)
        y += w.value[static_cast<std::size_t>(e)] * cur[w.column[static_cast<std::size_t>(e)]];
      w.next[i] = y;
      a += y * cur[i];
    }
    double b2 = 0;
    for (std::size_t i = 0; i < active; ++i) {
      w.next[i] -= a * w.cur[i] + betaPrev * w.prev[i];
      b2 += w.next[i] * w.next[i];
    }
    w.alpha.push_back(a);
    // The Gauss rule of T_steps: Σ_k exp(−t θ_k) u_k(1)².
    const auto m = static_cast<Eigen::Index>(w.alpha.size());
    const Eigen::Map<const Eigen::VectorXd> diag(w.alpha.data(), m);
    const Eigen::Map<const Eigen::VectorXd> sub(w.beta.data(), m - 1);
    tri.computeFromTridiagonal(diag, sub, Eigen::ComputeEigenvectors);
    bool settled = steps > 1;
    for (std::size_t ti = 0; ti < times.size(); ++ti) {
      double r = 0;
      for (Eigen::Index k = 0; k < m; ++k) {
        const double u = tri.eigenvectors()(0, k);
        r += std::exp(-times[ti] * tri.eigenvalues()[k]) * u * u;
      }
      // The exact value is positive; a rule of 0 has its nodes only where exp(−tθ) underflows.
      settled = settled && r > 0 && std::abs(r - w.rule[ti]) <= tolerance * r;
      w.rule[ti] = r;
    }
    const double b = std::sqrt(b2);
    // An invariant subspace (the ball is the whole component, or b vanishes): the rule is exact.
    const bool invariant = b <= 1e-14 * (std::abs(a) + betaPrev + 1e-300);
    if (settled || invariant) {
      converged = true;
      break;
    }
    if (steps == maxSteps) break;
    w.beta.push_back(b);
    for (std::size_t i = 0; i < active; ++i) {
      w.prev[i] = w.cur[i];
      w.cur[i] = w.next[i] / b;
      w.next[i] = 0;
    }
    betaPrev = b;
  }
  for (const int v : w.global) w.local[static_cast<std::size_t>(v)] = -1;
  for (std::size_t ti = 0; ti < times.size(); ++ti) out[ti] = w.rule[ti];
  return std::min(steps, maxSteps);
}

void lanczosDiagonal(const Mesh& mesh, const std::vector<double>& times, const Eigen::VectorXd& mass,
                     const HeatKernelDiagonalOptions& o, HeatKernelDiagonal& out) {
  const SymmetricOperator S = symmetricHeatOperator(mesh, mass, o.laplacian);
  const auto n = static_cast<std::size_t>(mesh.numVertices());
  const auto nt = times.size();
  std::vector<double> rule(n * nt);
  std::vector<int> steps(n, 0);
  std::vector<char> ok(n, 0);
  tbb::enumerable_thread_specific<LanczosWork> work([n] { return LanczosWork(n); });
  detail::parallelFor(n, o.threads, [&](std::size_t v) {
    bool c = false;
    steps[v] = lanczosRule(S, static_cast<int>(v), times, o.quadratureTolerance, o.maxLanczosSteps, work.local(),
                           rule.data() + v * nt, c);
    ok[v] = c ? 1 : 0;
  });
  long long total = 0;
  for (std::size_t v = 0; v < n; ++v) {
    total += steps[v];
    out.maxSteps = std::max(out.maxSteps, steps[v]);
    if (!ok[v]) ++out.unconverged;
    for (std::size_t ti = 0; ti < nt; ++ti) {
      // k_t(x, x) = e_xᵀ exp(−tS) e_x / M_x.
      out.values(static_cast<Eigen::Index>(v), static_cast<Eigen::Index>(ti)) =
          rule[v * nt + ti] / mass[static_cast<Eigen::Index>(v)];
    }
  }
  out.meanSteps = n > 0 ? static_cast<double>(total) / static_cast<double>(n) : 0;
  out.converged = out.unconverged == 0;
  for (const double t : times) out.info.push_back({t, 0, 0});
}

/// The largest absolute row sum of a matrix: a bound on its spectral radius (Gershgorin).
double gershgorinBound(const Eigen::SparseMatrix<double, Eigen::RowMajor>& A) {
  double bound = 0;
  for (Eigen::Index i = 0; i < A.outerSize(); ++i) {
    double row = 0;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(A, i); it; ++it) row += std::abs(it.value());
    bound = std::max(bound, row);
  }
  return bound;
}

/// gershgorinBound(M⁻¹ L) for a column-major L and the diagonal M, without forming the product.
double scaledGershgorinBound(const Eigen::SparseMatrix<double>& L, const Eigen::VectorXd& mass) {
  Eigen::VectorXd row = Eigen::VectorXd::Zero(L.rows());
  for (Eigen::Index c = 0; c < L.outerSize(); ++c) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, c); it; ++it) row[it.row()] += std::abs(it.value());
  }
  return row.size() > 0 ? row.cwiseQuotient(mass).maxCoeff() : 0.0;
}

/// The nodes z_k and weights w_k of e^(−x) ≈ Σ_k Re(w_k / (z_k + x)) for x ≥ 0: the trapezoid rule
/// with step h at u = (k + ½)h on the parabola z(u) = μ(1 + iu)², which passes right of the poles
/// −x, the conjugate nodes (u < 0) folded into the real part. μ and h minimize the largest error
/// over x ≥ 0 for each count (found by a grid search; the errors are in the option's comment).
struct ContourRule {
  std::vector<std::complex<double>> z, w;
};

ContourRule parabolicContour(int pairs) {
  static constexpr std::array<std::array<double, 2>, 10> kMuH{{{1.088102, 0.743909},
                                                               {2.168000, 0.464000},
                                                               {2.117214, 0.437077},
                                                               {2.122610, 0.404511},
                                                               {2.195126, 0.365511},
                                                               {3.186798, 0.285397},
                                                               {3.172309, 0.274023},
                                                               {3.207905, 0.260000},
                                                               {3.276170, 0.243800},
                                                               {4.181388, 0.207367}}};
  const auto [mu, h] = kMuH[static_cast<std::size_t>(pairs - 3)];
  ContourRule rule;
  const std::complex<double> i(0, 1);
  for (int k = 0; k < pairs; ++k) {
    const double u = (k + 0.5) * h;
    const std::complex<double> z = mu * (1.0 + i * u) * (1.0 + i * u), dz = 2.0 * i * mu * (1.0 + i * u);
    rule.z.push_back(z);
    rule.w.push_back(h / (std::numbers::pi * i) * std::exp(z) * dz);
  }
  return rule;
}

/// k_t(x, x) = Σ_i φ_i(x)² e^(−tλ_i) ≈ Σ_k Re(w_k Σ_i φ_i(x)² / (z_k + tλ_i)) = Σ_k Re(w_k [(z_k M + tL)⁻¹]_xx),
/// for M-orthonormal eigenvectors φ_i of L φ = λ M φ.
void contourDiagonal(const Mesh& mesh, const std::vector<double>& times, const Eigen::VectorXd& mass,
                     const HeatKernelDiagonalOptions& o, HeatKernelDiagonal& out) {
  const Eigen::SparseMatrix<double> L = cotanLaplacian(mesh, o.laplacian);
  // The resolvent's constant mode, 1/z, is what remains at large t, and the factorization
  // resolves it to about ε t λ_max / |z|: refuse times where that loses the answer.
  out.lambdaMax = scaledGershgorinBound(L, mass);
  for (const double t : times) {
    if (t * out.lambdaMax > kMaxContourStiffness) {
      char msg[320];
      std::snprintf(msg, sizeof msg,
                    "heat kernel time %.6g is too large for the contour method (t λ_max = %.3g > %.0e): its "
                    "factorizations would lose the answer; at such times the heat has spread over the whole surface "
                    "(k_t ≈ 1/area), and the eigen-expansion with a few eigenpairs applies",
                    t, t * out.lambdaMax, kMaxContourStiffness);
      throw InvalidInputError(msg);
    }
  }
  const SparseInverseDiagonal inverse(L);
  const ContourRule rule = parabolicContour(o.contourPairs);
  // The times × pairs resolvents share one pattern: they go in passes of up to kMaxBatch (one
  // pattern walk each), but in at least as many passes as there are threads, so that one time's
  // six still keep every core busy. Each resolvent's diagonal is the same whatever its pass, and
  // the sums run in a fixed order, so the result does not depend on the thread count.
  const std::size_t pairs = rule.z.size(), count = times.size() * pairs;
  const int cores = tbb::this_task_arena::max_concurrency();
  const auto threads = static_cast<std::size_t>(std::max(1, o.threads > 0       ? o.threads
                                                            : threadLimit() > 0 ? std::min(cores, threadLimit())
                                                                                : cores));
  // Enough passes for at most kMaxBatch resolvents each, rounded up to whole rounds over the threads.
  const auto most = static_cast<std::size_t>(SparseInverseDiagonal::kMaxBatch);
  std::size_t passes =
      std::max<std::size_t>(1, std::min(count, ((count + most - 1) / most + threads - 1) / threads * threads));
  const std::size_t batch = std::max<std::size_t>(1, (count + passes - 1) / passes);
  passes = (count + batch - 1) / batch;
  std::vector<Eigen::VectorXd> part(count);
  detail::parallelFor(passes, o.threads, [&](std::size_t pass) {
    const std::size_t first = pass * batch, size = std::min(batch, count - first);
    std::vector<Eigen::SparseMatrix<std::complex<double>>> As;
    As.reserve(size);
    for (std::size_t r = first; r < first + size; ++r) {
      As.emplace_back((times[r / pairs] * L).cast<std::complex<double>>());
      const std::complex<double> z = rule.z[r % pairs];
      for (Eigen::Index c = 0; c < As.back().outerSize(); ++c) {
        for (Eigen::SparseMatrix<std::complex<double>>::InnerIterator it(As.back(), c); it; ++it) {
          if (it.row() == c) it.valueRef() += z * mass[c];
        }
      }
    }
    const std::vector<Eigen::VectorXcd> diagonals = inverse.inverseDiagonals(As);
    for (std::size_t k = 0; k < size; ++k)
      part[first + k] = (rule.w[(first + k) % pairs] * diagonals[k].array()).real().matrix();
  });
  for (std::size_t ti = 0; ti < times.size(); ++ti) {
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(mesh.numVertices());
    for (std::size_t k = 0; k < pairs; ++k) sum += part[ti * pairs + k];
    out.values.col(static_cast<Eigen::Index>(ti)) = sum;
    out.info.push_back({times[ti], 0, 0});
  }
  out.resolvents = static_cast<int>(pairs);
  out.factorNonZeros = inverse.factorNonZeros();
}

}  // namespace

HeatKernelDiagonal computeHeatKernelDiagonal(const Mesh& mesh, const std::vector<double>& times,
                                             const HeatKernelDiagonalOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!(o.separation > 0) || o.blockColumns < 1 || o.maxDegree < 8 || !(o.quadratureTolerance > 0) ||
      o.maxLanczosSteps < 1 || o.threads < 0 || o.contourPairs < 3 || o.contourPairs > 12) {
    throw InvalidInputError(
        "heat kernel diagonal: need separation > 0, blockColumns ≥ 1, maxDegree ≥ 8, quadratureTolerance > 0, "
        "maxLanczosSteps ≥ 1, threads ≥ 0, contourPairs in 3..12");
  }
  for (const double t : times) {
    if (!(t > 0) || !std::isfinite(t))
      throw InvalidInputError("heat kernel times must be positive, got " + std::to_string(t));
  }
  const Eigen::Index n = mesh.numVertices();
  const Eigen::VectorXd mass = vertexAreas(mesh);
  for (Eigen::Index v = 0; v < n; ++v) {
    if (!(mass[v] > 0))
      throw InvalidInputError("vertex " + std::to_string(v) +
                              " has zero area (only degenerate faces): its heat kernel is undefined");
  }
  HeatKernelDiagonal out;
  out.values.resize(n, static_cast<Eigen::Index>(times.size()));
  if (o.method == HeatKernelDiagonalMethod::Contour) {
    contourDiagonal(mesh, times, mass, o, out);
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }
  if (o.method == HeatKernelDiagonalMethod::Lanczos) {
    lanczosDiagonal(mesh, times, mass, o, out);
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }
  Eigen::SparseMatrix<double, Eigen::RowMajor> A = cotanLaplacian(mesh, o.laplacian);
  A = mass.cwiseInverse().asDiagonal() * A;  // M⁻¹L: similar to a symmetric PSD matrix
  const double lambdaMax = gershgorinBound(A);
  // B = (2/λmax) A − I maps the spectrum into [−1, 1].
  Eigen::SparseMatrix<double, Eigen::RowMajor> B = (2.0 / lambdaMax) * A;
  Eigen::SparseMatrix<double, Eigen::RowMajor> I(n, n);
  I.setIdentity();
  B -= I;

  const PositionCloud cloud{mesh.V()};
  PositionTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();

  const double edge = meanEdgeLength(mesh);
  out.lambdaMax = lambdaMax;
  for (std::size_t ti = 0; ti < times.size(); ++ti) {
    const double t = times[ti];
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
    detail::parallelFor(static_cast<std::size_t>(blocks), o.threads,
                        [&](std::size_t k) { runBlock(static_cast<int>(k)); });
    // k_t(x, x) = exp(−t M⁻¹L)(x, x) / M_x.
    out.values.col(static_cast<Eigen::Index>(ti)) = diag.cwiseQuotient(mass);
    out.info.push_back({t, static_cast<int>(c.size()) - 1, colours});
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

HeatKernelDiagonalMethod heatKernelDiagonalMethod(HksMethod method) {
  switch (method) {
    case HksMethod::Contour: return HeatKernelDiagonalMethod::Contour;
    case HksMethod::Lanczos: return HeatKernelDiagonalMethod::Lanczos;
    case HksMethod::Probing: return HeatKernelDiagonalMethod::ChebyshevProbing;
    case HksMethod::Eigen: break;
  }
  throw InvalidInputError("the truncated eigen-expansion HKS has no heat kernel diagonal method");
}

}  // namespace nrg
