# Fuzz targets (DESIGN.md sec. 7, STYLE.md "Tests"). Each fuzz_<name>.cpp defines LLVMFuzzerTestOneInput
# and aborts (fuzz_support.hpp's FUZZ_CHECK traps) when an invariant fails. It is built as
#   fuzz_<name>    the libFuzzer binary (PENUMBRA_FUZZ=ON, clang); fuzz/run_campaign.sh runs campaigns;
#   replay_<name>  the same code with replay_main.cpp, which feeds it every corpus file once (any
#                  compiler), registered as the test fuzz.replay.<name> when the tests are built.
# A target's corpora are fuzz/corpus/<name>/ and the folders given after CORPORA (relative to the
# source root; a folder that does not exist is skipped). Adding a target is one line:
#   penumbra_fuzz_target(<name> [CORPORA dir...] [DEPS library...])     (DEPS default: penumbra)

# Longest a single input may take in a replay before it counts as a hang, and the bound on a whole
# replay; sanitizer builds are several times slower, hence the margin.
set(PENUMBRA_REPLAY_INPUT_SECONDS 20)
set(PENUMBRA_REPLAY_TIMEOUT 600)

function(penumbra_fuzz_target name)
  cmake_parse_arguments(F "" "" "CORPORA;DEPS" ${ARGN})
  if(NOT F_DEPS)
    set(F_DEPS penumbra)
  endif()
  set(corpora ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  foreach(dir IN LISTS F_CORPORA)
    if(EXISTS ${PROJECT_SOURCE_DIR}/${dir})
      list(APPEND corpora ${PROJECT_SOURCE_DIR}/${dir})
    endif()
  endforeach()
  set(penumbra_fuzz_corpora_${name} ${corpora} PARENT_SCOPE)
  # run_campaign.sh seeds libFuzzer from the same folders
  string(REPLACE ";" "\n" lines "${corpora}")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/${name}.corpora "${lines}\n")

  add_library(fuzz_${name}_code OBJECT fuzz_${name}.cpp)
  target_include_directories(fuzz_${name}_code PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_${name}_code PUBLIC ${F_DEPS} PRIVATE penumbra_warnings penumbra_fp)

  add_executable(replay_${name} replay_main.cpp)
  target_link_libraries(replay_${name} PRIVATE fuzz_${name}_code penumbra_warnings)
  if(PENUMBRA_FUZZ)
    add_executable(fuzz_${name} $<TARGET_OBJECTS:fuzz_${name}_code>)
    target_link_libraries(fuzz_${name} PRIVATE ${F_DEPS})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
  if(PENUMBRA_BUILD_TESTS)
    add_test(NAME fuzz.replay.${name}
             COMMAND replay_${name} --max-input-seconds ${PENUMBRA_REPLAY_INPUT_SECONDS} ${corpora})
    set_tests_properties(fuzz.replay.${name} PROPERTIES TIMEOUT ${PENUMBRA_REPLAY_TIMEOUT} LABELS fuzz)
  endif()
endfunction()

# The scenes of scenes/ itself, not of scenes/paper: its 300-530-polygon scenes take a second each
# here, beyond the per-input bound under the sanitizers (tests/scene/test_paper_scenes.cpp checks them)
file(GLOB penumbra_top_scenes RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/scenes/*.obj ${PROJECT_SOURCE_DIR}/scenes/*.mtl)
penumbra_fuzz_target(obj_loader CORPORA tests/data/bad ${penumbra_top_scenes} degenerate_scenes)
penumbra_fuzz_target(mgf_loader CORPORA tests/data/bad tests/data/mgf)
penumbra_fuzz_target(decimal)
penumbra_fuzz_target(predicates)
penumbra_fuzz_target(convex_difference)
penumbra_fuzz_target(shaft)
penumbra_fuzz_target(cdt DEPS penumbra_mesh)
penumbra_fuzz_target(view)
penumbra_fuzz_target(point_view CORPORA fuzz/corpus/view)
penumbra_fuzz_target(view_update CORPORA fuzz/corpus/view)
penumbra_fuzz_target(split_view CORPORA fuzz/corpus/view)
penumbra_fuzz_target(events)
penumbra_fuzz_target(discontinuities)
penumbra_fuzz_target(limit)
penumbra_fuzz_target(lines DEPS penumbra_exact)
penumbra_fuzz_target(ply_reader DEPS penumbra_io)
penumbra_fuzz_target(samples_csv DEPS penumbra_io)

# `penumbra check` itself on every loader input: no crash, no hang, the library's exit code
add_executable(replay_cli replay_cli.cpp)
target_link_libraries(replay_cli PRIVATE penumbra nlohmann_json::nlohmann_json penumbra_warnings)
if(PENUMBRA_BUILD_TESTS)
  add_test(NAME fuzz.replay.cli COMMAND replay_cli $<TARGET_FILE:penumbra_cli> ${penumbra_fuzz_corpora_obj_loader})
  set_tests_properties(fuzz.replay.cli PROPERTIES TIMEOUT ${PENUMBRA_REPLAY_TIMEOUT} LABELS fuzz)
endif()
