#include "penumbra/scene/adjacency.hpp"

#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <map>
#include <ostream>
#include <tuple>

namespace penumbra {

namespace {
using Mesh = OpenMesh::PolyMesh_ArrayKernelT<>;
}

Adjacency Adjacency::build(const Scene& scene) {
  Adjacency adj;
  adj.m_polygon_edges.resize(scene.polygons.size());

  // Group polygons by object; each object becomes one halfedge mesh
  std::map<int, std::vector<int>> by_object;
  for (std::size_t i = 0; i < scene.polygons.size(); ++i) by_object[scene.polygons[i].object].push_back(static_cast<int>(i));

  std::map<std::tuple<int, int, int>, int> edge_index; // (object, v0, v1) -> index in m_edges
  auto edge_of = [&](int object, int a, int b) {
    auto key = std::make_tuple(object, std::min(a, b), std::max(a, b));
    auto [it, inserted] = edge_index.try_emplace(key, static_cast<int>(adj.m_edges.size()));
    if (inserted) adj.m_edges.push_back({std::min(a, b), std::max(a, b), object, {}});
    return it->second;
  };

  for (const auto& [object, polys] : by_object) {
    Mesh mesh;
    OpenMesh::VPropHandleT<int> scene_vertex;
    OpenMesh::FPropHandleT<int> scene_polygon;
    mesh.add_property(scene_vertex);
    mesh.add_property(scene_polygon);
    std::map<int, Mesh::VertexHandle> handle;
    auto vertex = [&](int v) {
      auto it = handle.find(v);
      if (it != handle.end()) return it->second;
      const Point_3& p = scene.vertices[static_cast<std::size_t>(v)];
      Mesh::VertexHandle h = mesh.add_vertex(Mesh::Point(static_cast<float>(to_real(p.x)),
                                                         static_cast<float>(to_real(p.y)),
                                                         static_cast<float>(to_real(p.z))));
      mesh.property(scene_vertex, h) = v;
      handle.emplace(v, h);
      return h;
    };

    // Attach faces; a face OpenMesh refuses is attached with private vertex copies (OpenMesh's
    // own complaint on stderr is silenced: the caller reports these edges as warnings)
    std::vector<int> detached;
    omerr().disable();
    for (int pi : polys) {
      const Polygon& poly = scene.polygons[static_cast<std::size_t>(pi)];
      std::vector<Mesh::VertexHandle> vs;
      for (int v : poly.vertices) vs.push_back(vertex(v));
      Mesh::FaceHandle f = mesh.add_face(vs);
      if (!f.is_valid()) {
        detached.push_back(pi);
        vs.clear();
        for (int v : poly.vertices) {
          Mesh::Point copy = mesh.point(vertex(v)); // a copy: add_vertex may reallocate what point() refers to
          Mesh::VertexHandle h = mesh.add_vertex(copy);
          mesh.property(scene_vertex, h) = v;
          vs.push_back(h);
        }
        f = mesh.add_face(vs);
      }
      mesh.property(scene_polygon, f) = pi;
    }
    omerr().enable();
    ++adj.m_mesh_count;

    // Read the edges back from the halfedge structure
    for (Mesh::EdgeHandle e : mesh.edges()) {
      Mesh::HalfedgeHandle h0 = mesh.halfedge_handle(e, 0), h1 = mesh.halfedge_handle(e, 1);
      int a = mesh.property(scene_vertex, mesh.from_vertex_handle(h0));
      int b = mesh.property(scene_vertex, mesh.to_vertex_handle(h0));
      int idx = edge_of(object, a, b);
      for (Mesh::HalfedgeHandle h : {h0, h1}) {
        Mesh::FaceHandle f = mesh.face_handle(h);
        if (!f.is_valid()) continue;
        int pi = mesh.property(scene_polygon, f);
        adj.m_edges[static_cast<std::size_t>(idx)].polygons.push_back(pi);
      }
    }
    for (int pi : detached) {
      const Polygon& poly = scene.polygons[static_cast<std::size_t>(pi)];
      for (std::size_t k = 0; k < poly.vertices.size(); ++k) {
        int idx = edge_of(object, poly.vertices[k], poly.vertices[(k + 1) % poly.vertices.size()]);
        adj.m_non_manifold.push_back(idx);
      }
    }
  }

  // Sort for determinism and index edges per polygon
  for (std::size_t i = 0; i < adj.m_edges.size(); ++i) {
    SceneEdge& e = adj.m_edges[i];
    std::sort(e.polygons.begin(), e.polygons.end());
    for (int pi : e.polygons) adj.m_polygon_edges[static_cast<std::size_t>(pi)].push_back(static_cast<int>(i));
  }
  std::sort(adj.m_non_manifold.begin(), adj.m_non_manifold.end());
  adj.m_non_manifold.erase(std::unique(adj.m_non_manifold.begin(), adj.m_non_manifold.end()), adj.m_non_manifold.end());
  // A detached face's edge is non-manifold only if another face really shares it
  std::erase_if(adj.m_non_manifold, [&](int idx) { return adj.m_edges[static_cast<std::size_t>(idx)].polygons.size() < 2; });
  return adj;
}

std::vector<int> Adjacency::neighbours(int p) const {
  std::vector<int> out;
  for (int ei : m_polygon_edges[static_cast<std::size_t>(p)])
    for (int q : m_edges[static_cast<std::size_t>(ei)].polygons)
      if (q != p) out.push_back(q);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::size_t Adjacency::boundary_edge_count() const {
  return static_cast<std::size_t>(
      std::count_if(m_edges.begin(), m_edges.end(), [](const SceneEdge& e) { return e.polygons.size() == 1; }));
}

bool Adjacency::is_valid(const Scene& scene, std::ostream* why) const {
  std::map<std::tuple<int, int, int>, int> count;
  for (const SceneEdge& e : m_edges) {
    if (e.v0 >= e.v1) {
      if (why) *why << "edge with v0 >= v1\n";
      return false;
    }
    if (!std::is_sorted(e.polygons.begin(), e.polygons.end())) {
      if (why) *why << "edge polygons not sorted\n";
      return false;
    }
    if (++count[{e.object, e.v0, e.v1}] > 1) {
      if (why) *why << "edge listed twice\n";
      return false;
    }
  }
  for (std::size_t i = 0; i < scene.polygons.size(); ++i) {
    const Polygon& p = scene.polygons[i];
    if (m_polygon_edges[i].size() != p.vertices.size()) {
      if (why) *why << "polygon " << i << " has " << m_polygon_edges[i].size() << " edges, expected " << p.vertices.size() << '\n';
      return false;
    }
  }
  return true;
}

} // namespace penumbra
