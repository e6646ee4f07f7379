#pragma once
// Writing a morph into a run folder (docs/method.md §8), its figures, and the `morph` task of run
// configs. Shared by `fdaqc morph SOURCE TARGET` and `fdaqc run CONFIG` (task: morph).
//
// Files of one morph, under `prefix` in the run folder (docs/morphing.md):
//   meshes/tau_<k>.ply   f_τ with per-face abs_mu, area_change, rotation_change (the step into
//                        frame k; 1 and 0 at k = 0), area_from_source, rotation_from_source
//   frames.csv           one row per frame: tau, area, perimeter, flipped faces, closure, ...
//   transitions.csv      one row per step: area ratio, weighted Δ_A, quantiles, mean |Δ_p|
//   growth_fields.csv    step, tau_from, tau_to, face, area_change, rotation_change
//   boundaries.csv       frame, tau, i, x, y: the boundary path γ_τ
//   mu.csv               the FDA-QC map's μ per face
//   figures/morph_sequence.{png,svg}, figures/growth_maps.{png,svg},
//   figures/correspondence.{png,svg}
//   summary.json
#include <string>

#include <nlohmann/json.hpp>

#include "fdaqc/config/run_config.h"
#include "fdaqc/pipeline/morph_pair.h"
#include "fdaqc/pipeline/resolve.h"
#include "fdaqc/pipeline/run_folder.h"

namespace fdaqc {

/// The morph sequence figure (as the paper's Arabidopsis morphing figure): f_τ at up to
/// `max_panels` frames (evenly chosen, first and last always), one scale for all panels.
void write_morph_sequence_figure(const TriMesh& mesh, const MorphResult& morph,
                                 const std::string& title, const std::filesystem::path& stem,
                                 int max_panels = 6, const FiguresConfig& figures = {});

/// The growth maps (as the paper's temporal figure): one column per transition (up to
/// `max_columns`, evenly chosen), Δ_A on top and Δ_p below, each drawn on the frame the step
/// arrives at, with one symmetric colour scale per row (figures.area_range / rotation_range, else
/// the 99th percentile) whose bar, in a column of its own, has extend triangles where values
/// exceed it; all panels have the same size and world scale.
void write_growth_maps_figure(const TriMesh& mesh, const MorphResult& morph,
                              const std::string& title, const std::filesystem::path& stem,
                              int max_columns = 8, const FiguresConfig& figures = {});

/// Writes every file of one morph (list above) under `prefix` ("" or "pairs/0_a_b/") and
/// returns the summary that summary.json holds (MorphSummary with its frames and transitions,
/// fdaqc/morph/morph_records.h); the map's metrics are those of `pipeline`.
nlohmann::json write_morph_outputs(RunFolder& folder, const std::string& prefix,
                                   const PreparedShape& source, const PreparedShape& target,
                                   const PairMorph& morph, const ResolvedPipeline& pipeline,
                                   bool figures, const FiguresConfig& figure_style = {});

/// The `morph` task: morph.source → morph.target, or each consecutive pair of morph.series,
/// specimens taken from dataset.manifest. A series writes each pair under
/// pairs/<k>_<source>_to_<target>/, a series.csv, and (with figures) figures/series_morph
/// (one row of frames per pair) and figures/series_growth (Δ_A, Δ_p of each whole step f on the
/// later specimen: the series as the paper's temporal figure). Throws ConfigError for a missing
/// manifest, both or neither of source/target and series, a series of fewer than 2 ids; InputError
/// for an id not in the manifest.
void run_morph(const LoadedConfig& loaded, const ResolvedPipeline& pipeline, RunFolder& folder);

}  // namespace fdaqc
