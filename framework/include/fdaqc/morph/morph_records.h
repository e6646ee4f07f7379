#pragma once
// The result records of a morph (fdaqc/core/record.h; docs/morphing.md): one per frame
// (frames.csv, the "frames" of summary.json), one per step (transitions.csv, "transitions") and
// the morph's summary (summary.json). Fields are declared once; the writers follow the lists.
#include <string>

#include "fdaqc/core/record.h"

namespace fdaqc {

/// Frame k of a morph, f_τ at τ_k = k/K (paper §3.2).
struct MorphFrameRecord {
  int frame = 0;
  double tau = 0.0;
  double area = 0.0;          ///< Σ signed face areas of f_τ
  double outline_area = 0.0;  ///< shoelace area of γ_τ
  double perimeter = 0.0;     ///< of γ_τ
  int flipped_faces = 0;
  int untangled_faces = 0;
  double mean_abs_mu = 0.0;  ///< d_QC of f_τ from the source
  double max_abs_mu = 0.0;
  bool boundary_in_order = true;
  int closure_iterations = 0;
  double closure_residual = 0.0;

  template <class V>
  void visit(V& v) {
    fields(*this, v);
  }
  template <class V>
  void visit(V& v) const {
    fields(*this, v);
  }

 private:
  template <class Self, class V>
  static void fields(Self& f, V& v) {
    v.field("frame", f.frame, "frame index k");
    v.field("tau", f.tau, "tau_k = k/K");
    v.field("area", f.area, "sum of signed face areas of f_tau");
    v.field("outline_area", f.outline_area, "shoelace area of the boundary gamma_tau");
    v.field("perimeter", f.perimeter, "perimeter of gamma_tau");
    v.field("flipped_faces", f.flipped_faces, "faces of f_tau with |mu| >= 1");
    v.field("untangled_faces", f.untangled_faces, "flipped faces repaired by untangling");
    v.field("mean_abs_mu", f.mean_abs_mu, "mean |mu| of f_tau");
    v.field("max_abs_mu", f.max_abs_mu, "largest finite |mu| of f_tau");
    v.field("boundary_in_order", f.boundary_in_order, "gamma_tau is a simple CCW polygon");
    v.field("closure_iterations", f.closure_iterations, "closure projection iterations");
    v.field("closure_residual", f.closure_residual, "closure residual of the SRVF path");
  }
};

/// Step k of a morph, τ_k → τ_{k+1}: local area change Δ_A and rotation Δ_p (paper §3.2).
struct MorphTransitionRecord {
  int step = 0;
  double tau_from = 0.0;
  double tau_to = 0.0;
  double outline_area_ratio = 0.0;
  double weighted_area_change = 0.0;
  double area_change_min = 0.0;
  double area_change_median = 0.0;
  double area_change_max = 0.0;
  double mean_abs_rotation = 0.0;
  double rotation_min = 0.0;
  double rotation_max = 0.0;
  int inverted_faces = 0;

  template <class V>
  void visit(V& v) {
    fields(*this, v);
  }
  template <class V>
  void visit(V& v) const {
    fields(*this, v);
  }

 private:
  template <class Self, class V>
  static void fields(Self& t, V& v) {
    v.field("step", t.step, "step index k");
    v.field("tau_from", t.tau_from, "tau_k");
    v.field("tau_to", t.tau_to, "tau_k+1");
    v.field("outline_area_ratio", t.outline_area_ratio, "outline area ratio of the step");
    v.field("weighted_area_change", t.weighted_area_change, "area-weighted mean of Delta_A");
    v.field("area_change_min", t.area_change_min, "smallest Delta_A");
    v.field("area_change_median", t.area_change_median, "median Delta_A");
    v.field("area_change_max", t.area_change_max, "largest Delta_A");
    v.field("mean_abs_rotation", t.mean_abs_rotation, "area-weighted mean |Delta_p| (rad)");
    v.field("rotation_min", t.rotation_min, "smallest Delta_p (rad)");
    v.field("rotation_max", t.rotation_max, "largest Delta_p (rad)");
    v.field("inverted_faces", t.inverted_faces, "faces with det J <= 0 or non-finite");
  }
};

/// What a morph gave (summary.json, with its frames and transitions).
struct MorphSummary {
  std::string source;
  std::string target;
  int steps = 0;
  MetricValues metrics;  ///< of the FDA-QC map: d_fda, d_qc, then the configured metrics
  double geodesic_angle = 0.0;
  int map_flipped_faces = 0;
  std::string map_branch;
  int truncated_faces = 0;
  bool bijective = false;
  std::string status;
  std::string message;
  int n_vertices = 0;
  int n_faces = 0;
  double mesh_source_ms = 0.0;
  double registration_ms = 0.0;
  double map_ms = 0.0;
  double morph_ms = 0.0;
  std::string error;  ///< metrics that could not be evaluated

  template <class V>
  void visit(V& v) {
    fields(*this, v);
  }
  template <class V>
  void visit(V& v) const {
    fields(*this, v);
  }

 private:
  template <class Self, class V>
  static void fields(Self& s, V& v) {
    v.field("source", s.source, "source specimen id");
    v.field("target", s.target, "target specimen id");
    v.field("steps", s.steps, "number of steps K");
    v.metrics(s.metrics);
    v.field("geodesic_angle", s.geodesic_angle, "angle of the SRVF boundary geodesic (rad)");
    v.field("map_flipped_faces", s.map_flipped_faces, "flipped faces of the FDA-QC map");
    v.field("map_branch", s.map_branch, "overlap-corrector branch of the FDA-QC map");
    v.field("truncated_faces", s.truncated_faces, "faces whose mu was truncated for the morph");
    v.field("bijective", s.bijective, "every frame is bijective");
    v.field("status", s.status, "morph status");
    v.field("message", s.message, "why the status is not success");
    v.field("n_vertices", s.n_vertices, "vertices of the source mesh");
    v.field("n_faces", s.n_faces, "faces of the source mesh");
    v.field("mesh_source_ms", s.mesh_source_ms, "meshing of the source (ms)");
    v.field("registration_ms", s.registration_ms, "boundary registration (ms)");
    v.field("map_ms", s.map_ms, "FDA-QC map (ms)");
    v.field("morph_ms", s.morph_ms, "morph frames (ms)");
    v.field("error", s.error, "metrics that could not be evaluated");
  }
};

}  // namespace fdaqc
