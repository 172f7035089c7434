// The files of `nrg synth` (the robustness study of Huang, Guibas & Mitra 2014, Sec. 5).
#include "nrg/synth/synthetic_output.h"

#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"
#include "nrg/mesh/mesh_io.h"

#include <filesystem>
#include <string>

namespace nrg {

nlohmann::json syntheticTruthJson(const SyntheticPattern& p, const SyntheticPatternOptions& o) {
  return {{"location_points", p.locationPoints},
          {"patches", p.patches},
          {"spacing", p.spacing},
          {"pattern", latticeName(p.lattice)},
          {"genus", p.genus},
          {"extra_points", p.extraPoints},
          {"vertices", p.mesh.numVertices()},
          {"faces", p.mesh.numFaces()},
          {"options",
           {{"extra", o.extra},
            {"delta", o.delta},
            {"min_scale", o.minScale},
            {"noise", o.noise},
            {"crop", o.crop},
            {"seed", o.seed},
            {"refinement", o.refinement},
            {"bump_height", o.bumpHeight},
            {"bump_width", o.bumpWidth}}}};
}

void writeSyntheticPattern(const std::string& dir, const SyntheticPattern& p, const SyntheticPatternOptions& o) {
  createOutputFolder(dir);
  writeMesh(dir + "/mesh.obj", p.mesh);
  std::string ids = "# nrg synth: the elements' vertex ids (0-based), true and extra, shuffled\n";
  for (const int v : p.samples) ids += std::to_string(v) + '\n';
  writeTextFileAtomically(dir + "/samples.txt", ids);
  writeTextFileAtomically(dir + "/truth.json", syntheticTruthJson(p, o).dump(1) + '\n');
}

}  // namespace nrg
