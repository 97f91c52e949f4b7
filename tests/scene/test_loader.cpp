// OBJ/MTL loading: exact coordinates, statement forms, splitting, duplicates, adjacency.
#include "penumbra/scene/adjacency.hpp"
#include "penumbra/scene/obj_loader.hpp"

#include "support/run.hpp"
#include "support/scene_text.hpp"

#include <catch2/catch.hpp>
#include <tiny_obj_loader.h>

#include <cmath>
#include <sstream>

using namespace penumbra;
using namespace penumbra::test;

TEST_CASE("coordinates are exact rationals", "[scene][loader]") {
  Scene s = load_ok("mtllib std.mtl\nusemtl light\nv 0.1 0.2 0.3\nv 0.2 0.4 0.6\nv 1e-6 -2.5 3\nf 1 2 3\n");
  REQUIRE(s.vertices.size() == 3);
  CHECK(s.vertices[0] == Point_3{Rational(1, 10), Rational(1, 5), Rational(3, 10)});
  CHECK(s.vertices[2] == Point_3{Rational(1, 1000000), Rational(-5, 2), 3});
  CHECK(s.is_valid());
}

TEST_CASE("statement forms: v/vt/vn refs, negative indices, weights, continuation, CRLF", "[scene][loader]") {
  std::string obj = "# comment\r\nmtllib std.mtl\r\nusemtl light\r\n"
                    "v 0 0 0\r\nv 2 0 0 2\r\nv 0 1 0 # trailing comment\r\nvt 0 0\r\nvn 0 0 1\r\n"
                    "f 1/1/1 2//1 \\\r\n  -1/1\r\n";
  Scene s = load_ok(obj);
  REQUIRE(s.polygons.size() == 1);
  CHECK(s.vertices[1] == Point_3{1, 0, 0}); // (2, 0, 0) with weight 2
  CHECK(s.polygons[0].normal == Vector_3{0, 0, 1});
  CHECK(s.polygons[0].area == Approx(0.5).epsilon(1e-15));
}

TEST_CASE("vertices with equal coordinates are merged", "[scene][loader]") {
  Scene s = load_ok("mtllib std.mtl\nusemtl light\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0.0 0e5 -0\nv 1 1 0\nv 0 1 0\n"
                    "f 1 2 3\nf 4 5 6\n");
  CHECK(s.vertices.size() == 4);
  CHECK(s.polygons[0].vertices[0] == s.polygons[1].vertices[0]);
}

TEST_CASE("exact duplicate faces are dropped with a warning", "[scene][loader]") {
  LoadResult r = load_text("mtllib std.mtl\nusemtl light\nv 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\nf 2 3 1\nf 3 2 1\n");
  REQUIRE(r.scene);
  CHECK(has_code(r.diagnostics, "duplicate_face"));
  REQUIRE(r.scene->polygons.size() == 2); // the reversed face is a different (back-facing) polygon
  CHECK(r.scene->polygons[1].number == 2);
  CHECK(r.scene->face_statements == 3);
}

TEST_CASE("non-planar faces are split into triangles that keep their number", "[scene][loader]") {
  // A quad with one corner lifted: the 4th vertex is off the plane of the first three
  LoadResult r = load_text("mtllib std.mtl\nusemtl light\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0.001\nf 1 2 3 4\n");
  REQUIRE(r.scene);
  CHECK(has_code(r.diagnostics, "non_planar"));
  const Scene& s = *r.scene;
  REQUIRE(s.polygons.size() == 2);
  CHECK(s.polygons[0].number == 0);
  CHECK(s.polygons[1].number == 0);
  CHECK(s.polygons[0].part == 0);
  CHECK(s.polygons[1].part == 1);
  // Split along the diagonal 0-2: triangles (0,1,2) and (0,2,3)
  CHECK(s.polygons[0].vertices == std::vector<int>{0, 1, 2});
  CHECK(s.polygons[1].vertices == std::vector<int>{0, 2, 3});
  CHECK(s.is_valid());
}

TEST_CASE("a concave non-planar polygon is split without crossing triangles", "[scene][loader]") {
  // An L shape, one vertex lifted; the area of the split triangles' projections equals the L's
  LoadResult r = load_text("mtllib std.mtl\nusemtl light\n"
                           "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0.5\nv 0 2 0\nf 1 2 3 4 5 6\n");
  REQUIRE(r.scene);
  const Scene& s = *r.scene;
  REQUIRE(s.polygons.size() == 4);
  Rational projected = 0;
  for (const Polygon& p : s.polygons) projected += p.normal.z; // z component = twice the xy-projected area
  CHECK(projected == 6);                                        // the L covers 3 units
  for (const Polygon& p : s.polygons) CHECK(sgn(p.normal.z) > 0);
}

