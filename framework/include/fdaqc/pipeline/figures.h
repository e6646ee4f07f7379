#pragma once
// The figures the pipelines write (docs/method.md §8, docs/figures.md), drawn with fdaqc/viz.
// Each writes `stem`.<format> for every format of the run's `figures:` config (png and svg by
// default) atomically and throws IOError naming the file on failure. Only drawing: no number
// of a run depends on these functions.
#include <filesystem>
#include <string>

#include "fdaqc/config/run_config.h"
#include "fdaqc/core/map_result.h"
#include "fdaqc/core/specimen.h"
#include "fdaqc/core/tri_mesh.h"
#include "fdaqc/interfaces/curve_registrar.h"

namespace fdaqc {

/// One specimen: its outline (over the source image when it came from one), the resampled
/// boundary samples and the numbered landmarks (1-based numbers, as biologists count them).
void write_specimen_figure(const Specimen& specimen, const ClosedCurve& resampled,
                           const std::filesystem::path& stem, const FiguresConfig& figures = {});

/// The paper's leaf-mapping figure, panel a: source and registered target (rotated by the
/// registration) side by side, offset across their long axis so that correspondence lines run
/// across the gap instead of along the outlines. Every k-th source sample (figures.
/// correspondence_lines lines in all) is joined to its match, coloured by the source's arc-length
/// parameter (colour bar); landmark pairs (#L by 2 each, in the curves' input coordinates, may
/// be empty) are numbered on both shapes and joined by heavier lines.
void write_correspondence_figure(const SrvfCurve& source, const SrvfCurve& target,
                                 const RegistrationResult& registration, const std::string& title,
                                 const std::filesystem::path& stem,
                                 const FiguresConfig& figures = {},
                                 const Points2& source_landmarks = Points2(0, 2),
                                 const Points2& target_landmarks = Points2(0, 2));

/// Panels b and c: the source mesh, its image on the target (with the target outline), and the
/// image coloured by |μ| with a colour bar. Landmarks drawn when given (#L by 2, may be empty).
void write_map_figure(const TriMesh& source_mesh, const MapResult& map,
                      const ClosedCurve& target_outline, const Points2& source_landmarks,
                      const Points2& target_landmarks, const std::string& title,
                      const std::filesystem::path& stem, const FiguresConfig& figures = {});

}  // namespace fdaqc
