// Inputs the fuzzers once crashed on (tests/data/fuzz-regressions/<format>/*), plus the seed
// corpus: each must parse or fail with an nrg error, never crash.
#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"
#include "nrg/mesh/mesh_io.h"
#include "nrg/mesh/validation.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace nrg {
namespace {

void parseAll(const std::filesystem::path& root, int& count) {
  if (!std::filesystem::is_directory(root)) return;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file()) continue;
    const std::string format = entry.path().parent_path().filename().string();
    MeshFormat f{};
    if (format == "obj")
      f = MeshFormat::Obj;
    else if (format == "off")
      f = MeshFormat::Off;
    else if (format == "ply")
      f = MeshFormat::Ply;
    else if (format == "stl")
      f = MeshFormat::Stl;
    else
      continue;
    SCOPED_TRACE(entry.path().string());
    ++count;
    try {
      const PolygonSoup soup = parsePolygonSoup(readFileBytes(entry.path().string()), f, entry.path().string());
      (void)buildMesh(soup, entry.path().string());
    } catch (const Error&) {
      // a clear error is the right outcome for a broken file
    }
  }
}

TEST(FuzzRegression, SeedsAndCrashInputsNeverCrash) {
  int count = 0;
  parseAll(std::filesystem::path(NRG_TEST_DATA_DIR) / "fuzz-regressions", count);
  parseAll(std::filesystem::path(NRG_TEST_DATA_DIR) / "fuzz-seeds", count);
  EXPECT_GT(count, 0) << "no inputs found under " << NRG_TEST_DATA_DIR;
}

}  // namespace
}  // namespace nrg
