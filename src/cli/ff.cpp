// penumbra ff SCENE --source I (--at X,Y,Z --normal NX,NY,NZ | --points FILE.csv) [--method M]
//             (M: exact, skeleton, unoccluded, update, rays:N)
//             [--precision double|mpfr:BITS] [--seed S]
// One JSON object per query point, one line each (DESIGN.md sec. 5).
#include "commands.hpp"

#include "penumbra/formfactor/point_query.hpp"
#include "penumbra/io/points_csv.hpp"
#include "penumbra/scene/load.hpp"

#include <nlohmann/json.hpp>

#include <iostream>

namespace penumbra::cli {

namespace {

struct FfOptions {
  std::string scene, at, normal, points, method = "exact", precision = "double";
  int source = -1;
  std::uint64_t seed = 0;
  bool two_sided = false;
};

/// A usage problem with an option's value: printed like a file diagnostic, exit 2.
[[noreturn]] void bad_option(const std::string& option, const std::string& message) {
  throw InputError(FileLoc{"penumbra ff", 0, 0}, "bad_option", option + ": " + message);
}

nlohmann::ordered_json triple(const Rational& a, const Rational& b, const Rational& c) {
  return nlohmann::ordered_json::array({to_real(a), to_real(b), to_real(c)});
}

nlohmann::ordered_json describe(const FfOptions& o, const ReceiverPoint& at, const FormFactorMethod& method,
                                const PointFormFactor& r) {
  nlohmann::ordered_json j;
  j["source"] = o.source;
  j["point"] = triple(at.p.x, at.p.y, at.p.z);
  j["normal"] = triple(at.n.x, at.n.y, at.n.z);
  j["ff"] = r.value.value;
  j["method"] = method.name();
  j["precision"] = o.precision;
  j["seconds"] = r.seconds;
  if (method.kind == FormFactorMethod::Kind::rays) {
    j["rays"] = r.rays;
    j["blocked"] = r.blocked;
    j["seed"] = o.seed;
    return j;
  }
  j["position"] = std::string(to_string(r.value.position));
  if (!r.value.text.empty() && o.precision != "double") j["ff_digits"] = r.value.text;
  if (o.precision != "double") j["difference_from_double"] = r.value.difference_from_double;
  j["clipped_by_receiver_plane"] = r.value.clipped;
  if (method.kind == FormFactorMethod::Kind::exact || method.kind == FormFactorMethod::Kind::skeleton ||
      method.kind == FormFactorMethod::Kind::update) {
    j["region_vertices"] = r.region_vertices;
    j["vertex_kinds"] = {{"source_vertex", r.vertex_kinds[0]},
                         {"blocker_vertex", r.vertex_kinds[1]},
                         {"edge_crossing", r.vertex_kinds[2]},
                         {"degenerate", r.vertex_kinds[3]}};
    j["blockers"] = r.blockers;
    if (method.kind == FormFactorMethod::Kind::skeleton) j["arcs"] = r.arcs;
    if (method.kind == FormFactorMethod::Kind::update) j["blocker_list"] = r.blocker_list;
  }
  nlohmann::ordered_json tags = nlohmann::ordered_json::object();
  for (Degeneracy d : DegeneracyCounts::all())
    if (r.degeneracies[d] > 0) tags[std::string(to_string(d))] = r.degeneracies[d];
  j["degeneracies"] = tags;
  return j;
}

int run_ff(const FfOptions& o) {
  // Check the options before loading anything
  std::optional<FormFactorMethod> method = FormFactorMethod::parse(o.method);
  if (!method) bad_option("--method", "'" + o.method + "' is not one of exact, skeleton, unoccluded, update, rays:N (N in 1..10^8)");
  std::optional<Precision> precision = parse_precision(o.precision);
  if (!precision) bad_option("--precision", "'" + o.precision + "' is not double or mpfr:BITS (BITS in 16..100000)");
  if (!precision->is_double() && method->kind == FormFactorMethod::Kind::rays)
    bad_option("--precision", "the ray estimate is evaluated in double only");
  if (!precision->is_double() && method->kind == FormFactorMethod::Kind::update)
    bad_option("--precision", "the update method's stored contour is evaluated in double only");
  bool single = !o.at.empty() || !o.normal.empty();
  if (single == !o.points.empty()) bad_option("--at", "give either --at and --normal, or --points FILE.csv");

  std::vector<ReceiverPoint> queries;
  if (single) {
    if (o.at.empty() || o.normal.empty()) bad_option(o.at.empty() ? "--at" : "--normal", "--at and --normal go together");
    std::string why;
    std::optional<std::array<Rational, 3>> p = parse_triple(o.at, &why);
    if (!p) bad_option("--at", "'" + o.at + "' " + why);
    std::optional<std::array<Rational, 3>> n = parse_triple(o.normal, &why);
    if (!n) bad_option("--normal", "'" + o.normal + "' " + why);
    ReceiverPoint q{{(*p)[0], (*p)[1], (*p)[2]}, {(*n)[0], (*n)[1], (*n)[2]}};
    if (q.n.is_zero()) bad_option("--normal", "the normal is zero");
    queries.push_back(q);
  }

  Scene scene = load_scene(o.scene, LoadOptions{o.two_sided});
  FormFactorQueries engine(scene);
  if (engine.parts_of(o.source).empty())
    bad_option("--source", "no polygon numbered " + std::to_string(o.source) + " in " + o.scene + " (polygons are 0.." +
                               std::to_string(scene.face_statements - 1) + ", numbered in the order of its f statements)");
  if (!single)
    for (const CsvPoint& row : read_points_csv(o.points)) queries.push_back({row.p, row.n});

  for (const ReceiverPoint& q : queries) {
    PointFormFactor r = engine.evaluate(o.source, q, *method, *precision, o.seed);
    std::cout << describe(o, q, *method, r).dump() << '\n';
  }
  return ok;
}

} // namespace

void register_ff(CLI::App& app, Outcome& outcome) {
  auto* cmd = app.add_subcommand("ff", "Point-to-polygon form factors, one JSON line per query point");
  static FfOptions options;
  auto* opts = &options;
  cmd->add_option("SCENE", opts->scene, "Scene file: OBJ (with MTL) or MGF")->required();
  cmd->add_option("--source", opts->source, "Source polygon number (0-based, in the order of the f statements)")->required();
  cmd->add_option("--at", opts->at, "X,Y,Z of the receiving point (exact decimals)");
  cmd->add_option("--normal", opts->normal, "NX,NY,NZ of the receiving point's normal (need not be unit)");
  cmd->add_option("--points", opts->points, "CSV file of x,y,z,nx,ny,nz rows");
  cmd->add_option("--method", opts->method, "exact, skeleton, unoccluded, update or rays:N")->capture_default_str();
  cmd->add_option("--precision", opts->precision, "double or mpfr:BITS")->capture_default_str();
  cmd->add_option("--seed", opts->seed, "Seed of the ray estimator")->capture_default_str();
  cmd->add_flag("--two-sided", opts->two_sided, two_sided_help);
  cmd->callback([&outcome, opts] { outcome.code = run_ff(*opts); });
}

} // namespace penumbra::cli
