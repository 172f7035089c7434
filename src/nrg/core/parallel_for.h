// A TBB parallel loop on a chosen number of threads (internal to the library's .cpp files).
#pragma once

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cstddef>
#include <functional>

namespace nrg::detail {

/// Runs body(i) for i in [0, n) over TBB, on `threads` threads (0: every core).
inline void parallelFor(std::size_t n, int threads, const std::function<void(std::size_t)>& body) {
  auto run = [&] { tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) { body(i); }); };
  if (threads > 0) {
    tbb::task_arena arena(threads);
    arena.execute(run);
  } else {
    run();
  }
}

/// Runs a() and b() side by side over TBB, on `threads` threads (0: every core); 1 runs them in turn.
inline void parallelInvoke(int threads, const std::function<void()>& a, const std::function<void()>& b) {
  parallelFor(2, threads, [&](std::size_t i) { i == 0 ? a() : b(); });
}

}  // namespace nrg::detail
