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
  double sum = 0;
  int interior = 0;
  for (int v = 0; v < mesh.numVertices(); ++v) {
    if (mesh.isBoundaryVertex(v)) continue;
    Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
    int k = 0;
    mesh.forEachOutgoing(v, [&](int he) {
      c += V.row(mesh.head(he));
      ++k;
    });
    const double d = (c / k - V.row(v)).dot(N.row(v));
    sum += d * d;
    ++interior;
  }
  return interior > 0 ? std::sqrt(sum / interior) / h : 0.0;
}

TaubinSmoothingResult computeTaubinSmoothing(const Mesh& mesh, const TaubinSmoothingOptions& o) {
  if (o.iterations < 0) throw InvalidInputError("the smoothing iterations must be 0 or more");
  if (!(o.lambda > 0 && o.lambda < 1)) throw InvalidInputError("the smoothing step lambda must be in (0, 1)");
  if (!(o.targetRoughness >= 0)) throw InvalidInputError("the target roughness must be 0 (none) or positive");
  if (!(o.passBand > 0 && o.passBand < 1))
    throw InvalidInputError("the smoothing pass band must be in (0, 1)");
  const double mu = 1.0 / (o.passBand - 1.0 / o.lambda);
  const int n = mesh.numVertices();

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
    if (mesh.isBoundaryVertex(v)) {
      // The boundary halfedge leaving v and the one arriving at it; Cotan weighs them by their
      // inverse lengths, which is exact on a straight, unevenly spaced boundary.
      const int out = mesh.vertexHalfedge(v), in = mesh.prev(out);
      for (const int u : {mesh.head(out), mesh.tail(in)}) {
        ring.push_back(u);
        const double len = (X.row(u) - X.row(v)).norm();
        weight.push_back(o.weights == SmoothingWeights::Cotan && len > 0 ? 1.0 / len : 1.0);
      }
    } else {
      mesh.forEachOutgoing(v, [&](int h) {
        ring.push_back(mesh.head(h));
        weight.push_back(o.weights == SmoothingWeights::Cotan
                             ? std::max(0.0, cotOpposite(h) + cotOpposite(mesh.twin(h)))
                             : 1.0);
      });
    }
    double sum = 0;
    for (auto k = first; k < weight.size(); ++k) sum += weight[k];
    // A vertex whose weights all vanish (degenerate triangles) falls back to the plain average.
    for (auto k = first; k < weight.size(); ++k) weight[k] = sum > 0 ? weight[k] / sum : 1.0 / static_cast<double>(weight.size() - first);
    start[static_cast<std::size_t>(v) + 1] = static_cast<int>(ring.size());
  }

  TaubinSmoothingResult out;
  out.V = mesh.V();
  Positions delta(n, 3);
  auto step = [&](double w) {
    for (int v = 0; v < n; ++v) {
      const int b = start[static_cast<std::size_t>(v)], e = start[static_cast<std::size_t>(v) + 1];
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
