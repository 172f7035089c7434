// `nrg edit`: structure-preserving editing (Sec. 5): replace the base texel of a structure, or
// swap the base texels of two.
#include "commands.h"

#include "nrg/core/atomic_file.h"
#include "nrg/core/errors.h"
#include "nrg/edit/edit_check.h"
#include "nrg/edit/row_removal.h"
#include "nrg/edit/texel_swap.h"
#include "nrg/mesh/mesh_io.h"
#include "nrg/texel/texel_output.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

namespace nrg::cli {

namespace {

struct ReplaceSettings {
  std::string mesh, texels, with, out;
  bool json = false;
  TexelReplaceOptions options;
};

struct RemoveRowSettings {
  std::string mesh, texels, out;
  bool json = false;
  RowRemovalOptions options;
};

struct SwapSettings {
  std::string a, b, texelsA, texelsB, outA, outB;
  bool json = false;
  TexelReplaceOptions options;
};

// Refuses an output path that cannot be written (unknown format, missing folder) before any work.
void checkOutputPath(const std::string& path) {
  (void)formatFromPath(path);
  requireOutputFolderOf(path);
}

// Checks an edited surface and writes it, or throws with the reason (nothing is written).
EditCheck checkAndWrite(const LoadedMesh& m, const Positions& V, const std::string& out) {
  EditCheck c = checkEditedSurface(m.mesh, V, out);
  if (!c.ok) throw InvalidInputError(c.message + " (nothing was written)");
  writeMesh(out, V, m.mesh.F());
  return c;
}

nlohmann::json summaryJson(const TexelReplaceResult& r, const EditCheck& c, const TexelResult& t,
                           const std::string& out) {
  nlohmann::json timings = nlohmann::json::object();
  for (const auto& [stage, s] : r.timings) timings[stage] = s;
  double rigid = 0, registered = 0;
  for (const TexelCorrespondence& x : r.correspondence.texels) {
    rigid = std::max(rigid, x.rigidResidual);
    registered = std::max(registered, x.registeredResidual);
  }
  return {{"out", out},
          {"texels", t.texels.size()},
          {"edited_texels", r.editedTexels},
          {"free_vertices", r.freeVertices},
          {"matched_vertices", r.matchedVertices},
          {"max_displacement", r.maxDisplacement},
          {"spacing", t.spacing},
          {"residual", r.residual},
          {"registration", {{"max_rigid_residual", rigid}, {"max_registered_residual", registered}}},
          {"self_intersections", {{"input", c.inputIntersections}, {"output", c.outputIntersections}}},
          {"timings", timings}};
}

std::string summaryText(const TexelReplaceResult& r, const EditCheck& c, const TexelResult& t, const std::string& out) {
  char buf[768];
  std::snprintf(buf, sizeof buf,
                "edited:    %d of %zu texels; %d vertices solved, %d of them matched to the base texel\n"
                "moved:     at most %.4g (%.2f%% of the spacing %.4g)\n"
                "checks:    valid mesh; %lld self-intersecting face pairs (input %lld)\n"
                "wrote:     %s\n",
                r.editedTexels, t.texels.size(), r.freeVertices, r.matchedVertices, r.maxDisplacement,
                100 * r.maxDisplacement / t.spacing, t.spacing, static_cast<long long>(c.outputIntersections),
                static_cast<long long>(c.inputIntersections), out.c_str());
  return buf;
}

int runReplace(const ReplaceSettings& s, const GlobalOptions& g) {
  const Console console(g);
  checkOutputPath(s.out);
  const LoadedMesh m = loadMesh(s.mesh);
  const TexelResult t = readTexelFiles(s.texels, m);
  const LoadedMesh fresh = loadMesh(s.with);
  // The same connectivity as base_texel.ply: new positions as they are; otherwise resampled.
  const bool same =
      fresh.mesh.F().rows() == t.baseF.rows() && fresh.mesh.V().rows() == t.baseV.rows() && fresh.mesh.F() == t.baseF;
  if (!same)
    console.note(s.with + " has another connectivity than the base texel: resampling it along the base texel's normal");
  const Positions newBase =
      same ? Positions(fresh.mesh.V()) : resampleBaseTexel(t.baseV, t.baseF, fresh.mesh.V(), fresh.mesh.F());
  console.progress("replacing the base texel of " + std::to_string(t.texels.size()) + " texels ...");
  const TexelReplaceResult r = replaceBaseTexel(m.mesh, t, t.baseV, t.baseF, newBase, s.options);
  console.endProgress();
  const EditCheck c = checkAndWrite(m, r.V, s.out);
  if (s.json) {
    nlohmann::json j = summaryJson(r, c, t, s.out);
    j["resampled"] = !same;
    std::cout << j.dump(2) << '\n';
  } else {
    std::cout << summaryText(r, c, t, s.out);
  }
  return kOk;
}

int runSwap(const SwapSettings& s, const GlobalOptions& g) {
  const Console console(g);
  checkOutputPath(s.outA);
  checkOutputPath(s.outB);
  const LoadedMesh a = loadMesh(s.a), b = loadMesh(s.b);
  const TexelResult ta = readTexelFiles(s.texelsA, a), tb = readTexelFiles(s.texelsB, b);
  console.progress("swapping the base texels ...");
  const TexelSwapResult r = swapBaseTexels(a.mesh, ta, b.mesh, tb, s.options);
  console.endProgress();
  const EditCheck ca = checkEditedSurface(a.mesh, r.a.V, s.outA), cb = checkEditedSurface(b.mesh, r.b.V, s.outB);
  if (!ca.ok || !cb.ok) throw InvalidInputError((ca.ok ? cb.message : ca.message) + " (nothing was written)");
  // Both or neither: A is taken back when B cannot be written.
  writeMesh(s.outA, r.a.V, a.mesh.F());
  try {
    writeMesh(s.outB, r.b.V, b.mesh.F());
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(s.outA, ec);
    throw;
  }
  if (s.json) {
    std::cout << nlohmann::json{{"a", summaryJson(r.a, ca, ta, s.outA)}, {"b", summaryJson(r.b, cb, tb, s.outB)}}.dump(
                     2)
              << '\n';
  } else {
    std::cout << "A (" << s.a << ", with B's element):\n" << summaryText(r.a, ca, ta, s.outA);
    std::cout << "B (" << s.b << ", with A's element):\n" << summaryText(r.b, cb, tb, s.outB);
  }
  return kOk;
}

int runRemoveRow(const RemoveRowSettings& s, const GlobalOptions& g) {
  const Console console(g);
  checkOutputPath(s.out);
  const LoadedMesh m = loadMesh(s.mesh);
  const TexelResult t = readTexelFiles(s.texels, m);
  const RowRemovalResult r = removeTexelRow(m.mesh, t, s.options);
  const EditCheck c = checkEditedSurface(m.mesh, r.V, r.F, s.out);
  if (!c.ok) throw InvalidInputError(c.message + " (nothing was written)");
  writeMesh(s.out, r.V, r.F);
  std::string row;
  for (const int p : r.row) row += (row.empty() ? "" : " ") + std::to_string(p);
  if (s.json) {
    nlohmann::json j = {{"out", s.out},
                        {"row", r.row},
                        {"closure", r.closure},
                        {"step", {{"angle", r.stepAngle}, {"length", r.stepLength}}},
                        {"removed_faces", r.removedFaces},
                        {"seam_faces", r.seamFaces},
                        {"vertices", r.V.rows()},
                        {"faces", r.F.rows()},
                        {"self_intersections", {{"input", c.inputIntersections}, {"output", c.outputIntersections}}},
                        {"seconds", r.seconds}};
    std::cout << j.dump(2) << '\n';
    return kOk;
  }
  char buf[768];
  std::snprintf(buf, sizeof buf,
                "removed:   the row of %zu texels through location points %s\n"
                "closed:    %s (step %.4g, turning %.3g degrees); %d faces cut, %d seam faces\n"
                "surface:   %lld vertices, %lld faces; valid; %lld self-intersecting face pairs (input %lld)\n"
                "wrote:     %s\n",
                r.row.size(), row.c_str(),
                r.closure == "moved" ? "the shorter side moved by one lattice step"
                                     : "the rest bent by fractions of one lattice step",
                r.stepLength, r.stepAngle * 180 / 3.14159265358979323846, r.removedFaces, r.seamFaces,
                static_cast<long long>(r.V.rows()), static_cast<long long>(r.F.rows()),
                static_cast<long long>(c.outputIntersections), static_cast<long long>(c.inputIntersections),
                s.out.c_str());
  std::cout << buf;
  return kOk;
}

void addCorrespondenceOptions(CLI::App* sub, TexelCorrespondenceOptions& o) {
  sub->add_option("--max-distance", o.maxDistance,
                  "Texel vertices farther than this from the registered base texel keep their place, relative to "
                  "the spacing (default 0.1)")
      ->check(positiveNumber());
  sub->add_option("--icp-iterations", o.iterations, "Non-rigid ICP iterations of the texel correspondence (default 12)")
      ->check(positiveNumber());
}

}  // namespace

void registerEdit(CLI::App& app, const GlobalOptions& global, Command* selected) {
  CLI::App* edit =
      app.add_subcommand("edit", "Edit a structure's elements, keeping the structure (replace, swap, remove-row)");
  edit->require_subcommand(1);

  auto r = std::make_shared<ReplaceSettings>();
  CLI::App* rep = edit->add_subcommand(
      "replace", "Give every texel a new base texel (an edited base_texel.ply), each keeping its own deformation");
  rep->add_option("MESH", r->mesh, "The mesh the texels were extracted from")->required();
  rep->add_option("--texels", r->texels, "The folder nrg texels wrote (texels.json, base_texel.ply)")->required();
  rep->add_option("--with", r->with,
                  "The new base texel, in base_texel.ply's frame: an edit of it (same connectivity: used as is) or "
                  "any mesh (resampled along the base texel's normal)")
      ->required();
  rep->add_option("--out", r->out, "The edited surface (OBJ, PLY or OFF; same vertices and faces as MESH)")->required();
  rep->add_flag("--json", r->json, "Print the summary as JSON instead of text");
  addCorrespondenceOptions(rep, r->options.correspondence);
  rep->callback([r, &global, selected] { *selected = [r, &global] { return runReplace(*r, global); }; });

  auto d = std::make_shared<RemoveRowSettings>();
  CLI::App* rr = edit->add_subcommand(
      "remove-row", "Cut out one closed row of texels (around a cylinder or a torus's tube) and close the gap");
  rr->add_option("MESH", d->mesh, "The mesh the texels were extracted from")->required();
  rr->add_option("--texels", d->texels, "The folder nrg texels wrote (texels.json)")->required();
  rr->add_option("--through", d->options.throughPoint, "A location point of the row (texels.json: location_point)")
      ->required();
  rr->add_option("--towards", d->options.towardsPoint, "Its neighbour along the row (the row's direction)")->required();
  rr->add_option("--out", d->out, "The shortened surface (OBJ, PLY or OFF)")->required();
  rr->add_flag("--json", d->json, "Print the summary as JSON instead of text");
  rr->callback([d, &global, selected] { *selected = [d, &global] { return runRemoveRow(*d, global); }; });

  auto w = std::make_shared<SwapSettings>();
  CLI::App* swap =
      edit->add_subcommand("swap", "Exchange the elements of two structures: each surface gets the other's element");
  swap->add_option("A", w->a, "The first mesh")->required();
  swap->add_option("B", w->b, "The second mesh")->required();
  swap->add_option("--texels-a", w->texelsA, "nrg texels' folder for A")->required();
  swap->add_option("--texels-b", w->texelsB, "nrg texels' folder for B")->required();
  swap->add_option("--out-a", w->outA, "A with B's element")->required();
  swap->add_option("--out-b", w->outB, "B with A's element")->required();
  swap->add_flag("--json", w->json, "Print the summary as JSON instead of text");
  addCorrespondenceOptions(swap, w->options.correspondence);
  swap->callback([w, &global, selected] { *selected = [w, &global] { return runSwap(*w, global); }; });
}

}  // namespace nrg::cli
