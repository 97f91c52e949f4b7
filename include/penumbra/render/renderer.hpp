#pragma once
// render.png: an image of a view-independent solution from a camera. Embree primary rays through
// the pixels, Gouraud interpolation of the vertex radiance with the hit's barycentric coordinates,
// Ward's tone map, sRGB encoding. Optionally the leaf mesh drawn over it, coloured by hierarchy
// level as in the paper's Fig. 3 and 24. Ref: paper sec. 6.1, Fig. 24.

#include "penumbra/io/pfm.hpp"
#include "penumbra/io/png_writer.hpp"
#include "penumbra/radiosity/solution.hpp"
#include "penumbra/radiosity/tone_map.hpp"
#include "penumbra/render/camera.hpp"

#include <array>
#include <vector>

namespace penumbra {

struct RenderOptions {
  int samples_per_axis = 2; ///< n × n stratified samples a pixel on a regular grid (1: the pixel centre only)
  int threads = 2;          ///< image rows are shared round-robin among this many std::threads
  bool wireframe = false;   ///< draw the edges of the leaf triangles over the image
  /// Draw the leaf edges that lie on mesh constraints (SolutionMesh::triangle_edges) over the
  /// image: discontinuities red, contacts blue (the paper's Fig. 24 (g)); with wireframe, these win.
  bool constraints = false;
  double line_width = 1.0;  ///< wireframe line width in pixels
};

/// A linear image, row-major, top row first: display values from render_linear (each pixel the mean
/// over its samples of ToneMap::display, in [0, 1], not gamma-encoded), radiance from render_radiance.
using LinearImage = FloatImage;

/// Colour of a wireframe edge of a triangle at hierarchy level `level` (SolutionMesh::triangle_level):
/// level 0 (the unsubdivided polygon's triangles) white; levels 1, 2, 3 green, blue, red as in the
/// paper's figures; 4, 5, 6 yellow, cyan, magenta; deeper levels repeat from green. Linear display RGB.
std::array<float, 3> wireframe_colour(int level);

/// The image of a solution from a camera, width × height pixels, in linear display values.
/// Sample (i, j) of pixel (x, y) (x to the right, y down, top-left pixel (0, 0)) looks along
/// forward + sx·tan(fovy/2)·aspect·right + sy·tan(fovy/2)·up with sx = 2 (x + (i + 0.5)/n)/width - 1,
/// sy = 1 - 2 (y + (j + 0.5)/n)/height, aspect = width/height: the ray from the eye through it
/// hits the nearest triangle of the mesh (Embree, float geometry, t > 0). A hit on a triangle's
/// front (counter-clockwise side) shows tone_map.display of the radiance interpolated linearly from
/// its three vertices; a hit on a back shows black (polygons are one-sided, DESIGN.md sec. 6); a
/// miss shows black. Where an emitter and another triangle coincide (the Cornell light lies in the
/// ceiling's plane), the front-facing emitter wins when its hit distance is within a relative 1e-5
/// of the nearest. With options.wireframe, a sample within line_width / 2 pixels (in screen space)
/// of an edge of its triangle takes that triangle's wireframe_colour(level) instead; with
/// options.constraints, one near an edge on a constraint (SolutionMesh::triangle_edges) takes red
/// for a discontinuity, blue for a contact (before the wireframe's colour).
/// Throws std::invalid_argument for an invalid camera, a size outside [1, max_image_side], bad
/// options, or a mesh whose arrays disagree in size or whose indices are out of range;
/// std::runtime_error if Embree fails. Exact: no (float rays). Cost: one Embree scene build, then
/// width·height·n² primary rays (twice for meshes with emitters: a second ray against the emitters).
LinearImage render_linear(const SolutionMesh& mesh, const Camera& camera, int width, int height,
                          const ToneMap& tone_map, const RenderOptions& options = {});

/// The same rays as render_linear, each pixel the mean over its samples of the interpolated linear
/// radiance (W/(m² sr), B/π) instead of its display value: render.pfm. options.wireframe and
/// options.constraints are ignored.
/// Throws as render_linear.
LinearImage render_radiance(const SolutionMesh& mesh, const Camera& camera, int width, int height,
                            RenderOptions options = {});

/// A radiance image tone-mapped pixel by pixel (tone_map.display, then encode_srgb): render.png,
/// so that it is exactly the tone-mapped render.pfm. It differs from render() only in pixels where
/// some samples are brighter than the display and others are not (render() clamps each sample).
Image8 tone_mapped(const LinearImage& radiance, const ToneMap& tone_map);

/// render_linear, sRGB-encoded to 8 bits (encode_srgb), ready for write_png.
Image8 render(const SolutionMesh& mesh, const Camera& camera, int width, int height, const ToneMap& tone_map,
              const RenderOptions& options = {});

/// render with options.constraints set: the discontinuities and contacts the solver inserted drawn
/// over the shaded image (render_discontinuities.png). Throws std::invalid_argument if the mesh
/// has no triangle_edges.
Image8 render_constraints(const SolutionMesh& mesh, const Camera& camera, int width, int height, const ToneMap& tone_map,
                          RenderOptions options = {});

/// render with options.wireframe set: the same image with the leaf mesh edges drawn over it.
Image8 render_wireframe(const SolutionMesh& mesh, const Camera& camera, int width, int height, const ToneMap& tone_map,
                        RenderOptions options = {});

/// sRGB encoding of a linear display image.
Image8 to_srgb8(const LinearImage& image);

} // namespace penumbra
