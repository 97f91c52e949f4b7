# One library target per module (DESIGN.md sec. 2); its link line is its dependency list.
function(penumbra_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS" ${ARGN})
  add_library(penumbra_${name} STATIC ${M_SOURCES})
  target_include_directories(penumbra_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(penumbra_${name} PUBLIC ${M_DEPS} PRIVATE penumbra_warnings penumbra_fp)
endfunction()

# What every module may use: progress lines (parallel.hpp is header-only)
penumbra_module(base
  SOURCES progress.cpp
  DEPS Threads::Threads)

penumbra_module(exact
  SOURCES exact/rational.cpp exact/point.cpp exact/predicates.cpp exact/polygon_2.cpp
          exact/quadratic_number.cpp exact/plucker.cpp exact/lines_through_four.cpp exact/interval.cpp
  DEPS penumbra_base PkgConfig::GMPXX CGAL::CGAL ${MPFR_LIBRARY} Threads::Threads)

# The default scene, compiled in (scene/cornell_box.hpp); reconfigures when the files change
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/scenes/cornell_box.obj ${PROJECT_SOURCE_DIR}/scenes/cornell_box.mtl)
file(READ ${PROJECT_SOURCE_DIR}/scenes/cornell_box.obj CORNELL_OBJ)
file(READ ${PROJECT_SOURCE_DIR}/scenes/cornell_box.mtl CORNELL_MTL)
configure_file(scene/cornell_box.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/cornell_box.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/scenes/furnished_room.obj ${PROJECT_SOURCE_DIR}/scenes/furnished_room.mtl)
file(READ ${PROJECT_SOURCE_DIR}/scenes/furnished_room.obj FURNISHED_OBJ)
file(READ ${PROJECT_SOURCE_DIR}/scenes/furnished_room.mtl FURNISHED_MTL)
configure_file(scene/furnished_room.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/furnished_room.cpp @ONLY)

penumbra_module(scene
  SOURCES ${CMAKE_CURRENT_BINARY_DIR}/generated/cornell_box.cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/furnished_room.cpp
          scene/diagnostic.cpp scene/scene.cpp scene/obj_loader.cpp scene/polygon_split.cpp
          scene/line_reader.cpp scene/scene_builder.cpp scene/load.cpp scene/mgf_loader.cpp scene/mgf_colour.cpp
          scene/affine.cpp
          scene/adjacency.cpp scene/contacts.cpp scene/check.cpp scene/point_location.cpp
  DEPS penumbra_exact OpenMeshCore CGAL::CGAL)

penumbra_module(io
  SOURCES io/report.cpp io/ply_writer.cpp io/png_writer.cpp io/points_csv.cpp io/svg_plot.cpp io/mesh_export.cpp io/gltf_writer.cpp
          io/csv_text.cpp io/ply_reader.cpp io/samples_csv.cpp io/pfm.cpp io/solution_dir.cpp io/reference_points.cpp
          io/comparison.cpp io/radiance_lookup.cpp io/web_viewer.cpp io/web_viewer_server.cpp io/web_viewer_assets.cpp
  DEPS penumbra_exact penumbra_scene penumbra_mesh nlohmann_json::nlohmann_json PNG::PNG Boost::headers Threads::Threads)
if(PENUMBRA_WEB_VIEWER)
  set(viewer_index ${CMAKE_CURRENT_SOURCE_DIR}/viewer/index.html)
  set_source_files_properties(io/web_viewer_assets.cpp PROPERTIES
    OBJECT_DEPENDS "${viewer_index};${PENUMBRA_VIEWER_SCRIPT_FILE}"
    COMPILE_DEFINITIONS "PENUMBRA_VIEWER_INDEX=\"${viewer_index}\";PENUMBRA_VIEWER_SCRIPT=\"${PENUMBRA_VIEWER_SCRIPT_FILE}\"")
  add_dependencies(penumbra_io penumbra_viewer_bundle)
endif()

penumbra_module(skeleton
  SOURCES skeleton/skeleton_scene.cpp skeleton/tangency.cpp skeleton/line_trace.cpp skeleton/node.cpp
          skeleton/node_finder.cpp skeleton/arcs.cpp skeleton/point_view.cpp skeleton/check.cpp skeleton/pairs.cpp skeleton/events.cpp skeleton/skeleton.cpp
  DEPS penumbra_exact penumbra_scene penumbra_view)
penumbra_module(view
  SOURCES view/box_tree.cpp view/convex_difference.cpp view/visible_region.cpp view/shaft.cpp view/double_view.cpp view/split_view.cpp
          view/view_batch.cpp
  DEPS penumbra_exact penumbra_scene)

penumbra_module(formfactor
  SOURCES formfactor/contour.cpp formfactor/contour_mpfr.cpp formfactor/ray_caster.cpp
          formfactor/point_query.cpp formfactor/contour_real.cpp formfactor/embree_scene.cpp
          formfactor/kernel_moment.cpp
  DEPS penumbra_exact penumbra_scene penumbra_view penumbra_skeleton Boost::headers ${MPFR_LIBRARY} embree)

penumbra_module(radiosity
  SOURCES radiosity/tone_map.cpp radiosity/hsa91.cpp radiosity/vdhr.cpp radiosity/event_oracle.cpp
  DEPS penumbra_exact penumbra_scene penumbra_view penumbra_formfactor penumbra_io penumbra_mesh)

penumbra_module(render
  SOURCES render/camera.cpp render/renderer.cpp render/path_tracer.cpp
  DEPS penumbra_radiosity penumbra_io embree)

penumbra_module(mesh
  SOURCES mesh/hierarchical_triangulation.cpp mesh/push_pull.cpp
  DEPS penumbra_exact penumbra_scene CGAL::CGAL)

# The library as a whole: what the CLI, tests and fuzzers link.
add_library(penumbra INTERFACE)
target_link_libraries(penumbra INTERFACE penumbra_base penumbra_exact penumbra_scene penumbra_mesh penumbra_io penumbra_view penumbra_formfactor penumbra_radiosity penumbra_render
  penumbra_skeleton)

add_executable(penumbra_cli cli/main.cpp cli/check.cpp cli/solve.cpp cli/output.cpp cli/ff.cpp cli/bench.cpp cli/bench_ff.cpp cli/bench_views.cpp cli/bench_solve.cpp cli/bench_mesh.cpp cli/bench_skeleton.cpp cli/bench_predicates.cpp cli/skeleton.cpp cli/events.cpp cli/not_built.cpp cli/export_reference.cpp cli/compare.cpp cli/reference.cpp cli/view.cpp)
set_target_properties(penumbra_cli PROPERTIES OUTPUT_NAME penumbra RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_definitions(penumbra_cli PRIVATE PENUMBRA_VERSION="${PROJECT_VERSION}")
target_link_libraries(penumbra_cli PRIVATE penumbra CLI11::CLI11 nlohmann_json::nlohmann_json penumbra_warnings)
