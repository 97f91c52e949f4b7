// The render module: camera syntax and validity, default framing, and images of hand-built
// solutions whose pixels are known from the exact projection (constant and linear radiance,
// one-sided faces, coplanar lights, the wireframe overlay), and the Cornell box's orientation.
#include "penumbra/render/camera.hpp"
#include "penumbra/render/renderer.hpp"
#include "penumbra/scene/cornell_box.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

using namespace penumbra;

namespace {

using Vec3 = SolutionMesh::Vec3;

constexpr double pi = 3.14159265358979323846;

/// Append a planar quad p0 p1 p2 p3 (counter-clockwise seen from its front) as the triangles
/// (p0, p1, p2) and (p0, p2, p3), with the given vertex radiances.
void add_quad(SolutionMesh& mesh, const std::array<Vec3, 4>& p, const std::array<Rgb, 4>& radiance, int level = 0,
              bool emitter = false, int polygon = 0) {
  const int base = static_cast<int>(mesh.positions.size());
  for (std::size_t k = 0; k < 4; ++k) {
    mesh.positions.push_back(p[k]);
    mesh.radiance.push_back(radiance[k]);
  }
  for (const std::array<int, 3>& t : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
    mesh.triangles.push_back({base + t[0], base + t[1], base + t[2]});
    mesh.triangle_polygon.push_back(polygon);
    mesh.triangle_level.push_back(level);
    mesh.triangle_emitter.push_back(emitter);
  }
}

Rgb grey(double r) { return {r, r, r}; }

/// The square [-a, a]² in the plane z = z0, facing -z (toward a camera on the -z side).
std::array<Vec3, 4> square_facing_minus_z(double a, double z0 = 0) {
  return {Vec3{-a, -a, z0}, Vec3{-a, a, z0}, Vec3{a, a, z0}, Vec3{a, -a, z0}};
}

Camera looking_along_z(double distance, double fovy = 40) {
  Camera c;
  c.eye = {0, 0, -distance};
  c.target = {0, 0, 0};
  c.up = {0, 1, 0};
  c.fovy = fovy;
  return c;
}

/// Exact projection for a camera looking along +z with up +y (so the image's right is -x):
/// the image position (in pixels from the top-left corner) of a world point in front of it.
std::array<double, 2> project(const Camera& c, const Vec3& p, int w, int h) {
  const double th = std::tan(c.fovy * pi / 360), aspect = static_cast<double>(w) / h;
  const double dz = p[2] - c.eye[2];
  const double sx = -(p[0] - c.eye[0]) / dz / (th * aspect);
  const double sy = (p[1] - c.eye[1]) / dz / th;
  return {(sx + 1) / 2 * w, (1 - sy) / 2 * h};
}

/// The direction of the ray through image position (px, py) for such a camera (not normalised).
Vec3 ray_direction(const Camera& c, double px, double py, int w, int h) {
  const double th = std::tan(c.fovy * pi / 360), aspect = static_cast<double>(w) / h;
  const double sx = 2 * px / w - 1, sy = 1 - 2 * py / h;
  return {-sx * th * aspect, sy * th, 1};
}

double distance_to_segment(const std::array<double, 2>& q, const std::array<double, 2>& a,
                           const std::array<double, 2>& b) {
  const double ux = b[0] - a[0], uy = b[1] - a[1];
  const double t = std::clamp(((q[0] - a[0]) * ux + (q[1] - a[1]) * uy) / (ux * ux + uy * uy), 0.0, 1.0);
  const double dx = a[0] + t * ux - q[0], dy = a[1] + t * uy - q[1];
  return std::sqrt(dx * dx + dy * dy);
}

/// Write an image for a person to look at when PENUMBRA_TEST_IMAGES names a directory.
void maybe_write(const Image8& image, const char* name) {
  if (const char* dir = std::getenv("PENUMBRA_TEST_IMAGES")) write_png(std::filesystem::path(dir) / name, image);
}

/// A stand-in solution of the Cornell box for looking at, not for values: every polygon a triangle
/// fan, each triangle split 4-way `levels` times (levels recorded), radiance Ke on the light and
/// elsewhere Kd · (direct light from a point source at the light's centre with the light's cosine,
/// no shadows, + a constant ambient term).
SolutionMesh fake_cornell_solution(int levels) {
  const Scene scene = cornell_box();
  const Vec3 light_centre{278, 548.8, 279.5};
  const double light_area = 130.0 * 105.0;
  const Rgb ke{17, 12, 4};
  SolutionMesh mesh;
  for (const Polygon& poly : scene.polygons) {
    const Material& m = scene.materials[static_cast<std::size_t>(poly.material)];
    std::vector<Vec3> pts;
    for (const Point_3& q : scene.points_of(poly)) pts.push_back({to_real(q.x), to_real(q.y), to_real(q.z)});
    Vec3 n{to_real(poly.normal.x), to_real(poly.normal.y), to_real(poly.normal.z)};
    const double nl = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (double& c : n) c /= nl;
    auto radiance_at = [&](const Vec3& p) -> Rgb {
      if (m.is_emitter()) return m.ke;
      const Vec3 d{light_centre[0] - p[0], light_centre[1] - p[1], light_centre[2] - p[2]};
      const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2], r = std::sqrt(r2);
      const double cos_receiver = std::max(0.0, (d[0] * n[0] + d[1] * n[1] + d[2] * n[2]) / r);
      const double cos_light = std::max(0.0, d[1] / r);
      const double direct = light_area * cos_receiver * cos_light / (pi * r2);
      Rgb out;
      for (std::size_t c = 0; c < 3; ++c) out[c] = m.kd[c] * ke[c] * (direct + 0.01);
      return out;
    };
    std::vector<std::array<Vec3, 3>> tris;
    for (std::size_t k = 1; k + 1 < pts.size(); ++k) tris.push_back({pts[0], pts[k], pts[k + 1]});
    for (int level = 0; level <= levels; ++level) {
      if (level == levels) {
        for (const auto& t : tris) {
          const int base = static_cast<int>(mesh.positions.size());
          for (const Vec3& p : t) {
            mesh.positions.push_back(p);
            mesh.radiance.push_back(radiance_at(p));
          }
          mesh.triangles.push_back({base, base + 1, base + 2});
          mesh.triangle_polygon.push_back(poly.number);
          mesh.triangle_level.push_back(levels);
          mesh.triangle_emitter.push_back(m.is_emitter());
        }
        break;
      }
      // Split each triangle at its edge midpoints, keeping the orientation
      std::vector<std::array<Vec3, 3>> finer;
      auto mid = [](const Vec3& a, const Vec3& b) {
        return Vec3{(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2};
      };
      for (const auto& t : tris) {
        const Vec3 a = mid(t[0], t[1]), b = mid(t[1], t[2]), c = mid(t[2], t[0]);
        finer.push_back({t[0], a, c});
        finer.push_back({a, t[1], b});
        finer.push_back({c, b, t[2]});
        finer.push_back({a, b, c});
      }
      tris = std::move(finer);
    }
  }
  return mesh;
}

} // namespace

