// The partial patch-selection program (eq. 14 of Huang, Guibas & Mitra, "Near-Regular Structure
// Discovery Using Linear Programming", TOG 2014) by local programs: the relaxation by block
// coordinate descent over overlapping blocks, and the rounding of Sec. 3.4 with each re-solve
// restricted to the fixed patches' neighbourhood. Each local program is solved with COIN-OR Clp.
#include "nrg/lp/block_selection.h"

#include "nrg/core/errors.h"
#include "nrg/lp/coin_bridge.h"
#include "nrg/lp/rounding_detail.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <numeric>
#include <string>
#include <utility>

namespace nrg::detail {

namespace {

using coin::clpStatusName;
using coin::toCoin;

/// A sparse matrix in compressed form, by rows or by columns.
struct Compressed {
  std::vector<int> start, index;
  std::vector<double> value;
  [[nodiscard]] int begin(int i) const { return start[static_cast<std::size_t>(i)]; }
  [[nodiscard]] int end(int i) const { return start[static_cast<std::size_t>(i) + 1]; }
};

Compressed compress(int n, const std::vector<int>& major, const std::vector<int>& minor,
                    const std::vector<double>& value) {
  Compressed m;
  m.start.assign(static_cast<std::size_t>(n) + 1, 0);
  for (const int a : major) ++m.start[static_cast<std::size_t>(a) + 1];
  std::partial_sum(m.start.begin(), m.start.end(), m.start.begin());
  m.index.resize(major.size());
  m.value.resize(major.size());
  std::vector<int> fill(m.start.begin(), m.start.end() - 1);
  for (std::size_t k = 0; k < major.size(); ++k) {
    const auto pos = static_cast<std::size_t>(fill[static_cast<std::size_t>(major[k])]++);
    m.index[pos] = minor[k];
    m.value[pos] = value[k];
  }
  return m;
}

constexpr int kFar = std::numeric_limits<int>::max();

class LocalSolver {
 public:
  LocalSolver(const SelectionProgram& sp, const PatchCollection& pc, const SelectionSolveOptions& o,
              const std::vector<double>& start)
      : sp_(sp),
        ip_(sp.program),
        pc_(pc),
        o_(o),
        nc_(ip_.numCols()),
        nr_(ip_.numRows()),
        np_(static_cast<int>(sp.patchColumn.size())),
        byCol_(compress(nc_, ip_.entryCol, ip_.entryRow, ip_.entryValue)),
        byRow_(compress(nr_, ip_.entryRow, ip_.entryCol, ip_.entryValue)),
        patchOfCol_(static_cast<std::size_t>(nc_), -1),
        x_(start.empty() ? std::vector<double>(static_cast<std::size_t>(nc_), 0.0) : start),
        z_(static_cast<std::size_t>(np_), 0.0),
        lower_(ip_.colLower),
        upper_(ip_.colUpper),
        local_(static_cast<std::size_t>(nc_), -1),
        rowIn_(static_cast<std::size_t>(nr_), 0),
        coupling_(static_cast<std::size_t>(nr_), 0),
        fixed_(static_cast<std::size_t>(np_), 0) {
    for (const int row : sp.budgetRows) coupling_[static_cast<std::size_t>(row)] = 1;
    for (int p = 0; p < np_; ++p) {
      patchOfCol_[static_cast<std::size_t>(col(p))] = p;
      z_[static_cast<std::size_t>(p)] = x_[static_cast<std::size_t>(col(p))];
    }
  }

  /// Splits the patches into blocks; returns Σ over the blocks of their free columns / all columns.
  double splitIntoBlocks() {
    partition();
    double free = 0;
    for (const auto& own : core_) {
      gather(own, 1);
      free += static_cast<double>(cols_.size());
      release();
    }
    return free / std::max(1, nc_);
  }

