// penumbra bench mesh: insertion throughput of the hierarchical triangulation (paper sec. 3.1) on a
// 16 x 16 square, and its memory per leaf triangle. Cases: grid points (one level refined), grid
// points then long segments crossing each other and the grid's triangles, random long segments
// alone, and points at random leaves (each a new level). Memory is the growth of glibc's heap in use
// (mallinfo2: uordblks + hblkhd) while the hierarchy is built, divided by its leaves: every byte the
// hierarchy, its CGAL triangulations and their GMP numbers hold, and nothing else (the bench
// allocates nothing else meanwhile). Under AddressSanitizer, whose allocator glibc's counters do not
// see, the same figure comes from the sanitizer's own count of allocated bytes.
#include "bench.hpp"
#include "commands.hpp"

#include "penumbra/io/mesh_export.hpp"
#include "penumbra/io/svg_plot.hpp"
#include "penumbra/mesh/hierarchical_triangulation.hpp"

#include <nlohmann/json.hpp>

#include <malloc.h>

#if defined(__SANITIZE_ADDRESS__)
#define PENUMBRA_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PENUMBRA_ASAN 1
#endif
#endif
#ifdef PENUMBRA_ASAN
#include <sanitizer/allocator_interface.h>
#endif

#include <chrono>
#include <iostream>
#include <random>
#include <sstream>