TEST_CASE("parse_camera reads ten numbers", "[render]") {
  std::string why;
  std::optional<Camera> c = parse_camera("278,273,-800,278,273,0,0,1,0,39.3", &why);
  REQUIRE(c);
  CHECK(c->eye == Vec3{278, 273, -800});
  CHECK(c->target == Vec3{278, 273, 0});
  CHECK(c->up == Vec3{0, 1, 0});
  CHECK(c->fovy == 39.3);
  CHECK(parse_camera(" 1, 2 ,3,4,5,6, 0,0,1 , 90 "));
  // A camera inside a wall (the Cornell box's left wall) is valid
  CHECK(parse_camera("554,273,100,0,273,100,0,1,0,60"));
  // The up vector need not be orthogonal to the view direction
  CHECK(parse_camera("0,0,0,0,0,1,0,1,1,45"));
}

TEST_CASE("parse_camera rejects bad cameras with a reason", "[render]") {
  auto rejects = [](const char* text, const char* reason_part) {
    std::string why;
    INFO(text);
    CHECK_FALSE(parse_camera(text, &why));
    INFO(why);
    CHECK(why.find(reason_part) != std::string::npos);
  };
  rejects("0,0,0,0,0,1,0,1,0", "ten");
  rejects("0,0,0,0,0,1,0,1,0,45,1", "ten");
  rejects("", "ten");
  rejects("0,0,0,0,0,1,0,abc,0,45", "UY 'abc' is not a decimal number");
  rejects("0,0,0,0,0,1,0,1,0,", "FOVY");
  rejects("nan,0,0,0,0,1,0,1,0,45", "NaN");
  rejects("0,0,0,0,0,1,0,inf,0,45", "infinite");
  rejects("0,0,0,0,0,1,0,1e400,0,45", "beyond the range");
  rejects("0,0,0,0,0,1,0,0,0,45", "up vector is zero");
  rejects("0,0,0,0,0,1,0,0,-3,45", "parallel");
  rejects("0,0,0,0.1,0.1,0,1,1,0,45", "parallel");
  rejects("0,0,0,1,1,0,0.1,0.1,0,45", "parallel");
  rejects("5,5,5,5,5,5,0,1,0,45", "same point");
  rejects("0,0,0,0,0,1,0,1,0,0", "field of view");
  rejects("0,0,0,0,0,1,0,1,0,180", "field of view");
  rejects("0,0,0,0,0,1,0,1,0,-10", "field of view");
  rejects("0,0,0,0,0,1,0,1,0,200", "field of view");
}