TEST_CASE("objects come from o, else g, else the file", "[scene][loader]") {
  Scene s = load_ok("mtllib std.mtl\nusemtl light\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\ng walls\nf 1 3 2\n"
                    "o box\ng inner\nf 1 3 4\n");
  REQUIRE(s.polygons.size() == 3);
  REQUIRE(s.objects.size() == 3);
  CHECK(s.objects[0].name == "test");
  CHECK(s.objects[1].name == "walls");
  CHECK(s.objects[2].name == "box");
  CHECK(s.polygons[2].object == 2);
}

TEST_CASE("faces without a material get the default one with a warning", "[scene][loader]") {
  LoadResult r = load_text("mtllib std.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\nusemtl light\nf 1 3 2\n");
  REQUIRE(r.scene);
  CHECK(has_code(r.diagnostics, "no_material"));
  CHECK(r.scene->materials[static_cast<std::size_t>(r.scene->polygons[0].material)].kd[0] == 0.5);
}

TEST_CASE("the loader agrees with tinyobjloader on the Cornell box", "[scene][loader]") {
  // Independent parser: same faces, same vertex count per face, coordinates equal after rounding
  std::string path = source_path("scenes/cornell_box.obj");
  tinyobj::ObjReader reader;
  tinyobj::ObjReaderConfig config;
  config.triangulate = false;
  config.mtl_search_path = source_path("scenes");
  REQUIRE(reader.ParseFromFile(path, config));
  std::vector<std::vector<int>> faces;
  for (const auto& shape : reader.GetShapes()) {
    std::size_t offset = 0;
    for (unsigned char n : shape.mesh.num_face_vertices) {
      std::vector<int> f;
      for (std::size_t k = 0; k < n; ++k) f.push_back(shape.mesh.indices[offset + k].vertex_index);
      faces.push_back(f);
      offset += n;
    }
  }
  const auto& xyz = reader.GetAttrib().vertices;

  Scene s = load_scene(path);
  CHECK(s.face_statements == static_cast<int>(faces.size()));
  for (const Polygon& p : s.polygons) {
    if (p.part != 0) continue;
    const std::vector<int>& f = faces[static_cast<std::size_t>(p.number)];
    if (p.vertices.size() != f.size()) continue; // split faces hold a triangle of the original
    for (std::size_t k = 0; k < f.size(); ++k) {
      const Point_3& v = s.vertices[static_cast<std::size_t>(p.vertices[k])];
      std::size_t i = static_cast<std::size_t>(f[k]) * 3;
      CHECK(static_cast<float>(to_real(v.x)) == Approx(xyz[i]));
      CHECK(static_cast<float>(to_real(v.y)) == Approx(xyz[i + 1]));
      CHECK(static_cast<float>(to_real(v.z)) == Approx(xyz[i + 2]));
    }
  }
}

TEST_CASE("adjacency of a closed cube", "[scene][adjacency]") {
  // Unit cube, faces outward: 12 edges, each shared by exactly two faces
  Scene s = load_ok("mtllib std.mtl\nusemtl light\n"
                    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  Adjacency adj = Adjacency::build(s);
  CHECK(adj.is_valid(s));
  CHECK(adj.edges().size() == 12);
  CHECK(adj.boundary_edge_count() == 0);
  CHECK(adj.non_manifold_edges().empty());
  for (const SceneEdge& e : adj.edges()) CHECK(e.polygons.size() == 2);
  CHECK(adj.neighbours(0) == std::vector<int>{2, 3, 4, 5}); // the bottom touches all four sides
}

TEST_CASE("adjacency reports a flipped face as non-manifold", "[scene][adjacency]") {
  // Two triangles sharing edge 1-2 but with opposite orientations
  Scene s = load_ok("mtllib std.mtl\nusemtl light\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 3 4\n");
  Adjacency adj = Adjacency::build(s);
  CHECK(adj.is_valid(s));
  REQUIRE(adj.non_manifold_edges().size() == 1);
  const SceneEdge& e = adj.edges()[static_cast<std::size_t>(adj.non_manifold_edges()[0])];
  CHECK(e.polygons == std::vector<int>{0, 1});
}
