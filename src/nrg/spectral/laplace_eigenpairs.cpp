// Generalized symmetric eigenproblem L φ = λ M φ in shift-and-invert mode (Spectra 1.0,
// SymGEigsShiftSolver), with our own operator that solves with a SimplicialLDLT factorization
// of L − σM (Spectra's default wrapper would use a sparse LU). Large counts go band by band
// around interior shifts (Vallet & Lévy, "Spectral geometry processing with manifold
// harmonics", 2008), with the bands checked by Sylvester's law of inertia.
#include "nrg/spectral/laplace_eigenpairs.h"

#include "nrg/core/errors.h"
#include "nrg/core/parallel_for.h"

#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace nrg {

namespace {

constexpr double kPi = 3.14159265358979323846;

using SparseMatrix = Eigen::SparseMatrix<double>;
using Factor = Eigen::SimplicialLDLT<SparseMatrix>;

/// y = (L − σM)⁻¹ x with a prefactored matrix; the shift is fixed at factorization time.
class FactoredShiftInvert {
 public:
  using Scalar = double;
  FactoredShiftInvert(const Factor& f, Eigen::Index n, int* count) : f_(f), n_(n), count_(count) {}
  [[nodiscard]] Eigen::Index rows() const { return n_; }
  [[nodiscard]] Eigen::Index cols() const { return n_; }
  void set_shift(double /*sigma*/) {}  // the factorization already holds the shift
  void perform_op(const double* x, double* y) const {
    Eigen::Map<const Eigen::VectorXd> in(x, n_);
    Eigen::Map<Eigen::VectorXd> out(y, n_);
    out = f_.solve(in);
    ++*count_;
  }