TEST_CASE("parse_size reads WxH within [1, 16384]", "[render]") {
  CHECK(parse_size("512x384") == ImageSize{512, 384});
  CHECK(parse_size("1x1") == ImageSize{1, 1});
  CHECK(parse_size("16384x16384") == ImageSize{16384, 16384});
  CHECK(parse_size("640X480") == ImageSize{640, 480});
  CHECK(parse_size(" 64x32 ") == ImageSize{64, 32});
  for (const char* bad : {"0x0", "0x5", "5x0", "16385x10", "10x16385", "-1x5", "5x", "x5", "5", "5.5x5", "axb", "",
                          "5x5x5", "99999999999x5"}) {
    std::string why;
    INFO(bad);
    CHECK_FALSE(parse_size(bad, &why));
    CHECK_FALSE(why.empty());
  }
}

TEST_CASE("camera frame: Cornell camera looks along +z with the image's right toward -x", "[render]") {
  const Camera c = cornell_box_camera();
  CHECK(c.eye == Vec3{278, 273, -800});
  CHECK(c.target == Vec3{278, 273, 0});
  CHECK(c.fovy == Approx(39.3077).epsilon(1e-5));
  const CameraFrame f = camera_frame(c);
  CHECK(f.forward[2] == Approx(1));
  CHECK(f.right[0] == Approx(-1));
  CHECK(f.up[1] == Approx(1));
  Camera bad = c;
  bad.up = {0, 0, 0};
  CHECK_THROWS_AS(camera_frame(bad), std::invalid_argument);
}

TEST_CASE("default_camera uses the Cornell camera for the Cornell box and frames other scenes", "[render]") {
  const SolutionMesh cornell = fake_cornell_solution(0);
  const Camera c = default_camera(cornell);
  CHECK(c.eye == cornell_box_camera().eye);
  CHECK(c.target == cornell_box_camera().target);
  CHECK(c.fovy == cornell_box_camera().fovy);

  // A box that is not the Cornell box: every corner projects into the image, looking along +z
  SolutionMesh box;
  const Vec3 lo{-3, 10, 5}, hi{7, 12, 9};
  add_quad(box,
           {Vec3{lo[0], lo[1], lo[2]}, Vec3{hi[0], lo[1], lo[2]}, Vec3{hi[0], hi[1], hi[2]}, Vec3{lo[0], hi[1], hi[2]}},
           {grey(1), grey(1), grey(1), grey(1)});
  const Camera d = default_camera(box);
  CHECK(d.eye[2] < lo[2]);
  CHECK(d.target == Vec3{2, 11, 7});
  CHECK(d.is_valid());
  for (double x : {lo[0], hi[0]})
    for (double y : {lo[1], hi[1]})
      for (double z : {lo[2], hi[2]}) {
        const std::array<double, 2> p = project(d, {x, y, z}, 100, 100);
        CHECK(p[0] > 0);
        CHECK(p[0] < 100);
        CHECK(p[1] > 0);
        CHECK(p[1] < 100);
      }
  // The front face fills most of the width: framed, not lost in the distance
  const double width_px =
      project(d, {lo[0], lo[1], lo[2]}, 100, 100)[0] - project(d, {hi[0], lo[1], lo[2]}, 100, 100)[0];
  CHECK(width_px > 85);
  CHECK(default_camera(SolutionMesh{}).is_valid());
}

