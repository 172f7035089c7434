// The global thread cap, through TBB's global_control.
#include "nrg/core/thread_limit.h"

#include "nrg/core/errors.h"

#include <tbb/global_control.h>

#include <memory>
#include <string>

namespace nrg {

namespace {
std::unique_ptr<tbb::global_control>& control() {
  static std::unique_ptr<tbb::global_control> c;
  return c;
}
int& limit() {
  static int n = 0;
  return n;
}
}  // namespace

void limitThreads(int threads) {
  if (threads < 0) throw InvalidInputError("the thread count must be at least 0, got " + std::to_string(threads));
  control().reset();
  if (threads > 0)
    control() = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      static_cast<std::size_t>(threads));
  limit() = threads;
}

int threadLimit() {
  return limit();
}

}  // namespace nrg
