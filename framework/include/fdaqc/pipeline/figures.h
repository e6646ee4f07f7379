#pragma once
// The figures the pipelines write (docs/method.md §8), drawn with fdaqc/viz. Each writes PNG and
// SVG
// (`stem`.png, `stem`.svg) atomically and throws IOError naming the file on failure.
#include <filesystem>
#include <string>

#include "fdaqc/core/map_result.h"
#include "fdaqc/core/specimen.h"
#include "fdaqc/core/tri_mesh.h"
#include "fdaqc/interfaces/curve_registrar.h"

namespace fdaqc {

/// One specimen: its outline (over the source image when it came from one), the resampled
/// boundary samples and the numbered landmarks (1-based numbers, as biologists count them).
void write_specimen_figure(const Specimen& specimen, const ClosedCurve& resampled,
                           const std::filesystem::path& stem);

/// The paper's leaf-mapping figure, panel a: source (red) and registered target (blue) side by
/// side, the target rotated by the registration, with black lines between `n_lines`
/// corresponding sample points.
void write_correspondence_figure(const SrvfCurve& source, const SrvfCurve& target,
                                 const RegistrationResult& registration, const std::string& title,
                                 const std::filesystem::path& stem, int n_lines = 40);

/// Panels b and c: the source mesh, its image on the target (with the target outline), and the
/// image coloured by |μ| with a colour bar. Landmarks drawn when given (#L by 2, may be empty).
void write_map_figure(const TriMesh& source_mesh, const MapResult& map,
                      const ClosedCurve& target_outline, const Points2& source_landmarks,
                      const Points2& target_landmarks, const std::string& title,
                      const std::filesystem::path& stem);

}  // namespace fdaqc