TEST_CASE("a quad filling the view with constant radiance renders as the tone-mapped value", "[render]") {
  SolutionMesh mesh;
  const Rgb r{0.3, 0.2, 0.05};
  add_quad(mesh, square_facing_minus_z(100), {r, r, r, r});
  const ToneMap tm(20);
  const Camera cam = looking_along_z(10);
  const Rgb expected = tm.display(r);
  const LinearImage linear = render_linear(mesh, cam, 48, 32, tm);
  const Image8 image = render(mesh, cam, 48, 32, tm);
  REQUIRE(image.width == 48);
  REQUIRE(image.height == 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 48; ++x)
      for (std::size_t c = 0; c < 3; ++c) {
        REQUIRE(linear.at(x, y)[c] == Approx(expected[c]).epsilon(1e-6));
        REQUIRE(image.rgb[(static_cast<std::size_t>(y) * 48 + static_cast<std::size_t>(x)) * 3 + c] ==
                encode_srgb(expected[c]));
      }
}

TEST_CASE("a quad seen from behind renders black, and so does the background", "[render]") {
  SolutionMesh mesh;
  add_quad(mesh, square_facing_minus_z(100), {grey(1), grey(1), grey(1), grey(1)});
  const ToneMap tm(20);
  Camera behind;
  behind.eye = {0, 0, 10};
  behind.target = {0, 0, 0};
  const Image8 back = render(mesh, behind, 16, 16, tm);
  CHECK(std::all_of(back.rgb.begin(), back.rgb.end(), [](std::uint8_t v) { return v == 0; }));
  Camera away = looking_along_z(10);
  away.target = {0, 0, -20};
  const Image8 nothing = render(mesh, away, 16, 16, tm);
  CHECK(std::all_of(nothing.rgb.begin(), nothing.rgb.end(), [](std::uint8_t v) { return v == 0; }));
  // The back face still hides what lies behind it (occlusion is two-sided)
  SolutionMesh two = mesh;
  add_quad(two, {Vec3{-1, -1, 5}, Vec3{1, -1, 5}, Vec3{1, 1, 5}, Vec3{-1, 1, 5}}, {grey(1), grey(1), grey(1), grey(1)});
  Camera far_behind;
  far_behind.eye = {0, 0, 10};
  far_behind.target = {0, 0, 0};
  const Image8 hidden = render(two, far_behind, 16, 16, tm);
  CHECK(hidden.pixel(8, 8)[0] > 0); // the small quad at z = 5 faces +z, toward this camera
  Camera beyond = far_behind;
  beyond.eye = {0, 0, -10};
  const Image8 front = render(two, beyond, 16, 16, tm);
  CHECK(front.pixel(8, 8)[0] > 0); // the big quad is in front now and lit
}

TEST_CASE("a linear radiance ramp renders as a linear ramp (fronto-parallel)", "[render]") {
  // Radiance 0.25 + 0.02 x on [-10, 10]²: within the display range for sf = 0.01 (display = 1.79 · radiance)
  auto ramp = [](double x) { return 0.25 + 0.02 * x; };
  SolutionMesh mesh;
  const auto p = square_facing_minus_z(10);
  add_quad(mesh, p, {grey(ramp(p[0][0])), grey(ramp(p[1][0])), grey(ramp(p[2][0])), grey(ramp(p[3][0]))});
  const ToneMap tm(50);
  const Camera cam = looking_along_z(20, 40); // sees x in about ±7.3
  const int w = 64, h = 48;
  const LinearImage image = render_linear(mesh, cam, w, h, tm);
  // The pixel centre's world point: on a plane parallel to the image the projection is affine, so
  // the mean over the 2 × 2 samples of a linear function is its value at the pixel centre
  const double th = std::tan(40 * pi / 360), aspect = static_cast<double>(w) / h;
  for (int x : {0, 5, 17, 32, 46, 63})
    for (int y : {0, 11, 24, 47}) {
      const double sx = 2 * (x + 0.5) / w - 1;
      const double world_x = -sx * th * aspect * 20;
      INFO("pixel " << x << ", " << y);
      CHECK(image.at(x, y)[0] == Approx(tm.display(grey(ramp(world_x)))[0]).epsilon(1e-5));
    }
}

