// Validation of a polygon soup and its conversion to a Mesh, with a report of every finding.
#pragma once

#include "nrg/mesh/mesh.h"
#include "nrg/mesh/polygon_soup.h"

#include <optional>
#include <string>
#include <vector>

namespace nrg {

/// How serious a finding is. Errors prevent building a mesh.
enum class Severity { Info, Warning, Error };

/// One class of problem (or notable fact) found in an input, with the elements concerned.
struct Finding {
  std::string code;  ///< stable snake_case id, e.g. "degenerate_face" (tools rely on it)
  Severity severity = Severity::Info;
  std::string message;                 ///< what, where, and what to do about it
  std::int64_t count = 0;              ///< number of elements concerned
  std::vector<std::int64_t> elements;  ///< the first few element ids (input ids, 0-based)
};

/// Every finding about one input.
struct ValidationReport {
  std::string source;  ///< file name, or a description of the input
  std::vector<Finding> findings;

  /// True when no finding is an error.
  [[nodiscard]] bool ok() const;
  /// The findings that are errors, as one message (one line each, prefixed by the source).
  [[nodiscard]] std::string errorMessage() const;
  /// Throws TopologyError or InvalidInputError with errorMessage() unless ok().
  void throwIfError() const;
};

/// Options of buildMesh().
struct MeshBuildOptions {
  /// A face is degenerate when 2·area / (longest edge)² falls below this (dimensionless: it is the
  /// height-to-base ratio of the triangle). Exact zero area and repeated corners always count.
  double degenerateTolerance = 1e-12;
  /// Re-orient faces so that the orientation is consistent (when the surface is orientable).
  bool orient = true;
  /// Drop vertices no face uses (with a warning). When false they are an error.
  bool dropIsolatedVertices = true;
  /// Give each extra fan of faces at a non-manifold vertex a copy of the vertex (a warning,
  /// split_non_manifold_vertices) instead of failing with non_manifold_vertex. The copies map back
  /// to the same input vertex.
  bool splitNonManifoldVertices = false;
  /// Max. number of element ids listed per finding.
  int maxListed = 10;
};

/// The outcome of buildMesh(): a mesh when the report has no errors, and the id maps back to the
/// input (vertex and face ids in outputs refer to the input as it was read).
struct MeshBuildResult {
  std::optional<Mesh> mesh;
  ValidationReport report;
  std::vector<int> inputVertex;  ///< mesh vertex → input point index
  std::vector<int> inputFace;    ///< mesh face → input polygon index (polygons are triangulated)
  int inputVertexCount = 0;      ///< number of points in the input (isolated ones included)
};

/// Validates a soup and builds a Mesh. Findings: non_finite_coordinate, index_out_of_range,
/// too_few_corners, degenerate_face, duplicate_face, non_manifold_edge, non_manifold_vertex,
/// non_orientable (errors); reoriented, isolated_vertices, split_non_manifold_vertices (warnings);
/// polygons_triangulated, components (info). Never throws for a bad soup: errors are in the report and `mesh` is empty.
[[nodiscard]] MeshBuildResult buildMesh(const PolygonSoup& soup, const std::string& source,
                                        const MeshBuildOptions& options = {});

/// Triangulates a planar-ish polygon given by corner positions, by ear clipping in its best-fit
/// plane (falls back to a fan when no ear is found). Returns corner-index triples.
[[nodiscard]] std::vector<std::array<int, 3>> triangulatePolygon(const std::vector<std::array<double, 3>>& corners);

/// Lower-case name of a severity ("info", "warning", "error").
[[nodiscard]] const char* severityName(Severity s);

}  // namespace nrg
