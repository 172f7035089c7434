// Transform synchronization of Huang, Guibas & Mitra 2014, eq. 15, solved by Gauss–Newton on the
// similarity group as in Krishnan, Lee, Moore & Venkatasubramanian, "Global registration of
// multiple 3D point sets via optimization-on-a-manifold" (SGP 2005).
#include "nrg/texel/transform_sync.h"

#include "nrg/core/errors.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <cmath>
#include <queue>

namespace nrg {

namespace {

using Mat34 = Eigen::Matrix<double, 3, 4>;

// The top 3×4 block of T's matrix, translations divided by the length scale.
Mat34 block(const Similarity& T, double L) {
  Mat34 M;
  M.leftCols<3>() = T.s * T.R;
  M.col(3) = T.t / L;
  return M;
}

// d/dδ_k of the top block of (I + G(δ)) T at δ = 0, for the 7 generators: rotations about x, y, z
// (applied about the origin), translations along x, y, z, and the scale.
Mat34 generatorTimes(int k, const Similarity& T, double L) {
  Eigen::Matrix4d G = Eigen::Matrix4d::Zero();
  if (k < 3) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
    G(1, 2) = -e.x(), G(2, 1) = e.x();
    G(2, 0) = -e.y(), G(0, 2) = e.y();
    G(0, 1) = -e.z(), G(1, 0) = e.z();
  } else if (k < 6) {
    G(k - 3, 3) = L;  // a translation of L (one length unit of the residual)
  } else {
    G.topLeftCorner<3, 3>().setIdentity();
  }
  const Eigen::Matrix4d M = G * T.matrix();
  Mat34 out;
  out.leftCols<3>() = M.topLeftCorner<3, 3>();
  out.col(3) = M.topRightCorner<3, 1>() / L;
  return out;
}

double pairResidual2(const RelativeSimilarity& p, const std::vector<Similarity>& T, double L) {
  return p.weight *
         (block(T[static_cast<std::size_t>(p.j)], L) - block(p.T * T[static_cast<std::size_t>(p.i)], L)).squaredNorm();
}

}  // namespace

