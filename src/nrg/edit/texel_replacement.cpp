// Base-texel replacement (Huang, Guibas & Mitra 2014, Sec. 5) by Laplacian surface editing
// (Sorkine, Cohen-Or, Lipman, Alexa, Rössl & Seidel, SGP 2004), with the detail change carried in
// the strong form M⁻¹ L x of the cotangent Laplacian (Meyer, Desbrun, Schröder & Barr 2003).
#include "nrg/edit/texel_replacement.h"

#include "nrg/core/errors.h"
#include "nrg/edit/laplacian_editing.h"
#include "nrg/mesh/closest_point.h"
#include "nrg/mesh/edge_graph_distance.h"
#include "nrg/mesh/geometry.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

namespace nrg {

namespace {

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// A base texel as a Mesh, with the failure named for the user.
Mesh baseMesh(const Positions& V, const Faces& F, const std::string& what) {
  try {
    return {V, F};
  } catch (const Error& e) {
    throw InvalidInputError(what + " is not a valid triangle mesh: " + e.what());
  }
}

// Ray (o + t d) against triangle (a, b, c): t, or NaN when it misses (Möller & Trumbore 1997).
double rayTriangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                   const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a, p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-300) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector3d s = o - a;
  const double u = s.dot(p) / det;
  if (u < -1e-12 || u > 1 + 1e-12) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) / det;
  if (v < -1e-12 || u + v > 1 + 1e-12) return std::numeric_limits<double>::quiet_NaN();
  return e2.dot(q) / det;
}

}  // namespace

Positions resampleBaseTexel(const Positions& oldBaseV, const Faces& baseF, const Positions& newV, const Faces& newF) {
  (void)baseMesh(oldBaseV, baseF, "the base texel");  // validates both
  (void)baseMesh(newV, newF, "the new base texel");
  // The old base texel's least-squares plane normal, turned to agree with its vertex normals.
  const Eigen::RowVector3d mean = oldBaseV.colwise().mean();
  const Eigen::MatrixXd X = oldBaseV.rowwise() - mean;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(X.transpose() * X);
  Eigen::Vector3d n = eig.eigenvectors().col(0);
  Eigen::Vector3d areaNormal = Eigen::Vector3d::Zero();
  for (Eigen::Index f = 0; f < baseF.rows(); ++f) {
    const Eigen::Vector3d a = oldBaseV.row(baseF(f, 0)), b = oldBaseV.row(baseF(f, 1)), c = oldBaseV.row(baseF(f, 2));
    areaNormal += (b - a).cross(c - a);
  }
  if (n.dot(areaNormal) < 0) n = -n;
  const TriangleClosestPoints closest(newV, newF);
  Positions out(oldBaseV.rows(), 3);
  for (Eigen::Index v = 0; v < oldBaseV.rows(); ++v) {
    const Eigen::Vector3d o = oldBaseV.row(v).transpose();
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index f = 0; f < newF.rows(); ++f) {
      const double t = rayTriangle(o, n, newV.row(newF(f, 0)), newV.row(newF(f, 1)), newV.row(newF(f, 2)));
      if (std::isfinite(t) && std::abs(t) < std::abs(best)) best = t;
    }
    const Eigen::Vector3d p = std::isfinite(best) ? Eigen::Vector3d(o + best * n) : closest.query(o).point;
    out.row(v) = p.transpose();
  }
  return out;
}

