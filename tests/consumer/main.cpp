// Registers and maps two outlines with an installed fdaqc: fdaqc_consumer SOURCE TARGET, each an
// outline file, image or manifest.csv#id. Checks what is known of the answer and exits 1 if it
// does not hold: an outline registered to itself is at distance 0, the map's d_FDA is the
// registration's distance, and the map sends every boundary vertex to its registered target
// point (the Dirichlet condition, docs/method.md §5).
#include <cmath>
#include <iostream>

#include "fdaqc/config/run_config.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/curve/srvf.h"
#include "fdaqc/io/dataset.h"
#include "fdaqc/pipeline/map_task.h"
#include "fdaqc/pipeline/resolve.h"
#include "plugins/register_builtin.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: fdaqc_consumer SOURCE TARGET\n";
    return 2;
  }
  try {
    const fdaqc::LoadedConfig loaded = fdaqc::parse_run_config("", "<defaults>", ".", {});
    const fdaqc::ResolvedPipeline pipeline =
        fdaqc::resolve_pipeline(loaded, fdaqc::builtin_registries());
    const fdaqc::Specimen a = fdaqc::io::load_specimen(argv[1], loaded.config.dataset.loading);
    const fdaqc::Specimen b = fdaqc::io::load_specimen(argv[2], loaded.config.dataset.loading);
    const int n = loaded.config.dataset.n_samples;
    const fdaqc::SrvfCurve ca = fdaqc::prepare_srvf_curve(a.outline, n);
    const fdaqc::SrvfCurve cb = fdaqc::prepare_srvf_curve(b.outline, n);
    const double self = pipeline.registrar->register_pair(ca, ca).distance;
    const double d_ab = pipeline.registrar->register_pair(ca, cb).distance;
    const fdaqc::MapComputation m = fdaqc::compute_map(loaded, pipeline, a, b);
    const fdaqc::Points2 targets = fdaqc::boundary_targets(m.mapping.registration, m.target.curve);
    double boundary_error = 0.0;
    const auto& loop = m.source.mesh.mesh.boundary_loop;
    for (size_t i = 0; i < loop.size(); ++i)
      boundary_error =
          std::max(boundary_error,
                   (m.mapping.map.mapped.row(loop[i]) - targets.row(static_cast<long>(i))).norm());
    std::cout << a.id << " -> " << b.id << ": d_FDA " << m.summary.metric("d_fda") << ", d_QC "
              << m.summary.metric("d_qc") << ", " << m.summary.n_vertices << " vertices, "
              << m.summary.flipped_faces << " flipped faces; self-distance " << self
              << ", boundary error " << boundary_error << "\n";
    bool ok = true;
    auto check = [&](bool condition, const char* what) {
      if (!condition) std::cerr << "fdaqc_consumer: FAILED: " << what << "\n";
      ok = ok && condition;
    };
    check(self < 1e-6, "an outline registered to itself is at distance 0");
    check(m.summary.metric("d_fda") == d_ab, "the map's d_FDA is the registration's distance");
    check(d_ab > 0.0, "two different leaves are at a positive distance");
    check(boundary_error < 1e-8, "every boundary vertex maps to its registered target point");
    const double d_qc = m.summary.metric("d_qc");
    check(std::isfinite(d_qc) && d_qc >= 0.0 && d_qc < 1.0, "d_QC = mean |mu| is in [0, 1)");
    return ok ? 0 : 1;
  } catch (const fdaqc::Error& e) {
    std::cerr << "fdaqc_consumer: " << e.what() << "\n";
    return 1;
  }
}
