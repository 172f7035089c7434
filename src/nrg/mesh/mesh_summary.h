// The facts `nrg info` reports about a mesh: counts, topology, size, and validation findings.
#pragma once

#include "nrg/mesh/geometry.h"
#include "nrg/mesh/mesh.h"
#include "nrg/mesh/topology.h"
#include "nrg/mesh/validation.h"

#include <nlohmann/json_fwd.hpp>

#include <optional>
#include <string>

namespace nrg {

/// A summary of one input: its validation report and, when valid, counts and topology.
struct MeshSummary {
  std::string source;  ///< file name or description
  bool valid = false;  ///< false when the report has errors (then only `findings` are meaningful)
  int vertices = 0, edges = 0, faces = 0;
  int components = 0;
  int boundaryLoops = 0;
  int eulerCharacteristic = 0;
  int genus = 0;  ///< sum of the components' genera
  std::vector<ComponentTopology> perComponent;
  double meanEdgeLength = 0;  ///< mesh units
  double area = 0;            ///< mesh units²
  BoundingBox bbox;
  std::vector<Finding> findings;
};

/// Summarizes a validated mesh together with the findings that came with it.
[[nodiscard]] MeshSummary summarizeMesh(const Mesh& mesh, const ValidationReport& report);

/// Summarizes an input that failed validation: only the findings.
[[nodiscard]] MeshSummary summarizeInvalid(const ValidationReport& report);

/// Reads, validates and summarizes a mesh file. Validation errors are findings of an invalid
/// summary; a file that cannot be parsed at all throws (IoError, InvalidInputError).
[[nodiscard]] MeshSummary inspectMeshFile(const std::string& path, const MeshBuildOptions& options = {});

/// The summary as JSON. Keys (tools rely on them): valid, source, vertices, edges, faces,
/// components, boundary_loops, genus, euler_characteristic, mean_edge_length, area,
/// bbox {min, max, diagonal}, per_component, findings [{code, severity, message, count, elements}].
[[nodiscard]] nlohmann::json toJson(const MeshSummary& summary);

/// A human-readable, one-screen rendering of the summary.
[[nodiscard]] std::string formatSummary(const MeshSummary& summary);

}  // namespace nrg
