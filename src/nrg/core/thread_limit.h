// A process-wide cap on the threads nrg's parallel stages use (the global --threads flag).
#pragma once

namespace nrg {

/// Caps every TBB pool of this process at `threads` threads from now on (0 lifts the cap).
/// Throws InvalidInputError for a negative count.
void limitThreads(int threads);

/// The cap set by limitThreads(), or 0 when there is none.
[[nodiscard]] int threadLimit();

}  // namespace nrg
