// Dense texel-to-base correspondence for structure-preserving editing (Huang, Guibas & Mitra 2014,
// Sec. 5): similarity placement by T_i, then non-rigid ICP (Amberg, Romdhani & Vetter, "Optimal
// Step Nonrigid ICP Algorithms for Surface Registration", CVPR 2007: a closest-point term and a
// smoothness term whose weight is lowered step by step; here on per-vertex translations), then
// closest points.
#include "nrg/edit/texel_correspondence.h"

#include "nrg/core/errors.h"
#include "nrg/core/parallel_for.h"
#include "nrg/mesh/closest_point.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

namespace nrg {

namespace {

// The uniform graph Laplacian (degree − adjacency) of a face set's edges.
Eigen::SparseMatrix<double> graphLaplacian(Eigen::Index nv, const Faces& F) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(F.rows()) * 12);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      // Each interior edge is seen from both faces; the weight is 1/2 per side, 1 in all.
      t.emplace_back(a, b, -0.5);
      t.emplace_back(b, a, -0.5);
      t.emplace_back(a, a, 0.5);
      t.emplace_back(b, b, 0.5);
    }
  }
  Eigen::SparseMatrix<double> G(nv, nv);
  G.setFromTriplets(t.begin(), t.end());
  return G;
}

double rmsDistance(const Positions& X, const TriangleClosestPoints& surface) {
  double sum = 0;
  for (Eigen::Index b = 0; b < X.rows(); ++b) sum += std::pow(surface.query(X.row(b).transpose()).distance, 2);
  return X.rows() > 0 ? std::sqrt(sum / static_cast<double>(X.rows())) : 0.0;
}

}  // namespace

TexelCorrespondenceResult computeTexelCorrespondence(const Mesh& mesh, const TexelResult& texels,
                                                     const Positions& baseV, const Faces& baseF,
                                                     const TexelCorrespondenceOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (baseF.rows() == 0 || baseV.rows() == 0) throw InvalidInputError("texel correspondence: the base texel is empty");
  if (baseF.minCoeff() < 0 || baseF.maxCoeff() >= baseV.rows())
    throw InvalidInputError("texel correspondence: a base texel face refers to a vertex it does not have");
  if (!baseV.allFinite()) throw InvalidInputError("texel correspondence: the base texel has non-finite positions");
  if (o.iterations < 1 || !(o.stiffness > 0) || !(o.finalStiffness > 0) || !(o.maxDistance > 0)) {
    throw InvalidInputError(
        "texel correspondence: iterations must be ≥ 1, and the stiffnesses and maxDistance positive");
  }
  if (!(texels.spacing > 0)) throw InvalidInputError("texel correspondence: the texels have no spacing");

  // Face → texel, then each texel's interior vertices.
  const int nf = mesh.numFaces(), nv = mesh.numVertices();
  std::vector<int> label(static_cast<std::size_t>(nf), -1);
  for (std::size_t i = 0; i < texels.texels.size(); ++i) {
    for (const int f : texels.texels[i].faces) {
      if (f < 0 || f >= nf) {
        throw InvalidInputError("texel correspondence: texel " + std::to_string(i) + " has face " + std::to_string(f) +
                                ", which the mesh of " + std::to_string(nf) + " faces does not");
      }
      label[static_cast<std::size_t>(f)] = static_cast<int>(i);
    }
  }
  TexelCorrespondenceResult out;
  out.texels.resize(texels.texels.size());
  for (int v = 0; v < nv; ++v) {
    if (mesh.isBoundaryVertex(v)) continue;
    int l = -2;
    bool one = true;
    mesh.forEachOutgoing(v, [&](int h) {
      const int f = mesh.face(h);
      const int lf = f >= 0 ? label[static_cast<std::size_t>(f)] : -1;
      if (l == -2) l = lf;
      one = one && lf == l;
    });
    if (one && l >= 0) out.texels[static_cast<std::size_t>(l)].vertices.push_back(v);
  }

  const TriangleClosestPoints surface(mesh.V(), mesh.F());
  const Eigen::SparseMatrix<double> G = graphLaplacian(baseV.rows(), baseF);
  Eigen::SparseMatrix<double> I(baseV.rows(), baseV.rows());
  I.setIdentity();
  const double maxDistance = o.maxDistance * texels.spacing;

  detail::parallelFor(texels.texels.size(), o.threads, [&](std::size_t i) {
    TexelCorrespondence& c = out.texels[i];
    const Similarity& T = texels.texels[i].transform;
    Positions P0(baseV.rows(), 3);
    for (Eigen::Index b = 0; b < baseV.rows(); ++b) P0.row(b) = T.apply(baseV.row(b).transpose()).transpose();
    c.rigidResidual = rmsDistance(P0, surface);
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(baseV.rows(), 3);
    Eigen::MatrixXd rhs(baseV.rows(), 3);
    for (int k = 0; k < o.iterations; ++k) {
      const double a = o.iterations == 1 ? o.finalStiffness
                                         : o.stiffness * std::pow(o.finalStiffness / o.stiffness,
                                                                  static_cast<double>(k) / (o.iterations - 1));
      for (Eigen::Index b = 0; b < baseV.rows(); ++b) {
        const Eigen::Vector3d x = P0.row(b).transpose() + D.row(b).transpose();
        rhs.row(b) = (surface.query(x).point - P0.row(b).transpose()).transpose();
      }
      // min Σ |P0 + D − c|² + a Σ_edges |D_u − D_w|²  ⇔  (I + a G) D = c − P0.
      const Eigen::SparseMatrix<double> A = I + a * G;
      const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
      if (solver.info() != Eigen::Success) continue;  // cannot happen for a > 0 (A is SPD); keep D
      D = solver.solve(rhs);
    }
    c.registeredBase = P0 + D;
    c.registeredResidual = rmsDistance(c.registeredBase, surface);
    const TriangleClosestPoints base(c.registeredBase, baseF);
    c.baseFace.assign(c.vertices.size(), -1);
    c.barycentric.assign(c.vertices.size(), Eigen::Vector3d::Zero());
    for (std::size_t k = 0; k < c.vertices.size(); ++k) {
      const ClosestPoint q = base.query(mesh.position(c.vertices[k]));
      if (q.distance <= maxDistance) {
        c.baseFace[k] = q.face;
        c.barycentric[k] = q.barycentric;
        ++c.matched;
      }
    }
  });
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace nrg
