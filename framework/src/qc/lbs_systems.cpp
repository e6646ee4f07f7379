#include "fdaqc/interfaces/overlap_corrector.h"

namespace fdaqc {

LbsSystems::LbsSystems(const TriMesh& mesh, const BeltramiSolver& solver,
                       std::vector<int> boundary_vertices, std::vector<int> landmark_vertices)
    : mesh_(mesh),
      solver_(solver),
      boundary_(std::move(boundary_vertices)),
      landmarks_(std::move(landmark_vertices)) {}

BeltramiSystem& LbsSystems::hard() {
  if (!hard_) {
    std::vector<int> all = boundary_;
    all.insert(all.end(), landmarks_.begin(), landmarks_.end());
    hard_ = solver_.prepare(mesh_, all);
  }
  return *hard_;
}

BeltramiSystem& LbsSystems::boundary_only() {
  if (landmarks_.empty()) return hard();
  if (!boundary_only_) boundary_only_ = solver_.prepare(mesh_, boundary_);
  return *boundary_only_;
}

const FaceGradients& LbsSystems::gradients() {
  if (!have_gradients_) {
    gradients_ = p1_gradients(mesh_.vertices, mesh_.faces);
    have_gradients_ = true;
  }
  return gradients_;
}

}  // namespace fdaqc
