// Removing a row of repeated elements (Huang, Guibas & Mitra 2014, Sec. 5, Fig. 2): the cut,
// the closure by one lattice step (rigid, or spread by a harmonic coordinate with the
// similarity's matrix power), the seam strip, and its fairing by Laplacian surface editing
// (Sorkine et al. 2004). The step is a similarity fit (Umeyama 1991).
#include "nrg/edit/row_removal.h"

#include "nrg/core/errors.h"
#include "nrg/edit/laplacian_editing.h"
#include "nrg/mesh/geometry.h"
#include "nrg/mesh/topology.h"

#include <Eigen/SVD>
#include <Eigen/SparseCholesky>
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace nrg {

namespace {

// The similarity x ↦ s R x + t that best maps the points P onto Q (Umeyama 1991: Kabsch's
// rotation with the least-squares scale), as a 4×4 matrix.
Eigen::Matrix4d similarityFit(const std::vector<Eigen::Vector3d>& P, const std::vector<Eigen::Vector3d>& Q) {
  Eigen::Vector3d cp = Eigen::Vector3d::Zero(), cq = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < P.size(); ++i) cp += P[i], cq += Q[i];
  cp /= static_cast<double>(P.size());
  cq /= static_cast<double>(Q.size());
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < P.size(); ++i) H += (P[i] - cp) * (Q[i] - cq).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
  double varP = 0;
  for (const auto& p : P) varP += (p - cp).squaredNorm();
  const double scale = varP > 0 ? (svd.singularValues().asDiagonal() * D).trace() / varP : 1.0;
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.topLeftCorner<3, 3>() = scale * R;
  M.topRightCorner<3, 1>() = cq - scale * R * cp;
  return M;
}

Eigen::Vector3d apply(const Eigen::Matrix4d& M, const Eigen::Vector3d& x) {
  return M.topLeftCorner<3, 3>() * x + M.topRightCorner<3, 1>();
}

}  // namespace