SimilaritySyncResult synchronizeSimilarities(int n, const std::vector<RelativeSimilarity>& pairs,
                                             const SimilaritySyncOptions& o) {
  if (n < 1) throw InvalidInputError("synchronization needs at least one node");
  if (!(o.lengthScale > 0)) throw InvalidInputError("synchronization: the length scale must be positive");
  std::vector<std::vector<std::pair<int, int>>> adj(static_cast<std::size_t>(n));  // (other node, pair)
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const RelativeSimilarity& p = pairs[k];
    if (p.i < 0 || p.i >= n || p.j < 0 || p.j >= n || p.i == p.j) {
      throw InvalidInputError("synchronization: pair " + std::to_string(k) + " has bad node ids");
    }
    if (!(p.weight >= 0)) throw InvalidInputError("synchronization: weights must be non-negative");
    adj[static_cast<std::size_t>(p.i)].emplace_back(p.j, static_cast<int>(k));
    adj[static_cast<std::size_t>(p.j)].emplace_back(p.i, static_cast<int>(k));
  }
  const double L = o.lengthScale;
  SimilaritySyncResult r;
  r.transforms.assign(static_cast<std::size_t>(n), Similarity{});
  r.reached.assign(static_cast<std::size_t>(n), 0);
  // Start: compose along a breadth-first tree from node 0.
  std::queue<int> queue;
  queue.push(0);
  r.reached[0] = 1;
  while (!queue.empty()) {
    const int a = queue.front();
    queue.pop();
    for (const auto& [b, k] : adj[static_cast<std::size_t>(a)]) {
      if (r.reached[static_cast<std::size_t>(b)]) continue;
      const RelativeSimilarity& p = pairs[static_cast<std::size_t>(k)];
      r.transforms[static_cast<std::size_t>(b)] = p.i == a ? p.T * r.transforms[static_cast<std::size_t>(a)]
                                                           : p.T.inverse() * r.transforms[static_cast<std::size_t>(a)];
      r.reached[static_cast<std::size_t>(b)] = 1;
      queue.push(b);
    }
  }
  // Unknowns: 7 per reached node other than 0.
  std::vector<int> column(static_cast<std::size_t>(n), -1);
  int unknowns = 0;
  for (int v = 1; v < n; ++v) {
    if (r.reached[static_cast<std::size_t>(v)]) column[static_cast<std::size_t>(v)] = 7 * unknowns++;
  }
  std::vector<const RelativeSimilarity*> used;
  for (const RelativeSimilarity& p : pairs) {
    if (r.reached[static_cast<std::size_t>(p.i)]) used.push_back(&p);  // both ends are, then
  }
  auto objective = [&] {
    double sum = 0;
    for (const RelativeSimilarity* p : used) sum += pairResidual2(*p, r.transforms, L);
    return sum;
  };
  if (unknowns > 0) {
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
    for (int it = 0; it < o.maxIterations; ++it) {
      r.iterations = it + 1;
      std::vector<Eigen::Triplet<double>> H;
      Eigen::VectorXd g = Eigen::VectorXd::Zero(7 * unknowns);
      for (const RelativeSimilarity* p : used) {
        const Similarity& Ti = r.transforms[static_cast<std::size_t>(p->i)];
        const Similarity& Tj = r.transforms[static_cast<std::size_t>(p->j)];
        const Mat34 e = block(Tj, L) - block(p->T * Ti, L);
        // Jacobian columns: +G_k T_j for δ_j, −T̄ G_k T_i for δ_i.
        Eigen::Matrix<double, 12, 14> J = Eigen::Matrix<double, 12, 14>::Zero();
        for (int k = 0; k < 7; ++k) {
          const Mat34 dj = generatorTimes(k, Tj, L);
          Mat34 di;
          {
            const Mat34 gi = generatorTimes(k, Ti, L);
            // T̄ (G_k T_i): the linear part multiplies both blocks; the translation of T̄ adds nothing
            // (the generator's last row is zero).
            di.leftCols<3>() = p->T.s * p->T.R * gi.leftCols<3>();
            di.col(3) = p->T.s * p->T.R * gi.col(3);
          }
          J.col(k) = Eigen::Map<const Eigen::Matrix<double, 12, 1>>(di.data()) * -1.0;
          J.col(7 + k) = Eigen::Map<const Eigen::Matrix<double, 12, 1>>(dj.data());
        }
        const Eigen::Map<const Eigen::Matrix<double, 12, 1>> res(e.data());
        const int ci = column[static_cast<std::size_t>(p->i)], cj = column[static_cast<std::size_t>(p->j)];
        const int cols[2] = {ci, cj};
        for (int a = 0; a < 2; ++a) {
          if (cols[a] < 0) continue;
          g.segment<7>(cols[a]) -= p->weight * J.middleCols<7>(7 * a).transpose() * res;
          for (int b2 = 0; b2 < 2; ++b2) {
            if (cols[b2] < 0) continue;
            const Eigen::Matrix<double, 7, 7> blockH =
                p->weight * J.middleCols<7>(7 * a).transpose() * J.middleCols<7>(7 * b2);
            for (int x = 0; x < 7; ++x) {
              for (int y = 0; y < 7; ++y) H.emplace_back(cols[a] + x, cols[b2] + y, blockH(x, y));
            }
          }
        }
      }
      Eigen::SparseMatrix<double> A(7 * unknowns, 7 * unknowns);
      A.setFromTriplets(H.begin(), H.end());
      for (int d = 0; d < A.rows(); ++d) A.coeffRef(d, d) += 1e-12;  // nodes tied by one pair only
      solver.compute(A);
      if (solver.info() != Eigen::Success) throw SolverError("synchronization: the normal equations are singular");
      const Eigen::VectorXd delta = solver.solve(g);
      if (!delta.allFinite()) throw SolverError("synchronization: the Gauss-Newton step is not finite");
      for (int v = 1; v < n; ++v) {
        const int c = column[static_cast<std::size_t>(v)];
        if (c < 0) continue;
        const Eigen::Matrix<double, 7, 1> d = delta.segment<7>(c);
        r.transforms[static_cast<std::size_t>(v)] = Similarity::fromIncrement(d.head<3>(), d[6], d.segment<3>(3) * L) *
                                                    r.transforms[static_cast<std::size_t>(v)];
      }
      if (delta.norm() < o.tolerance) {
        r.converged = true;
        break;
      }
    }
  } else {
    r.converged = true;
  }
  r.residual = used.empty() ? 0.0 : std::sqrt(objective() / static_cast<double>(used.size()));
  return r;
}

}  // namespace nrg
