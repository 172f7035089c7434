// Laplacian surface editing (Sorkine, Cohen-Or, Lipman, Alexa, Rössl & Seidel, "Laplacian Surface
// Editing", SGP 2004): the linear least-change system with the cotangent Laplacian (Pinkall &
// Polthier 1993) and Dirichlet conditions outside the edited region.
#include "nrg/edit/laplacian_editing.h"

#include "nrg/core/errors.h"

#include <Eigen/SparseCholesky>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

namespace nrg {

Eigen::MatrixXd laplacianCoordinates(const Mesh& mesh, const LaplacianOptions& options) {
  const Eigen::SparseMatrix<double> L = cotanLaplacian(mesh, options);
  return L * mesh.V();
}

LaplacianEditResult computeLaplacianEdit(const Mesh& mesh, const LaplacianEditOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const int nv = mesh.numVertices();
  const auto nf = static_cast<int>(o.freeVertices.size());
  if (nf == 0) throw InvalidInputError("Laplacian editing: the region to edit has no vertex");
  std::vector<int> slot(static_cast<std::size_t>(nv), -1);  // free vertex → row
  for (int i = 0; i < nf; ++i) {
    const int v = o.freeVertices[static_cast<std::size_t>(i)];
    if (v < 0 || v >= nv)
      throw InvalidInputError("Laplacian editing: vertex " + std::to_string(v) + " is not in the mesh");
    if (slot[static_cast<std::size_t>(v)] >= 0)
      throw InvalidInputError("Laplacian editing: vertex " + std::to_string(v) + " is listed twice");
    slot[static_cast<std::size_t>(v)] = i;
  }
  const bool own = o.targetCoordinates.size() == 0;
  if (!own && (o.targetCoordinates.rows() != nf || o.targetCoordinates.cols() != 3)) {
    throw InvalidInputError("Laplacian editing: the target coordinates must be " + std::to_string(nf) +
                            " × 3 (one row per free vertex), not " + std::to_string(o.targetCoordinates.rows()) +
                            " × " + std::to_string(o.targetCoordinates.cols()));
  }
  if (!own && !o.targetCoordinates.allFinite())
    throw InvalidInputError("Laplacian editing: the target coordinates are not finite");

  // Each part of the region must touch a fixed vertex, or L_FF is singular there.
  std::vector<char> seen(static_cast<std::size_t>(nf), 0);
  for (int s = 0; s < nf; ++s) {
    if (seen[static_cast<std::size_t>(s)]) continue;
    bool anchored = false;
    std::vector<int> stack{s};
    seen[static_cast<std::size_t>(s)] = 1;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      for (const int w : mesh.neighbors(o.freeVertices[static_cast<std::size_t>(i)])) {
        const int j = slot[static_cast<std::size_t>(w)];
        if (j < 0) {
          anchored = true;
        } else if (!seen[static_cast<std::size_t>(j)]) {
          seen[static_cast<std::size_t>(j)] = 1;
          stack.push_back(j);
        }
      }
    }
    if (!anchored) {
      throw InvalidInputError("Laplacian editing: the part of the region around vertex " +
                              std::to_string(o.freeVertices[static_cast<std::size_t>(s)]) +
                              " has no fixed neighbour; leave at least one vertex of each part fixed");
    }
  }

  const Eigen::SparseMatrix<double> L = cotanLaplacian(mesh, o.laplacian);
  const Positions& V = mesh.V();
  // δ' at the free vertices (the mesh's own when none is given); rhs = δ' − L_FB x_B.
  Eigen::MatrixXd target = o.targetCoordinates;
  if (own) {
    const Eigen::MatrixXd delta = L * V;
    target.resize(nf, 3);
    for (int i = 0; i < nf; ++i) target.row(i) = delta.row(o.freeVertices[static_cast<std::size_t>(i)]);
  }
  Eigen::MatrixXd rhs = target;
  std::vector<Eigen::Triplet<double>> trip;
  for (int i = 0; i < nf; ++i) {
    // L is symmetric: column v holds row v.
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, o.freeVertices[static_cast<std::size_t>(i)]); it; ++it) {
      const auto w = static_cast<int>(it.row());
      const int j = slot[static_cast<std::size_t>(w)];
      if (j >= 0) {
        trip.emplace_back(i, j, it.value());
      } else {
        rhs.row(i) -= it.value() * V.row(w);
      }
    }
  }
  Eigen::SparseMatrix<double> A(nf, nf);
  A.setFromTriplets(trip.begin(), trip.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  if (solver.info() != Eigen::Success)
    throw SolverError("Laplacian editing: the factorization of the region's Laplacian failed");
  const Eigen::MatrixXd x = solver.solve(rhs);
  if (solver.info() != Eigen::Success || !x.allFinite())
    throw SolverError("Laplacian editing: the solve failed (the region's Laplacian is singular)");

  LaplacianEditResult r;
  r.V = V;
  for (int i = 0; i < nf; ++i) r.V.row(o.freeVertices[static_cast<std::size_t>(i)]) = x.row(i);
  r.freeCount = nf;
  const Eigen::MatrixXd achieved = L * r.V;
  for (int i = 0; i < nf; ++i) {
    r.residual =
        std::max(r.residual, (achieved.row(o.freeVertices[static_cast<std::size_t>(i)]) - target.row(i)).norm());
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace nrg
