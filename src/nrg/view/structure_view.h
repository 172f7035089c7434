// view.html: a self-contained page (three.js inlined, no network) that shows a structure folder
// written by `nrg detect --out DIR`: the mesh, samples, curves, patches, location points and,
// when DIR/texels.json exists, the texels, with a summary of counts, LP status and timings.
#pragma once

#include <cstddef>
#include <string>

namespace nrg {

/// Options of the structure viewer page.
struct StructureViewOptions {
  /// Title shown by the page; empty means the folder's name.
  std::string title;
};

/// What writeStructureView() wrote.
struct StructureViewResult {
  std::string path;         ///< DIR/view.html
  std::size_t bytes = 0;    ///< size of the page
  bool hasSamples = false;  ///< samples.ply was found and embedded
  bool hasTexels = false;   ///< texels.json was found and embedded
};

/// True when this build of nrg includes the viewer page (CMake option NRG_BUILD_VIEWER).
[[nodiscard]] bool structureViewAvailable();

/// Writes DIR/view.html (atomically) from DIR/structure.json and DIR/structure.ply, plus
/// DIR/samples.ply and DIR/texels.json when present. texels.json holds {"texels": [{"faces":
/// [input face ids], ...}, ...]}. Throws InvalidInputError when a required file is missing or
/// malformed, IoError when the page cannot be written, and Error when this build has no viewer.
StructureViewResult writeStructureView(const std::string& dir, const StructureViewOptions& options = {});

}  // namespace nrg
