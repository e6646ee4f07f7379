#include "fdaqc/mesh/openmesh_adapter.h"

#include <cctype>
#include <fstream>
#include <iomanip>
#include <system_error>

#include "fdaqc/core/errors.h"

namespace fdaqc {

OpenMeshTri to_openmesh(const TriMesh& mesh) {
  OpenMeshTri om;
  std::vector<OpenMeshTri::VertexHandle> vh;
  vh.reserve(static_cast<size_t>(mesh.n_vertices()));
  for (Eigen::Index v = 0; v < mesh.n_vertices(); ++v)
    vh.push_back(om.add_vertex(OpenMeshTri::Point(static_cast<float>(mesh.vertices(v, 0)),
                                                  static_cast<float>(mesh.vertices(v, 1)), 0.0f)));
  for (Eigen::Index t = 0; t < mesh.n_faces(); ++t) {
    const auto f = om.add_face(vh[mesh.faces(t, 0)], vh[mesh.faces(t, 1)], vh[mesh.faces(t, 2)]);
    if (!f.is_valid())
      throw InputError("to_openmesh: face " + std::to_string(t) +
                       " is non-manifold or inconsistently oriented");
  }
  return om;
}

TopologyReport check_topology(const TriMesh& mesh) {
  TopologyReport r;
  OpenMeshTri om;
  std::vector<OpenMeshTri::VertexHandle> vh;
  for (Eigen::Index v = 0; v < mesh.n_vertices(); ++v)
    vh.push_back(om.add_vertex(OpenMeshTri::Point(static_cast<float>(mesh.vertices(v, 0)),
                                                  static_cast<float>(mesh.vertices(v, 1)), 0.0f)));
  for (Eigen::Index t = 0; t < mesh.n_faces(); ++t) {
    bool ok = true;
    for (int a = 0; a < 3; ++a) ok &= mesh.faces(t, a) >= 0 && mesh.faces(t, a) < mesh.n_vertices();
    if (!ok ||
        !om.add_face(vh[mesh.faces(t, 0)], vh[mesh.faces(t, 1)], vh[mesh.faces(t, 2)]).is_valid())
      r.manifold = false;
  }
  r.n_vertices = static_cast<int>(om.n_vertices());
  r.n_edges = static_cast<int>(om.n_edges());
  r.n_faces = static_cast<int>(om.n_faces());
  for (auto v : om.vertices()) {
    if (om.is_isolated(v))
      ++r.n_isolated_vertices;
    else if (!om.is_manifold(v))
      r.manifold = false;
  }
  std::vector<char> seen(om.n_halfedges(), 0);
  for (auto h : om.halfedges()) {
    if (!om.is_boundary(h) || seen[h.idx()]) continue;
    ++r.n_boundary_loops;
    auto g = h;
    do {
      seen[g.idx()] = 1;
      g = om.next_halfedge_handle(g);
    } while (g != h && !seen[g.idx()]);
  }
  r.euler_characteristic = r.n_vertices - r.n_isolated_vertices - r.n_edges + r.n_faces;
  return r;
}

void write_mesh_file(const std::filesystem::path& path, const TriMesh& mesh,
                     const Points2* positions, const std::vector<FaceField>& fields) {
  const Points2& p = positions ? *positions : mesh.vertices;
  if (p.rows() != mesh.n_vertices())
    throw InputError("write_mesh_file: positions have " + std::to_string(p.rows()) +
                     " rows, the mesh has " + std::to_string(mesh.n_vertices()) + " vertices");
  for (const auto& [name, values] : fields) {
    if (values.size() != mesh.n_faces())
      throw InputError("write_mesh_file: face field '" + name + "' has " +
                       std::to_string(values.size()) + " values, the mesh has " +
                       std::to_string(mesh.n_faces()) + " faces");
    bool ident = !name.empty() && !std::isdigit(static_cast<unsigned char>(name[0]));
    for (char c : name) ident &= std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    if (!ident)
      throw InputError("write_mesh_file: face field name '" + name + "' is not an identifier");
  }
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".obj" && ext != ".off" && ext != ".ply")
    throw IOError("write_mesh_file: " + path.string() +
                  ": unknown mesh format (use .obj, .off or .ply)");
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw IOError("write_mesh_file: cannot write " + tmp.string());
    out << std::setprecision(17);
    const auto nv = mesh.n_vertices(), nf = mesh.n_faces();
    if (ext == ".obj") {
      out << "# fdaqc mesh, " << nv << " vertices, " << nf << " faces (OBJ indices are 1-based)\n";
      for (Eigen::Index v = 0; v < nv; ++v) out << "v " << p(v, 0) << ' ' << p(v, 1) << " 0\n";
      for (Eigen::Index t = 0; t < nf; ++t)
        out << "f " << mesh.faces(t, 0) + 1 << ' ' << mesh.faces(t, 1) + 1 << ' '
            << mesh.faces(t, 2) + 1 << '\n';
    } else if (ext == ".off") {
      out << "OFF\n" << nv << ' ' << nf << " 0\n";
      for (Eigen::Index v = 0; v < nv; ++v) out << p(v, 0) << ' ' << p(v, 1) << " 0\n";
      for (Eigen::Index t = 0; t < nf; ++t)
        out << "3 " << mesh.faces(t, 0) << ' ' << mesh.faces(t, 1) << ' ' << mesh.faces(t, 2)
            << '\n';
    } else {
      out << "ply\nformat ascii 1.0\ncomment fdaqc mesh\nelement vertex " << nv
          << "\nproperty double x\nproperty double y\nproperty double z\nelement face " << nf
          << "\nproperty list uchar int vertex_indices\n";
      for (const auto& f : fields) out << "property double " << f.first << '\n';
      out << "end_header\n";
      for (Eigen::Index v = 0; v < nv; ++v) out << p(v, 0) << ' ' << p(v, 1) << " 0\n";
      for (Eigen::Index t = 0; t < nf; ++t) {
        out << "3 " << mesh.faces(t, 0) << ' ' << mesh.faces(t, 1) << ' ' << mesh.faces(t, 2);
        for (const auto& f : fields) out << ' ' << f.second[t];
        out << '\n';
      }
    }
    out.flush();
    if (!out) throw IOError("write_mesh_file: error while writing " + tmp.string());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw IOError("write_mesh_file: cannot rename " + tmp.string() + " to " + path.string());
  }
}

}  // namespace fdaqc
