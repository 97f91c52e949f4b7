// The camera a scene carries (its `# camera:` comment) and the default camera of a closed room:
// which meshes are rooms, where the camera stands in one and what it looks at, all against the
// geometry the tests build by hand.
#include "penumbra/render/camera.hpp"
#include "penumbra/render/renderer.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

using namespace penumbra;

namespace {

using Vec3 = SolutionMesh::Vec3;

/// Append the rectangle of the plane coordinate[axis] = at spanning [lo, hi] in the two other
/// axes, as two triangles facing `facing` (+1: toward +axis, -1: toward -axis).
void add_rectangle(SolutionMesh& mesh, std::size_t axis, double at, const Vec3& lo, const Vec3& hi, int facing,
                   double radiance = 0, bool emitter = false) {
  const std::size_t u = (axis + 1) % 3, v = (axis + 2) % 3;
  std::array<Vec3, 4> p;
  const double corners[4][2] = {{lo[u], lo[v]}, {hi[u], lo[v]}, {hi[u], hi[v]}, {lo[u], hi[v]}};
  for (std::size_t k = 0; k < 4; ++k) {
    p[k][axis] = at;
    p[k][u] = corners[k][0];
    p[k][v] = corners[k][1];
  }
  // (u, v, axis) is a right-handed cycle, so this order faces +axis
  if (facing < 0) std::swap(p[1], p[3]);
  const int base = static_cast<int>(mesh.positions.size());
  for (const Vec3& q : p) {
    mesh.positions.push_back(q);
    mesh.radiance.push_back({radiance, radiance, radiance});
  }
  for (const std::array<int, 3>& t : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
    mesh.triangles.push_back({base + t[0], base + t[1], base + t[2]});
    mesh.triangle_polygon.push_back(0);
    mesh.triangle_level.push_back(0);
    mesh.triangle_emitter.push_back(emitter);
  }
}

/// The six faces of the box [lo, hi], facing into it (inward) or out of it, without the faces
/// listed in `omit` (2·axis + side, side 0 the lo face).
SolutionMesh box(const Vec3& lo, const Vec3& hi, bool inward, std::vector<int> omit = {}) {
  SolutionMesh mesh;
  for (std::size_t axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      if (std::find(omit.begin(), omit.end(), static_cast<int>(2 * axis) + side) != omit.end()) continue;
      const int out = side == 0 ? -1 : 1;
      add_rectangle(mesh, axis, side == 0 ? lo[axis] : hi[axis], lo, hi, inward ? -out : out);
    }
  return mesh;
}

std::filesystem::path temp_file(const std::string& name, const std::string& text) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "-" + name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

} // namespace

TEST_CASE("a scene file's camera comment is read with the --camera syntax", "[render][camera]") {
  const SceneFileCamera c = scene_file_camera("# a room\n# camera: 1,2,3, 4,5,6, 0,1,0, 45\nv 0 0 0\n", "room.obj");
  CHECK(c.diagnostics.empty());
  REQUIRE(c.camera);
  CHECK(c.camera->eye == Vec3{1, 2, 3});
  CHECK(c.camera->target == Vec3{4, 5, 6});
  CHECK(c.camera->up == Vec3{0, 1, 0});
  CHECK(c.camera->fovy == 45);
  // No blanks, Windows line ends, a leading blank: the same camera
  const SceneFileCamera tight = scene_file_camera("v 0 0 0\r\n  #camera:1,2,3,4,5,6,0,1,0,45\r\n", "room.obj");
  CHECK(tight.diagnostics.empty());
  REQUIRE(tight.camera);
  CHECK(tight.camera->eye == c.camera->eye);
  // Other comments, and text that merely mentions a camera, carry none
  for (const char* text : {"", "# the camera: 1,2,3,4,5,6,0,1,0,45\n", "v 0 0 0 # camera: 1,2,3,4,5,6,0,1,0,45\n",
                           "# cameras: 1,2,3,4,5,6,0,1,0,45"}) {
    INFO(text);
    const SceneFileCamera none = scene_file_camera(text, "room.obj");
    CHECK_FALSE(none.camera);
    CHECK(none.diagnostics.empty());
  }
  // From a file; a file that cannot be read has none (the loader reports it)
  const std::filesystem::path p = temp_file("camera.obj", "# camera: 0,1,-5,0,1,0,0,1,0,30\n");
  const SceneFileCamera from_file = scene_file_camera(p);
  REQUIRE(from_file.camera);
  CHECK(from_file.camera->eye == Vec3{0, 1, -5});
  std::filesystem::remove(p);
  CHECK_FALSE(scene_file_camera(std::filesystem::path("/no/such/scene.obj")).camera);
  CHECK(scene_file_camera(std::filesystem::temp_directory_path()).diagnostics.empty());
}

TEST_CASE("a malformed or repeated camera comment is an error naming file and line", "[render][camera]") {
  struct Case {
    const char* text;
    int line;
    const char* code;
    const char* says;
  } cases[] = {
      {"v 0 0 0\n\n# camera: 1,2,3\n", 3, "bad_camera", "ten comma-separated"},
      {"# camera: 1,2,3,1,2,3,0,1,0,45\n", 1, "bad_camera", "same point"},
      {"# camera: 0,0,0,0,0,1,0,0,1,45\n", 1, "bad_camera", "parallel"},
      {"# camera: 0,0,0,0,0,1,0,1,0,180\n", 1, "bad_camera", "field of view"},
      {"# camera: 0,0,0,0,0,1,0,1,0,x\n", 1, "bad_camera", "FOVY 'x'"},
      {"# camera: 0,0,0,0,0,1,0,1,0,45\nv 0 0 0\n\n# camera: 0,0,0,0,0,1,0,1,0,45\n", 4, "duplicate_camera", "line 1"},
  };
  for (const Case& c : cases) {
    INFO(c.text);
    const SceneFileCamera r = scene_file_camera(c.text, "scenes/room.obj");
    CHECK_FALSE(r.camera);
    REQUIRE(r.diagnostics.size() == 1);
    const Diagnostic& d = r.diagnostics[0];
    CHECK(d.severity == Severity::error);
    CHECK(d.code == c.code);
    CHECK(d.loc.file == "scenes/room.obj");
    CHECK(d.loc.line == c.line);
    CHECK(d.loc.column == 1);
    CHECK(d.message.find(c.says) != std::string::npos);
  }
}