  /// The relaxation by block coordinate descent from the feasible point 0 (after splitIntoBlocks()).
  void relaxByBlocks(SelectionResult& r) {
    const auto t0 = std::chrono::steady_clock::now();
    r.blocks = static_cast<int>(core_.size());
    double previous = 0;
    for (int s = 0; s < std::max(1, o_.blockSweeps); ++s) {
      for (const auto& own : core_) {
        const auto sub = build(own, 1);
        const int status = coin::runClp(*sub, o_.method);
        if (status != 0) fail("the relaxation of a block", status);
        r.iterations += sub->numberIterations();
        take(*sub);
        release();
      }
      r.sweeps = s + 1;
      const double now = objective();
      if (s > 0 && previous - now <= 1e-6 * std::max(1.0, std::abs(now))) break;
      previous = now;
    }
    r.relaxationSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.objective = objective();
    r.fractional = countFractional(z_, o_.integralityTolerance);
    r.integral = r.fractional == 0;
  }

  /// The rounding of Sec. 3.4 with local re-solves: fix the largest fractional patches next to
  /// the patches at 1 (else anywhere), then re-solve only the program of their neighbourhood,
  /// `roundingHops` rows deep, with every other column kept. Repeats until no patch is
  /// fractional; a batch that makes its program infeasible falls back to its first patch.
  void round(SelectionResult& r) {
    const double tol = o_.integralityTolerance;
    neighbours_.resize(static_cast<std::size_t>(np_));
    onesAround_.assign(static_cast<std::size_t>(np_), 0);
    atOne_.assign(static_cast<std::size_t>(np_), 0);
    for (int p = 0; p < np_; ++p) {
      auto& nb = neighbours_[static_cast<std::size_t>(p)];
      const auto& P = pc_.patches[static_cast<std::size_t>(p)];
      for (const auto& [c, sign] : P.curves) {
        for (const int q : pc_.leftPatches[static_cast<std::size_t>(c)]) nb.push_back(q);
        for (const int q : pc_.rightPatches[static_cast<std::size_t>(c)]) nb.push_back(q);
      }
      for (const int v : P.corners) {
        for (const int q : pc_.vertexPatches[static_cast<std::size_t>(v)]) nb.push_back(q);
      }
      std::sort(nb.begin(), nb.end());
      nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
    }
    for (int p = 0; p < np_; ++p) updateOne(p);
    for (;;) {
      std::vector<int> pool, near;
      for (int p = 0; p < np_; ++p) {
        const double v = z_[static_cast<std::size_t>(p)];
        if (!(v > tol && v < 1 - tol) || fixed_[static_cast<std::size_t>(p)]) continue;
        pool.push_back(p);
        if (onesAround_[static_cast<std::size_t>(p)] > 0) near.push_back(p);
      }
      if (pool.empty()) break;
      if (static_cast<int>(r.rounding.size()) >= o_.maxRoundingSteps)
        throw SolverError("patch selection: rounding did not finish");
      std::vector<int> batch =
          roundingBatch(near.empty() ? pool : near, pc_, z_, o_.roundingBatch > 0 ? o_.roundingBatch : 1);
      RoundingStep rs;
      rs.patch = batch.front();
      rs.value = z_[static_cast<std::size_t>(rs.patch)];
      std::vector<int> zeroed = fix(batch);
      auto sub = build(batch, o_.roundingHops);
      int status = coin::runClp(*sub, o_.method);
      if (status != 0 && batch.size() > 1) {
        release();
        unfix(batch, zeroed);
        batch = {rs.patch};
        zeroed = fix(batch);
        sub = build(batch, o_.roundingHops);
        status = coin::runClp(*sub, o_.method);
      }
      if (status != 0) {
        throw SolverError("patch selection: after fixing patch " + std::to_string(rs.patch) + " to 1 (step " +
                          std::to_string(r.rounding.size() + 1) + "), the LP is " + clpStatusName(status) +
                          "; rounding failed. Use the exact mode (Cbc) for this instance");
      }
      rs.batch = static_cast<int>(batch.size());
      take(*sub);
      for (const int c : cols_) {
        if (const int p = patchOfCol_[static_cast<std::size_t>(c)]; p >= 0) updateOne(p);
      }
      release();
      rs.objective = objective();
      rs.fractional = countFractional(z_, tol);
      r.rounding.push_back(rs);
    }
  }

