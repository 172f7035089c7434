// Base-texel swap between two structures (Huang, Guibas & Mitra 2014, Sec. 5, Fig. 15): the two
// elements correspond through mean value disc parameterizations (Floater 2003), each aligned to
// its structure's lattice direction; the transplanted element is carried to every texel by
// replaceBaseTexel().
#include "nrg/edit/texel_swap.h"

#include "nrg/core/errors.h"
#include "nrg/mesh/topology.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace nrg {

namespace {

// Barycentric coordinates of p in the 2D triangle (a, b, c); NaN for a degenerate one.
Eigen::Vector3d barycentric2(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                             const Eigen::Vector2d& c) {
  const Eigen::Vector2d u = b - a, v = c - a, w = p - a;
  const double den = u.x() * v.y() - u.y() * v.x();
  if (std::abs(den) < 1e-300) return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  const double s = (w.x() * v.y() - w.y() * v.x()) / den, t = (u.x() * w.y() - u.y() * w.x()) / den;
  return {1 - s - t, s, t};
}

}  // namespace

TexelElement texelElement(const Mesh& mesh, const TexelResult& texels) {
  int ref = -1;
  std::map<int, int> texelOf;  // location point → texel
  for (std::size_t i = 0; i < texels.texels.size(); ++i) {
    texelOf[texels.texels[i].locationPoint] = static_cast<int>(i);
    if (texels.texels[i].locationPoint == texels.reference) ref = static_cast<int>(i);
  }
  if (ref < 0) throw InvalidInputError("texel element: no texel is the reference texel");
  int neighbour = -1;
  for (const auto& [p, q] : texels.neighbours) {
    const int other = p == texels.reference ? q : q == texels.reference ? p : -1;
    if (other >= 0 && texelOf.count(other)) {
      neighbour = texelOf[other];
      break;
    }
  }
  if (neighbour < 0) throw InvalidInputError("texel element: the reference texel has no neighbouring texel");
  const Texel& r = texels.texels[static_cast<std::size_t>(ref)];
  if (r.faces.empty()) throw InvalidInputError("texel element: the reference texel has no faces");
  const Similarity toBase = r.transform.inverse();

  TexelElement e;
  const Submesh cellFaces = submeshOfFaces(mesh, r.faces);
  e.V = cellFaces.V;
  for (Eigen::Index v = 0; v < e.V.rows(); ++v) e.V.row(v) = toBase.apply(e.V.row(v).transpose()).transpose();
  e.F = cellFaces.F;
  const Mesh cell(e.V, e.F);  // throws TopologyError for a non-manifold cell

  // The border's least-squares plane, its normal on the side of the cell's area normal.
  std::vector<int> border;
  for (int v = 0; v < cell.numVertices(); ++v) {
    if (cell.isBoundaryVertex(v)) border.push_back(v);
  }
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const int v : border) c += e.V.row(v).transpose();
  c /= static_cast<double>(border.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const int v : border) C += (e.V.row(v).transpose() - c) * (e.V.row(v).transpose() - c).transpose();
  Eigen::Vector3d n = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C).eigenvectors().col(0);
  Eigen::Vector3d area = Eigen::Vector3d::Zero();
  for (Eigen::Index f = 0; f < e.F.rows(); ++f) {
    const Eigen::Vector3d a = e.V.row(e.F(f, 0)), b = e.V.row(e.F(f, 1)), d = e.V.row(e.F(f, 2));
    area += (b - a).cross(d - a);
  }
  if (n.dot(area) < 0) n = -n;
  const Eigen::Vector3d centre = toBase.apply(mesh.position(r.centre));
  e.normal = n;
  e.origin = centre - (centre - c).dot(n) * n;
  const Eigen::Vector3d towards =
      toBase.apply(mesh.position(texels.texels[static_cast<std::size_t>(neighbour)].centre)) - e.origin;
  e.e1 = (towards - towards.dot(n) * n).normalized();
  e.e2 = n.cross(e.e1);
  e.spacing = texels.spacing / r.transform.s;

  // The parameterization is of the cell projected onto its border's plane: an element is a height
  // field over it, and the 3D cell's mean value map would spread a tall element's top over more
  // of the disc than its footprint.
  Positions flat = e.V;
  for (Eigen::Index v = 0; v < flat.rows(); ++v) {
    const Eigen::Vector3d d = e.V.row(v).transpose() - e.origin;
    flat.row(v) = (e.V.row(v).transpose() - d.dot(n) * n).transpose();
  }
  e.uv = parameterizeDisc(flat, e.F);
  // Turn (or mirror, then turn) the parameter disc onto the frame's tangent coordinates: the
  // orthogonal Procrustes fit of uv to ((x − o)·e1, (x − o)·e2).
  Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
  for (Eigen::Index v = 0; v < e.V.rows(); ++v) {
    const Eigen::Vector3d d = e.V.row(v).transpose() - e.origin;
    H += Eigen::Vector2d(d.dot(e.e1), d.dot(e.e2)) * e.uv.row(v);
  }
  if (H.determinant() < 0) {
    e.uv.col(1) *= -1;
    H.col(1) *= -1;
  }
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix2d Q = svd.matrixU() * svd.matrixV().transpose();
  e.uv = (e.uv * Q.transpose()).eval();
  return e;
}

