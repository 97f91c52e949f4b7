# Flag bundles as INTERFACE targets (pbrt's pbrt_warnings): link them, never copy flags around.
add_library(penumbra_warnings INTERFACE)
target_compile_options(penumbra_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Werror=switch -Werror=return-type -Wno-unused-parameter)
# GCC 12 at -O2 reports -Wmaybe-uninitialized inside libstdc++ and OpenMesh headers on code that is
# initialised (GCC bug 105562), and -Wrestrict inside std::string (bug 105329); both buried real warnings, so
# they are off for GCC only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(penumbra_warnings INTERFACE -Wno-maybe-uninitialized -Wno-restrict)
endif()

# Floating point stays IEEE: no -ffast-math anywhere; clang must not contract a*b+c either.
add_library(penumbra_fp INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  target_compile_options(penumbra_fp INTERFACE -ffp-contract=off)
endif()

# Sanitizers apply to every target (libraries, tests, CLI, fuzz replays). A finding stops the
# process: ASan always does, UBSan because nothing is recoverable; the test or the CLI's caller fails.
if(PENUMBRA_SANITIZE OR PENUMBRA_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # CGAL's arrangements trip UBSan's vptr check by design (cmake/sanitizer_ignorelist.txt says why).
  # Clang exempts that one header; GCC has no ignore lists, so it loses the vptr check altogether.
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_compile_options(-fsanitize-ignorelist=${PROJECT_SOURCE_DIR}/cmake/sanitizer_ignorelist.txt)
  else()
    add_compile_options(-fno-sanitize=vptr)
  endif()
endif()
# The sanitizer build optimizes less and keeps line tables only (-O1 -g1, after the build type's
# flags so they win): stack traces still name file and line, and CGAL's templates compile in about
# half the time -O2 -g takes under ASan and UBSan. Fuzz builds keep the build type's -O2 for speed.
if(PENUMBRA_SANITIZE)
  add_compile_options(-O1 -g1)
endif()

# libFuzzer needs clang; every target gets coverage instrumentation, the fuzz_* binaries link the
# fuzzer's main() (fuzz/CMakeLists.txt).
if(PENUMBRA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PENUMBRA_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