TEST_CASE("a linear radiance ramp on a tilted plane follows the exact projection", "[render]") {
  // The plane z = x tan 30°, radiance linear in world x; one sample at each pixel centre
  const double slope = std::tan(30 * pi / 180);
  auto ramp = [](double x) { return 0.25 + 0.007 * x; };
  std::array<Vec3, 4> p{Vec3{-30, -30, -30 * slope}, Vec3{-30, 30, -30 * slope}, Vec3{30, 30, 30 * slope},
                        Vec3{30, -30, 30 * slope}};
  SolutionMesh mesh;
  add_quad(mesh, p, {grey(ramp(p[0][0])), grey(ramp(p[1][0])), grey(ramp(p[2][0])), grey(ramp(p[3][0]))});
  const ToneMap tm(50);
  const Camera cam = looking_along_z(20, 40);
  const int w = 64, h = 48;
  RenderOptions one;
  one.samples_per_axis = 1;
  const LinearImage image = render_linear(mesh, cam, w, h, tm, one);
  double lo = 1, hi = 0;
  for (int x : {0, 9, 21, 32, 40, 63})
    for (int y : {0, 13, 30, 47}) {
      // Meet the ray with the plane: -20 + s dz = slope · s dx
      const Vec3 d = ray_direction(cam, x + 0.5, y + 0.5, w, h);
      const double s = 20 / (d[2] - slope * d[0]);
      const double world_x = s * d[0];
      INFO("pixel " << x << ", " << y << " world x " << world_x);
      const double expected = tm.display(grey(ramp(world_x)))[0];
      CHECK(image.at(x, y)[0] == Approx(expected).epsilon(1e-5));
      lo = std::min(lo, expected);
      hi = std::max(hi, expected);
    }
  CHECK(hi - lo > 0.2); // the check spans a real part of the ramp
}

TEST_CASE("a front-facing light coplanar with a surface shows the light", "[render]") {
  // A grey ceiling and a light lying in its plane, in both triangle orders
  const ToneMap tm(20);
  const Camera cam = looking_along_z(10, 60);
  for (bool light_first : {false, true}) {
    SolutionMesh mesh;
    auto ceiling = [&] {
      add_quad(mesh, square_facing_minus_z(100), {grey(0.1), grey(0.1), grey(0.1), grey(0.1)}, 0, false, 0);
    };
    auto light = [&] {
      add_quad(mesh, square_facing_minus_z(2), {grey(50), grey(50), grey(50), grey(50)}, 0, true, 1);
    };
    if (light_first) {
      light();
      ceiling();
    } else {
      ceiling();
      light();
    }
    const LinearImage image = render_linear(mesh, cam, 32, 32, tm);
    INFO("light first " << light_first);
    CHECK(image.at(16, 16)[0] == 1.0f);
    CHECK(image.at(2, 2)[0] == Approx(tm.display(grey(0.1))[0]).epsilon(1e-6));
  }
}

TEST_CASE("the image does not depend on the number of threads", "[render]") {
  const SolutionMesh mesh = fake_cornell_solution(1);
  const ToneMap tm = ToneMap::for_solution(mesh);
  RenderOptions one, three;
  one.threads = 1;
  three.threads = 3;
  CHECK(render(mesh, cornell_box_camera(), 40, 30, tm, one).rgb ==
        render(mesh, cornell_box_camera(), 40, 30, tm, three).rgb);
}

namespace {

/// The square square_facing_minus_z(1) as four triangles (centre, corner k, corner k + 1) at a
/// level, grey 0.2.
SolutionMesh square_around_centre(int level) {
  SolutionMesh mesh;
  const Vec3 c{0, 0, 0};
  const auto q = square_facing_minus_z(1);
  for (std::size_t k = 0; k < 4; ++k) {
    const int base = static_cast<int>(mesh.positions.size());
    for (const Vec3& p : {c, q[k], q[(k + 1) % 4]}) {
      mesh.positions.push_back(p);
      mesh.radiance.push_back(grey(0.2));
    }
    mesh.triangles.push_back({base, base + 1, base + 2});
    mesh.triangle_polygon.push_back(0);
    mesh.triangle_level.push_back(level);
    mesh.triangle_emitter.push_back(false);
  }
  return mesh;
}

} // namespace

