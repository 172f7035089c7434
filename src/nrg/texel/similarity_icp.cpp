// Trimmed point-to-plane ICP for similarity transforms: Chen & Medioni, "Object modelling by
// registration of multiple range images" (1992), with the linearized scale term and the trimmed
// least squares of Chetverikov et al., "The trimmed iterative closest point algorithm" (2002).
#include "nrg/texel/similarity_icp.h"

#include "nrg/core/errors.h"
#include "nrg/mesh/point_kd_tree.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace nrg {

SimilarityIcpResult alignSimilarity(const Positions& source, const Positions& sourceNormals, const Positions& target,
                                    const Positions& targetNormals, const Similarity& initial,
                                    const SimilarityIcpOptions& o) {
  if (source.rows() == 0 || target.rows() == 0) throw InvalidInputError("ICP needs non-empty point sets");
  if (sourceNormals.rows() != source.rows() || targetNormals.rows() != target.rows()) {
    throw InvalidInputError("ICP needs one normal per point");
  }
  if (!(o.trimFraction > 0 && o.trimFraction <= 1) || o.maxIterations < 1 || !(o.tolerance > 0) ||
      !(o.maxStepRotation > 0) || !(o.maxStepLogScale > 0) || !(o.maxScaleChange > 1) || o.stallIterations < 1) {
    throw InvalidInputError(
        "ICP options: need a trim fraction in (0, 1], at least one iteration, a positive tolerance");
  }
  const detail::PositionCloud cloud{target};
  detail::PositionTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  const double cosMax = std::cos(o.maxNormalAngle);
  const int unknowns = o.scale ? 7 : 6;

  SimilarityIcpResult r;
  r.transform = initial;
  struct Pair {
    Eigen::Vector3d p, q, n;
    double d2;
  };
  std::vector<Pair> pairs;
  pairs.reserve(static_cast<std::size_t>(source.rows()));
  SimilarityIcpResult best;  // the iterate with the lowest residual so far
  int stalled = 0;
  for (int it = 0; it < o.maxIterations; ++it) {
    r.iterations = it + 1;
    pairs.clear();
    for (Eigen::Index i = 0; i < source.rows(); ++i) {
      const Eigen::Vector3d p = r.transform.apply(source.row(i).transpose());
      const Eigen::Vector3d np = r.transform.rotate(sourceNormals.row(i).transpose());
      std::size_t id = 0;
      double d2 = 0;
      const double q[3] = {p.x(), p.y(), p.z()};
      if (tree.knnSearch(q, 1, &id, &d2) == 0) continue;
      const Eigen::Vector3d n = targetNormals.row(static_cast<Eigen::Index>(id)).transpose();
      if (np.dot(n) < cosMax) continue;
      pairs.push_back({p, target.row(static_cast<Eigen::Index>(id)).transpose(), n, d2});
    }
    const auto keep = static_cast<std::size_t>(std::ceil(o.trimFraction * static_cast<double>(pairs.size())));
    if (keep < static_cast<std::size_t>(2 * unknowns)) {
      throw SolverError("ICP: only " + std::to_string(pairs.size()) +
                        " correspondences with agreeing normals; the shapes do not overlap enough");
    }
    std::nth_element(pairs.begin(), pairs.begin() + static_cast<std::ptrdiff_t>(keep - 1), pairs.end(),
                     [](const Pair& a, const Pair& b) { return a.d2 < b.d2; });
    pairs.resize(keep);
    // Linearized step about the centroid c of the kept source points:
    // x ↦ c + (1 + σ)(I + [ω]×)(x − c) + τ, residual (x − q)·n.
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const Pair& pr : pairs) c += pr.p;
    c /= static_cast<double>(pairs.size());
    double radius2 = 0;
    for (const Pair& pr : pairs) radius2 += (pr.p - c).squaredNorm();
    const double radius = std::sqrt(radius2 / static_cast<double>(pairs.size()));
    Eigen::Matrix<double, 7, 7> A = Eigen::Matrix<double, 7, 7>::Zero();
    Eigen::Matrix<double, 7, 1> b = Eigen::Matrix<double, 7, 1>::Zero();
    double sum2 = 0;
    for (const Pair& pr : pairs) {
      const Eigen::Vector3d d = pr.p - c;
      const double res = (pr.p - pr.q).dot(pr.n);
      sum2 += res * res;
      Eigen::Matrix<double, 7, 1> J;
      // Columns scaled by the radius so that all unknowns are dimensionless.
      J.head<3>() = d.cross(pr.n);
      J.segment<3>(3) = pr.n * radius;
      J[6] = d.dot(pr.n);
      A.noalias() += J * J.transpose();
      b.noalias() -= J * res;
    }
    r.residual = std::sqrt(sum2 / static_cast<double>(pairs.size()));
    r.pairs = static_cast<int>(pairs.size());
    if (it == 0 || r.residual < (1 - 1e-4) * best.residual) {
      best = r;
      stalled = 0;
    } else if (++stalled >= o.stallIterations) {
      const int iterations = r.iterations;
      r = best;
      r.iterations = iterations;
      r.converged = true;
      return r;
    }
    if (!o.scale) {
      A.row(6).setZero();
      A.col(6).setZero();
      b[6] = 0;
      A(6, 6) = 1;
    }
    A.diagonal().array() += 1e-12 * A.diagonal().maxCoeff();
    Eigen::Matrix<double, 7, 1> x = A.ldlt().solve(b);
    if (!x.allFinite()) throw SolverError("ICP: the linearized step is singular");
    const double angle = x.head<3>().norm();
    if (angle > o.maxStepRotation) x.head<3>() *= o.maxStepRotation / angle;
    x[6] = std::clamp(x[6], -o.maxStepLogScale, o.maxStepLogScale);
    const Similarity step = Similarity::fromIncrement(x.head<3>(), o.scale ? x[6] : 0.0, x.segment<3>(3) * radius, c);
    r.transform = step * r.transform;
    const double drift = r.transform.s / initial.s;
    if (drift > o.maxScaleChange || drift < 1 / o.maxScaleChange) {
      throw SolverError("ICP: the scale drifted by a factor " + std::to_string(drift) +
                        " from the start (the source collapses or blows up; start closer or fix the scale)");
    }
    if (x.norm() < o.tolerance) {
      r.converged = true;
      return r;
    }
  }
  const int iterations = r.iterations;  // out of iterations: the best iterate
  r = best;
  r.iterations = iterations;
  r.converged = false;
  return r;
}

}  // namespace nrg
