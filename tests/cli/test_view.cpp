// `penumbra view`: the page's files from a solution directory, and bad input. The page itself runs
// in headless Chromium in the test viewer.headless (tests/viewer/check_viewer.cjs).
#include "penumbra/io/web_viewer.hpp"

#include "support/run.hpp"
#include "support/solved_cornell.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

using namespace penumbra::test;
namespace fs = std::filesystem;

namespace {

/// Whether this build has the viewer; without it (PENUMBRA_WEB_VIEWER=OFF), `view` must say so.
bool viewer_in_build() {
  if (penumbra::web_viewer_built()) return true;
  RunResult r = run_cli("view . --out .");
  CHECK(r.status == 2);
  CHECK(r.err.find("not built yet") != std::string::npos);
  return false;
}

void write(const fs::path& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

} // namespace

TEST_CASE("base64 as RFC 4648 sec. 10 gives it", "[io][view]") {
  using penumbra::internal::base64;
  CHECK(base64("") == "");
  CHECK(base64("f") == "Zg==");
  CHECK(base64("fo") == "Zm8=");
  CHECK(base64("foo") == "Zm9v");
  CHECK(base64("foob") == "Zm9vYg==");
  CHECK(base64("fooba") == "Zm9vYmE=");
  CHECK(base64("foobar") == "Zm9vYmFy");
  CHECK(base64(std::string("\xff\xfe\x00", 3)) == "//4A");
}

TEST_CASE("view writes the page: index.html, the script, the solution as a script, and copies", "[cli][view]") {
  if (!viewer_in_build()) return;
  const fs::path solution = solve_cornell_coarse("view-page"), out = solution / "page";
  RunResult r = run_cli("view " + shell_quote(solution.string()) + " --out " + shell_quote(out.string()));
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("index.html") != std::string::npos);
  for (const char* f : {"solution.glb", "report.json", "render.png"}) CHECK(slurp(out / f) == slurp(solution / f));
  const std::string index = slurp(out / "index.html");
  CHECK(index.find("<script src=\"solution.js\">") != std::string::npos);
  CHECK(index.find("<script src=\"penumbra-viewer.js\">") != std::string::npos);
  CHECK(slurp(out / "penumbra-viewer.js").find("Three.js Authors") != std::string::npos); // three's licence kept
  // solution.js: one assignment of a JSON object holding the report and the GLB's bytes
  const std::string script = slurp(out / "solution.js");
  const std::string head = "window.PENUMBRA_SOLUTION = ";
  REQUIRE(script.rfind(head, 0) == 0);
  REQUIRE(script.size() > head.size() + 2);
  REQUIRE(script.substr(script.size() - 2) == ";\n");
  const nlohmann::json data = nlohmann::json::parse(script.substr(head.size(), script.size() - head.size() - 2));
  CHECK(data["format"] == 1);
  CHECK(data["report"] == nlohmann::json::parse(slurp(solution / "report.json")));
  CHECK(data["glb_base64"] == penumbra::internal::base64(slurp(solution / "solution.glb")));
  fs::remove_all(solution);
}

TEST_CASE("view refuses bad input with exit 2 naming the file or the option", "[cli][view]") {
  if (!viewer_in_build()) return;
  const fs::path solution = solve_cornell_coarse("view-bad"), out = solution / "page";
  const std::string glb = slurp(solution / "solution.glb"), report = slurp(solution / "report.json");
  auto view = [&](const fs::path& dir, const std::string& extra = "") {
    return run_cli("view " + shell_quote(dir.string()) + " --out " + shell_quote(out.string()) + extra);
  };
  auto refused = [](const RunResult& r, const std::string& file, const std::string& code) {
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(file) != std::string::npos);
    CHECK(r.err.find("[" + code + "]") != std::string::npos);
  };
  refused(view(solution / "nothing"), "nothing", "not_a_solution");
  refused(view(solution / "report.json"), "report.json", "not_a_solution");
  {
    INFO("usage");
    CHECK(run_cli("view " + shell_quote(solution.string())).status == 2); // --out is required
    refused(view(solution, " --serve 70000"), "--serve", "bad_option");
    refused(view(solution, " --serve -1"), "--serve", "bad_option");
    RunResult blocked = run_cli("view " + shell_quote(solution.string()) + " --out " +
                                shell_quote((solution / "report.json" / "page").string()));
    refused(blocked, "--out: cannot create the folder", "bad_option");
  }
  write(solution / "solution.glb", glb.substr(0, glb.size() - 4));
  refused(view(solution), "solution.glb", "bad_glb"); // shorter than its header says
  std::string v1 = glb;
  v1[4] = 1;
  write(solution / "solution.glb", v1);
  refused(view(solution), "solution.glb", "bad_glb");
  write(solution / "solution.glb", "ply\nformat ascii 1.0\n");
  refused(view(solution), "solution.glb", "bad_glb");
  write(solution / "solution.glb", glb);
  write(solution / "report.json", "{\"scene\": ");
  refused(view(solution), "report.json", "bad_report");
  fs::remove(solution / "report.json");
  refused(view(solution), "report.json", "unreadable_file");
  write(solution / "report.json", report);
  fs::remove(solution / "solution.glb");
  refused(view(solution), "solution.glb", "unreadable_file");
  fs::remove_all(solution);
}

TEST_CASE("view --serve on a port another socket listens on is exit 2", "[cli][view]") {
  if (!viewer_in_build()) return;
  const fs::path solution = solve_cornell_coarse("view-port");
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  REQUIRE(fd >= 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  REQUIRE(::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0);
  REQUIRE(::listen(fd, 1) == 0);
  socklen_t length = sizeof address;
  REQUIRE(::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) == 0);
  const int port = ntohs(address.sin_port);
  RunResult r = run_cli("view " + shell_quote(solution.string()) + " --out " +
                        shell_quote((solution / "page").string()) + " --serve " + std::to_string(port));
  ::close(fd);
  INFO(r.err);
  CHECK(r.status == 2);
  CHECK(r.err.find("cannot listen on 127.0.0.1:" + std::to_string(port)) != std::string::npos);
  fs::remove_all(solution);
}
