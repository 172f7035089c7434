// The candidate patch collection M̄ = (M̄_V, M̄_C, M̄_P) of Sec. 3.2: the only input of the LP
// stage. It holds no geometry, so a single surface and a pair of surfaces (the hyper-patches
// of Sec. 4.2) fill the same structure.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace nrg {

/// Vertices, curves and patches of a candidate collection, with the incidences the integer
/// programs of eq. 11 and eq. 14 need. Fill `vertices`, `curves`, `patches` and `numCells`,
/// then call buildIncidences(). Ids are indices into these vectors.
struct PatchCollection {
  struct Vertex {
    int label = -1;         ///< the caller's id (a mesh vertex, or a hyper-vertex id)
    bool boundary = false;  ///< on the surface boundary: w_v = 0 in both programs
    /// The closed surface the vertex lies on, as an index into `closedEuler`, or -1 (a surface
    /// with boundary, or not known).
    int closedSurface = -1;
  };
  struct Curve {
    int a = -1, b = -1;     ///< end vertices; the curve is oriented from a to b
    bool boundary = false;  ///< lies on the surface boundary (not in C_I: no curve term)
  };
  struct Patch {
    std::vector<int> corners;                 ///< vertex ids in loop order, inside on the left
    std::vector<std::pair<int, int>> curves;  ///< (curve id, +1 if the loop runs a→b, else −1)
    std::vector<int> cells;                   ///< covered cells (mesh faces, or face pairs), sorted
    double area = 0;                          ///< surface area covered (informative)
    double score = 0;                         ///< regularity score w_P (Sec. 4.1), larger is better
  };

  std::vector<Vertex> vertices;
  std::vector<Curve> curves;
  std::vector<Patch> patches;
  int numCells = 0;  ///< cell ids are in [0, numCells)
  /// Euler characteristic χ of each closed surface that `Vertex::closedSurface` names (the
  /// forced valence defects of SelectionProgramOptions::forcedDefectsFree).
  std::vector<int> closedEuler;
  /// Start of each group of cells on which uniqueness holds separately (one surface each: the
  /// hyper-patch collection of Sec. 4.2 has two). Empty means one group, all cells.
  std::vector<int> cellGroupStart;

  // Incidences, filled by buildIncidences().
  std::vector<std::vector<int>> leftPatches;    ///< A_L(c): patches with c on their loop, on its left
  std::vector<std::vector<int>> rightPatches;   ///< A_R(c): patches on the right of c
  std::vector<std::vector<int>> vertexPatches;  ///< A(v): patches whose loop contains v
  std::vector<std::vector<int>> vertexCurves;   ///< curves ending at v
  std::vector<std::vector<int>> cellPatches;    ///< M̄_P(f): patches that cover cell f

  /// Checks the ids and fills the incidences (each list sorted). Throws InvalidInputError on an
  /// id out of range (a corner, a curve end, a cell, a closed surface), a patch with fewer than
  /// 3 corners, or a loop whose curves do not join its corners in order.
  void buildIncidences();
};

}  // namespace nrg
