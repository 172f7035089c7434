// Registration of the nrg subcommands. Each adds itself to the app, parses into its own
// Settings, and sets `*selected` to the body to run.
#pragma once

#include "cli_common.h"

namespace nrg::cli {

/// `nrg info [MESH] [--json]`.
void registerInfo(CLI::App& app, const GlobalOptions& global, Command* selected);

/// `nrg samples MESH [--out FILE] [--json] [--spacing D] ...`.
void registerSamples(CLI::App& app, const GlobalOptions& global, Command* selected);

/// `nrg candidates MESH --samples FILE --out FILE.json [--pattern tri|quad] [--dmax D] ...`.
void registerCandidates(CLI::App& app, const GlobalOptions& global, Command* selected);

/// `nrg detect [MESH] [--samples FILE] [--pattern auto|tri|quad] [--mode partial|complete] ...`.
void registerDetect(CLI::App& app, const GlobalOptions& global, Command* selected);

/// `nrg correspond SOURCE TARGET [--out DIR] [--partial|--complete] [--samples N] [--iterations K] ...`.
void registerCorrespond(CLI::App& app, const GlobalOptions& global, Command* selected);

/// `nrg geodesic MESH --source V [--max-distance D] [--path-to W] [--out FILE]`.
void registerGeodesic(CLI::App& app, const GlobalOptions& global, Command* selected);

/// `nrg texels [MESH] --structure FILE [--out DIR] [--json]`.
void registerTexels(CLI::App& app, const GlobalOptions& global, Command* selected);

/// `nrg edit replace MESH --texels DIR --with NEW --out OUT` and `nrg edit swap A B ...`.
void registerEdit(CLI::App& app, const GlobalOptions& global, Command* selected);

/// `nrg synth --genus G --pattern tri|quad [--extra F] [--delta D] ... --out DIR`.
void registerSynth(CLI::App& app, const GlobalOptions& global, Command* selected);

/// `nrg eval synthetic [--quick] [--out DIR] [--jobs N] ...`.
void registerEval(CLI::App& app, const GlobalOptions& global, Command* selected);

/// `nrg batch MANIFEST --out DIR [--jobs N] [--retry-failed] [--json]`, also under mpirun.
void registerBatch(CLI::App& app, const GlobalOptions& global, Command* selected);

/// `nrg view DIR [--title T]`.
void registerView(CLI::App& app, const GlobalOptions& global, Command* selected);

}  // namespace nrg::cli