RowRemovalResult removeTexelRow(const Mesh& mesh, const TexelResult& texels, const RowRemovalOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  RowRemovalResult out;
  // Location points: texel, position, normal, neighbours.
  std::map<int, int> texelOf;
  for (std::size_t i = 0; i < texels.texels.size(); ++i) texelOf[texels.texels[i].locationPoint] = static_cast<int>(i);
  for (const int p : {o.throughPoint, o.towardsPoint}) {
    if (!texelOf.count(p)) {
      throw InvalidInputError("row removal: location point " + std::to_string(p) + " has no texel");
    }
  }
  std::map<int, std::set<int>> nbrs;
  for (const auto& [a, b] : texels.neighbours) {
    if (texelOf.count(a) && texelOf.count(b)) nbrs[a].insert(b), nbrs[b].insert(a);
  }
  if (!nbrs[o.throughPoint].count(o.towardsPoint)) {
    throw InvalidInputError("row removal: location points " + std::to_string(o.throughPoint) + " and " +
                            std::to_string(o.towardsPoint) + " are not neighbours");
  }
  const Positions normals = vertexNormals(mesh);
  auto pos = [&](int p) { return mesh.position(texels.texels[static_cast<std::size_t>(texelOf.at(p))].centre); };
  auto normal = [&](int p) -> Eigen::Vector3d {
    return normals.row(texels.texels[static_cast<std::size_t>(texelOf.at(p))].centre).transpose();
  };
  auto dir = [&](int a, int b) -> Eigen::Vector3d {  // from a towards b, in a's tangent plane
    const Eigen::Vector3d n = normal(a), d = pos(b) - pos(a);
    return (d - d.dot(n) * n).normalized();
  };

  // The row, straight through the lattice until it closes.
  auto straightOn = [&](int from, int at) {  // the neighbour of `at` most nearly opposite `from`
    int best = -1;
    double bestCos = -2;
    for (const int n : nbrs[at]) {
      if (n == from) continue;
      const double c = -dir(at, from).dot(dir(at, n));
      if (c > bestCos) bestCos = c, best = n;
    }
    return bestCos >= o.straightness ? best : -1;
  };
  std::vector<int>& row = out.row;
  row = {o.throughPoint, o.towardsPoint};
  std::set<int> onRow(row.begin(), row.end());
  for (;;) {
    const int next = straightOn(row[row.size() - 2], row.back());
    if (next < 0) {
      throw InvalidInputError("row removal: the row through " + std::to_string(o.throughPoint) + " towards " +
                              std::to_string(o.towardsPoint) + " ends at location point " + std::to_string(row.back()) +
                              " (no neighbour straight ahead); only rows that close around a tube (a cylinder or a "
                              "torus) can be removed");
    }
    if (next == row.front()) break;
    if (onRow.count(next)) {
      throw InvalidInputError("row removal: the row through " + std::to_string(o.throughPoint) +
                              " runs into itself at location point " + std::to_string(next));
    }
    row.push_back(next);
    onRow.insert(next);
  }
  const auto m = row.size();
  if (m < 3) throw InvalidInputError("row removal: the row has fewer than 3 location points");

  // The neighbour on each side of every row point, the one most nearly square to the row, and
  // the next one beyond it (straight on, away from the row), where there is one.
  std::vector<Eigen::Vector3d> rowPos, sidePos[2], beyondPos[2];
  bool beyondAll[2] = {true, true};
  for (std::size_t k = 0; k < m; ++k) {
    const int r = row[k];
    const Eigen::Vector3d n = normal(r);
    const Eigen::Vector3d along = (dir(r, row[(k + 1) % m]) - dir(r, row[(k + m - 1) % m])).normalized();
    const Eigen::Vector3d across = n.cross(along);
    int best[2] = {-1, -1};
    double score[2] = {-2, -2};
    for (const int c : nbrs[r]) {
      if (onRow.count(c)) continue;
      const Eigen::Vector3d d = dir(r, c);
      const int side = d.dot(across) > 0 ? 0 : 1;
      // Square to the row first; between the two of a triangular lattice, the one ahead.
      const double sc = std::abs(d.dot(across)) + 1e-3 * d.dot(along);
      if (sc > score[side]) score[side] = sc, best[side] = c;
    }
    if (best[0] < 0 || best[1] < 0) {
      throw InvalidInputError("row removal: location point " + std::to_string(r) +
                              " of the row has no neighbour on one side; the row must lie between two others");
    }
    rowPos.push_back(pos(r));
    for (int side = 0; side < 2; ++side) {
      sidePos[side].push_back(pos(best[side]));
      const int beyond = straightOn(r, best[side]);
      if (beyond < 0 || onRow.count(beyond)) {
        beyondAll[side] = false;
      } else {
        beyondPos[side].push_back(pos(beyond));
      }
    }
  }
  // step[s] moves side s's neighbours onto the row: side s closes the gap when moved by it.
  const Eigen::Matrix4d step[2] = {similarityFit(sidePos[0], rowPos), similarityFit(sidePos[1], rowPos)};
  // The step must repeat the lattice: it also maps the points beyond the neighbours onto the
  // neighbours. Across a ring around a torus's axis it does not (the rings on either side differ
  // in radius), and the closure would squash the tube.
  for (int side = 0; side < 2; ++side) {
    if (!beyondAll[side]) continue;
    double sum = 0;
    for (std::size_t k = 0; k < m; ++k) sum += (apply(step[side], beyondPos[side][k]) - sidePos[side][k]).squaredNorm();
    const double rms = std::sqrt(sum / static_cast<double>(m));
    if (rms > o.maxStepMismatch * texels.spacing) {
      throw InvalidInputError(
          "row removal: the lattice does not repeat across the row through " + std::to_string(o.throughPoint) +
          " (one step maps the next row onto its neighbour only to within " + std::to_string(rms / texels.spacing) +
          " spacings): only rows across which the structure repeats by one similarity can be removed, such as rings "
          "around a cylinder or around a torus's tube");
    }
  }

  // The cut: the row's texel regions and the faces that touch them.
  const int nf = mesh.numFaces(), nv = mesh.numVertices();
  std::vector<char> cut(static_cast<std::size_t>(nf), 0), touched(static_cast<std::size_t>(nv), 0);
  for (const int p : row) {
    for (const int f : texels.texels[static_cast<std::size_t>(texelOf.at(p))].faces) {
      cut[static_cast<std::size_t>(f)] = 1;
      for (int k = 0; k < 3; ++k) touched[static_cast<std::size_t>(mesh.F()(f, k))] = 1;
    }
  }
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      if (touched[static_cast<std::size_t>(mesh.F()(f, k))]) cut[static_cast<std::size_t>(f)] = 1;
    }
  }
  // The rest, with compact vertex ids.
  std::vector<int> kept;
  for (int f = 0; f < nf; ++f) {
    if (cut[static_cast<std::size_t>(f)]) {
      ++out.removedFaces;
    } else {
      kept.push_back(f);
    }
  }
  const Submesh restFaces = submeshOfFaces(mesh, kept);
  out.vertexOrigin = restFaces.vertex;
  const std::vector<int>& origin = out.vertexOrigin;
  Positions V = restFaces.V;
  const Faces& F = restFaces.F;
  Mesh rest;
  try {
    rest = Mesh(V, F);
  } catch (const Error& e) {
    throw InvalidInputError(std::string("row removal: the cut around the row does not leave a clean surface (") +
                            e.what() + ")");
  }
  // The two new border loops: those along the cut.
  std::vector<char> nearCut(static_cast<std::size_t>(rest.numVertices()), 0);
  for (int f = 0; f < nf; ++f) {
    if (!cut[static_cast<std::size_t>(f)]) continue;
    for (int k = 0; k < 3; ++k) {
      const int w = restFaces.local(mesh.F()(f, k));
      if (w >= 0) nearCut[static_cast<std::size_t>(w)] = 1;
    }
  }
  std::vector<std::vector<int>> loops;
  for (BoundaryLoop& loop : computeBoundaryLoops(rest)) {
    if (std::any_of(loop.vertices.begin(), loop.vertices.end(),
                    [&](int v) { return nearCut[static_cast<std::size_t>(v)] != 0; }))
      loops.push_back(std::move(loop.vertices));
  }
  if (loops.size() != 2) {
    throw InvalidInputError("row removal: the cut leaves " + std::to_string(loops.size()) +
                            " new border loops, not 2; the row must go around a tube of the surface");
  }
  // Which loop is on which side: the nearer to that side's neighbours.
  auto meanDistance = [&](const std::vector<int>& loop, const std::vector<Eigen::Vector3d>& pts) {
    double sum = 0;
    for (const int v : loop) {
      double best = 1e300;
      for (const auto& p : pts) best = std::min(best, (rest.position(v) - p).norm());
      sum += best;
    }
    return sum / static_cast<double>(loop.size());
  };
  if (meanDistance(loops[0], sidePos[0]) > meanDistance(loops[1], sidePos[0])) std::swap(loops[0], loops[1]);

  // Components of the rest (by edges).
  const Components parts = computeComponents(rest);
  const std::vector<int>& comp = parts.vertexComponent;
  std::vector<int> compSize(static_cast<std::size_t>(parts.count), 0);
  for (const int c : comp) ++compSize[static_cast<std::size_t>(c)];
  const int c0 = comp[static_cast<std::size_t>(loops[0].front())],
            c1 = comp[static_cast<std::size_t>(loops[1].front())];
  // The transform of each vertex (identity where nothing moves).
  std::vector<Eigen::Matrix4d> motion(static_cast<std::size_t>(rest.numVertices()), Eigen::Matrix4d::Identity());
  int moved = 1;  // the side that moves onto the row
  if (c0 != c1) {
    out.closure = "moved";
    moved = compSize[static_cast<std::size_t>(c0)] < compSize[static_cast<std::size_t>(c1)] ? 0 : 1;
    const int c = moved == 0 ? c0 : c1;
    for (int v = 0; v < rest.numVertices(); ++v) {
      if (comp[static_cast<std::size_t>(v)] == c) motion[static_cast<std::size_t>(v)] = step[moved];
    }
  } else {
    out.closure = "bent";
    // u = 0 on the moved side's loop, 1 on the other, harmonic in between (cotangent weights).
    const int still = 1 - moved;
    std::vector<double> fixedValue(static_cast<std::size_t>(rest.numVertices()), -1);
    for (const int v : loops[static_cast<std::size_t>(moved)]) fixedValue[static_cast<std::size_t>(v)] = 0;
    for (const int v : loops[static_cast<std::size_t>(still)]) fixedValue[static_cast<std::size_t>(v)] = 1;
    std::vector<int> slot(static_cast<std::size_t>(rest.numVertices()), -1), freeV;
    for (int v = 0; v < rest.numVertices(); ++v) {
      if (comp[static_cast<std::size_t>(v)] == c0 && fixedValue[static_cast<std::size_t>(v)] < 0) {
        slot[static_cast<std::size_t>(v)] = static_cast<int>(freeV.size());
        freeV.push_back(v);
      }
    }
    const Eigen::SparseMatrix<double> L = cotanLaplacian(rest, o.laplacian);
    std::vector<Eigen::Triplet<double>> t;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(freeV.size()));
    for (int k = 0; k < L.outerSize(); ++k) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(L, k); it; ++it) {
        const int i = slot[static_cast<std::size_t>(it.row())];
        if (i < 0) continue;
        const int j = slot[static_cast<std::size_t>(it.col())];
        if (j >= 0) {
          t.emplace_back(i, j, it.value());
        } else {
          rhs[i] -= it.value() * std::max(0.0, fixedValue[static_cast<std::size_t>(it.col())]);
        }
      }
    }
    Eigen::SparseMatrix<double> A(static_cast<Eigen::Index>(freeV.size()), static_cast<Eigen::Index>(freeV.size()));
    A.setFromTriplets(t.begin(), t.end());
    const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
    if (solver.info() != Eigen::Success) throw SolverError("row removal: the harmonic coordinate's system is singular");
    const Eigen::VectorXd u = solver.solve(rhs);
    const Eigen::Matrix4d logStep = step[moved].log();
    for (int v = 0; v < rest.numVertices(); ++v) {
      if (comp[static_cast<std::size_t>(v)] != c0) continue;
      const int i = slot[static_cast<std::size_t>(v)];
      const double uv = i >= 0 ? std::clamp(u[i], 0.0, 1.0) : fixedValue[static_cast<std::size_t>(v)];
      motion[static_cast<std::size_t>(v)] = ((1 - uv) * logStep).exp();
    }
  }
  {
    const Eigen::Matrix3d sR = step[moved].topLeftCorner<3, 3>();
    out.stepScale = std::cbrt(sR.determinant());
    const Eigen::Matrix3d R = sR / out.stepScale;
    out.stepAngle = std::acos(std::clamp((R.trace() - 1) / 2, -1.0, 1.0));
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : sidePos[moved]) c += p;
    c /= static_cast<double>(m);
    out.stepLength = (apply(step[moved], c) - c).norm();
  }
  for (int v = 0; v < rest.numVertices(); ++v)
    V.row(v) = apply(motion[static_cast<std::size_t>(v)], V.row(v).transpose()).transpose();

  // The seam: a strip of triangles between the still loop a (forwards) and the moved loop b
  // (backwards), the shorter diagonal first.
  const std::vector<int>& a = loops[static_cast<std::size_t>(1 - moved)];
  const std::vector<int>& b = loops[static_cast<std::size_t>(moved)];
  const auto na = a.size(), nb = b.size();
  std::size_t j = 0;
  for (std::size_t k = 1; k < nb; ++k) {
    if ((V.row(b[k]) - V.row(a[0])).norm() < (V.row(b[j]) - V.row(a[0])).norm()) j = k;
  }
  std::vector<Eigen::RowVector3i> seam;
  std::size_t i = 0, ia = 0, ib = 0;
  while (ia < na || ib < nb) {
    const int ai = a[i % na], an = a[(i + 1) % na], bj = b[j % nb], bp = b[(j + nb - 1) % nb];
    const bool advanceA = ib >= nb || (ia < na && (V.row(an) - V.row(bj)).norm() <= (V.row(ai) - V.row(bp)).norm());
    if (advanceA) {
      seam.emplace_back(ai, an, bj);
      i = (i + 1) % na;
      ++ia;
    } else {
      seam.emplace_back(bp, bj, ai);
      j = (j + nb - 1) % nb;
      ++ib;
    }
  }
  out.seamFaces = static_cast<int>(seam.size());
  Faces G(F.rows() + static_cast<Eigen::Index>(seam.size()), 3);
  G.topRows(F.rows()) = F;
  for (std::size_t k = 0; k < seam.size(); ++k) G.row(F.rows() + static_cast<Eigen::Index>(k)) = seam[k];
  Mesh closed;
  try {
    closed = Mesh(V, G);
  } catch (const Error& e) {
    throw SolverError(std::string("row removal: the seam does not close the surface (") + e.what() + ")");
  }
  // Seam fairing: the loops' vertices take their original mean-curvature normals (turned with the
  // motion), scaled by their new areas, with everything else fixed.
  const Eigen::MatrixXd delta0 = laplacianCoordinates(mesh, o.laplacian);
  const Eigen::VectorXd area0 = vertexAreas(mesh), area1 = vertexAreas(closed);
  LaplacianEditOptions e;
  e.laplacian = o.laplacian;
  for (const auto* loop : {&a, &b}) e.freeVertices.insert(e.freeVertices.end(), loop->begin(), loop->end());
  e.targetCoordinates.resize(static_cast<Eigen::Index>(e.freeVertices.size()), 3);
  for (std::size_t k = 0; k < e.freeVertices.size(); ++k) {
    const int v = e.freeVertices[k], w = origin[static_cast<std::size_t>(v)];
    const Eigen::Vector3d h = delta0.row(w).transpose() / std::max(area0[w], 1e-300);
    e.targetCoordinates.row(static_cast<Eigen::Index>(k)) =
        (area1[v] * (motion[static_cast<std::size_t>(v)].topLeftCorner<3, 3>() * h)).transpose() /
        std::pow(std::cbrt(motion[static_cast<std::size_t>(v)].topLeftCorner<3, 3>().determinant()), 2);
  }
  out.V = computeLaplacianEdit(closed, e).V;
  out.F = G;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace nrg
