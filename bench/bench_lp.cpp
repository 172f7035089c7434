// Patch-selection LPs of about 1k, 5k and 20k patches (lattice collections with competitors):
// Clp dual simplex, Clp barrier, Clp's automatic choice and Cbc branch and bound side by side in
// one run.
#include "lattice_collections.h"
#include "nrg/lp/patch_selection_program.h"
#include "nrg/lp/patch_selection_solver.h"

#include <chrono>
#include <cstdio>

int main() {
  std::printf("%8s %9s %9s | %10s %10s %10s %10s | %s\n", "patches", "columns", "rows", "dual s", "barrier s", "auto s",
              "cbc s", "integral / same selection");
  for (const int n : {16, 35, 71}) {
    for (const bool tri : {false, true}) {
      const auto [pc, truth] = tri ? nrg::test::triGrid(n * 4 / 5) : nrg::test::quadGrid(n);
      nrg::SelectionProgramOptions po;
      po.eta = tri ? 6 : 4;
      const auto t0 = std::chrono::steady_clock::now();
      const nrg::SelectionProgram sp = nrg::buildSelectionProgram(pc, po);
      const double build = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      nrg::SelectionSolveOptions dual, barrier, automatic, exact;
      // The whole relaxation by each method.
      dual.decomposeAbove = barrier.decomposeAbove = automatic.decomposeAbove = 0;
      barrier.method = nrg::LpMethod::Barrier;
      automatic.method = nrg::LpMethod::Automatic;
      exact.exact = true;
      const auto a = nrg::solveSelection(sp, pc, dual);
      const auto b = nrg::solveSelection(sp, pc, barrier);
      const auto d = nrg::solveSelection(sp, pc, automatic);
      const auto c = nrg::solveSelection(sp, pc, exact);
      std::printf("%8zu %9d %9d | %10.3f %10.3f %10.3f %10.3f | %s %s (%s, build %.3f s)\n", pc.patches.size(),
                  a.variables, a.constraints, a.seconds, b.seconds, d.seconds, c.exactSeconds,
                  a.integral && b.integral && d.integral ? "yes" : "no",
                  a.selected == b.selected && a.selected == d.selected && a.selected == c.exactSelected ? "yes" : "no",
                  tri ? "tri" : "quad", build);
    }
  }
  return 0;
}