  /// Checks the point and fills the result's final fields.
  void finish(SelectionResult& r) const {
    checkFeasible();
    r.finalObjective = objective();
    r.patchValue = z_;
    r.selected.clear();
    for (int p = 0; p < np_; ++p) {
      if (z_[static_cast<std::size_t>(p)] >= 1 - o_.integralityTolerance) r.selected.push_back(p);
    }
  }

 private:
  [[nodiscard]] int col(int p) const { return sp_.patchColumn[static_cast<std::size_t>(p)]; }

  /// Breadth-first growth over the rows from the columns `sources`: each column's distance (in
  /// rows crossed, kFar when unreached) and the index of the source it grew from.
  std::pair<std::vector<int>, std::vector<int>> grow(const std::vector<int>& sources) const {
    std::vector<int> d(static_cast<std::size_t>(nc_), kFar), from(static_cast<std::size_t>(nc_), -1);
    std::vector<char> seen(static_cast<std::size_t>(nr_), 0);
    std::deque<int> queue;
    for (std::size_t s = 0; s < sources.size(); ++s) {
      const auto c = static_cast<std::size_t>(sources[s]);
      if (d[c] == 0) continue;
      d[c] = 0;
      from[c] = static_cast<int>(s);
      queue.push_back(sources[s]);
    }
    while (!queue.empty()) {
      const int c = queue.front();
      queue.pop_front();
      for (int k = byCol_.begin(c); k < byCol_.end(c); ++k) {
        const int row = byCol_.index[static_cast<std::size_t>(k)];
        if (seen[static_cast<std::size_t>(row)]) continue;
        seen[static_cast<std::size_t>(row)] = 1;
        for (int j = byRow_.begin(row); j < byRow_.end(row); ++j) {
          const auto c2 = static_cast<std::size_t>(byRow_.index[static_cast<std::size_t>(j)]);
          if (d[c2] != kFar) continue;
          d[c2] = d[static_cast<std::size_t>(c)] + 1;
          from[c2] = from[static_cast<std::size_t>(c)];
          queue.push_back(static_cast<int>(c2));
        }
      }
    }
    return {std::move(d), std::move(from)};
  }

  /// Farthest-first seeds, then each patch joins its nearest seed's block (ties: earlier seed).
  /// Every connected part of the program gets a seed of its own, beyond the np / blockPatches
  /// seeds that the parts share out by distance.
  void partition() {
    const int wanted = std::max(1, static_cast<int>(std::lround(static_cast<double>(np_) / o_.blockPatches)));
    auto farthest = [&](const std::vector<int>& d) {
      int best = 0;
      for (int p = 1; p < np_; ++p) {
        if (d[static_cast<std::size_t>(col(p))] > d[static_cast<std::size_t>(col(best))]) best = p;
      }
      return best;
    };
    std::vector<int> seeds{farthest(grow({col(0)}).first)};
    std::vector<int> nearest = grow({col(seeds[0])}).first;
    int counted = 1;  // seeds within a component already seeded: a new component's first is free
    for (;;) {
      const int next = farthest(nearest);
      const bool unreached = nearest[static_cast<std::size_t>(col(next))] == kFar;
      if (!unreached && counted >= wanted) break;
      if (!unreached) ++counted;
      if (nearest[static_cast<std::size_t>(col(next))] == 0) break;  // every patch is a seed
      seeds.push_back(next);
      const std::vector<int> d = grow({col(next)}).first;
      for (std::size_t c = 0; c < nearest.size(); ++c) nearest[c] = std::min(nearest[c], d[c]);
    }
    std::vector<int> seedColumns;
    for (const int p : seeds) seedColumns.push_back(col(p));
    const std::vector<int> owner = grow(seedColumns).second;
    core_.assign(seeds.size(), {});
    for (int p = 0; p < np_; ++p) core_[static_cast<std::size_t>(owner[static_cast<std::size_t>(col(p))])].push_back(p);
    core_.erase(std::remove_if(core_.begin(), core_.end(), [](const auto& c) { return c.empty(); }), core_.end());
  }

