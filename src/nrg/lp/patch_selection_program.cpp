// Builders of the patch-selection integer programs, eq. 11 (complete) and eq. 14 (partial), of
// Huang, Guibas & Mitra, "Near-Regular Structure Discovery Using Linear Programming", TOG 2014.
#include "nrg/lp/patch_selection_program.h"

#include "nrg/core/errors.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

namespace nrg {

namespace {

std::string tag(const char* what, int id) {
  return std::string(what) + std::to_string(id);
}

}  // namespace

SelectionProgram buildSelectionProgram(const PatchCollection& pc, const SelectionProgramOptions& o) {
  if (pc.patches.empty()) throw InvalidInputError("the patch collection is empty: there is nothing to select");
  if (pc.leftPatches.size() != pc.curves.size() || pc.vertexPatches.size() != pc.vertices.size() ||
      static_cast<int>(pc.cellPatches.size()) != pc.numCells) {
    throw InvalidInputError("the patch collection's incidences are not built (call buildIncidences())");
  }
  if (!(o.lambdaV >= 0) || !(o.lambdaC >= 0) || !(o.eta > 0) ||
      !(o.uniquenessFraction > 0 && o.uniquenessFraction <= 1) || !(o.countWeight >= 0)) {
    throw InvalidInputError(
        "selection program: need λ_v ≥ 0, λ_c ≥ 0, η > 0, γ ≥ 0 and a uniqueness fraction in (0, 1]");
  }
  SelectionProgram sp;
  sp.mode = o.mode;
  IntegerProgram& ip = sp.program;
  const bool complete = o.mode == SelectionMode::Complete;
  const auto np = static_cast<int>(pc.patches.size()), nv = static_cast<int>(pc.vertices.size()),
             nc = static_cast<int>(pc.curves.size());

  // z_P: cost −w_P, or −w_P (area_P / Ā + γ) / (1 + γ).
  double areaScale = 0;
  if (o.reward == PatchReward::ScoreTimesArea) {
    std::vector<double> areas;
    for (const auto& p : pc.patches) {
      if (p.area > 0) areas.push_back(p.area);
    }
    if (!areas.empty()) {
      std::nth_element(areas.begin(), areas.begin() + static_cast<std::ptrdiff_t>(areas.size() / 2), areas.end());
      areaScale = 1.0 / areas[areas.size() / 2];
    }
  }
  sp.patchColumn.resize(static_cast<std::size_t>(np));
  sp.patchReward.resize(static_cast<std::size_t>(np));
  for (int p = 0; p < np; ++p) {
    const auto& patch = pc.patches[static_cast<std::size_t>(p)];
    const double reward =
        areaScale > 0 ? patch.score * (patch.area * areaScale + o.countWeight) / (1 + o.countWeight) : patch.score;
    sp.patchReward[static_cast<std::size_t>(p)] = reward;
    sp.patchColumn[static_cast<std::size_t>(p)] = ip.addColumn(0, 1, -reward, true, tag("z", p));
  }

  // Curve weights: w_c = min(max_L w_P, max_R w_P) (partial), used for interior curves only.
  sp.curveWeight.assign(static_cast<std::size_t>(nc), 0.0);
  for (int c = 0; c < nc; ++c) {
    const auto& L = pc.leftPatches[static_cast<std::size_t>(c)];
    const auto& R = pc.rightPatches[static_cast<std::size_t>(c)];
    if (pc.curves[static_cast<std::size_t>(c)].boundary || (L.empty() && R.empty())) continue;
    if (complete) {
      sp.curveWeight[static_cast<std::size_t>(c)] = 1;
      continue;
    }
    double wl = 0, wr = 0;
    for (int p : L) wl = std::max(wl, pc.patches[static_cast<std::size_t>(p)].score);
    for (int p : R) wr = std::max(wr, pc.patches[static_cast<std::size_t>(p)].score);
    sp.curveWeight[static_cast<std::size_t>(c)] = (L.empty() || R.empty()) ? 0.0 : std::min(wl, wr);
  }

  // Vertex weights: 0 on the boundary; else 1 (complete) or the least w_c of the incident curves.
  sp.vertexWeight.assign(static_cast<std::size_t>(nv), 0.0);
  sp.vertexColumn.assign(static_cast<std::size_t>(nv), -1);
  for (int v = 0; v < nv; ++v) {
    if (pc.vertices[static_cast<std::size_t>(v)].boundary || pc.vertexPatches[static_cast<std::size_t>(v)].empty())
      continue;
    if (complete) {
      sp.vertexWeight[static_cast<std::size_t>(v)] = 1;
    } else {
      double w = 1;
      bool any = false;
      for (int c : pc.vertexCurves[static_cast<std::size_t>(v)]) {
        if (pc.leftPatches[static_cast<std::size_t>(c)].empty() && pc.rightPatches[static_cast<std::size_t>(c)].empty())
          continue;
        w = std::min(
            w, pc.curves[static_cast<std::size_t>(c)].boundary ? 0.0 : sp.curveWeight[static_cast<std::size_t>(c)]);
        any = true;
      }
      sp.vertexWeight[static_cast<std::size_t>(v)] = any ? w : 0.0;
    }
  }

  // The vertex term, only where its weight is positive: with w_v = 0, x_v has no cost and
  // x_v = 1 satisfies its rows for any z, so x_v and its rows would not change the program.
  // Per closed surface with χ > 0, the free defect columns u_v of its vertices (forcedDefectsFree).
  std::vector<std::vector<std::pair<int, double>>> budget(pc.closedEuler.size());
  if (o.lambdaV > 0) {
    for (int v = 0; v < nv; ++v) {
      const double w = sp.vertexWeight[static_cast<std::size_t>(v)];
      if (pc.vertexPatches[static_cast<std::size_t>(v)].empty() || !(w > 0)) continue;
      const int x = ip.addColumn(0, 1, 0, true, tag("x", v));
      sp.vertexColumn[static_cast<std::size_t>(v)] = x;
      // z_P ≤ x_v (eq. 9).
      for (int p : pc.vertexPatches[static_cast<std::size_t>(v)]) {
        ip.addRow(-IntegerProgram::kInf, 0, {{sp.patchColumn[static_cast<std::size_t>(p)], 1.0}, {x, -1.0}},
                  tag("corner_p", p) + "_v" + std::to_string(v));
      }
      // λ_v w_v |Σ_{P ∈ A(v)} z_P − η x_v| (eq. 8), as Σ z_P − η x_v = t⁺ − t⁻ with t± ≥ 0 at
      // that cost each: one equality row, which the dual simplex solves faster than the two
      // inequalities t_v ≥ ±(Σ z_P − η x_v) of the same program.
      const int tp = ip.addColumn(0, IntegerProgram::kInf, o.lambdaV * w, false, tag("tvp", v));
      const int tm = ip.addColumn(0, IntegerProgram::kInf, o.lambdaV * w, false, tag("tvm", v));
      std::vector<std::pair<int, double>> row{{x, -o.eta}, {tp, -1.0}, {tm, 1.0}};
      for (int p : pc.vertexPatches[static_cast<std::size_t>(v)])
        row.emplace_back(sp.patchColumn[static_cast<std::size_t>(p)], 1.0);
      // A forced defect: a free u_v ≤ x_v that takes up a deficit.
      const int surface = pc.vertices[static_cast<std::size_t>(v)].closedSurface;
      if (o.forcedDefectsFree && surface >= 0 && pc.closedEuler[static_cast<std::size_t>(surface)] > 0) {
        const int u = ip.addColumn(0, 1, 0, false, tag("defect", v));
        row.emplace_back(u, 1.0);
        ip.addRow(-IntegerProgram::kInf, 0, {{u, 1.0}, {x, -1.0}}, tag("defect_v", v));
        budget[static_cast<std::size_t>(surface)].emplace_back(u, 1.0);
      }
      ip.addRow(0, 0, row, tag("valence", v));
    }
  }
  // Σ_{v on the surface} u_v ≤ η χ.
  for (std::size_t k = 0; k < budget.size(); ++k) {
    if (budget[k].empty()) continue;
    sp.budgetRows.push_back(
        ip.addRow(-IntegerProgram::kInf, o.eta * pc.closedEuler[k], budget[k], tag("defects_s", static_cast<int>(k))));
  }

  // Curves: Σ_L z − Σ_R z = 0 (eq. 10), or the penalty λ_c w_c |Σ_L z − Σ_R z| (eq. 12).
  for (int c = 0; c < nc; ++c) {
    const auto& L = pc.leftPatches[static_cast<std::size_t>(c)];
    const auto& R = pc.rightPatches[static_cast<std::size_t>(c)];
    if (pc.curves[static_cast<std::size_t>(c)].boundary || (L.empty() && R.empty())) continue;
    std::vector<std::pair<int, double>> d;
    for (int p : L) d.emplace_back(sp.patchColumn[static_cast<std::size_t>(p)], 1.0);
    for (int p : R) d.emplace_back(sp.patchColumn[static_cast<std::size_t>(p)], -1.0);
    if (complete) {
      ip.addRow(0, 0, d, tag("curve", c));
      continue;
    }
    const double w = sp.curveWeight[static_cast<std::size_t>(c)];
    if (!(w > 0) || o.lambdaC == 0) continue;
    // λ_c w_c |Σ_L z − Σ_R z| as Σ_L z − Σ_R z = s⁺ − s⁻ (as for the vertex term).
    const int sp1 = ip.addColumn(0, IntegerProgram::kInf, o.lambdaC * w, false, tag("scp", c));
    const int sm1 = ip.addColumn(0, IntegerProgram::kInf, o.lambdaC * w, false, tag("scm", c));
    d.emplace_back(sp1, -1.0);
    d.emplace_back(sm1, 1.0);
    ip.addRow(0, 0, d, tag("curve", c));
  }

  // Uniqueness, per cell group.
  std::vector<int> groups = pc.cellGroupStart.empty() ? std::vector<int>{0} : pc.cellGroupStart;
  if (groups.front() != 0) groups.insert(groups.begin(), 0);  // cells before the first start: a group too
  groups.push_back(pc.numCells);
  // Overlapping patches share a row when every covered cell has one (partial, fraction 1).
  bool everyCoveredCell = !complete;
  for (std::size_t g = 0; g + 1 < groups.size(); ++g) {
    std::vector<int> covered;
    for (int f = groups[g]; f < groups[g + 1]; ++f) {
      if (!pc.cellPatches[static_cast<std::size_t>(f)].empty()) covered.push_back(f);
    }
    if (covered.empty()) {
      if (complete)
        throw InvalidInputError("complete selection: no candidate patch covers cell group " + std::to_string(g));
      continue;
    }
    std::vector<int> chosen;
    if (complete) {
      chosen.push_back(covered.front());  // f_0: the smallest covered cell
    } else {
      const double stride = 1.0 / o.uniquenessFraction;
      const auto count =
          static_cast<std::size_t>(std::max(1.0, std::floor(static_cast<double>(covered.size()) / stride)));
      for (std::size_t k = 0; k < count; ++k) {
        const auto i =
            static_cast<std::size_t>((static_cast<double>(k) + 0.5) * stride + o.sampleOffset) % covered.size();
        chosen.push_back(covered[i]);
      }
      if (o.uniqueness == UniquenessCells::SampleAndOverlaps) {
        sp.overlapsExcluded = true;
        // For each pair of overlapping candidates, the smallest cell both cover.
        std::vector<int> stamp(static_cast<std::size_t>(np), -1);
        for (int p = 0; p < np; ++p) {
          for (int f : pc.patches[static_cast<std::size_t>(p)].cells) {
            if (f < groups[g] || f >= groups[g + 1]) continue;
            bool needed = false;
            for (int q : pc.cellPatches[static_cast<std::size_t>(f)]) {
              if (q > p && stamp[static_cast<std::size_t>(q)] != p) {
                stamp[static_cast<std::size_t>(q)] = p;
                needed = true;
              }
            }
            if (needed) chosen.push_back(f);
          }
        }
      }
      std::sort(chosen.begin(), chosen.end());
      chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
      everyCoveredCell = everyCoveredCell && chosen.size() == covered.size();  // chosen ⊆ covered
    }
    std::set<std::vector<int>> seen;  // a row whose patch set repeats an earlier one's adds nothing
    for (int f : chosen) {
      if (!complete && !seen.insert(pc.cellPatches[static_cast<std::size_t>(f)]).second) continue;
      std::vector<std::pair<int, double>> terms;
      for (int p : pc.cellPatches[static_cast<std::size_t>(f)])
        terms.emplace_back(sp.patchColumn[static_cast<std::size_t>(p)], 1.0);
      ip.addRow(complete ? 1.0 : -IntegerProgram::kInf, 1.0, terms, tag("unique_f", f));
      sp.uniquenessCells.push_back(f);
    }
  }
  if (everyCoveredCell) sp.overlapsExcluded = true;
  return sp;
}

}  // namespace nrg