TexelReplaceResult replaceBaseTexel(const Mesh& mesh, const TexelResult& texels, const Positions& oldBaseV,
                                    const Faces& baseF, const Positions& newBaseV, const TexelReplaceOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (newBaseV.rows() != oldBaseV.rows()) {
    throw InvalidInputError("texel replacement: the new base texel has " + std::to_string(newBaseV.rows()) +
                            " vertices, the old one " + std::to_string(oldBaseV.rows()) +
                            " (give it the old one's connectivity, e.g. with resampleBaseTexel)");
  }
  if (!newBaseV.allFinite()) throw InvalidInputError("texel replacement: the new base texel has non-finite positions");
  if (!(o.borderBlend >= 0 && o.borderBlend <= 1))
    throw InvalidInputError("texel replacement: borderBlend must be in [0, 1]");
  (void)baseMesh(oldBaseV, baseF, "the base texel");      // validates both
  (void)baseMesh(newBaseV, baseF, "the new base texel");  // validates it
  TexelReplaceResult out;
  out.correspondence = computeTexelCorrespondence(mesh, texels, oldBaseV, baseF, o.correspondence);
  out.timings.emplace_back("correspondence", out.correspondence.seconds);

  const auto t1 = std::chrono::steady_clock::now();
  // The displacement of each texel vertex: the base texel's change at its corresponding point,
  // mapped by T_i and then turned by the least rotation that takes the base texel's normal there
  // (mapped by T_i) onto the vertex's own normal, so that a bent instance keeps its own shape.
  const Positions change = newBaseV - oldBaseV;
  const Positions baseN = areaWeightedNormals(oldBaseV, baseF);
  const Positions meshN = areaWeightedNormals(mesh.V(), mesh.F());
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(mesh.numVertices(), 3);
  LaplacianEditOptions e;
  e.laplacian = o.laplacian;
  for (std::size_t i = 0; i < texels.texels.size(); ++i) {
    const TexelCorrespondence& c = out.correspondence.texels[i];
    const Similarity& T = texels.texels[i].transform;
    if (c.matched > 0) ++out.editedTexels;
    out.matchedVertices += c.matched;
    for (std::size_t k = 0; k < c.vertices.size(); ++k) {
      const int v = c.vertices[k];
      e.freeVertices.push_back(v);
      const int f = c.baseFace[k];
      if (f < 0) continue;
      Eigen::Vector3d d = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero();
      for (int j = 0; j < 3; ++j) {
        d += c.barycentric[k][j] * change.row(baseF(f, j)).transpose();
        n += c.barycentric[k][j] * baseN.row(baseF(f, j)).transpose();
      }
      const Eigen::Vector3d from = T.rotate(n).normalized(), to = meshN.row(v).transpose();
      const Eigen::Matrix3d turn = from.allFinite() && to.squaredNorm() > 0
                                       ? Eigen::Quaterniond::FromTwoVectors(from, to).toRotationMatrix()
                                       : Eigen::Matrix3d::Identity();
      D.row(v) = (T.s * (turn * T.rotate(d))).transpose();
    }
  }
  // Fade D towards the texel borders: distances along edges from the fixed vertices (Dijkstra).
  if (o.borderBlend > 0) {
    std::vector<char> isFree(static_cast<std::size_t>(mesh.numVertices()), 0);
    for (const int v : e.freeVertices) isFree[static_cast<std::size_t>(v)] = 1;
    std::vector<char> isFixed(isFree.size());
    for (std::size_t v = 0; v < isFree.size(); ++v) isFixed[v] = isFree[v] ? 0 : 1;
    const std::vector<double> depth = edgeGraphDistances(mesh, isFixed, isFree);
    for (const TexelCorrespondence& c : out.correspondence.texels) {
      double deepest = 0;
      for (const int v : c.vertices) deepest = std::max(deepest, depth[static_cast<std::size_t>(v)]);
      if (!(deepest > 0)) continue;
      for (const int v : c.vertices) {
        const double x = std::clamp(depth[static_cast<std::size_t>(v)] / (o.borderBlend * deepest), 0.0, 1.0);
        D.row(v) *= x * x * (3 - 2 * x);
      }
    }
  }
  // The transferred Laplacian coordinates L (x + D), solved for with the texel borders fixed.
  const Eigen::MatrixXd target = cotanLaplacian(mesh, o.laplacian) * (Eigen::MatrixXd(mesh.V()) + D);
  e.targetCoordinates.resize(static_cast<Eigen::Index>(e.freeVertices.size()), 3);
  for (std::size_t k = 0; k < e.freeVertices.size(); ++k)
    e.targetCoordinates.row(static_cast<Eigen::Index>(k)) = target.row(e.freeVertices[k]);
  out.freeVertices = static_cast<int>(e.freeVertices.size());
  if (e.freeVertices.empty()) {
    throw InvalidInputError("texel replacement: the texels have no interior vertex to edit");
  }
  const LaplacianEditResult r = computeLaplacianEdit(mesh, e);
  out.V = r.V;
  out.residual = r.residual;
  out.maxDisplacement = (out.V - mesh.V()).rowwise().norm().maxCoeff();
  out.timings.emplace_back("laplacian_edit", since(t1));
  out.timings.emplace_back("total", since(t0));
  return out;
}

}  // namespace nrg
