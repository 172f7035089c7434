// The viewer page when nrg is configured with NRG_BUILD_VIEWER=OFF: there is none.
#include "nrg/view/viewer_page.h"

namespace nrg::detail {

bool viewerPageAvailable() {
  return false;
}

std::string viewerPageTemplate() {
  return {};
}

}  // namespace nrg::detail
