#pragma once
// Receiving points for `penumbra ff --points FILE.csv`: rows "x,y,z,nx,ny,nz" of decimal numbers,
// read exactly (as scene coordinates are). Blank lines and lines starting with '#' are skipped; a
// first row that is not numeric is a header and is skipped too. A header that names the columns
// x, y, z, nx, ny, nz among others (as `penumbra export-reference` writes) makes every row take
// those six by name and have the header's field count; where it also names exact_x, exact_y,
// exact_z (export-reference's exact coordinates, decimals or fractions P/Q), the position is read
// from those, so that a point exported on a polygon lies on it exactly.

#include "penumbra/exact/point.hpp"
#include "penumbra/scene/diagnostic.hpp"

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace penumbra {

struct CsvPoint {
  Point_3 p;
  Vector_3 n;
  FileLoc loc; ///< the row
};

/// Parse "X,Y,Z" (exactly three comma-separated decimals, spaces allowed) into an exact triple;
/// nullopt and a reason in `why` otherwise (not a number, NaN, infinite, beyond double's range).
std::optional<std::array<Rational, 3>> parse_triple(std::string_view text, std::string* why = nullptr);

/// Read every row. Throws InputError naming file, line and problem (unreadable file, a row without
/// six numbers, a zero normal, no rows at all). Cost: O(file size).
std::vector<CsvPoint> read_points_csv(const std::string& path);

/// The same from text, `name` standing for the file in messages.
std::vector<CsvPoint> parse_points_csv(std::string_view text, const std::string& name);

} // namespace penumbra
