// libFuzzer target for one mesh reader (NRG_FUZZ_FORMAT = OBJ, OFF, PLY or STL): parse, validate
// and build. A clear nrg error is fine; a crash, a hang, a leak or any other exception is a bug.
#include "nrg/core/errors.h"
#include "nrg/mesh/mesh_io.h"
#include "nrg/mesh/topology.h"
#include "nrg/mesh/validation.h"

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace {
#define NRG_FORMAT_ENUM(name) nrg::MeshFormat::name
#define NRG_FORMAT_OF(name) NRG_FORMAT_ENUM(name)
// The formats are spelled in upper case in CMake; map them to the enum.
#define OBJ Obj
#define OFF Off
#define PLY Ply
#define STL Stl
constexpr nrg::MeshFormat kFormat = NRG_FORMAT_OF(NRG_FUZZ_FORMAT);
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const nrg::PolygonSoup soup = nrg::parsePolygonSoup(bytes, kFormat, "fuzz-input");
    const nrg::MeshBuildResult built = nrg::buildMesh(soup, "fuzz-input");
    if (built.mesh) (void)nrg::computeTopology(*built.mesh);
  } catch (const nrg::Error&) {
    // the expected outcome for a broken file
  }
  return 0;
}
