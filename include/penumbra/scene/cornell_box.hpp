#pragma once
// The default scene, scenes/cornell_box.obj and its .mtl, compiled into the library so that
// `penumbra bench` and the tests can use it from any working directory.

#include "penumbra/scene/obj_loader.hpp"

#include <string_view>

namespace penumbra {

std::string_view cornell_box_obj_text();
std::string_view cornell_box_mtl_text();

/// The embedded Cornell box, loaded as if from "scenes/cornell_box.obj". Throws InputError if it
/// does not load (it always does; tests check it is the file in scenes/).
Scene cornell_box();

} // namespace penumbra
