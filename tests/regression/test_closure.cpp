// Closure in the degenerate corpus (degenerate_scenes/README.md, `closure_points`): in a closed
// scene, the form factors from a point to every polygon, each seen from whichever side faces the
// point and occluded exactly by all others, sum to 1. A check of the view and formfactor modules
// together on scenes full of touching, coplanar and aligned geometry, against mathematics only.
#include "penumbra/formfactor/point_query.hpp"
#include "penumbra/exact/predicates.hpp"
#include "penumbra/scene/obj_loader.hpp"

#include "support/scene_files.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>

using namespace penumbra;
namespace fs = std::filesystem;

namespace {

Rational parse(const nlohmann::json& j) {
  DecimalParse p = parse_decimal(j.get<std::string>());
  REQUIRE(p.status == DecimalStatus::ok);
  return p.value;
}


} // namespace

TEST_CASE("form factors from closure points of closed corpus scenes sum to 1", "[regression][degenerate][formfactor]") {
  fs::path dir = fs::path(PENUMBRA_SOURCE_DIR) / "degenerate_scenes";
  int points = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    std::string name = entry.path().filename().string();
    if (name.size() < 12 || name.substr(name.size() - 12) != ".expect.json") continue;
    std::ifstream in(entry.path());
    nlohmann::json expect = nlohmann::json::parse(in);
    if (!expect.contains("closure_points")) continue;
    fs::path obj = dir / (name.substr(0, name.size() - 12) + ".obj");
    LoadResult lr = load_obj_file(obj);
    REQUIRE(lr.scene);
    for (const nlohmann::json& c : expect["closure_points"]) {
      Point_3 p{parse(c["point"][0]), parse(c["point"][1]), parse(c["point"][2])};
      Vector_3 n{parse(c["normal"][0]), parse(c["normal"][1]), parse(c["normal"][2])};
      Scene s = test::facing(*lr.scene, p);
      REQUIRE(s.is_valid(&std::cerr));
      FormFactorQueries queries(s);
      double sum = 0;
      for (int number = 0; number < s.face_statements; ++number)
        if (!queries.parts_of(number).empty())
          sum += queries.evaluate(number, {p, n}, {FormFactorMethod::Kind::exact, 0}).value.value;
      INFO(name << " at " << to_string(p));
      CHECK(sum == Approx(1.0).margin(1e-12));
      ++points;
    }
  }
  CHECK(points >= 10);
}
