// The cotangent Laplace–Beltrami operator and the lumped mass matrix of a triangle mesh.
#pragma once

#include "nrg/mesh/mesh.h"

#include <Eigen/SparseCore>

namespace nrg {

/// Options of cotanLaplacian() and massMatrix().
struct LaplacianOptions {
  /// Each cotangent weight is clamped to [-maxCotangent, maxCotangent] (dimensionless). This keeps
  /// near-degenerate triangles (angles near 0 or π) from producing huge entries; 1e5 corresponds
  /// to an angle of about 1e-5 rad. Obtuse triangles keep their (negative) weights: the matrix
  /// stays positive semi-definite, being the FEM stiffness matrix of linear elements.
  double maxCotangent = 1e5;
};

/// The cotangent Laplacian L (#V×#V, symmetric, positive semi-definite, L·1 = 0), with the sign
/// convention L = −Δ: L_ij = −(cot α_ij + cot β_ij)/2 for an edge ij, L_ii = −Σ_j L_ij. The weak
/// Laplace–Beltrami eigenproblem is L φ = λ M φ with λ ≥ 0 (Pinkall & Polthier 1993).
[[nodiscard]] Eigen::SparseMatrix<double> cotanLaplacian(const Mesh& mesh, const LaplacianOptions& options = {});

/// The lumped mass matrix M (#V×#V, diagonal, positive): the mixed Voronoi area of each vertex
/// (Meyer, Desbrun, Schröder & Barr 2003), which stays positive and sums to the surface area
/// on obtuse triangles. Units: mesh units².
[[nodiscard]] Eigen::SparseMatrix<double> massMatrix(const Mesh& mesh);

/// The diagonal of massMatrix() as a vector (#V).
[[nodiscard]] Eigen::VectorXd vertexAreas(const Mesh& mesh);

}  // namespace nrg