  bool isFree(int c) const { return local_[static_cast<std::size_t>(c)] >= 0; }

  void addFree(int c) {
    if (isFree(c)) return;
    local_[static_cast<std::size_t>(c)] = static_cast<int>(cols_.size());
    cols_.push_back(c);
  }

  /// Frees the patches `own` and those up to `hops` rows away, with the auxiliary columns of
  /// every row these touch (closed: all rows of a free column are in), except the columns of a
  /// budget row (SelectionProgram::budgetRows), which keep their values: fills cols_ and rows_.
  void gather(const std::vector<int>& own, int hops) {
    if (!cols_.empty() || !rows_.empty()) throw std::logic_error("patch selection: a local program was not released");
    std::vector<int> frontier;
    for (const int p : own) {
      if (!isFree(col(p))) frontier.push_back(p);
      addFree(col(p));
    }
    for (int h = 0; h < hops; ++h) {
      std::vector<int> next;
      for (const int p : frontier) {
        for (int k = byCol_.begin(col(p)); k < byCol_.end(col(p)); ++k) {
          const int row = byCol_.index[static_cast<std::size_t>(k)];
          for (int j = byRow_.begin(row); j < byRow_.end(row); ++j) {
            const int c2 = byRow_.index[static_cast<std::size_t>(j)];
            const int q = patchOfCol_[static_cast<std::size_t>(c2)];
            if (q < 0 || isFree(c2)) continue;
            addFree(c2);
            next.push_back(q);
          }
        }
      }
      frontier = std::move(next);
    }
    for (std::size_t i = 0; i < cols_.size(); ++i) {
      const int c = cols_[i];
      for (int k = byCol_.begin(c); k < byCol_.end(c); ++k) {
        const int row = byCol_.index[static_cast<std::size_t>(k)];
        if (rowIn_[static_cast<std::size_t>(row)]) continue;
        rowIn_[static_cast<std::size_t>(row)] = 1;
        rows_.push_back(row);
        if (coupling_[static_cast<std::size_t>(row)]) continue;  // a surface's budget: its other units stay
        for (int j = byRow_.begin(row); j < byRow_.end(row); ++j) {
          const int c2 = byRow_.index[static_cast<std::size_t>(j)];
          if (patchOfCol_[static_cast<std::size_t>(c2)] < 0) addFree(c2);
        }
      }
    }
  }

  /// The program of gather(own, hops). The other columns keep their values, which move into the
  /// row bounds.
  std::unique_ptr<ClpSimplex> build(const std::vector<int>& own, int hops) {
    gather(own, hops);
    if (!wholeLoaded_) {  // only once a local program is solved: a split over the overlap limit needs none
      coin::loadClp(whole_, ip_);
      wholeLoaded_ = true;
    }
    auto sub = std::make_unique<ClpSimplex>(&whole_, static_cast<int>(rows_.size()), rows_.data(),
                                            static_cast<int>(cols_.size()), cols_.data());
    sub->setLogLevel(0);
    for (std::size_t i = 0; i < cols_.size(); ++i) {
      const auto c = static_cast<std::size_t>(cols_[i]);
      sub->setColumnBounds(static_cast<int>(i), toCoin(lower_[c]), toCoin(upper_[c]));
    }
    for (std::size_t i = 0; i < rows_.size(); ++i) {
      const int row = rows_[i];
      double fixed = 0, freeLeast = 0, freeMost = 0;  // kept activity; the free part's range
      for (int j = byRow_.begin(row); j < byRow_.end(row); ++j) {
        const auto c = static_cast<std::size_t>(byRow_.index[static_cast<std::size_t>(j)]);
        const double a = byRow_.value[static_cast<std::size_t>(j)];
        if (!isFree(static_cast<int>(c))) {
          fixed += a * x_[c];
        } else {
          freeLeast += std::min(a * lower_[c], a * upper_[c]);
          freeMost += std::max(a * lower_[c], a * upper_[c]);
        }
      }
      // The kept values carry the simplex's tolerance: kept values summing to 1 + 1e-7 would
      // leave a packing row's free columns no room. An inequality is therefore never tighter
      // than its free part can meet (in partial mode only that tolerance can make it so: a
      // patch fixed at 1 has its overlaps at 0). An equality has its own free deviation
      // columns and stays exact.
      const double lo = ip_.rowLower[static_cast<std::size_t>(row)], hi = ip_.rowUpper[static_cast<std::size_t>(row)];
      double subLo = lo == -IntegerProgram::kInf ? lo : lo - fixed,
             subHi = hi == IntegerProgram::kInf ? hi : hi - fixed;
      if (lo != hi) {
        if (subLo != -IntegerProgram::kInf) subLo = std::min(subLo, freeMost);
        if (subHi != IntegerProgram::kInf) subHi = std::max(subHi, freeLeast);
      }
      sub->setRowBounds(static_cast<int>(i), toCoin(subLo), toCoin(subHi));
    }
    return sub;
  }