Positions transplantElement(const TexelElement& receiver, const TexelElement& donor, double taperStart) {
  if (!(taperStart > 0 && taperStart < 1)) throw InvalidInputError("transplantElement: taperStart must be in (0, 1)");
  Positions out = receiver.V;
  for (Eigen::Index v = 0; v < receiver.V.rows(); ++v) {
    const Eigen::Vector2d p = receiver.uv.row(v).transpose();
    // The donor face holding p, or the nearest by barycentric margin (the donor's border polygon
    // is inscribed in the circle, so rim points may lie just outside it).
    int best = -1;
    double margin = -std::numeric_limits<double>::infinity();
    Eigen::Vector3d beta = Eigen::Vector3d::Zero();
    for (Eigen::Index f = 0; f < donor.F.rows(); ++f) {
      const Eigen::Vector3d b =
          barycentric2(p, donor.uv.row(donor.F(f, 0)).transpose(), donor.uv.row(donor.F(f, 1)).transpose(),
                       donor.uv.row(donor.F(f, 2)).transpose());
      if (b.allFinite() && b.minCoeff() > margin) {
        margin = b.minCoeff();
        best = static_cast<int>(f);
        beta = b;
      }
    }
    if (best < 0) continue;
    beta = beta.cwiseMax(0.0);
    beta /= beta.sum();
    Eigen::Vector3d q = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) q += beta[k] * donor.V.row(donor.F(best, k)).transpose();
    const Eigen::Vector3d d = (q - donor.origin) / donor.spacing;
    const Eigen::Vector3d moved =
        receiver.origin + receiver.spacing * (d.dot(donor.e1) * receiver.e1 + d.dot(donor.e2) * receiver.e2 +
                                              d.dot(donor.normal) * receiver.normal);
    const double rho = p.norm();
    const double t = std::clamp((rho - taperStart) / (1 - taperStart), 0.0, 1.0);
    const double w = 1 - t * t * (3 - 2 * t);
    out.row(v) = (receiver.V.row(v).transpose() + w * (moved - receiver.V.row(v).transpose())).transpose();
  }
  return out;
}

TexelSwapResult swapBaseTexels(const Mesh& a, const TexelResult& texelsA, const Mesh& b, const TexelResult& texelsB,
                               const TexelReplaceOptions& options) {
  const TexelElement ea = texelElement(a, texelsA), eb = texelElement(b, texelsB);
  TexelSwapResult out;
  out.a = replaceBaseTexel(a, texelsA, ea.V, ea.F, transplantElement(ea, eb), options);
  out.b = replaceBaseTexel(b, texelsB, eb.V, eb.F, transplantElement(eb, ea), options);
  return out;
}

}  // namespace nrg