TEST_CASE("the wireframe image differs from the plain one only near edges", "[render]") {
  // A square split into four level-2 triangles around its centre
  const Vec3 c{0, 0, 0};
  const auto q = square_facing_minus_z(1);
  const SolutionMesh mesh = square_around_centre(2);
  const ToneMap tm(50);
  const Camera cam = looking_along_z(4, 40);
  const int w = 80, h = 60;
  const LinearImage plain = render_linear(mesh, cam, w, h, tm);
  RenderOptions wire;
  wire.wireframe = true;
  const LinearImage lines = render_linear(mesh, cam, w, h, tm, wire);

  // Edges in the image, by the exact projection
  std::vector<std::array<std::array<double, 2>, 2>> edges;
  for (std::size_t k = 0; k < 4; ++k) {
    edges.push_back({project(cam, q[k], w, h), project(cam, q[(k + 1) % 4], w, h)});
    edges.push_back({project(cam, c, w, h), project(cam, q[k], w, h)});
  }
  int differing = 0, far_from_edges = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double d = 1e9;
      for (const auto& e : edges) d = std::min(d, distance_to_segment({x + 0.5, y + 0.5}, e[0], e[1]));
      const bool differs = plain.at(x, y) != lines.at(x, y);
      INFO("pixel " << x << ", " << y << " at " << d << " px from an edge");
      // A sample within line_width / 2 of an edge; samples lie within √2/2 px of the centre
      if (differs) CHECK(d <= wire.line_width / 2 + std::sqrt(0.5) + 1e-9);
      if (d > 2) {
        ++far_from_edges;
        CHECK_FALSE(differs);
      }
      differing += differs;
    }
  CHECK(differing > 4 * 20); // the six edges are drawn (boundary ~ 4 × 26 px, diagonals ~ 2 × 37 px)
  CHECK(far_from_edges > w * h / 2);
  // On the diagonal through the centre a pixel is (mostly) the level-2 colour, blue
  const std::array<double, 2> centre = project(cam, c, w, h);
  const std::array<float, 3>& on_edge = lines.at(static_cast<int>(centre[0]) + 5, static_cast<int>(centre[1]) + 5);
  CHECK(on_edge[2] > 0.5f);
  CHECK(on_edge[2] > on_edge[0]);
  CHECK(on_edge[2] > on_edge[1]);
  CHECK(wireframe_colour(1) == std::array<float, 3>{0, 1, 0});
  CHECK(wireframe_colour(2) == std::array<float, 3>{0, 0, 1});
  CHECK(wireframe_colour(3) == std::array<float, 3>{1, 0, 0});
  CHECK(wireframe_colour(7) == wireframe_colour(1));
}

TEST_CASE("the constraints image draws only the edges on constraints: discontinuities red and contacts blue",
          "[render]") {
  // A square split into four triangles around its centre; the diagonal from the centre to corner
  // 0 is a discontinuity (edge 0 of triangle 0, edge 2 of triangle 3), the one to corner 1 a
  // contact (edge 0 of triangle 1, edge 2 of triangle 0), everything else free
  using Kind = SolutionMesh::EdgeKind;
  const Vec3 c{0, 0, 0};
  const auto q = square_facing_minus_z(1);
  SolutionMesh mesh = square_around_centre(1);
  mesh.triangle_edges.assign(4, {Kind::free, Kind::free, Kind::free});
  mesh.triangle_edges[0][0] = Kind::discontinuity;
  mesh.triangle_edges[3][2] = Kind::discontinuity;
  mesh.triangle_edges[1][0] = Kind::contact;
  mesh.triangle_edges[0][2] = Kind::contact;
  const ToneMap tm(50);
  const Camera cam = looking_along_z(4, 40);
  const int w = 80, h = 60;
  const LinearImage plain = render_linear(mesh, cam, w, h, tm);
  RenderOptions o;
  o.constraints = true;
  const LinearImage drawn = render_linear(mesh, cam, w, h, tm, o);
  const std::array<std::array<double, 2>, 2> red{project(cam, c, w, h), project(cam, q[0], w, h)};
  const std::array<std::array<double, 2>, 2> blue{project(cam, c, w, h), project(cam, q[1], w, h)};
  int reds = 0, blues = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double dr = distance_to_segment({x + 0.5, y + 0.5}, red[0], red[1]);
      const double db = distance_to_segment({x + 0.5, y + 0.5}, blue[0], blue[1]);
      const std::array<float, 3>& p = drawn.at(x, y);
      INFO("pixel " << x << ", " << y << ": " << dr << " px from the discontinuity, " << db << " from the contact");
      if (dr > 2 && db > 2) CHECK(p == plain.at(x, y)); // free edges and faces as in the plain image
      reds += p[0] > 0.5f && p[1] < 0.1f && p[2] < 0.1f;
      blues += p[2] > 0.5f && p[0] < 0.1f;
    }
  CHECK(reds > 10); // the diagonal, about 18 px long on screen
  CHECK(blues > 10);
  SolutionMesh without = mesh;
  without.triangle_edges.clear();
  CHECK_THROWS_AS(render_constraints(without, cam, 10, 10, tm), std::invalid_argument);
}

