#include "output.hpp"

#include "penumbra/io/gltf_writer.hpp"
#include "penumbra/io/pfm.hpp"
#include "penumbra/io/ply_writer.hpp"
#include "penumbra/io/png_writer.hpp"
#include "penumbra/radiosity/tone_map.hpp"
#include "penumbra/render/renderer.hpp"
#include "penumbra/scene/diagnostic.hpp"

#include <chrono>
#include <filesystem>
#include <iostream>

namespace penumbra::cli {

RenderRequest parse_render_request(const std::string& camera, const std::string& size, const std::string& command) {
  RenderRequest r;
  std::string why;
  if (!camera.empty()) {
    r.camera = parse_camera(camera, &why);
    if (!r.camera) throw InputError(FileLoc{command, 0, 0}, "bad_option", "--camera: '" + camera + "' " + why);
  }
  std::optional<ImageSize> s = parse_size(size, &why);
  if (!s) throw InputError(FileLoc{command, 0, 0}, "bad_option", "--size: '" + size + "' " + why);
  r.size = *s;
  return r;
}

namespace {

/// The solution's vertices with their radiance and tone-mapped sRGB colour, and its triangles with
/// polygon number and level, as solution.ply and solution.glb store them.
PlyMesh leaf_records(const SolutionMesh& mesh, const ToneMap& tone) {
  PlyMesh records;
  records.vertices.resize(mesh.positions.size());
  for (std::size_t i = 0; i < records.vertices.size(); ++i) {
    Rgb display = tone.display(mesh.radiance[i]);
    for (std::size_t c = 0; c < 3; ++c) {
      records.vertices[i].position[c] = static_cast<float>(mesh.positions[i][c]);
      records.vertices[i].radiance[c] = static_cast<float>(mesh.radiance[i][c]);
      records.vertices[i].colour[c] = encode_srgb(display[c]);
    }
  }
  records.triangles.resize(mesh.triangles.size());
  for (std::size_t t = 0; t < records.triangles.size(); ++t) {
    PlyTriangle& r = records.triangles[t];
    for (std::size_t k = 0; k < 3; ++k) r.vertices[k] = static_cast<std::uint32_t>(mesh.triangles[t][k]);
    r.polygon = mesh.triangle_polygon[t];
    r.level = t < mesh.triangle_level.size() ? mesh.triangle_level[t] : 0;
  }
  return records;
}

} // namespace

void write_outputs(const std::string& out, const Scene& scene, const SolutionMesh& mesh, const RenderRequest& render,
                   Report& report, bool quiet) {
  auto t0 = std::chrono::steady_clock::now();
  std::filesystem::create_directories(out);
  ToneMap tone = ToneMap::for_solution(mesh);

  // solution.ply and solution.glb: the same vertices and triangles
  const PlyMesh leaves = leaf_records(mesh, tone);
  write_ply(std::filesystem::path(out) / "solution.ply", leaves.vertices, leaves.triangles);
  write_glb(std::filesystem::path(out) / "solution.glb", leaves.vertices, leaves.triangles,
            scene_objects(scene, leaves.triangles));

  // render.pfm, render.png (the same pixels tone-mapped) and render_mesh.png
  Camera camera = render.camera ? *render.camera : default_camera(mesh);
  const LinearImage radiance = render_radiance(mesh, camera, render.size.width, render.size.height);
  write_pfm(std::filesystem::path(out) / "render.pfm", radiance);
  write_png(std::filesystem::path(out) / "render.png", tone_mapped(radiance, tone));
  write_png(std::filesystem::path(out) / "render_mesh.png",
            render_wireframe(mesh, camera, render.size.width, render.size.height, tone));
  if (!mesh.triangle_edges.empty()) // the solver says which edges lie on its constraints (vdhr)
    write_png(std::filesystem::path(out) / "render_discontinuities.png",
              render_constraints(mesh, camera, render.size.width, render.size.height, tone));
  report.add_timing("output", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  report.memory_peak_bytes = peak_memory_bytes();
  report.tone_map = ToneMapRecord{tone.world_adaptation_luminance(), tone.options().display_max_luminance,
                                  tone.options().luminous_efficacy};
  report.render = RenderRecord{camera.eye,
                               camera.target,
                               camera.up,
                               camera.fovy,
                               render.size.width,
                               render.size.height,
                               RenderOptions{}.samples_per_axis};
  write_report(report, std::filesystem::path(out) / "report.json");
  if (!quiet)
    std::cerr << "wrote " << out
              << "/solution.ply, solution.glb, report.json, render.png, render.pfm, render_mesh.png"
              << (mesh.triangle_edges.empty() ? "" : ", render_discontinuities.png") << " (world adaptation "
              << tone.world_adaptation_luminance() << " cd/m2)\n";
}

} // namespace penumbra::cli
