// Transform synchronization of Huang, Guibas & Mitra 2014, eq. 15, solved by Levenberg–Marquardt
// on the similarity group as in Krishnan, Lee, Moore & Venkatasubramanian, "Global registration of
// multiple 3D point sets via optimization-on-a-manifold" (SGP 2005), with a Cauchy loss, and
// started from the spanning tree of the most cycle-consistent pairs (Zach, Klopschitz & Pollefeys,
// "Disambiguating visual relations using loop constraints", CVPR 2010).
#include "nrg/texel/transform_sync.h"

#include "nrg/core/errors.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <queue>

namespace nrg {

namespace {

using Residual = Eigen::Matrix<double, 13, 1>;

// Where a node is, and its surface normal (zero when unknown).
struct Frame {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
};

// How far a similarity C that should be the identity is from it, at a node's frame: s R_swing − I
// (9 entries), the displacement of the node's point over the length scale (3), and the turn about
// the node's normal, √spinWeight · 2√2 sin(φ/2) (1; the Frobenius norm of R(φ) − I is 2√2 |sin(φ/2)|).
// R = R_swing R_twist is the swing–twist split of C's rotation about the normal; without a normal
// the twist is the identity and this is the top 3×4 block of C − I at the node.
Residual discrepancy(const Similarity& C, const Frame& f, double L, double spinWeight) {
  Eigen::Matrix3d swing = C.R;
  double twist = 0;
  if (f.n.squaredNorm() > 0) {
    const Eigen::Quaterniond q(C.R);
    const double along = q.vec().dot(f.n);
    const double norm = std::hypot(q.w(), along);
    if (norm > 1e-9) {  // else a half turn about an axis across the normal: no twist to split off
      Eigen::Quaterniond tw(q.w() / norm, along * f.n.x() / norm, along * f.n.y() / norm, along * f.n.z() / norm);
      if (tw.w() < 0) tw.coeffs() *= -1;
      swing = (q * tw.conjugate()).toRotationMatrix();
      twist = 2 * std::numbers::sqrt2 * tw.vec().dot(f.n);
    }
  }
  Residual r;
  Eigen::Map<Eigen::Matrix3d>(r.data()) = C.s * swing - Eigen::Matrix3d::Identity();
  r.segment<3>(9) = (C.apply(f.x) - f.x) / L;
  r[12] = std::sqrt(spinWeight) * twist;
  return r;
}

// The relative residual of a pair, C = T̄ T_i T_j⁻¹ against the identity at node j (eq. 15's
// T_j − T̄ T_i times T_j⁻¹): it depends on the ratio of the scales only, so that shrinking
// transforms cannot lower it.
Residual pairResidual(const RelativeSimilarity& p, const Similarity& Ti, const Similarity& Tj, const Frame& fj,
                      double L, double spinWeight) {
  return discrepancy(p.T * Ti * Tj.inverse(), fj, L, spinWeight);
}

// The increment of a node's transform: turn by ω and scale by e^σ about the node's point x, then
// move by τ L.
Similarity increment(const Eigen::Matrix<double, 7, 1>& d, const Eigen::Vector3d& x, double L) {
  return Similarity::fromIncrement(d.head<3>(), d[6], d.segment<3>(3) * L, x);
}

// The Cauchy loss ρ(r²) = c² log(1 + r²/c²) and its derivative ρ'(r²) = 1 / (1 + r²/c²), the IRLS
// weight; plain least squares for c = 0.
double loss(double r2, double c) {
  return c > 0 ? c * c * std::log1p(r2 / (c * c)) : r2;
}
double lossWeight(double r2, double c) {
  return c > 0 ? 1 / (1 + r2 / (c * c)) : 1.0;
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(static_cast<std::size_t>(n)) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
      x = parent[static_cast<std::size_t>(x)];
    }
    return x;
  }
  bool unite(int a, int b) {
    a = find(a), b = find(b);
    if (a == b) return false;
    parent[static_cast<std::size_t>(a)] = b;
    return true;
  }
};

