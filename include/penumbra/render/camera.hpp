#pragma once
// A pinhole camera for images of a solution, its command-line syntax (--camera, --size) and a
// default per scene that frames it. Ref: DESIGN.md sec. 5; issue 7 item 3.

#include "penumbra/radiosity/solution.hpp"

#include <array>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>

namespace penumbra {

struct Camera {
  using Vec3 = std::array<double, 3>;
  Vec3 eye{0, 0, 0};
  Vec3 target{0, 0, 1};
  Vec3 up{0, 1, 0}; ///< need not be unit nor orthogonal to the view direction, only not parallel to it
  double fovy = 45; ///< vertical field of view in degrees, in (0, 180)

  /// Whether the camera defines a view: finite values, eye != target, up not zero and not parallel
  /// to target - eye (both exact, on the double values as given), fovy in (0, 180), and an
  /// orthonormal basis that is finite in double. A camera inside a wall is valid.
  /// Writes the first problem found to *why.
  bool is_valid(std::ostream* why = nullptr) const;
};

/// The orthonormal frame of a valid camera: `forward` toward the target, `right` and `up` spanning
/// the image plane (right = forward × up normalised, up = right × forward), so that with the
/// Cornell camera (looking along +z, up +y) the image's right is -x.
struct CameraFrame {
  Camera::Vec3 forward{}, right{}, up{};
  double tan_half_fovy = 0;
};

/// Throws std::invalid_argument naming the problem if the camera is not valid.
CameraFrame camera_frame(const Camera& camera);

struct ImageSize {
  int width = 0, height = 0;
  friend bool operator==(const ImageSize&, const ImageSize&) = default;
};

/// Largest image side parse_size() accepts.
inline constexpr int max_image_side = 16384;

/// Parse "EX,EY,EZ,TX,TY,TZ,UX,UY,UZ,FOVY" (decimal numbers; spaces around them allowed): eye,
/// target, up and vertical field of view in degrees. Returns nullopt and writes the reason to *why
/// for a wrong field count, a field that is not a finite decimal number, or a camera that is not
/// valid (Camera::is_valid: zero up vector, up parallel to the view direction, eye == target, fovy
/// outside (0, 180)).
std::optional<Camera> parse_camera(std::string_view text, std::string* why = nullptr);

/// Parse "WxH" (positive decimal integers, 'x' or 'X' between them), each side at most
/// max_image_side. Returns nullopt and writes the reason to *why otherwise (0x0, 0x5, -1x5, 5x, ...).
std::optional<ImageSize> parse_size(std::string_view text, std::string* why = nullptr);

/// The camera of the Cornell box data page: eye (278, 273, -800), target (278, 273, 0), up (0, 1, 0),
/// a 35 mm lens on 25 mm film, fovy = 2 atan(12.5 / 35) = 39.3077 degrees.
Camera cornell_box_camera();

/// A camera that frames the solution: the Cornell box camera when the mesh's bounding box is the
/// Cornell box's, x in [0, 556], y in [0, 548.8], z in [0, 559.2] (to a relative 1e-6); otherwise one
/// on the -z side of the bounding box looking along +z at its centre, up +y, fovy 39.3077 degrees,
/// far enough that the box's front face, grown by 5%, fits a square image. An empty mesh gives
/// the camera at (0, 0, -1) looking at the origin.
Camera default_camera(const SolutionMesh& mesh);

} // namespace penumbra
