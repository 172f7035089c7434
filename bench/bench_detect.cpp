// nrg detect on the meshes of the paper's Table II (what ../shared/data has of them), printed in
// its columns: candidate samples |M_V| (of the kept patterns' last rounds), curves |M_C| and
// patches |M_P| (of each pattern's last round), selected patches n_P*, preprocessing t_pre
// (samples, descriptors, candidates), LP time per round t_LP (the patterns' programs of a round
// run concurrently), rounds n and total t. Targets on 2 cores: chinese-dragon 5 s, stanford-dragon 20 s.
#include "nrg/mesh/mesh_io.h"
#include "nrg/structure/detect_structure.h"

#include <cstdio>
#include <filesystem>
#include <string>

int main(int argc, char** argv) {
  std::vector<std::string> names = {"chinese-dragon-10k.off", "gargoyle.off", "stanford-dragon-50k.off"};
  if (argc > 1) names.assign(argv + 1, argv + argc);
  std::printf("%-26s %7s %7s %8s %6s %8s %8s %3s %8s\n", "model", "|M_V|", "|M_C|", "|M_P|", "n_P*", "t_pre s",
              "t_LP s", "n", "total s");
  for (const auto& name : names) {
    const std::string path = name.find('/') == std::string::npos ? std::string(NRG_DATA_DIR) + "/" + name : name;
    if (!std::filesystem::exists(path)) {
      std::printf("%-26s skipped: %s not found\n", name.c_str(), path.c_str());
      continue;
    }
    const nrg::LoadedMesh m = nrg::loadMesh(path);
    const nrg::StructureResult r = nrg::detectStructure(m.mesh);
    double pre = 0, lp = 0, total = 0;
    for (const auto& [stage, s] : r.timings) {
      if (stage == "samples" || stage == "descriptors" || stage == "candidates") pre += s;
      if (stage == "lp") lp = s;
      if (stage == "total") total = s;
    }
    std::printf("%-26s %7zu %7zu %8zu %6zu %8.2f %8.2f %3d %8.2f  (%s)\n", name.c_str(), r.activeSamples.size(),
                r.candidateCurves, r.candidates, r.patches.size(), pre, lp / r.iterations, r.iterations, total,
                r.pattern.c_str());
  }
  return 0;
}
