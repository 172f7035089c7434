// `nrg view DIR`: view.html, a self-contained page that shows a structure folder in a browser.
#include "commands.h"

#include "nrg/view/structure_view.h"

#include <iostream>
#include <memory>

namespace nrg::cli {

namespace {

struct ViewSettings {
  std::string dir;
  StructureViewOptions options;
};

int runView(const ViewSettings& s, const GlobalOptions& global) {
  const Console console(global);
  const StructureViewResult r = writeStructureView(s.dir, s.options);
  if (!r.hasSamples) console.note("no samples.ply in " + s.dir + ": the page has no samples layer");
  std::cout << "wrote " << r.path << " (" << (r.bytes + 512) / 1024 << " KiB" << (r.hasTexels ? ", with texels" : "")
            << "); open it in a browser, no network needed\n";
  return kOk;
}

}  // namespace

void registerView(CLI::App& app, const GlobalOptions& global, Command* selected) {
  auto s = std::make_shared<ViewSettings>();
  CLI::App* sub =
      app.add_subcommand("view", "Write DIR/view.html: the structure of `nrg detect --out DIR` in a browser page");
  sub->add_option("DIR", s->dir, "Folder written by `nrg detect --out` (structure.json, structure.ply, ...)")
      ->required();
  sub->add_option("--title", s->options.title, "Page title (default: the folder name)");
  sub->callback([s, &global, selected] { *selected = [s, &global] { return runView(*s, global); }; });
}

}  // namespace nrg::cli
