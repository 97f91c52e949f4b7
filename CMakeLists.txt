# penumbra: exact hierarchical radiosity with global visibility (Durand, Drettakis, Puech).
# This file only sets options and adds subdirectories; flag bundles live in cmake/.
cmake_minimum_required(VERSION 3.22)
project(penumbra VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(PENUMBRA_BUILD_TESTS "Build the Catch2 test binary" ON)
option(PENUMBRA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PENUMBRA_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(PENUMBRA_WEB_VIEWER "Bundle the web viewer (penumbra view) with three.js from npm" ON)

include(cmake/penumbra_flags.cmake)
include(cmake/penumbra_dependencies.cmake)
if(PENUMBRA_WEB_VIEWER)
  include(cmake/penumbra_viewer.cmake)
endif()

add_subdirectory(src)
if(PENUMBRA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# Fuzz targets (PENUMBRA_FUZZ) and their corpus replays, which the tests run with any compiler
if(PENUMBRA_BUILD_TESTS OR PENUMBRA_FUZZ)
  add_subdirectory(fuzz)
endif()