TEST_CASE("is_enclosure: a box facing inward is a room, facing outward, open or half bare it is not",
          "[render][camera]") {
  const Vec3 lo{0, 0, 0}, hi{4, 3, 5};
  CHECK(is_enclosure(box(lo, hi, true)));
  CHECK_FALSE(is_enclosure(box(lo, hi, false)));
  CHECK_FALSE(is_enclosure(SolutionMesh{}));
  // Each missing face on its own (an open front like the Cornell box's, a missing ceiling, ...)
  for (int face = 0; face < 6; ++face) {
    INFO("without face " << face);
    CHECK_FALSE(is_enclosure(box(lo, hi, true, {face})));
  }
  // The wall z = 0 replaced by a part covering a fraction of it: 0.4 is too little, 0.6 enough
  for (const auto& [fraction, closed] : {std::pair{0.4, false}, std::pair{0.6, true}}) {
    SolutionMesh room = box(lo, hi, true, {4});
    add_rectangle(room, 2, 0, lo, Vec3{4 * fraction, 3, 0}, +1);
    INFO("fraction " << fraction);
    CHECK(is_enclosure(room) == closed);
  }
  // Furniture inside does not change the bounding box nor the walls
  SolutionMesh furnished = box(lo, hi, true);
  const SolutionMesh table = box({1, 0, 1}, {2, 0.8, 2}, false);
  for (std::size_t t = 0; t < table.triangles.size(); ++t) {
    const int base = static_cast<int>(furnished.positions.size());
    for (int k : table.triangles[t]) {
      furnished.positions.push_back(table.positions[static_cast<std::size_t>(k)]);
      furnished.radiance.push_back(table.radiance[static_cast<std::size_t>(k)]);
    }
    furnished.triangles.push_back({base, base + 1, base + 2});
    furnished.triangle_polygon.push_back(1);
    furnished.triangle_level.push_back(0);
    furnished.triangle_emitter.push_back(false);
  }
  CHECK(is_enclosure(furnished));
}

TEST_CASE("default_camera in a closed room stands near a wall and looks across at the lit region", "[render][camera]") {
  // The room [0, 4] x [0, 3] x [0, 5], dark, with a light on the ceiling (an emitter, not a lit
  // receiver) and one lit quad facing up at y = 0.8 over [2.5, 3.5] x [3.5, 4.5]
  const Vec3 lo{0, 0, 0}, hi{4, 3, 5};
  SolutionMesh room = box(lo, hi, true);
  add_rectangle(room, 1, 3, {1.5, 3, 2}, {2.5, 3, 3}, -1, 100, true);
  add_rectangle(room, 1, 0.8, {2.5, 0.8, 3.5}, {3.5, 0.8, 4.5}, +1, 1);
  REQUIRE(is_enclosure(room));

  // The lit centre: the lit quad's centre (two triangles of equal area and radiance)
  const Vec3 lit = lit_centre(room);
  CHECK(lit[0] == Approx(3));
  CHECK(lit[1] == Approx(0.8));
  CHECK(lit[2] == Approx(4));

  // The four eyes at 60% of the height, a tenth of the room in from each wall's middle:
  // (0.4, 1.8, 2.5), (3.6, 1.8, 2.5), (2, 1.8, 0.5), (2, 1.8, 4.5). Horizontal distances to (3, 4):
  // sqrt(2.6² + 1.5²) = 3.00, sqrt(0.6² + 1.5²) = 1.62, sqrt(1² + 3.5²) = 3.64, sqrt(1² + 0.5²) = 1.12
  const Camera c = default_camera(room);
  CHECK(c.eye[0] == Approx(2));
  CHECK(c.eye[1] == Approx(1.8));
  CHECK(c.eye[2] == Approx(0.5));
  CHECK(c.target[0] == Approx(3));
  CHECK(c.target[1] == Approx(0.8));
  CHECK(c.target[2] == Approx(4));
  CHECK(c.up == Vec3{0, 1, 0});
  CHECK(c.fovy == 60);
  CHECK(c.is_valid());

  // From there the lit quad is at the image's centre
  const ToneMap tm(1);
  const LinearImage image = render_linear(room, c, 32, 32, tm);
  const std::array<float, 3>& centre = image.at(16, 16);
  CHECK(centre[0] > 0.1f);
  // A dark room (nothing lit): the camera still stands inside, looking at the room's centre
  SolutionMesh dark = box(lo, hi, true);
  const Camera d = default_camera(dark);
  CHECK(d.target == Vec3{2, 1.5, 2.5});
  for (std::size_t a = 0; a < 3; ++a) {
    CHECK(d.eye[a] > lo[a]);
    CHECK(d.eye[a] < hi[a]);
  }
  // The same box facing outward is framed from outside as before
  CHECK(default_camera(box(lo, hi, false)).eye[2] < lo[2]);
}
