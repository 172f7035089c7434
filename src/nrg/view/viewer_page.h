// The viewer page template, built from viewer/ (three.js bundled by esbuild) into a generated
// source file. Internal to nrg: writeStructureView() is the public entry.
#pragma once

#include <string>

namespace nrg::detail {

/// False when nrg was configured with NRG_BUILD_VIEWER=OFF (no page is compiled in).
[[nodiscard]] bool viewerPageAvailable();

/// The self-contained HTML page with two placeholders: <!--NRG-TITLE--> and <!--NRG-DATA-->.
[[nodiscard]] std::string viewerPageTemplate();

}  // namespace nrg::detail
