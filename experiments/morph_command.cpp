// `fdaqc morph SOURCE TARGET --steps K --out DIR`: the FDA-QC morph of one pair (paper §3.2,
// docs/method.md §6): frames f_τ at τ = k/K with meshes, growth fields, figures and a summary.
#include <iostream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/io/dataset.h"
#include "fdaqc/pipeline/morph_run.h"
#include "fdaqc/pipeline/resolve.h"
#include "fdaqc/pipeline/run_folder.h"
#include "plugins/register_builtin.h"
#include "run_support.h"

namespace fdaqc::cli {

void add_morph_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "morph",
      "FDA-QC morph of one shape into another: SRVF geodesic boundary, LBS with tau*mu, "
      "per-step area and orientation change");
  struct Request {
    std::string source, target, config, out;
    std::vector<std::string> sets;
    int steps = 0;  // used only when --steps is given (else morph.steps, default 5)
    bool json = false;
    bool force = false;
  };
  static Request r;
  cmd->add_option("source", r.source, "Outline file, image, or manifest.csv#id")->required();
  cmd->add_option("target", r.target, "Outline file, image, or manifest.csv#id")->required();
  static CLI::Option* steps_option = nullptr;
  steps_option =
      cmd->add_option("--steps", r.steps, "Number of steps K (frames at tau = k/K; default 5)");
  cmd->add_option("--config", r.config, "Config choosing the plugins (registrar, mesher, ...)")
      ->check(CLI::ExistingFile);
  add_set_option(cmd, r.sets, "Override a config key, e.g. dataset.n_samples=300");
  cmd->add_flag("--json", r.json, "Print the JSON summary");
  cmd->add_option("--out", r.out, "Run folder for meshes, fields and figures")->required();
  cmd->add_flag("--force", r.force, "Replace the earlier run in --out DIR");
  cmd->callback([] {
    claim_run_folder(r.out, false, r.force);
    // --steps is checked here rather than by CLI11 so the message names the option and the
    // rule, like every other bad input.
    const bool steps_given = steps_option->count() > 0;
    if (steps_given && r.steps < 1)
      throw InputError("--steps: the number of morph steps must be at least 1, got " +
                       std::to_string(r.steps));
    std::vector<std::string> sets = r.sets;
    if (steps_given) sets.push_back("morph.steps=" + std::to_string(r.steps));
    const LoadedConfig loaded = r.config.empty() ? parse_run_config("", "<command line>", ".", sets)
                                                 : load_run_config(r.config, sets);
    const RunConfig& c = loaded.config;
    const ResolvedPipeline pipeline = resolve_pipeline(loaded, builtin_registries());
    MorphOptions options;
    options.steps = c.morph.steps;
    options.untangle_rounds = c.morph.untangle_rounds;
    options.validate();
    const Specimen a = io::load_specimen(r.source, c.dataset.loading);
    const Specimen b = io::load_specimen(r.target, c.dataset.loading);
    const PreparedShape sa =
        prepare_shape(a, c.dataset.n_samples, *pipeline.mesher, c.dataset.use_landmarks);
    const PreparedShape sb =
        prepare_shape(b, c.dataset.n_samples, *pipeline.mesher, c.dataset.use_landmarks);
    RunFolder folder(r.out);
    folder.write_resolved_config(pipeline.resolved);
    Provenance provenance;
    provenance.command_line = command_line();
    provenance.seed = c.seed;
    provenance.threads = 1;
    provenance.extra_dependencies = builtin_plugin_dependency_versions();
    folder.start(provenance);
    try {
      LbsSystems systems = make_lbs_systems(sa, *pipeline.beltrami_solver);
      const PairMorph m =
          morph_pair(sa, sb, *pipeline.registrar, *pipeline.overlap_corrector, systems, options);
      const nlohmann::json j =
          write_morph_outputs(folder, "", sa, sb, m, pipeline, c.morph.figures, c.figures);
      folder.log("morph " + a.id + " -> " + b.id + ": " + std::to_string(options.steps) +
                 " steps, status " + to_string(m.morph.status));
      folder.finish(to_string(m.morph.status));
      if (r.json) {
        std::cout << j.dump(2) << "\n";
      } else {
        std::cout << a.id << " -> " << b.id << ": d_FDA "
                  << config::shortest_double(m.mapping.registration.distance) << ", d_QC "
                  << config::shortest_double(m.mapping.map.mean_abs_mu) << ", " << options.steps
                  << " steps, " << (m.morph.bijective() ? "no flipped faces" : "FLIPPED FACES")
                  << " (" << to_string(m.morph.status) << ")\n";
        if (!m.morph.message.empty()) std::cerr << "fdaqc: warning: " << m.morph.message << "\n";
        std::cerr << "fdaqc: results in " << r.out << "\n";
      }
    } catch (const std::exception& e) {
      folder.log(std::string("error: ") + e.what());
      folder.finish("failed");
      throw;
    }
  });
}

}  // namespace fdaqc::cli
