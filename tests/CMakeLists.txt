find_package(Catch2 2 REQUIRED)
find_package(rapidcheck REQUIRED)
find_package(tinyobjloader REQUIRED) # an independent parser to cross-check ours
include(Catch)

add_executable(penumbra_tests
  main.cpp
  exact/test_rational.cpp
  exact/test_predicates.cpp
  exact/test_plucker.cpp
  exact/test_lines_through_four.cpp
  exact/test_interval.cpp
  exact/test_progress.cpp
  skeleton/test_nodes.cpp
  skeleton/test_point_view.cpp
  scene/test_loader.cpp
  scene/test_bad_input.cpp
  scene/test_mgf.cpp
  scene/test_contacts.cpp
  scene/test_cornell.cpp
  scene/test_paper_scenes.cpp
  io/test_io.cpp
  io/test_compare.cpp
  io/test_reference_points.cpp
  io/test_gltf.cpp
  cli/test_compare.cpp
  skeleton/test_pairs.cpp
  skeleton/test_events.cpp
  view/test_visible_region.cpp
  view/test_convex_difference.cpp
  view/test_double_view.cpp
  view/test_view_update.cpp
  view/test_shaft.cpp
  view/test_limit_region.cpp
  cli/test_cli.cpp
  cli/test_ff.cpp
  cli/test_solve.cpp
  cli/test_solve_glb.cpp
  cli/test_view.cpp
  cli/test_reference.cpp
  radiosity/test_discontinuities.cpp
  radiosity/test_hsa91.cpp
  radiosity/test_vdhr.cpp
  regression/test_degenerate_scenes.cpp
  regression/test_closure.cpp
  regression/test_generated_degeneracies.cpp
  formfactor/test_contour.cpp
  formfactor/test_kernel_moment.cpp
  formfactor/test_limit_form_factor.cpp
  formfactor/test_precision.cpp
  formfactor/test_ray_caster.cpp
  render/test_tone_map.cpp
  render/test_render.cpp
  render/test_scene_camera.cpp
  render/test_scene_renders.cpp
  render/test_path_tracer.cpp
  mesh/test_hierarchical_triangulation.cpp
  mesh/test_push_pull.cpp
  mesh/test_mesh_export.cpp)
target_link_libraries(penumbra_tests PRIVATE penumbra Catch2::Catch2 rapidcheck nlohmann_json::nlohmann_json
  tinyobjloader::tinyobjloader OpenMeshCore penumbra_warnings)
target_include_directories(penumbra_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(penumbra_tests PRIVATE
  PENUMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PENUMBRA_BINARY="$<TARGET_FILE:penumbra_cli>")
add_dependencies(penumbra_tests penumbra_cli)
if(PENUMBRA_SANITIZE)
  # Under ASan and UBSan each RapidCheck property runs 25 cases instead of 100 (the optimised build
  # runs them all), which keeps the test command's sanitizer pass bounded
  catch_discover_tests(penumbra_tests PROPERTIES ENVIRONMENT "RC_PARAMS=max_success=25")
else()
  catch_discover_tests(penumbra_tests)
endif()

# The Khronos glTF validator (npm package gltf-validator, JavaScript) for the solution.glb test,
# installed into this build tree once, by version: quiet, and nothing to do when it is there
option(PENUMBRA_GLTF_VALIDATOR "Install the Khronos glTF validator from npm and test solution.glb with it" ON)
if(PENUMBRA_GLTF_VALIDATOR)
  find_program(PENUMBRA_NODE node)
  find_program(PENUMBRA_NPM npm)
  if(NOT PENUMBRA_NODE OR NOT PENUMBRA_NPM)
    message(FATAL_ERROR "node and npm are needed for the glTF validator: run scripts/setup, "
                        "or configure with -DPENUMBRA_GLTF_VALIDATOR=OFF")
  endif()
  set(validator_version 2.0.0-dev.3.10)
  set(validator_prefix ${CMAKE_BINARY_DIR}/npm)
  set(validator_stamp ${validator_prefix}/gltf-validator-${validator_version}.stamp)
  add_custom_command(OUTPUT ${validator_stamp}
    COMMAND ${PENUMBRA_NPM} install --prefix ${validator_prefix} --no-audit --no-fund --loglevel=error
            gltf-validator@${validator_version}
    COMMAND ${CMAKE_COMMAND} -E touch ${validator_stamp}
    COMMENT "npm: installing gltf-validator ${validator_version} into ${validator_prefix}")
  add_custom_target(gltf_validator ALL DEPENDS ${validator_stamp})
  add_dependencies(penumbra_tests gltf_validator)
  target_compile_definitions(penumbra_tests PRIVATE PENUMBRA_NODE="${PENUMBRA_NODE}"
    PENUMBRA_GLTF_VALIDATOR="${validator_prefix}/node_modules/gltf-validator")
endif()

# The generated scenes of scenes/paper are what scenes/generate/generate.py writes
find_program(PENUMBRA_PYTHON3 python3)
add_test(NAME scenes.generate.reproducible
         COMMAND ${CMAKE_COMMAND} -DPYTHON=${PENUMBRA_PYTHON3} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/regenerated_scenes -P ${CMAKE_CURRENT_SOURCE_DIR}/scene/regenerate_scenes.cmake)
set_tests_properties(scenes.generate.reproducible PROPERTIES TIMEOUT 60 LABELS scenes)

# The web viewer in headless Chromium (Debian's chromium; playwright-core and pngjs from the
# viewer's npm packages): the page loads without errors and matches render.png
if(PENUMBRA_WEB_VIEWER)
  find_program(PENUMBRA_CHROMIUM chromium)
  if(NOT PENUMBRA_CHROMIUM)
    message(FATAL_ERROR "chromium is needed for the web viewer's test: run scripts/setup, "
                        "or configure with -DPENUMBRA_WEB_VIEWER=OFF")
  endif()
  # The Cornell box (seen from outside its open side) and the furnished room (a closed room, the
  # camera inside)
  foreach(scene cornell_box furnished_room)
    add_test(NAME viewer.headless.${scene}
             COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${PENUMBRA_VIEWER_NODE_MODULES} PENUMBRA_CHROMIUM=${PENUMBRA_CHROMIUM}
                     ${PENUMBRA_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer/check_viewer.cjs $<TARGET_FILE:penumbra_cli>
                     ${PROJECT_SOURCE_DIR}/scenes/${scene}.obj ${CMAKE_CURRENT_BINARY_DIR}/viewer_check_${scene})
    set_tests_properties(viewer.headless.${scene} PROPERTIES TIMEOUT 600 LABELS viewer)
  endforeach()
endif()