// For every pair, the smallest discrepancy from the identity over the 3- and 4-cycles through it
// (composed from node i back to i, measured at node i); +inf for a pair on no cycle.
std::vector<double> cycleInconsistency(int n, const std::vector<RelativeSimilarity>& pairs,
                                       const std::vector<Frame>& frames, double L, double spinWeight) {
  // Directed relative transforms: node → (other node, transform from node onto other).
  std::vector<std::vector<std::pair<int, Similarity>>> out(static_cast<std::size_t>(n));
  for (const RelativeSimilarity& p : pairs) {
    if (!(p.weight > 0)) continue;
    out[static_cast<std::size_t>(p.i)].emplace_back(p.j, p.T);
    out[static_cast<std::size_t>(p.j)].emplace_back(p.i, p.T.inverse());
  }
  std::vector<double> cost(pairs.size(), std::numeric_limits<double>::infinity());
  for (std::size_t e = 0; e < pairs.size(); ++e) {
    const RelativeSimilarity& p = pairs[e];
    if (!(p.weight > 0)) continue;
    const Frame& fi = frames[static_cast<std::size_t>(p.i)];
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [k, Tjk] : out[static_cast<std::size_t>(p.j)]) {
      if (k == p.i) continue;
      const Similarity ik = Tjk * p.T;  // i → j → k
      for (const auto& [l, Tkl] : out[static_cast<std::size_t>(k)]) {
        if (l == p.j) continue;
        if (l == p.i) {  // the 3-cycle i → j → k → i
          best = std::min(best, discrepancy(Tkl * ik, fi, L, spinWeight).norm());
          continue;
        }
        const Similarity il = Tkl * ik;
        for (const auto& [m, Tlm] : out[static_cast<std::size_t>(l)]) {
          if (m == p.i) best = std::min(best, discrepancy(Tlm * il, fi, L, spinWeight).norm());  // i → j → k → l → i
        }
      }
    }
    cost[e] = best;
  }
  return cost;
}

}  // namespace