 private:
  const Factor& f_;
  Eigen::Index n_;
  int* count_;
};

/// One shift-and-invert run: the eigenpairs nearest σ, ascending.
struct Band {
  double sigma = 0;
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
  int below = -1;                   ///< eigenvalues below σ, from the inertia of L − σM (−1: not counted)
  int lowGuard = 0, highGuard = 0;  ///< entries at each end that may miss a copy of a repeated eigenvalue
  bool converged = false;
  int iterations = 0, operations = 0;
};

/// Unreliable entries at each end of a band of `bandSize` core pairs.
int bandGuard(int bandSize) {
  return std::max(8, bandSize / 4);
}

int ncvFor(int nev, const EigenpairOptions& o) {
  return o.lanczosVectors > 0 ? o.lanczosVectors : std::max(2 * nev + 1, nev + 20);
}

/// The nev eigenpairs of L φ = λ M φ nearest the shift of `factor` (a factorization of L − σM).
Band solveShifted(const Factor& factor, const SparseMatrix& M, double sigma, int nev, int ncv,
                  const EigenpairOptions& o) {
  Band b;
  b.sigma = sigma;
  FactoredShiftInvert op(factor, M.rows(), &b.operations);
  Spectra::SparseSymMatProd<double> bop(M);
  Spectra::SymGEigsShiftSolver<FactoredShiftInvert, Spectra::SparseSymMatProd<double>, Spectra::GEigsMode::ShiftInvert>
      eigs(op, bop, nev, ncv, sigma);
  eigs.init();
  const Eigen::Index found =
      eigs.compute(Spectra::SortRule::LargestMagn, o.maxIterations, o.tolerance, Spectra::SortRule::SmallestAlge);
  if (eigs.info() == Spectra::CompInfo::NumericalIssue) throw SolverError("the eigensolver hit a numerical issue");
  b.converged = eigs.info() == Spectra::CompInfo::Successful && found == nev;
  b.iterations = static_cast<int>(eigs.num_iterations());
  b.values = eigs.eigenvalues();
  b.vectors = eigs.eigenvectors();
  return b;
}

/// A band around an interior shift σ: factors L − σM (indefinite; LDLᵀ without pivoting) and
/// counts its negative pivots, which by Sylvester's law of inertia is the number of eigenvalues below σ.
Band solveInteriorBand(const SparseMatrix& L, const SparseMatrix& M, double sigma, int nev, const EigenpairOptions& o) {
  Factor f;
  const SparseMatrix A = L - sigma * M;
  f.compute(A);
  if (f.info() != Eigen::Success) throw SolverError("the LDLᵀ factorization of a shifted Laplacian failed");
  Band b = solveShifted(f, M, sigma, nev, ncvFor(nev, o), o);
  b.below = static_cast<int>((f.vectorD().array() < 0).count());
  b.lowGuard = b.highGuard = bandGuard(o.bandSize) / 2;
  return b;
}

/// The k-th eigenvalue (0-based) that Weyl's law predicts for a surface of this area and
/// boundary length: N(λ) ≈ (A λ + ℓ √λ) / 4π (free boundary).
double weylEigenvalue(double k, double area, double boundaryLength) {
  const double s = (-boundaryLength + std::sqrt(boundaryLength * boundaryLength + 16 * kPi * k * area)) / (2 * area);
  return s * s;
}

/// Bands of o.bandSize pairs placed by Weyl's law and run in parallel, then stitched: between two
/// neighbouring bands the cut is the widest relative gap among the eigenvalues both hold away from
/// their guarded ends. A gap in coverage gets a filler band. Returns false (leaving `out` for the
/// one-band fallback) when a cut cannot be placed or the inertia counts disagree with the result.
bool computeBanded(const SparseMatrix& L, const SparseMatrix& M, const Factor& factor0, double sigma0, double area,
                   double boundaryLength, const EigenpairOptions& o, Eigenbasis& out) {
  const int b = o.bandSize, g = bandGuard(b);
  const int n = static_cast<int>(L.rows());
  // Band j's core is the pairs [j·b, (j+1)·b); it computes g more on each side and trusts g/2.
  const int nBands = std::max(2, (o.count - g / 2 + b - 1) / b);
  out.bands = 0;
  std::vector<Band> bands(static_cast<std::size_t>(nBands));
  auto solvePlanned = [&](std::size_t j) {
    if (j == 0) {
      const int nev = b + g;
      bands[0] = solveShifted(factor0, M, sigma0, nev, std::min(n, ncvFor(nev, o)), o);
      bands[0].below = 0;
      bands[0].highGuard = g / 2;
    } else {
      const double centre = static_cast<double>(b) * static_cast<double>(j) + 0.5 * b;
      bands[j] = solveInteriorBand(L, M, weylEigenvalue(centre, area, boundaryLength), b + 2 * g, o);
    }
  };
  std::vector<char> failed(bands.size(), 0);
  detail::parallelFor(bands.size(), o.threads, [&](std::size_t j) {
    try {
      solvePlanned(j);
    } catch (const std::exception&) {  // e.g. a shift on an eigenvalue: the one-band fallback
      failed[j] = 1;
    }
  });
  if (std::find(failed.begin(), failed.end(), 1) != failed.end()) return false;
  auto account = [&](const Band& band) {
    out.iterations += band.iterations;
    out.operations += band.operations;
    out.bands += 1;
  };
  for (const Band& band : bands) account(band);
  std::vector<std::unique_ptr<Band>> fillers;
  auto filler = [&](double centre) -> const Band* {
    try {
      fillers.push_back(std::make_unique<Band>(solveInteriorBand(L, M, centre, b + 2 * g, o)));
    } catch (const std::exception&) {
      return nullptr;
    }
    account(*fillers.back());
    return fillers.back().get();
  };
  std::vector<const Band*> chain;
  for (const Band& band : bands) chain.push_back(&band);
  bool converged = true;
  double cut = -std::numeric_limits<double>::infinity();
  std::vector<std::pair<const Band*, int>> accepted;
  int fills = 0;
  for (std::size_t j = 0; j < chain.size(); ++j) {
    const Band& a = *chain[j];
    const auto m = static_cast<int>(a.values.size());
    const int top = m - 1 - a.highGuard;  // last trusted entry of a
    if (top <= a.lowGuard) return false;
    const double spacing = (a.values[top] - a.values[a.lowGuard]) / (top - a.lowGuard);  // per pair
    if (j + 1 == chain.size()) {
      int have = static_cast<int>(accepted.size());
      for (int i = 0; i <= top; ++i) have += a.values[i] >= cut ? 1 : 0;
      if (have < o.count) {  // Weyl's law undershot: one more band above a
        if (++fills > nBands) return false;
        const Band* more = filler(a.values[top] + 0.5 * b * spacing);
        if (!more) return false;
        chain.push_back(more);
      }
    }
    double next = std::numeric_limits<double>::infinity();
    if (j + 1 < chain.size()) {
      const Band& c = *chain[j + 1];
      if (c.lowGuard >= c.values.size()) return false;
      const double lo = std::max(cut, c.values[c.lowGuard]), hi = a.values[top];
      // The widest relative gap between consecutive trusted entries of a inside [lo, hi].
      double best = 0;
      for (int i = 0; i < top; ++i) {
        if (a.values[i] < lo || a.values[i + 1] > hi) continue;
        const double gap = (a.values[i + 1] - a.values[i]) / std::max(std::abs(a.values[i + 1]), 1e-300);
        if (gap > best) {
          best = gap;
          next = 0.5 * (a.values[i] + a.values[i + 1]);
        }
      }
      if (!(best > 0)) {  // no overlap: a filler band centred on the uncovered stretch
        if (++fills > nBands) return false;
        // Centred on the uncovered stretch, and off the eigenvalue the two ends may share.
        const Band* more = filler(0.5 * (a.values[top] + c.values[c.lowGuard]) + 0.25 * spacing);
        if (!more) return false;
        chain.insert(chain.begin() + static_cast<std::ptrdiff_t>(j) + 1, more);
        --j;  // stitch a again, now to the filler
        continue;
      }
      if (best < 1e-9) return false;  // one cluster spans the whole overlap
    }
    converged = converged && a.converged;
    for (int i = 0; i <= top; ++i) {
      if (a.values[i] >= cut && a.values[i] < next) accepted.emplace_back(&a, i);
    }
    cut = next;
    if (static_cast<int>(accepted.size()) >= o.count) break;
  }
  if (static_cast<int>(accepted.size()) < o.count) return false;
  // Inertia: every band whose shift lies inside the accepted range must see exactly the accepted
  // eigenvalues below its shift.
  const double last = accepted.back().first->values[accepted.back().second];
  for (const Band* band : chain) {
    if (band->below < 0 || band->sigma > last) continue;
    int below = 0;
    for (const auto& [owner, i] : accepted) below += owner->values[i] < band->sigma ? 1 : 0;
    if (below != band->below) return false;
  }
  accepted.resize(static_cast<std::size_t>(o.count));
  out.values.resize(o.count);
  out.vectors.resize(n, o.count);
  for (int k = 0; k < o.count; ++k) {
    const auto& [owner, i] = accepted[static_cast<std::size_t>(k)];
    out.values[k] = owner->values[i];
    out.vectors.col(k) = owner->vectors.col(i);
  }
  out.converged = converged;
  return true;
}

}  // namespace

