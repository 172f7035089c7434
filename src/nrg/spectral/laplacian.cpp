// Cotangent Laplacian (Pinkall & Polthier 1993) with clamped cotangents, and mixed Voronoi
// vertex areas (Meyer, Desbrun, Schröder & Barr, "Discrete differential-geometry operators
// for triangulated 2-manifolds", 2003).
#include "nrg/spectral/laplacian.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <vector>

namespace nrg {

Eigen::SparseMatrix<double> cotanLaplacian(const Mesh& mesh, const LaplacianOptions& options) {
  const auto& V = mesh.V();
  const auto& F = mesh.F();
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(mesh.numFaces()) * 12);
  for (int f = 0; f < mesh.numFaces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      // The angle at corner k is opposite the edge (i, j).
      const int c = F(f, k), i = F(f, (k + 1) % 3), j = F(f, (k + 2) % 3);
      const Eigen::Vector3d a = V.row(i) - V.row(c), b = V.row(j) - V.row(c);
      const double s = a.cross(b).norm();
      double cot = s > 0 ? a.dot(b) / s : options.maxCotangent;
      cot = std::clamp(cot, -options.maxCotangent, options.maxCotangent);
      const double w = 0.5 * cot;
      t.emplace_back(i, j, -w);
      t.emplace_back(j, i, -w);
      t.emplace_back(i, i, w);
      t.emplace_back(j, j, w);
    }
  }
  Eigen::SparseMatrix<double> L(mesh.numVertices(), mesh.numVertices());
  L.setFromTriplets(t.begin(), t.end());
  return L;
}

Eigen::VectorXd vertexAreas(const Mesh& mesh) {
  const auto& V = mesh.V();
  const auto& F = mesh.F();
  Eigen::VectorXd A = Eigen::VectorXd::Zero(mesh.numVertices());
  for (int f = 0; f < mesh.numFaces(); ++f) {
    const Eigen::Vector3d p[3] = {V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2))};
    const double area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    if (!(area > 0)) continue;
    double cot[3];
    bool obtuse = false;
    int obtuseCorner = -1;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
      const double d = a.dot(b);
      cot[k] = d / (2 * area);
      if (d < 0) {
        obtuse = true;
        obtuseCorner = k;
      }
    }
    for (int k = 0; k < 3; ++k) {
      double share;
      if (obtuse) {
        share = k == obtuseCorner ? area / 2 : area / 4;
      } else {
        // Voronoi area: (|e_kj|² cot θ_i + |e_ki|² cot θ_j) / 8 over the two edges at k.
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        share = ((p[k] - p[i]).squaredNorm() * cot[j] + (p[k] - p[j]).squaredNorm() * cot[i]) / 8;
      }
      A[F(f, k)] += share;
    }
  }
  return A;
}

Eigen::SparseMatrix<double> massMatrix(const Mesh& mesh) {
  const Eigen::VectorXd a = vertexAreas(mesh);
  Eigen::SparseMatrix<double> M(mesh.numVertices(), mesh.numVertices());
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(a.size()));
  for (Eigen::Index v = 0; v < a.size(); ++v) t.emplace_back(v, v, a[v]);
  M.setFromTriplets(t.begin(), t.end());
  return M;
}

}  // namespace nrg