TEST_CASE("render rejects bad sizes, cameras, options and meshes", "[render]") {
  SolutionMesh mesh;
  add_quad(mesh, square_facing_minus_z(1), {grey(1), grey(1), grey(1), grey(1)});
  const ToneMap tm(10);
  const Camera cam = looking_along_z(5);
  CHECK_THROWS_AS(render(mesh, cam, 0, 10, tm), std::invalid_argument);
  CHECK_THROWS_AS(render(mesh, cam, 10, max_image_side + 1, tm), std::invalid_argument);
  Camera bad = cam;
  bad.fovy = 180;
  CHECK_THROWS_AS(render(mesh, bad, 10, 10, tm), std::invalid_argument);
  RenderOptions o;
  o.samples_per_axis = 0;
  CHECK_THROWS_AS(render(mesh, cam, 10, 10, tm, o), std::invalid_argument);
  SolutionMesh broken = mesh;
  broken.triangles[1][2] = 99;
  CHECK_THROWS_AS(render(broken, cam, 10, 10, tm), std::invalid_argument);
  broken = mesh;
  broken.triangle_level.clear();
  CHECK_NOTHROW(render(broken, cam, 10, 10, tm));
  CHECK_THROWS_AS(render_wireframe(broken, cam, 10, 10, tm), std::invalid_argument);
  CHECK(render(SolutionMesh{}, cam, 4, 4, tm).rgb == std::vector<std::uint8_t>(4 * 4 * 3, 0));
}

TEST_CASE("the Cornell box renders with the red wall on the left and the green wall on the right", "[render]") {
  const SolutionMesh mesh = fake_cornell_solution(3);
  const ToneMap tm = ToneMap::for_solution(mesh);
  const Camera cam = default_camera(mesh);
  const int w = 256, h = 256;
  const LinearImage linear = render_linear(mesh, cam, w, h, tm);
  maybe_write(to_srgb8(linear), "cornell_fake.png");
  maybe_write(render_wireframe(mesh, cam, w, h, tm), "cornell_fake_mesh.png");
  auto px = [&](double fx, double fy) { return linear.at(static_cast<int>(fx * w), static_cast<int>(fy * h)); };
  // Left, half height: the red wall (x ≈ 556); right: the green wall (x = 0). Linear display values.
  const auto left = px(0.08, 0.5);
  CHECK(left[0] > 2 * left[1]);
  CHECK(left[0] > 2 * left[2]);
  const auto right = px(0.92, 0.5);
  CHECK(right[1] > 1.5 * right[0]);
  CHECK(right[1] > 2 * right[2]);
  // The light, centred at (278, 548.8, 279.5), seen from below near the top of the image: white
  const std::array<double, 2> light = project(cam, {278, 548.8, 279.5}, w, h);
  CHECK(light[1] / h == Approx(0.1423).margin(0.002));
  CHECK(linear.at(static_cast<int>(light[0]), static_cast<int>(light[1])) == std::array<float, 3>{1, 1, 1});
  // The open front: the corners of the image look past the box's front edges at nothing
  CHECK(px(0.0, 0.0) == std::array<float, 3>{0, 0, 0});
  CHECK(px(0.999, 0.999) == std::array<float, 3>{0, 0, 0});
}