  /// Copies the block's solution into the whole program's point.
  void take(const ClpSimplex& sub) {
    const double* v = sub.primalColumnSolution();
    for (std::size_t i = 0; i < cols_.size(); ++i) {
      const auto c = static_cast<std::size_t>(cols_[i]);
      const double value = std::clamp(v[i], lower_[c], upper_[c]);
      x_[c] = value;
      const int p = patchOfCol_[c];
      if (p >= 0) z_[static_cast<std::size_t>(p)] = value;
    }
  }

  void release() {
    for (const int c : cols_) local_[static_cast<std::size_t>(c)] = -1;
    for (const int row : rows_) rowIn_[static_cast<std::size_t>(row)] = 0;
    cols_.clear();
    rows_.clear();
  }

  [[nodiscard]] double objective() const {
    double s = 0;
    for (int c = 0; c < nc_; ++c) s += ip_.objective[static_cast<std::size_t>(c)] * x_[static_cast<std::size_t>(c)];
    return s;
  }

  [[noreturn]] static void fail(const std::string& what, int status) {
    throw SolverError("patch selection: " + what + " is " + clpStatusName(status));
  }

  /// Fixes the batch at 1 and, when overlapping pairs share rows, the patches overlapping it at
  /// 0; returns the columns given upper bound 0.
  std::vector<int> fix(const std::vector<int>& batch) {
    std::vector<int> zeroed;
    for (const int q : batch) {
      fixed_[static_cast<std::size_t>(q)] = 1;
      lower_[static_cast<std::size_t>(col(q))] = 1;
    }
    if (!sp_.overlapsExcluded) return zeroed;
    for (const int q : batch) {
      for (const int cell : pc_.patches[static_cast<std::size_t>(q)].cells) {
        for (const int other : pc_.cellPatches[static_cast<std::size_t>(cell)]) {
          const auto c = static_cast<std::size_t>(col(other));
          if (fixed_[static_cast<std::size_t>(other)] || !(upper_[c] > 0)) continue;
          upper_[c] = 0;
          zeroed.push_back(static_cast<int>(c));
        }
      }
    }
    return zeroed;
  }

  void unfix(const std::vector<int>& batch, const std::vector<int>& zeroed) {
    for (const int q : batch) {
      fixed_[static_cast<std::size_t>(q)] = 0;
      lower_[static_cast<std::size_t>(col(q))] = ip_.colLower[static_cast<std::size_t>(col(q))];
    }
    for (const int c : zeroed) upper_[static_cast<std::size_t>(c)] = ip_.colUpper[static_cast<std::size_t>(c)];
  }

  /// Keeps onesAround_ (neighbours at 1) current after patch p's value changed.
  void updateOne(int p) {
    const char one = z_[static_cast<std::size_t>(p)] >= 1 - o_.integralityTolerance ? 1 : 0;
    if (one == atOne_[static_cast<std::size_t>(p)]) return;
    atOne_[static_cast<std::size_t>(p)] = one;
    for (const int q : neighbours_[static_cast<std::size_t>(p)])
      onesAround_[static_cast<std::size_t>(q)] += one ? 1 : -1;
  }

