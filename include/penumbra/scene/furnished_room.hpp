#pragma once
// scenes/furnished_room.obj and its .mtl, compiled into the library (the unit scene of
// `penumbra bench skeleton`), and copies of it side by side.

#include "penumbra/scene/obj_loader.hpp"

#include <string_view>

namespace penumbra {

std::string_view furnished_room_obj_text();
std::string_view furnished_room_mtl_text();

/// The embedded furnished room, loaded as if from "scenes/furnished_room.obj". Throws InputError if
/// it does not load (tests check it is the file in scenes/).
Scene furnished_room();

/// `copies` copies of `scene` side by side: copy c translated by c·step (exact), its polygons
/// numbered after the previous copies', its objects named NAME#c. Precondition: the copies do not
/// meet (step longer than the scene along its direction), copies >= 1.
Scene replicate(const Scene& scene, int copies, const Vector_3& step);

} // namespace penumbra
