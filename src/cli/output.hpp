#pragma once
// The outputs every solver writes (DESIGN.md sec. 6): solution.ply, solution.glb (the same mesh for
// glTF viewers), report.json, render.pfm (the linear radiance image), render.png (it tone-mapped)
// and render_mesh.png (the leaf mesh drawn over the image, coloured by level).

#include "penumbra/io/report.hpp"
#include "penumbra/radiosity/solution.hpp"
#include "penumbra/render/camera.hpp"

#include <optional>
#include <string>

namespace penumbra::cli {

struct RenderRequest {
  std::optional<Camera> camera; ///< empty: default_camera(mesh)
  ImageSize size{512, 512};
};

/// --camera and --size checked up front; a bad value throws InputError (exit 2) naming the option.
RenderRequest parse_render_request(const std::string& camera, const std::string& size, const std::string& command);

/// Tone-map, write the six files into `out` (created), and the report with the output timings.
void write_outputs(const std::string& out, const Scene& scene, const SolutionMesh& mesh, const RenderRequest& render,
                   Report& report, bool quiet);

} // namespace penumbra::cli