LaplaceEigensolver::LaplaceEigensolver(const Mesh& mesh, const LaplacianOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  if (mesh.numVertices() < 3) throw InvalidInputError("the eigenproblem needs a mesh with at least 3 vertices");
  L_ = cotanLaplacian(mesh, options);
  mass_ = vertexAreas(mesh);
  area_ = mass_.sum();
  for (int h = mesh.numInteriorHalfedges(); h < mesh.numHalfedges(); ++h)
    boundaryLength_ += (mesh.V().row(mesh.head(h)) - mesh.V().row(mesh.tail(h))).norm();
  M_ = massMatrix(mesh);
  // σ slightly below the zero eigenvalue makes L − σM positive definite.
  sigma_ = -1e-8 / mass_.mean();
  factor_ = std::make_unique<Factor>();
  const SparseMatrix A = L_ - sigma_ * M_;
  factor_->compute(A);
  if (factor_->info() != Eigen::Success) {
    throw SolverError("the Cholesky factorization of the shifted Laplacian failed (a degenerate mesh?)");
  }
  setupSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

LaplaceEigensolver::~LaplaceEigensolver() = default;

Eigenbasis LaplaceEigensolver::compute(const EigenpairOptions& o) const {
  const auto t0 = std::chrono::steady_clock::now();
  const auto n = static_cast<int>(L_.rows());
  if (o.count < 1 || o.count >= n) {
    throw InvalidInputError("the eigenpair count must be in [1, " + std::to_string(n - 1) + "], got " +
                            std::to_string(o.count));
  }
  if (o.bandSize < 0 || o.threads < 0 || o.lanczosVectors < 0 || o.maxIterations < 1 || !(o.tolerance > 0)) {
    throw InvalidInputError(
        "eigenpairs: need bandSize ≥ 0, threads ≥ 0, lanczosVectors ≥ 0, maxIterations ≥ 1 and "
        "tolerance > 0");
  }
  Eigenbasis basis;
  const int guard = bandGuard(o.bandSize);
  const bool banded = o.bandSize > 0 && 2 * o.count > 3 * o.bandSize && ncvFor(o.bandSize + 2 * guard, o) < n / 4;
  bool done = false;
  if (banded) {
    done = computeBanded(L_, M_, *factor_, sigma_, area_, boundaryLength_, o, basis);
  }
  if (!done) {
    // Lanczos can miss a copy of a repeated eigenvalue at the end of the requested range (the
    // sphere's l(l+1) clusters), so a few extra pairs are computed and dropped.
    const int nev = std::min(n - 1, o.count + std::max(8, o.count / 4));
    const int ncv = std::min(ncvFor(nev, o), n);
    if (ncv <= nev) throw InvalidInputError("lanczosVectors must exceed the eigenpair count (plus a margin)");
    Band b = solveShifted(*factor_, M_, sigma_, nev, ncv, o);
    if (static_cast<int>(b.values.size()) < o.count) {
      throw SolverError("the eigensolver found only " + std::to_string(b.values.size()) + " eigenpairs");
    }
    basis.values = b.values.head(o.count);
    basis.vectors = b.vectors.leftCols(o.count);
    basis.converged = b.converged;
    basis.iterations += b.iterations;
    basis.operations += b.operations;
    basis.bands = 1;
  }
  basis.mass = mass_;
  // Fix each eigenvector's sign (largest-magnitude entry positive) so results are reproducible.
  for (Eigen::Index k = 0; k < basis.vectors.cols(); ++k) {
    Eigen::Index i = 0;
    basis.vectors.col(k).cwiseAbs().maxCoeff(&i);
    if (basis.vectors(i, k) < 0) basis.vectors.col(k) *= -1;
  }
  basis.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return basis;
}

Eigenbasis computeEigenbasis(const Mesh& mesh, const EigenpairOptions& options) {
  const LaplaceEigensolver solver(mesh);
  return solver.compute(options);
}

}  // namespace nrg