namespace penumbra::cli {

namespace {

using Clock = std::chrono::steady_clock;


struct Case {
  std::string name;
  std::string unit; ///< what one operation is: "points" or "segments"
  std::size_t operations = 0;
  double seconds = 0;
  std::size_t vertices = 0, leaves = 0, hedges = 0;
  int depth = 0;
  double bytes_per_leaf = 0;
};

Rational q(long n, long d = 1) {
  Rational r(n, d);
  r.canonicalize();
  return r;
}

const int side = 16;

std::vector<Point_2> square() { return {{0, 0}, {side, 0}, {side, side}, {0, side}}; }

/// The interior points of the lattice of step side / (n + 1).
std::vector<Point_2> grid_points(int n) {
  std::vector<Point_2> out;
  for (int i = 1; i <= n; ++i)
    for (int j = 1; j <= n; ++j) out.push_back({q(side * i, n + 1), q(side * j, n + 1)});
  return out;
}

/// Segments between random points of the square's boundary on different sides (lattice of step
/// 1/16), so that they are long and cross each other: about count^2 / 4 crossings.
std::vector<std::pair<Point_2, Point_2>> long_segments(int count, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> sdist(0, 3), tdist(1, side * 16 - 1);
  auto on_side = [&](int s) -> Point_2 {
    Rational t = q(tdist(rng), 16);
    switch (s) {
    case 0:
      return {t, 0};
    case 1:
      return {side, t};
    case 2:
      return {t, side};
    default:
      return {0, t};
    }
  };
  std::vector<std::pair<Point_2, Point_2>> out;
  while (static_cast<int>(out.size()) < count) {
    int s0 = sdist(rng), s1 = sdist(rng);
    if (s0 == s1) continue;
    Point_2 a = on_side(s0); // sequenced: argument order would differ between compilers
    Point_2 b = on_side(s1);
    out.emplace_back(std::move(a), std::move(b));
  }
  return out;
}

/// Build a hierarchy with `build` and time `run` on it; memory from before the hierarchy exists.
template <class Setup, class Run>
Case measure(std::string name, std::string unit, Setup&& setup, Run&& run) {
  Case c;
  c.name = std::move(name);
  c.unit = std::move(unit);
  std::size_t before = heap_in_use();
  {
    HierarchicalTriangulation h(square());
    setup(h);
    auto t0 = Clock::now();
    c.operations = run(h);
    c.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    c.vertices = h.vertex_count();
    c.leaves = h.leaves().size();
    c.hedges = h.hedge_count();
    c.depth = h.depth();
    std::size_t after = heap_in_use();
    c.bytes_per_leaf = after > before ? static_cast<double>(after - before) / static_cast<double>(c.leaves) : 0;
  }
  return c;
}

Point_2 centroid(const HierarchicalTriangulation& h, NodeId n) {
  const auto& c = h.corners(n);
  const Point_2 &a = h.vertex(c[0]).position, &b = h.vertex(c[1]).position, &d = h.vertex(c[2]).position;
  Rational x = (a.x + b.x + d.x) / 3, y = (a.y + b.y + d.y) / 3;
  return {x, y};
}

/// A small hierarchy in the manner of the paper's Fig. 3 for the docs' drawing: a coarse grid and
/// two discontinuities at level 0, the left half subdivided (level 1), its lower-left quarter again
/// (level 2), then a segment across all levels.
HierarchicalTriangulation demo_hierarchy() {
  HierarchicalTriangulation h(square());
  for (int i = 1; i <= 3; ++i)
    for (int j = 1; j <= 3; ++j) h.insert_point({4 * i, 4 * j}, {ProvenanceKind::grid, {}});
  h.insert_segment({2, 3}, {13, 6}, {ProvenanceKind::event, {0}});
  h.insert_segment({3, 13}, {12, 9}, {ProvenanceKind::event, {1}});
  for (int level = 0; level < 2; ++level) {
    Rational limit = level == 0 ? 8 : 5;
    for (NodeId l : h.nodes_at_level(level)) {
      if (!h.is_alive(l) || !h.is_leaf(l)) continue;
      Point_2 g = centroid(h, l);
      if (g.x < limit && (level == 0 || g.y < 8)) h.insert_point(g, {ProvenanceKind::maximum, {}}, l);
    }
  }
  h.insert_segment({1, 1}, {7, 15}, {ProvenanceKind::event, {2}});
  return h;
}

} // namespace

int bench_mesh(const BenchOptions& o) {
  std::mt19937_64 rng(o.seed);
  const Provenance grid{ProvenanceKind::grid, {}};
  const Provenance event{ProvenanceKind::event, {}};
  std::vector<Case> cases;
  auto nothing = [](HierarchicalTriangulation&) {};

  // Grid points, refining level 0
  for (int n : {15, 31, 63}) {
    std::vector<Point_2> pts = grid_points(n);
    cases.push_back(measure("grid " + std::to_string(n) + "x" + std::to_string(n), "points", nothing,
                            [&](HierarchicalTriangulation& h) {
                              for (const Point_2& p : pts) h.insert_point(p, grid);
                              return pts.size();
                            }));
  }
  // Long crossing segments, alone and across a 15 x 15 grid's triangles
  for (int count : {20, 40}) {
    auto segs = long_segments(count, rng);
    cases.push_back(
        measure(std::to_string(count) + " long segments", "segments", nothing, [&](HierarchicalTriangulation& h) {
          for (const auto& [a, b] : segs) h.insert_segment(a, b, event);
          return segs.size();
        }));
    std::vector<Point_2> pts = grid_points(15);
    cases.push_back(measure(
        std::to_string(count) + " long segments on grid 15x15", "segments",
        [&](HierarchicalTriangulation& h) {
          for (const Point_2& p : pts) h.insert_point(p, grid);
        },
        [&](HierarchicalTriangulation& h) {
          for (const auto& [a, b] : segs) h.insert_segment(a, b, event);
          return segs.size();
        }));
  }
  // Points at random leaves: each subdivides a leaf (a new level) or refines a parent, then anchors
  {
    std::uniform_int_distribution<int> w(1, 6);
    cases.push_back(measure("1000 points at random leaves", "points", nothing, [&](HierarchicalTriangulation& h) {
      std::size_t done = 0;
      for (int i = 0; i < 1000; ++i) {
        std::vector<NodeId> leaves = h.leaves();
        NodeId l = leaves[std::uniform_int_distribution<std::size_t>(0, leaves.size() - 1)(rng)];
        auto c = h.corners(l);
        int w0 = w(rng), w1 = w(rng), w2 = w(rng);
        Rational s = w0 + w1 + w2;
        const Point_2 &a = h.vertex(c[0]).position, &b = h.vertex(c[1]).position, &d = h.vertex(c[2]).position;
        Point_2 p{(w0 * a.x + w1 * b.x + w2 * d.x) / s, (w0 * a.y + w1 * b.y + w2 * d.y) / s};
        h.insert_point(p, grid, l);
        ++done;
      }
      return done;
    }));
  }

  std::ostringstream csv;
  csv << "case,unit,operations,seconds,per_second,vertices,leaves,hedges,depth,bytes_per_leaf\n";
  for (const Case& c : cases)
    csv << '"' << c.name << "\"," << c.unit << ',' << c.operations << ',' << c.seconds << ','
        << static_cast<double>(c.operations) / c.seconds << ',' << c.vertices << ',' << c.leaves << ',' << c.hedges
        << ',' << c.depth << ',' << c.bytes_per_leaf << '\n';
  write_text_file(o.out + "/bench_mesh.csv", csv.str());
  write_text_file(o.out + "/mesh_hierarchy.svg", hierarchy_svg(demo_hierarchy()));
  if (o.json) {
    nlohmann::ordered_json j = nlohmann::ordered_json::array();
    for (const Case& c : cases)
      j.push_back({{"case", c.name},
                   {"unit", c.unit},
                   {"operations", c.operations},
                   {"seconds", c.seconds},
                   {"per_second", static_cast<double>(c.operations) / c.seconds},
                   {"vertices", c.vertices},
                   {"leaves", c.leaves},
                   {"hedges", c.hedges},
                   {"depth", c.depth},
                   {"bytes_per_leaf", c.bytes_per_leaf}});
    std::cout << j.dump(2) << '\n';
    return 0;
  }
  std::cout << "penumbra bench mesh: hierarchical triangulation of a " << side << " x " << side
            << " square (memory: heap growth by mallinfo2 / leaves)\n\n"
            << "| case | operations | seconds | per second | vertices | leaves | depth | bytes per leaf |\n"
            << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const Case& c : cases)
    std::cout << "| " << c.name << " | " << c.operations << ' ' << c.unit << " | " << c.seconds << " | "
              << static_cast<double>(c.operations) / c.seconds << " | " << c.vertices << " | " << c.leaves << " | "
              << c.depth << " | " << static_cast<long>(c.bytes_per_leaf) << " |\n";
  std::cout << "\nwrote " << o.out << "/bench_mesh.csv and " << o.out << "/mesh_hierarchy.svg\n";
  return 0;
}

std::size_t heap_in_use() {
#ifdef PENUMBRA_ASAN
  return __sanitizer_get_current_allocated_bytes();
#else
  struct mallinfo2 mi = mallinfo2();
  return mi.uordblks + mi.hblkhd;
#endif
}

} // namespace penumbra::cli
