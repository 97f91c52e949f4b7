// penumbra bench ff: the paper's Fig. 10 on this machine. Random receiver points on the scene's
// surfaces that see some of the light; at each, the exact form factor (exact view + contour formula),
// the contour formula alone from the stored view, MPFR evaluations, and jittered shadow rays with
// 4 ... 100000 rays. Errors are relative to the exact value; times are medians per form factor.
#include "bench.hpp"
#include "bench_sampling.hpp"
#include "commands.hpp"

#include "penumbra/formfactor/contour_mpfr.hpp"
#include "penumbra/formfactor/point_query.hpp"
#include "penumbra/io/svg_plot.hpp"
#include "penumbra/scene/cornell_box.hpp"
#include "penumbra/scene/internal/polygon_split.hpp"
#include "penumbra/scene/obj_loader.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numeric>
#include <random>
#include <sstream>

namespace penumbra::cli {

namespace {

struct MethodRow {
  std::string method;
  int rays = 0;
  std::vector<double> seconds, rel_errors;
};

std::string fmt(double v, const char* f = "%.3g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

} // namespace

int bench_ff(const BenchOptions& o) {
  Scene scene = o.scene.empty() ? cornell_box() : load_scene(o.scene);
  std::vector<int> emitters = scene.emitters();
  const Polygon& light = scene.polygons[static_cast<std::size_t>(emitters.at(0))];
  int source = light.number;
  FormFactorQueries queries(scene);
  SurfaceSampler sampler(scene);
  if (sampler.empty()) {
    std::cerr << "penumbra bench ff: the scene has no receiving polygon\n";
    return bad_input;
  }
  const std::vector<int> ray_counts = {4, 16, 36, 64, 100, 1000, 10000, 100000};
  FormFactorMethod exact{FormFactorMethod::Kind::exact, 0};

  // Receivers that see some of the light (F > 0 exactly computed); others are counted, not used
  std::mt19937_64 rng(o.seed);
  std::vector<Receiver> receivers;
  std::vector<double> reference;
  int rejected = 0;
  while (static_cast<int>(receivers.size()) < o.points && rejected < 50 * o.points) {
    Receiver r = sampler.sample(rng);
    PointFormFactor f = queries.evaluate(source, r.at, exact);
    if (f.value.value > 0) {
      receivers.push_back(r);
      reference.push_back(f.value.value);
    } else {
      ++rejected;
    }
  }
  if (receivers.empty()) {
    std::cerr << "penumbra bench ff: no sampled point sees the light\n";
    return bad_input;
  }
  if (!o.json && !o.quiet) std::cerr << "bench ff: " << receivers.size() << " receivers (" << rejected << " sampled points saw no light)\n";

  // Exact: the view plus the formula, and the formula alone from the stored view, in double and MPFR
  MethodRow exact_row{"exact (view + contour)", 0, {}, {}};
  MethodRow stored_row{"exact from stored view (contour)", 0, {}, {}};
  MethodRow mpfr128_row{"exact from stored view, MPFR-128", 0, {}, {}};
  MethodRow mpfr256_row{"exact from stored view, MPFR-256", 0, {}, {}};
  double max_abs_diff_256 = 0, max_rel_diff_256 = 0, max_abs_diff_128 = 0;
  int occluded = 0;
  std::size_t region_vertices = 0;
  for (std::size_t i = 0; i < receivers.size(); ++i) {
    const ReceiverPoint& at = receivers[i].at;
    PointFormFactor f;
    exact_row.seconds.push_back(time_per_call([&] { f = queries.evaluate(source, at, exact); }));
    exact_row.rel_errors.push_back(0);
    occluded += f.blockers > 0;
    region_vertices += f.region_vertices;
    std::vector<VisibleRegion> views = queries.regions(source, at.p);
    const VisibleRegion& view = views.at(0);
    std::vector<std::vector<Point_3>> loops = view.point_loops();
    Point_3 plane_point = scene.vertices[static_cast<std::size_t>(light.vertices[0])];
    double v = 0;
    stored_row.seconds.push_back(time_per_call([&] { v = contour_form_factor(plane_point, light.normal, loops, at.p, at.n).value; }));
    stored_row.rel_errors.push_back(std::abs(v - reference[i]) / reference[i]);
    MpfrContourResult m128, m256;
    mpfr128_row.seconds.push_back(time_per_call([&] { m128 = contour_form_factor_mpfr(plane_point, light.normal, loops, at.p, at.n, 128); }));
    mpfr256_row.seconds.push_back(time_per_call([&] { m256 = contour_form_factor_mpfr(plane_point, light.normal, loops, at.p, at.n, 256); }));
    mpfr128_row.rel_errors.push_back(0);
    mpfr256_row.rel_errors.push_back(0);
    max_abs_diff_256 = std::max(max_abs_diff_256, std::abs(m256.difference_from_double));
    max_rel_diff_256 = std::max(max_rel_diff_256, std::abs(m256.difference_from_double) / m256.value_as_double);
    max_abs_diff_128 = std::max(max_abs_diff_128, std::abs(m128.value_as_double - m256.value_as_double));
  }

  // Shadow rays, each point with its own seed
  std::vector<MethodRow> ray_rows;
  for (int n : ray_counts) {
    MethodRow row{"rays:" + std::to_string(n), n, {}, {}};
    FormFactorMethod method{FormFactorMethod::Kind::rays, n};
    std::size_t count = n >= 100000 ? std::min<std::size_t>(receivers.size(), 50) : receivers.size();
    for (std::size_t i = 0; i < count; ++i) {
      PointFormFactor f = queries.evaluate(source, receivers[i].at, method, {}, o.seed * 1000003 + i);
      row.seconds.push_back(f.seconds);
      row.rel_errors.push_back(std::abs(f.value.value - reference[i]) / reference[i]);
    }
    ray_rows.push_back(std::move(row));
  }

  // Rays needed for a mean error of 1e-3: the first count that reaches it, else extrapolated
  // from the largest count by error ∝ 1/√N (time ∝ N)
  double target = 1e-3, rays_for_target = 0, time_for_target = 0;
  bool measured = false;
  for (const MethodRow& r : ray_rows)
    if (mean(r.rel_errors) <= target) {
      rays_for_target = r.rays;
      time_for_target = median(r.seconds);
      measured = true;
      break;
    }
  if (!measured) {
    const MethodRow& last = ray_rows.back();
    double e = mean(last.rel_errors);
    rays_for_target = last.rays * (e / target) * (e / target);
    time_for_target = median(last.seconds) * rays_for_target / last.rays;
  }
  double t_exact = median(exact_row.seconds), t_stored = median(stored_row.seconds);
  double t64 = median(ray_rows[3].seconds);

  // CSV, plot, and the table
  std::vector<const MethodRow*> rows = {&exact_row, &stored_row, &mpfr128_row, &mpfr256_row};
  for (const MethodRow& r : ray_rows) rows.push_back(&r);
  std::ostringstream csv;
  csv << "method,rays,points,median_seconds,mean_seconds,mean_rel_error,max_rel_error\n";
  for (const MethodRow* r : rows)
    csv << '"' << r->method << "\"," << r->rays << ',' << r->seconds.size() << ',' << fmt(median(r->seconds), "%.6g") << ','
        << fmt(mean(r->seconds), "%.6g") << ',' << fmt(mean(r->rel_errors), "%.6g") << ','
        << fmt(r->rel_errors.empty() ? 0 : *std::max_element(r->rel_errors.begin(), r->rel_errors.end()), "%.6g") << '\n';
  write_text_file(o.out + "/bench_ff.csv", csv.str());

  LogLogPlot plot;
  plot.title = "Form factor to the light: mean relative error vs time";
  plot.x_label = "median time per form factor (s)";
  plot.y_label = "mean relative error";
  PlotSeries rays_series{"jittered rays", {}, {}, true};
  for (const MethodRow& r : ray_rows) {
    rays_series.x.push_back(median(r.seconds));
    rays_series.y.push_back(mean(r.rel_errors));
  }
  plot.series.push_back(rays_series);
  double rounding = std::max(max_rel_diff_256, 1e-17);
  plot.series.push_back({"exact: view+contour", {t_exact}, {rounding}, false});
  plot.series.push_back({"exact: stored view", {t_stored}, {rounding}, false});
  write_text_file(o.out + "/bench_ff_error_vs_time.svg", plot.to_svg());

  if (o.json) {
    nlohmann::ordered_json j;
    j["scene"] = scene.path;
    j["source"] = source;
    j["receivers"] = receivers.size();
    j["rejected_unlit"] = rejected;
    j["occluded_receivers"] = occluded;
    j["mean_region_vertices"] = static_cast<double>(region_vertices) / static_cast<double>(receivers.size());
    for (const MethodRow* r : rows)
      j["methods"].push_back({{"method", r->method}, {"rays", r->rays}, {"points", r->seconds.size()},
                              {"median_seconds", median(r->seconds)}, {"mean_rel_error", mean(r->rel_errors)}});
    j["max_abs_difference_double_vs_mpfr256"] = max_abs_diff_256;
    j["max_rel_difference_double_vs_mpfr256"] = max_rel_diff_256;
    j["max_abs_difference_mpfr128_vs_mpfr256"] = max_abs_diff_128;
    j["rays_for_1e-3"] = rays_for_target;
    j["rays_for_1e-3_measured"] = measured;
    j["ratio_rays64_to_exact"] = t64 / t_exact;
    j["ratio_rays_1e-3_to_exact"] = time_for_target / t_exact;
    j["ratio_rays_1e-3_to_stored_view"] = time_for_target / t_stored;
    std::cout << j.dump(2) << '\n';
    return ok;
  }
  std::cout << "penumbra bench ff: " << scene.path << ", source polygon " << source << ", " << receivers.size()
            << " receivers (" << occluded << " partly occluded, " << rejected << " unlit rejected), mean "
            << fmt(static_cast<double>(region_vertices) / static_cast<double>(receivers.size())) << " region vertices\n\n";
  std::cout << "| method | points | median time | mean rel. error | max rel. error |\n| --- | --- | --- | --- | --- |\n";
  for (const MethodRow* r : rows)
    std::cout << "| " << r->method << " | " << r->seconds.size() << " | " << fmt(median(r->seconds) * 1e6) << " µs | "
              << fmt(mean(r->rel_errors)) << " | "
              << fmt(r->rel_errors.empty() ? 0 : *std::max_element(r->rel_errors.begin(), r->rel_errors.end())) << " |\n";
  std::cout << "\ndouble vs MPFR-256: max abs difference " << fmt(max_abs_diff_256) << ", max rel " << fmt(max_rel_diff_256)
            << "; MPFR-128 vs MPFR-256: max abs " << fmt(max_abs_diff_128) << "\n";
  std::cout << "rays for mean error 1e-3: " << fmt(rays_for_target) << (measured ? " (measured)" : " (extrapolated, error ~ 1/sqrt(N))")
            << ", " << fmt(time_for_target * 1e6) << " µs\n";
  std::cout << "time ratios: rays:64 / exact = " << fmt(t64 / t_exact) << "; rays at 1e-3 / exact = "
            << fmt(time_for_target / t_exact) << "; rays at 1e-3 / stored view = " << fmt(time_for_target / t_stored) << "\n";
  std::cout << "wrote " << o.out << "/bench_ff.csv and " << o.out << "/bench_ff_error_vs_time.svg\n";
  return ok;
}

} // namespace penumbra::cli
