// penumbra bench views: what the solver's view updates cost (paper sec. 5.3, Fig. 18). On the
// Cornell box and the furnished room, random exact points on receivers in front of each light and
// of the three largest non-emitting polygons; at each point the view of the source by
//   update     the view from the complete blocker list of (source, receiver polygon), lists built once;
//   exact      the Boolean reference over the whole scene (BVH candidates);
//   skeleton   the point's skeleton view built from scratch, per (point, source);
//   ff_stored  the form factor from the stored view (contour cached in double);
//   rays64     Embree shadow rays, 64 a form factor;
// and the ray count whose mean relative error reaches 1e-3. Times are per query, medians and p90.
#include "bench.hpp"
#include "bench_sampling.hpp"
#include "commands.hpp"

#include "penumbra/formfactor/point_query.hpp"
#include "penumbra/io/svg_plot.hpp"
#include "penumbra/progress.hpp"
#include "penumbra/scene/cornell_box.hpp"
#include "penumbra/scene/furnished_room.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <exception>
#include <iostream>
#include <sstream>

namespace penumbra::cli {

namespace {

struct Row {
  explicit Row(std::string name) : method(std::move(name)) {}
  std::string method;
  std::vector<double> seconds;
  std::vector<double> blockers;   ///< per query: the list's length (update) or the view's blockers
  std::vector<double> le10;       ///< update: seconds of queries whose list has at most 10 polygons
  std::vector<double> rel_errors; ///< rays: against the exact value
  int failures = 0;               ///< queries the method could not answer (it threw)
  std::string first_failure;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

/// A query: a source polygon number and a receiver point on a polygon in front of it.
struct Query {
  int source = 0;
  Receiver at;
};

/// Each light and the three largest non-emitting polygons (by area), as polygon numbers.
std::vector<int> bench_sources(const Scene& s) {
  std::vector<int> out;
  for (int e : s.emitters()) {
    int n = s.polygons[static_cast<std::size_t>(e)].number;
    if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
  }
  std::vector<std::size_t> order(s.polygons.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.polygons[a].area > s.polygons[b].area; });
  int others = 0;
  for (std::size_t i : order) {
    const Polygon& p = s.polygons[i];
    if (others == 3) break;
    if (s.materials[static_cast<std::size_t>(p.material)].is_emitter()) continue;
    if (std::find(out.begin(), out.end(), p.number) != out.end()) continue;
    out.push_back(p.number);
    ++others;
  }
  return out;
}

/// `points` receivers per source, strictly in front of it (others see nothing and are skipped).
std::vector<Query> bench_queries(const Scene& s, const FormFactorQueries& q, const std::vector<int>& sources, int points,
                                 std::uint64_t seed) {
  SurfaceSampler sampler(s);
  std::mt19937_64 rng(seed);
  std::vector<Query> out;
  for (int src : sources) {
    int part = q.parts_of(src).at(0);
    const Polygon& sp = s.polygons[static_cast<std::size_t>(part)];
    const Point_3& on = s.vertices[static_cast<std::size_t>(sp.vertices[0])];
    int got = 0;
    for (int tries = 0; got < points && tries < 100 * points; ++tries) {
      Receiver r = sampler.sample(rng);
      if (s.polygons[static_cast<std::size_t>(r.polygon)].number == src || sgn(dot(sp.normal, r.at.p - on)) <= 0) continue;
      out.push_back({src, r});
      ++got;
    }
  }
  return out;
}

/// The view methods and the stored form factor, per query.
std::vector<Row> time_views(const FormFactorQueries& q, const std::vector<Query>& queries, std::size_t skeleton_limit,
                            const ProgressSink& progress) {
  Row update("update"), exact("exact"), skeleton("skeleton"), stored("ff_stored");
  PhaseProgress meter(&progress, "bench views: views", queries.size(), "queries");
  for (std::size_t i = 0; i < queries.size(); ++i, meter.advance()) {
    const Query& qu = queries[i];
    const Point_3& p = qu.at.at.p;
    q.updated_regions(qu.source, p, qu.at.polygon); // the link's blocker lists, built once
    std::vector<UpdatedView> u;
    double t = time_per_call([&] { u = q.updated_regions(qu.source, p, qu.at.polygon); });
    std::size_t list = 0;
    for (const UpdatedView& v : u) list += v.blocker_list.size();
    update.seconds.push_back(t);
    update.blockers.push_back(static_cast<double>(list));
    if (list <= 10) update.le10.push_back(t);
    std::vector<VisibleRegion> ref;
    exact.seconds.push_back(time_per_call([&] { ref = q.regions(qu.source, p); }));
    int blockers = 0;
    for (const VisibleRegion& r : ref) blockers += r.blockers;
    exact.blockers.push_back(blockers);
    if (i < skeleton_limit) {
      try {
        skeleton.seconds.push_back(time_per_call([&] { q.skeleton_regions(qu.source, p); }));
        skeleton.blockers.push_back(blockers);
      } catch (const std::exception& e) { // counted and reported, never hidden
        if (skeleton.failures++ == 0) skeleton.first_failure = e.what();
      }
    }
    std::vector<StoredContour> contours;
    for (const UpdatedView& v : u) contours.push_back(store_contour(v.region));
    Vec3 n{to_real(qu.at.at.n.x), to_real(qu.at.at.n.y), to_real(qu.at.at.n.z)};
    double f = 0;
    stored.seconds.push_back(time_per_call([&] {
      f = 0;
      for (const StoredContour& c : contours) f += c.form_factor(n);
    }));
    stored.blockers.push_back(static_cast<double>(list));
  }
  return {update, exact, skeleton, stored};
}

/// Shadow rays at increasing counts against the exact values; the first count with mean error <= 1e-3.
std::vector<Row> time_rays(const FormFactorQueries& q, const std::vector<Query>& queries, std::uint64_t seed,
                           int* rays_for_target, double* time_for_target, const ProgressSink& progress) {
  std::vector<double> reference;
  for (const Query& qu : queries) reference.push_back(q.evaluate(qu.source, qu.at.at, {FormFactorMethod::Kind::exact, 0}).value.value);
  std::vector<Row> rows;
  *rays_for_target = 0;
  for (int n : {64, 256, 1024, 4096, 16384, 65536}) {
    Row row("rays" + std::to_string(n));
    std::size_t count = n >= 16384 ? std::min<std::size_t>(queries.size(), 200) : queries.size();
    PhaseProgress meter(&progress, "bench views: " + std::to_string(n) + " rays", count, "queries");
    for (std::size_t i = 0; i < count; ++i, meter.advance()) {
      if (reference[i] <= 0) continue; // unlit: no relative error
      PointFormFactor f = q.evaluate(queries[i].source, queries[i].at.at, {FormFactorMethod::Kind::rays, n}, {}, seed * 7919 + i);
      row.seconds.push_back(f.seconds);
      row.rel_errors.push_back(std::abs(f.value.value - reference[i]) / reference[i]);
    }
    rows.push_back(std::move(row));
    if (mean(rows.back().rel_errors) <= 1e-3) {
      *rays_for_target = n;
      *time_for_target = median(rows.back().seconds);
      break;
    }
  }
  return rows;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

} // namespace

int bench_views(const BenchOptions& o) {
  const std::vector<std::pair<std::string, Scene>> scenes = bench_scenes(o);
  std::ostringstream csv;
  csv << "scene,method,median_us,p90_us,count,mean_blockers,median_us_le10\n";
  for (const auto& [name, scene] : scenes) {
    FormFactorQueries q(scene);
    std::vector<int> sources = bench_sources(scene);
    std::vector<Query> queries = bench_queries(scene, q, sources, o.points, o.seed);
    if (queries.empty()) {
      std::cerr << "penumbra bench views: " << name << " has no receiver in front of a source\n";
      return bad_input;
    }
    if (!o.json && !o.quiet) std::cerr << "bench views: " << name << ", " << sources.size() << " sources, " << queries.size() << " queries\n";
    ProgressSink progress;
    if (!o.json && !o.quiet) progress = [](const std::string& line) { std::cerr << line << '\n'; };
    std::vector<Row> rows = time_views(q, queries, std::min<std::size_t>(queries.size(), 400), progress);
    int rays_for_target = 0;
    double time_for_target = 0;
    std::vector<Row> rays = time_rays(q, queries, o.seed, &rays_for_target, &time_for_target, progress);
    rows.push_back(rays.front());
    rows.back().method = "rays64";
    double t_update = median(rows[0].seconds), t_stored = median(rows[3].seconds);
    for (const Row& r : rows) {
      nlohmann::ordered_json j;
      j["scene"] = name;
      j["method"] = r.method;
      j["median_us"] = median(r.seconds) * 1e6;
      j["p90_us"] = percentile(r.seconds, 0.9) * 1e6;
      j["count"] = r.seconds.size();
      j["mean_blockers"] = mean(r.blockers);
      if (r.method == "update") j["median_us_le10"] = median(r.le10) * 1e6;
      if (!r.rel_errors.empty()) j["mean_rel_error"] = mean(r.rel_errors);
      if (r.failures) {
        j["failures"] = r.failures;
        j["first_failure"] = r.first_failure;
        if (!o.json) std::cerr << "bench views: " << r.method << " failed on " << r.failures << " queries, first: " << r.first_failure << '\n';
      }
      csv << name << ',' << r.method << ',' << median(r.seconds) * 1e6 << ',' << percentile(r.seconds, 0.9) * 1e6 << ','
          << r.seconds.size() << ',' << mean(r.blockers) << ',' << (r.method == "update" ? median(r.le10) * 1e6 : 0) << '\n';
      if (o.json) std::cout << j.dump() << '\n';
      else
        std::cout << "| " << name << " | " << r.method << " | " << fmt(median(r.seconds) * 1e6) << " | "
                  << fmt(percentile(r.seconds, 0.9) * 1e6) << " | " << r.seconds.size() << " | " << fmt(mean(r.blockers)) << " |\n";
    }
    nlohmann::ordered_json summary;
    summary["scene"] = name;
    summary["method"] = "rays_for_1e-3";
    summary["rays"] = rays_for_target; // 0: not reached by 65536 rays
    summary["median_us"] = time_for_target * 1e6;
    summary["ratio_to_update_plus_ff_stored"] = rays_for_target ? time_for_target / (t_update + t_stored) : 0;
    summary["count"] = rays.back().seconds.size();
    if (o.json) std::cout << summary.dump() << '\n';
    else
      std::cout << "| " << name << " | rays at mean error 1e-3: " << rays_for_target << " | " << fmt(time_for_target * 1e6)
                << " | ratio to update + ff_stored: " << fmt(rays_for_target ? time_for_target / (t_update + t_stored) : 0) << " |\n";
  }
  write_text_file(o.out + "/bench_views.csv", csv.str());
  return ok;
}

} // namespace penumbra::cli
