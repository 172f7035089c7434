// Taubin, "A signal processing approach to fair surface design", SIGGRAPH 1995: alternating
// shrinking (λ) and inflating (μ) Laplacian steps form a low-pass filter without shrinkage.
#include "nrg/mesh/taubin_smoothing.h"

#include "nrg/core/errors.h"
#include "nrg/mesh/geometry.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <vector>

namespace nrg {

double meshRoughness(const Mesh& mesh) {
  return meshRoughness(mesh, mesh.V());
}

double meshRoughness(const Mesh& mesh, const Positions& V) {
  if (V.rows() != mesh.numVertices()) throw InvalidInputError("roughness: one position per vertex is needed");
  const Positions N = areaWeightedNormals(V, mesh.F());
  double edges = 0;
  for (int e = 0; e < mesh.numEdges(); ++e) {
    const auto [a, b] = mesh.edgeVertices(e);
    edges += (V.row(a) - V.row(b)).norm();
  }
  if (mesh.numEdges() == 0 || !(edges > 0)) return 0.0;
  const double h = edges / mesh.numEdges();
  // d_v: the umbrella vector's normal component, a curvature estimate at interior vertices.
  const int n = mesh.numVertices();
  std::vector<double> d(static_cast<std::size_t>(n), 0.0);
  for (int v = 0; v < n; ++v) {
    if (mesh.isBoundaryVertex(v)) continue;
    Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
    int k = 0;
    mesh.forEachOutgoing(v, [&](int he) {
      c += V.row(mesh.head(he));
      ++k;
    });
    d[static_cast<std::size_t>(v)] = (c / k - V.row(v)).dot(N.row(v));
  }
  // Its deviation from the mean over the interior neighbours: smooth curvature, however strong,
  // varies little from a vertex to the next, white noise does.
  double sum = 0;
  int counted = 0;
  for (int v = 0; v < n; ++v) {
    if (mesh.isBoundaryVertex(v)) continue;
    double mean = 0;
    int k = 0;
    mesh.forEachOutgoing(v, [&](int he) {
      const int u = mesh.head(he);
      if (mesh.isBoundaryVertex(u)) return;
      mean += d[static_cast<std::size_t>(u)];
      ++k;
    });
    if (k == 0) continue;
    const double r = d[static_cast<std::size_t>(v)] - mean / k;
    sum += r * r;
    ++counted;
  }
  return counted > 0 ? std::sqrt(sum / counted) / h : 0.0;
}

TaubinSmoothingResult computeTaubinSmoothing(const Mesh& mesh, const TaubinSmoothingOptions& o) {
  if (o.iterations < 0) throw InvalidInputError("the smoothing iterations must be 0 or more");
  if (!(o.lambda > 0 && o.lambda < 1)) throw InvalidInputError("the smoothing step lambda must be in (0, 1)");
  if (!(o.targetRoughness >= 0)) throw InvalidInputError("the target roughness must be 0 (none) or positive");
  if (!(o.passBand > 0 && o.passBand < 1)) throw InvalidInputError("the smoothing pass band must be in (0, 1)");
  const double mu = 1.0 / (o.passBand - 1.0 / o.lambda);
  // A pair's gain (1 − λk)(1 − μk) is a concave parabola in the umbrella frequency k ∈ [0, 2],
  // so it stays ≥ −1 there when it does at k = 2; below −1 the highest frequencies would grow.
  if ((1 - 2 * o.lambda) * (1 - 2 * mu) < -1)
    throw InvalidInputError(
        "this smoothing step lambda and pass band make the filter unstable (the gain at the "
        "highest frequency is below -1); use a smaller lambda or pass band");
  const int n = mesh.numVertices();
  if (!o.fixed.empty() && o.fixed.size() != static_cast<std::size_t>(n))
    throw InvalidInputError("the smoothing's fixed-vertex mask needs one entry per vertex");

  // The neighbours each vertex averages, in compressed rows.
  std::vector<int> start(static_cast<std::size_t>(n) + 1, 0), ring;
  std::vector<double> weight;
  ring.reserve(static_cast<std::size_t>(mesh.numHalfedges()));
  weight.reserve(static_cast<std::size_t>(mesh.numHalfedges()));
  const Positions& X = mesh.V();
  // cot of the angle opposite halfedge h in its face (0 for a boundary halfedge).
  auto cotOpposite = [&](int h) {
    if (mesh.isBoundaryHalfedge(h)) return 0.0;
    const Eigen::Vector3d apex = X.row(mesh.tail(mesh.prev(h)));
    const Eigen::Vector3d a = X.row(mesh.tail(h)).transpose() - apex, b = X.row(mesh.head(h)).transpose() - apex;
    const double sine = a.cross(b).norm();
    return sine > 0 ? a.dot(b) / sine : 0.0;
  };
  for (int v = 0; v < n; ++v) {
    const auto first = weight.size();
    // Boundary vertices stay where they are: a loop of a few vertices, smoothed as a curve, has
    // only frequencies far above the pass band and would collapse (a one-face hole, to a point).
    if (!mesh.isBoundaryVertex(v) && (o.fixed.empty() || !o.fixed[static_cast<std::size_t>(v)])) {
      mesh.forEachOutgoing(v, [&](int h) {
        ring.push_back(mesh.head(h));
        weight.push_back(
            o.weights == SmoothingWeights::Cotan ? std::max(0.0, cotOpposite(h) + cotOpposite(mesh.twin(h))) : 1.0);
      });
    }
    double sum = 0;
    for (auto k = first; k < weight.size(); ++k) sum += weight[k];
    // A vertex whose weights all vanish (degenerate triangles) falls back to the plain average.
    for (auto k = first; k < weight.size(); ++k)
      weight[k] = sum > 0 ? weight[k] / sum : 1.0 / static_cast<double>(weight.size() - first);
    start[static_cast<std::size_t>(v) + 1] = static_cast<int>(ring.size());
  }

  TaubinSmoothingResult out;
  out.V = mesh.V();
  Positions delta(n, 3);
  auto step = [&](double w) {
    for (int v = 0; v < n; ++v) {
      const int b = start[static_cast<std::size_t>(v)], e = start[static_cast<std::size_t>(v) + 1];
      if (b == e) {  // a boundary or fixed vertex
        delta.row(v).setZero();
        continue;
      }
      Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
      for (int k = b; k < e; ++k)
        c += weight[static_cast<std::size_t>(k)] * out.V.row(ring[static_cast<std::size_t>(k)]);
      delta.row(v) = c - out.V.row(v);
    }
    out.V += w * delta;
  };
  if (o.targetRoughness > 0) out.roughnessBefore = out.roughness = meshRoughness(mesh);
  while (out.iterations < o.iterations && !(o.targetRoughness > 0 && out.roughness <= o.targetRoughness)) {
    step(o.lambda);
    step(mu);
    ++out.iterations;
    if (o.targetRoughness > 0) out.roughness = meshRoughness(mesh, out.V);
  }
  const Eigen::VectorXd moved = (out.V - mesh.V()).rowwise().norm();
  out.maxDisplacement = n > 0 ? moved.maxCoeff() : 0.0;
  out.meanDisplacement = n > 0 ? moved.mean() : 0.0;
  return out;
}

}  // namespace nrg
