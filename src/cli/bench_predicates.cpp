// penumbra bench predicates: the time per call of the sign tests the skeleton decides, on the
// scene's own queries, exact without a filter, filtered (intervals first, exact where they cannot
// decide) and inexact (double from rounded coordinates), with the share the filter left to the
// exact test and how often double got the sign wrong. The filtered signs are checked against the
// exact ones: a disagreement is an internal error (exit 1), since the filter must never decide
// wrongly.
#include "bench.hpp"
#include "commands.hpp"

#include "penumbra/exact/interval.hpp"
#include "penumbra/exact/plucker.hpp"
#include "penumbra/scene/cornell_box.hpp"
#include "penumbra/scene/furnished_room.hpp"
#include "penumbra/scene/load.hpp"
#include "penumbra/skeleton/internal/tangency.hpp"
#include "penumbra/skeleton/skeleton.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <compare>
#include <cstdio>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

namespace penumbra::cli {

namespace {

using Clock = std::chrono::steady_clock;

/// One family's measurements. Times are ns per call; filtered_ns < 0 when the family has no filter.
struct FamilyRow {
  std::string scene, family;
  std::size_t calls = 0;
  double exact_ns = 0, filtered_ns = -1, inexact_ns = 0;
  double undecided = 0;          ///< share of calls the filter left to the exact test
  std::size_t inexact_wrong = 0; ///< calls whose double sign differs from the exact one
};

/// A family's three evaluations of query i: each returns the sign (or a small code); `filter`
/// returns the certain sign or `uncertain`.
struct Family {
  std::string name;
  std::size_t calls = 0;
  std::function<int(std::size_t)> exact, filter, inexact;
};

/// ns per call of f over every query, repeated until a quarter of a second has passed; the sum of
/// the results is kept so that nothing is optimised away.
double ns_per_call(std::size_t calls, const std::function<int(std::size_t)>& f, long& sink) {
  if (calls == 0) return 0;
  std::size_t done = 0;
  const auto t0 = Clock::now();
  double elapsed = 0;
  do {
    for (std::size_t i = 0; i < calls; ++i) sink += f(i);
    done += calls;
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  } while (elapsed < 0.25);
  return elapsed * 1e9 / static_cast<double>(done);
}

/// Measures a family; throws std::logic_error when the filter decides a sign the exact test denies.
FamilyRow measure(const std::string& scene, const Family& f) {
  FamilyRow r;
  r.scene = scene;
  r.family = f.name;
  r.calls = f.calls;
  std::size_t undecided = 0;
  for (std::size_t i = 0; i < f.calls; ++i) {
    const int exact = f.exact(i);
    if (f.inexact(i) != exact) ++r.inexact_wrong;
    if (!f.filter) continue;
    const int filtered = f.filter(i);
    if (filtered == uncertain)
      ++undecided;
    else if (filtered != exact)
      throw std::logic_error("bench predicates: the " + f.name + " filter decided query " + std::to_string(i) +
                             " wrongly on " + scene);
  }
  long sink = 0;
  r.exact_ns = ns_per_call(f.calls, f.exact, sink);
  r.inexact_ns = ns_per_call(f.calls, f.inexact, sink);
  if (f.filter) {
    // Filtered: the interval first, the exact test where it cannot decide
    r.filtered_ns = ns_per_call(
        f.calls,
        [&](std::size_t i) {
          const int s = f.filter(i);
          return s == uncertain ? f.exact(i) : s;
        },
        sink);
    r.undecided = f.calls ? static_cast<double>(undecided) / static_cast<double>(f.calls) : 0;
  }
  if (sink == 42) std::fputc(' ', stderr); // keeps the sums alive
  return r;
}

int sign_of_double(double x) { return (x > 0) - (x < 0); }

/// Orientation: the side of every face's plane each scene vertex lies on (the node loops' plane
/// sides, the enclosure tests).
Family orientation(const SkeletonScene& s) {
  Family f;
  f.name = "orientation";
  const std::size_t nv = s.vertices().size(), nf = s.faces().size();
  f.calls = nv * nf;
  f.exact = [&s, nv](std::size_t i) {
    const SkeletonFace& face = s.faces()[i / nv];
    return sgn(dot(face.normal, s.point(static_cast<int>(i % nv)) - face.origin));
  };
  f.filter = [&s, nv](std::size_t i) {
    const int fi = static_cast<int>(i / nv);
    return certain_sign(dot(s.normal_iv(fi), s.point_iv(static_cast<int>(i % nv)) - s.origin_iv(fi)));
  };
  f.inexact = [&s, nv](std::size_t i) {
    const int fi = static_cast<int>(i / nv);
    return sign_of_double(internal::dot(s.normal_d(fi), s.point_d(static_cast<int>(i % nv)) - s.origin_d(fi)));
  };
  return f;
}

/// Plücker side of every pair of edge lines (the E4 loop's coplanarity table), at most `cap` pairs.
struct EdgeLines {
  std::vector<PluckerLine> exact;
  std::vector<std::array<IntervalVector_3, 2>> iv; ///< d, m
  std::vector<std::array<internal::Double3, 2>> d;
  std::vector<std::pair<int, int>> pairs;
};

Family plucker_side(const SkeletonScene& s, EdgeLines& lines, std::size_t cap) {
  for (const SkeletonEdge& e : s.edges()) {
    PluckerLine l = PluckerLine::through(s.point(e.v0), s.point(e.v1));
    lines.iv.push_back({to_interval(l.d), to_interval(l.m)});
    lines.d.push_back({internal::to_double3(l.d), internal::to_double3(l.m)});
    lines.exact.push_back(std::move(l));
  }
  const int ne = static_cast<int>(s.edges().size());
  for (int i = 0; i < ne && lines.pairs.size() < cap; ++i)
    for (int j = i + 1; j < ne && lines.pairs.size() < cap; ++j) lines.pairs.emplace_back(i, j);
  Family f;
  f.name = "plucker_side";
  f.calls = lines.pairs.size();
  f.exact = [&lines](std::size_t k) {
    auto [i, j] = lines.pairs[k];
    return static_cast<int>(side(lines.exact[static_cast<std::size_t>(i)], lines.exact[static_cast<std::size_t>(j)]));
  };
  f.filter = [&lines](std::size_t k) {
    auto [i, j] = lines.pairs[k];
    const auto &a = lines.iv[static_cast<std::size_t>(i)], &b = lines.iv[static_cast<std::size_t>(j)];
    return certain_sign(dot(a[0], b[1]) + dot(b[0], a[1]));
  };
  f.inexact = [&lines](std::size_t k) {
    auto [i, j] = lines.pairs[k];
    const auto &a = lines.d[static_cast<std::size_t>(i)], &b = lines.d[static_cast<std::size_t>(j)];
    return sign_of_double(internal::dot(a[0], b[1]) + internal::dot(b[0], a[1]));
  };
  return f;
}

/// Tangency at every edge generator of every rational node, along the node's direction (the
/// traces' contact tests). It has no interval filter.
Family tangency(const SkeletonScene& s, const SkeletonNodes& nodes, std::vector<std::pair<int, Vector_3>>& queries) {
  for (const Node& n : nodes.nodes()) {
    if (!n.is_rational()) continue;
    Vector_3 d{n.direction.x.rational_part(), n.direction.y.rational_part(), n.direction.z.rational_part()};
    for (int e : n.edges) queries.emplace_back(e, d);
  }
  Family f;
  f.name = "tangency";
  f.calls = queries.size();
  f.exact = [&s, &queries](std::size_t i) {
    return static_cast<int>(edge_tangency(s, queries[i].first, queries[i].second));
  };
  f.inexact = [&s, &queries](std::size_t i) {
    return static_cast<int>(edge_tangency(s, queries[i].first, internal::to_double3(queries[i].second)));
  };
  return f;
}

/// Signs in Q(√r): each irrational E4 node's edge parameters against its free segment's ends.
Family quadratic_signs(const SkeletonNodes& nodes, std::vector<std::pair<QuadraticNumber, QuadraticNumber>>& queries) {
  for (const Node& n : nodes.nodes()) {
    if (n.type != NodeType::E4 || n.is_rational()) continue;
    for (const QuadraticNumber& t : n.edge_t)
      for (const NodeExtremity* end : {&n.lo, &n.hi})
        if (end->t) queries.emplace_back(t, *end->t);
  }
  Family f;
  f.name = "quadratic_sign";
  f.calls = queries.size();
  f.exact = [&queries](std::size_t i) {
    const std::strong_ordering o = compare(queries[i].first, queries[i].second);
    return o < 0 ? -1 : o > 0 ? 1 : 0;
  };
  f.filter = [&queries](std::size_t i) {
    Interval a = to_interval(queries[i].first), b = to_interval(queries[i].second);
    if (a.hi < b.lo) return -1;
    if (a.lo > b.hi) return 1;
    return uncertain;
  };
  f.inexact = [&queries](std::size_t i) {
    return sign_of_double(to_real(queries[i].first) - to_real(queries[i].second));
  };
  return f;
}

std::vector<FamilyRow> measure_scene(const std::string& name, const Scene& scene) {
  SkeletonOptions options;
  options.threads = 0;
  Skeleton skeleton(scene, options);
  const SkeletonScene& s = skeleton.skeleton_scene();
  const SkeletonNodes& nodes = skeleton.nodes();
  EdgeLines lines;
  std::vector<std::pair<int, Vector_3>> tangency_queries;
  std::vector<std::pair<QuadraticNumber, QuadraticNumber>> quadratic_queries;
  std::vector<FamilyRow> rows;
  for (const Family& f : {orientation(s), plucker_side(s, lines, 200000), tangency(s, nodes, tangency_queries),
                          quadratic_signs(nodes, quadratic_queries)})
    rows.push_back(measure(name, f));
  return rows;
}

void print_table(const std::vector<FamilyRow>& rows) {
  std::cout << "| scene | family | calls | exact ns | filtered ns | inexact ns | left to exact | double wrong |\n"
               "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const FamilyRow& r : rows) {
    char filtered[32] = "no filter", left[32] = "-";
    if (r.filtered_ns >= 0) {
      std::snprintf(filtered, sizeof filtered, "%.1f", r.filtered_ns);
      std::snprintf(left, sizeof left, "%.1f%%", r.undecided * 100);
    }
    char line[256];
    std::snprintf(line, sizeof line, "| %s | %s | %zu | %.1f | %s | %.1f | %s | %zu |\n", r.scene.c_str(),
                  r.family.c_str(), r.calls, r.exact_ns, filtered, r.inexact_ns, left, r.inexact_wrong);
    std::cout << line;
  }
}

} // namespace

int bench_predicates(const BenchOptions& o) {
  const std::vector<std::pair<std::string, Scene>> scenes = bench_scenes(o);
  std::vector<FamilyRow> rows;
  for (const auto& [name, scene] : scenes) {
    if (!o.quiet && !o.json) std::cerr << "penumbra bench predicates: " << name << "\n";
    for (FamilyRow& r : measure_scene(name, scene)) rows.push_back(std::move(r));
  }
  if (o.json) {
    for (const FamilyRow& r : rows) {
      nlohmann::json j{{"scene", r.scene},       {"family", r.family},         {"calls", r.calls},
                       {"exact_ns", r.exact_ns}, {"inexact_ns", r.inexact_ns}, {"inexact_wrong", r.inexact_wrong}};
      if (r.filtered_ns >= 0) {
        j["filtered_ns"] = r.filtered_ns;
        j["filter_undecided"] = r.undecided;
      } else {
        j["filtered_ns"] = nullptr;
        j["filter_undecided"] = nullptr;
      }
      std::cout << j.dump() << '\n';
    }
    return 0;
  }
  print_table(rows);
  return 0;
}

} // namespace penumbra::cli
