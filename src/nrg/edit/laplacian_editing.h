// Laplacian surface editing: positions whose Laplacian coordinates match given ones on a region,
// with the rest of the surface fixed (Sorkine, Cohen-Or, Lipman, Alexa, Rössl & Seidel 2004).
#pragma once

#include "nrg/mesh/mesh.h"
#include "nrg/spectral/laplacian.h"

#include <Eigen/Core>
#include <vector>

namespace nrg {

/// The Laplacian coordinates δ = L V of every vertex (#V × 3), with L the cotangent Laplacian of
/// cotanLaplacian() (L = −Δ in weak form, so δ has units of mesh units: area × curvature-normal).
[[nodiscard]] Eigen::MatrixXd laplacianCoordinates(const Mesh& mesh, const LaplacianOptions& options = {});

/// Options of computeLaplacianEdit().
struct LaplacianEditOptions {
  /// The vertices to solve for (the region being edited, e.g. a texel's interior). Every other
  /// vertex keeps its position exactly; it is the boundary condition. Each connected part of the
  /// region (through mesh edges) must have an edge to a fixed vertex.
  std::vector<int> freeVertices;
  /// The Laplacian coordinates wanted at the free vertices, one row per entry of freeVertices
  /// (|free| × 3, as laplacianCoordinates() measures them). Empty takes the mesh's own, which
  /// reproduces the input: the identity edit.
  Eigen::MatrixXd targetCoordinates;
  LaplacianOptions laplacian;  ///< the operator (cotangent clamping)
};

/// The edited surface with its diagnostics.
struct LaplacianEditResult {
  Positions V;          ///< all vertices: fixed ones unchanged, free ones solved
  double residual = 0;  ///< max |L V − δ'| over the free vertices (mesh units), after the solve
  int freeCount = 0;    ///< free vertices
  double seconds = 0;   ///< factorization and solve
};

/// Solves L_FF x_F = δ' − L_FB x_B for the free vertices F, with the others B fixed: the linear
/// system of Laplacian surface editing. The target coordinates come already transformed (the
/// texel transfer rotates and scales the base texel's coordinates by T_i), so the paper's implicit
/// per-vertex transform estimation is not part of this solve. Throws InvalidInputError for an
/// empty region, a vertex id out of range or listed twice, a target of the wrong shape or not
/// finite, or a region part with no fixed neighbour (the system would be singular).
[[nodiscard]] LaplacianEditResult computeLaplacianEdit(const Mesh& mesh, const LaplacianEditOptions& options);

}  // namespace nrg