  /// Every row within 1e-5 (relative): each local program kept its rows up to the tolerances.
  void checkFeasible() const {
    for (int row = 0; row < nr_; ++row) {
      double a = 0, scale = 1;
      for (int j = byRow_.begin(row); j < byRow_.end(row); ++j) {
        const double term = byRow_.value[static_cast<std::size_t>(j)] *
                            x_[static_cast<std::size_t>(byRow_.index[static_cast<std::size_t>(j)])];
        a += term;
        scale = std::max(scale, std::abs(term));
      }
      const double slack = 1e-5 * scale;
      if (a < ip_.rowLower[static_cast<std::size_t>(row)] - slack ||
          a > ip_.rowUpper[static_cast<std::size_t>(row)] + slack) {
        throw SolverError("patch selection by local programs: the solution violates row " + ip_.rowNames.at(row) +
                          " (internal error)");
      }
    }
  }

  const SelectionProgram& sp_;
  const IntegerProgram& ip_;
  const PatchCollection& pc_;
  const SelectionSolveOptions& o_;
  int nc_, nr_, np_;
  Compressed byCol_, byRow_;
  std::vector<int> patchOfCol_;
  std::vector<double> x_, z_, lower_, upper_;
  std::vector<int> local_;
  std::vector<char> rowIn_;
  std::vector<char> coupling_;    // rows whose other columns a local program keeps (SelectionProgram::budgetRows)
  std::vector<int> cols_, rows_;  // the current block's program
  std::vector<char> fixed_;       // fixed at 1 by rounding
  std::vector<std::vector<int>> neighbours_;  // patches sharing a curve or a corner
  std::vector<int> onesAround_;               // of them, how many are at 1
  std::vector<char> atOne_;
  std::vector<std::vector<int>> core_;  // the blocks' own patches
  ClpSimplex whole_;                    // the whole program, which local programs are cut from (loaded by build())
  bool wholeLoaded_ = false;
};

}  // namespace

bool decomposesSelection(const SelectionProgram& sp, const SelectionSolveOptions& o) {
  const IntegerProgram& ip = sp.program;
  if (sp.mode != SelectionMode::Partial || o.decomposeAbove <= 0 || o.blockPatches <= 0 ||
      static_cast<int>(sp.patchColumn.size()) <= o.decomposeAbove)
    return false;
  for (int c = 0; c < ip.numCols(); ++c) {
    if (!(ip.colLower[static_cast<std::size_t>(c)] <= 0 && ip.colUpper[static_cast<std::size_t>(c)] >= 0)) return false;
  }
  for (int r = 0; r < ip.numRows(); ++r) {
    if (!(ip.rowLower[static_cast<std::size_t>(r)] <= 0 && ip.rowUpper[static_cast<std::size_t>(r)] >= 0)) return false;
  }
  return true;
}

std::optional<SelectionResult> solveSelectionByBlocks(const SelectionProgram& sp, const PatchCollection& pc,
                                                      const SelectionSolveOptions& o, double& overlap) {
  const auto t0 = std::chrono::steady_clock::now();
  LocalSolver solver(sp, pc, o, {});
  overlap = solver.splitIntoBlocks();
  if (o.maxBlockOverlap > 0 && overlap > o.maxBlockOverlap) return std::nullopt;
  SelectionResult r;
  r.variables = sp.program.numCols();
  r.constraints = sp.program.numRows();
  r.status = "optimal";
  r.blockOverlap = overlap;
  solver.relaxByBlocks(r);
  if (!r.integral && o.round) solver.round(r);
  solver.finish(r);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

void roundLocally(const SelectionProgram& sp, const PatchCollection& pc, const SelectionSolveOptions& o,
                  const std::vector<double>& relaxation, SelectionResult& r) {
  LocalSolver solver(sp, pc, o, relaxation);
  solver.round(r);
  solver.finish(r);
}

}  // namespace nrg::detail