SimilaritySyncResult synchronizeSimilarities(int n, const std::vector<RelativeSimilarity>& pairs,
                                             const SimilaritySyncOptions& o) {
  if (n < 1) throw InvalidInputError("synchronization needs at least one node");
  if (!(o.lengthScale > 0) || !std::isfinite(o.lengthScale))
    throw InvalidInputError("synchronization: the length scale must be positive");
  if (!(o.robustScale >= 0) || !std::isfinite(o.robustScale) || !(o.spinWeight >= 0) || !(o.spinWeight <= 1) ||
      o.maxIterations < 0 || !(o.tolerance >= 0)) {
    throw InvalidInputError(
        "synchronization options: need a non-negative robust scale and tolerance, and a spin weight in [0, 1]");
  }
  if (!o.positions.empty() && o.positions.size() != static_cast<std::size_t>(n))
    throw InvalidInputError("synchronization: need one position per node, or none");
  if (!o.normals.empty() && o.normals.size() != static_cast<std::size_t>(n))
    throw InvalidInputError("synchronization: need one normal per node, or none");
  std::vector<Frame> frames(static_cast<std::size_t>(n));
  for (std::size_t v = 0; v < frames.size(); ++v) {
    if (!o.positions.empty()) frames[v].x = o.positions[v];
    if (!o.normals.empty()) {
      const double len = o.normals[v].norm();
      if (!(len > 0) || !std::isfinite(len)) throw InvalidInputError("synchronization: normals must be non-zero");
      frames[v].n = o.normals[v] / len;
    }
    if (!frames[v].x.allFinite()) throw InvalidInputError("synchronization: node positions must be finite");
  }
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const RelativeSimilarity& p = pairs[k];
    if (p.i < 0 || p.i >= n || p.j < 0 || p.j >= n || p.i == p.j) {
      throw InvalidInputError("synchronization: pair " + std::to_string(k) + " has bad node ids");
    }
    if (!(p.weight >= 0) || !std::isfinite(p.weight))
      throw InvalidInputError("synchronization: weights must be finite and non-negative");
    if (!p.T.R.allFinite() || !p.T.t.allFinite() || !(p.T.s > 0) || !std::isfinite(p.T.s)) {
      throw InvalidInputError("synchronization: pair " + std::to_string(k) +
                              " has a non-finite transform or a scale that is not positive");
    }
  }
  const double L = o.lengthScale, c = o.robustScale, w = o.normals.empty() ? 1.0 : o.spinWeight;
  SimilaritySyncResult r;
  r.transforms.assign(static_cast<std::size_t>(n), Similarity{});
  r.reached.assign(static_cast<std::size_t>(n), 0);

  // Start: compose along the spanning tree of the most cycle-consistent pairs (Kruskal), from node 0.
  {
    const std::vector<double> cost = cycleInconsistency(n, pairs, frames, L, w);
    std::vector<std::size_t> order(pairs.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cost[a] < cost[b]; });
    UnionFind sets(n);
    std::vector<std::vector<std::pair<int, std::size_t>>> tree(static_cast<std::size_t>(n));
    for (const std::size_t e : order) {
      const RelativeSimilarity& p = pairs[e];
      if (!(p.weight > 0) || !sets.unite(p.i, p.j)) continue;
      tree[static_cast<std::size_t>(p.i)].emplace_back(p.j, e);
      tree[static_cast<std::size_t>(p.j)].emplace_back(p.i, e);
    }
    std::queue<int> queue;
    queue.push(0);
    r.reached[0] = 1;
    while (!queue.empty()) {
      const int a = queue.front();
      queue.pop();
      for (const auto& [b, e] : tree[static_cast<std::size_t>(a)]) {
        if (r.reached[static_cast<std::size_t>(b)]) continue;
        const RelativeSimilarity& p = pairs[e];
        r.transforms[static_cast<std::size_t>(b)] = p.i == a
                                                        ? p.T * r.transforms[static_cast<std::size_t>(a)]
                                                        : p.T.inverse() * r.transforms[static_cast<std::size_t>(a)];
        r.reached[static_cast<std::size_t>(b)] = 1;
        queue.push(b);
      }
    }
  }
  // Unknowns: 7 per reached node other than 0.
  std::vector<int> column(static_cast<std::size_t>(n), -1);
  int unknowns = 0;
  for (int v = 1; v < n; ++v) {
    if (r.reached[static_cast<std::size_t>(v)]) column[static_cast<std::size_t>(v)] = 7 * unknowns++;
  }
  std::vector<std::size_t> used;  // pairs between reached nodes with a positive weight
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (r.reached[static_cast<std::size_t>(pairs[k].i)] && pairs[k].weight > 0) used.push_back(k);
  }
  auto residualOf = [&](std::size_t k, const std::vector<Similarity>& T) {
    const RelativeSimilarity& p = pairs[k];
    return pairResidual(p, T[static_cast<std::size_t>(p.i)], T[static_cast<std::size_t>(p.j)],
                        frames[static_cast<std::size_t>(p.j)], L, w);
  };
  auto objective = [&](const std::vector<Similarity>& T) {
    double sum = 0;
    for (const std::size_t k : used) sum += pairs[k].weight * loss(residualOf(k, T).squaredNorm(), c);
    return sum;
  };
  double F = objective(r.transforms);
  if (unknowns > 0 && !used.empty()) {
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
    double lambda = 1e-6;
    constexpr double h = 1e-7;  // forward-difference step of the Jacobian (the increments are O(1))
    for (int it = 0; it < o.maxIterations; ++it) {
      r.iterations = it + 1;
      std::vector<Eigen::Triplet<double>> H;
      Eigen::VectorXd g = Eigen::VectorXd::Zero(7 * unknowns);
      for (const std::size_t k : used) {
        const RelativeSimilarity& p = pairs[k];
        const Similarity& Ti = r.transforms[static_cast<std::size_t>(p.i)];
        const Similarity& Tj = r.transforms[static_cast<std::size_t>(p.j)];
        const Frame& fj = frames[static_cast<std::size_t>(p.j)];
        const Residual e = pairResidual(p, Ti, Tj, fj, L, w);
        const double weight = p.weight * lossWeight(e.squaredNorm(), c);
        // Jacobian by forward differences in the increments of T_i and T_j about their points.
        Eigen::Matrix<double, 13, 14> J;
        for (int q = 0; q < 7; ++q) {
          Eigen::Matrix<double, 7, 1> d = Eigen::Matrix<double, 7, 1>::Zero();
          d[q] = h;
          const Similarity Ti2 = increment(d, frames[static_cast<std::size_t>(p.i)].x, L) * Ti;
          const Similarity Tj2 = increment(d, fj.x, L) * Tj;
          J.col(q) = (pairResidual(p, Ti2, Tj, fj, L, w) - e) / h;
          J.col(7 + q) = (pairResidual(p, Ti, Tj2, fj, L, w) - e) / h;
        }
        const int cols[2] = {column[static_cast<std::size_t>(p.i)], column[static_cast<std::size_t>(p.j)]};
        for (int a = 0; a < 2; ++a) {
          if (cols[a] < 0) continue;
          g.segment<7>(cols[a]) -= weight * J.middleCols<7>(7 * a).transpose() * e;
          for (int b = 0; b < 2; ++b) {
            if (cols[b] < 0) continue;
            const Eigen::Matrix<double, 7, 7> Hab =
                weight * J.middleCols<7>(7 * a).transpose() * J.middleCols<7>(7 * b);
            for (int x = 0; x < 7; ++x) {
              for (int y = 0; y < 7; ++y) H.emplace_back(cols[a] + x, cols[b] + y, Hab(x, y));
            }
          }
        }
      }
      Eigen::SparseMatrix<double> A0(7 * unknowns, 7 * unknowns);
      A0.setFromTriplets(H.begin(), H.end());
      const Eigen::VectorXd diag = A0.diagonal();
      const double ridge = 1e-12 * std::max(1.0, diag.maxCoeff());
      // Levenberg–Marquardt: raise the damping until the step lowers the objective.
      bool accepted = false;
      for (int attempt = 0; attempt < 30 && !accepted; ++attempt) {
        Eigen::SparseMatrix<double> A = A0;
        for (int d = 0; d < A.rows(); ++d) A.coeffRef(d, d) += lambda * diag[d] + ridge;
        solver.compute(A);
        if (solver.info() != Eigen::Success) {
          lambda *= 10;
          continue;
        }
        const Eigen::VectorXd delta = solver.solve(g);
        if (!delta.allFinite()) {
          lambda *= 10;
          continue;
        }
        std::vector<Similarity> next = r.transforms;
        for (int v = 1; v < n; ++v) {
          const int col = column[static_cast<std::size_t>(v)];
          if (col < 0) continue;
          next[static_cast<std::size_t>(v)] =
              increment(delta.segment<7>(col), frames[static_cast<std::size_t>(v)].x, L) *
              next[static_cast<std::size_t>(v)];
        }
        const double Fnext = objective(next);
        const bool tiny = delta.norm() < o.tolerance;
        if (Fnext <= F) {
          accepted = true;
          const double drop = F - Fnext;
          r.transforms = std::move(next);
          F = Fnext;
          lambda = std::max(lambda * 0.3, 1e-12);
          if (drop <= o.tolerance * std::max(F, 1e-300) || tiny) r.converged = true;
        } else {
          if (tiny) break;
          lambda *= 10;
        }
      }
      if (!accepted) r.converged = true;  // no descent step exists at this precision: a minimum
      if (r.converged) break;
    }
  } else {
    r.converged = true;
  }
  r.pairResiduals.assign(pairs.size(), 0.0);
  r.outliers.assign(pairs.size(), 0);
  double sum2 = 0;
  int inliers = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (!r.reached[static_cast<std::size_t>(pairs[k].i)]) continue;
    const double res = residualOf(k, r.transforms).norm();
    r.pairResiduals[k] = res;
    if (c > 0 && res > 3 * c) {
      r.outliers[k] = 1;
      ++r.outlierPairs;
    } else if (pairs[k].weight > 0) {
      sum2 += res * res;
      ++inliers;
    }
  }
  r.residual = inliers > 0 ? std::sqrt(sum2 / inliers) : 0.0;
  return r;
}

}  // namespace nrg
