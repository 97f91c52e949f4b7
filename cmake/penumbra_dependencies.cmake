# Every third-party package, found once. scripts/setup installs them from Debian.
find_package(CGAL REQUIRED)            # exact kernel, 2D polygons and Boolean operations
find_package(OpenMesh CONFIG REQUIRED)       # adjacency (the paper's winged-edge role)
find_package(nlohmann_json 3 REQUIRED) # report.json
find_package(CLI11 REQUIRED)           # the command line
find_package(PNG REQUIRED)             # render.png
find_package(PkgConfig REQUIRED)
pkg_check_modules(GMPXX REQUIRED IMPORTED_TARGET gmpxx gmp)
find_library(MPFR_LIBRARY mpfr REQUIRED)

if(NOT TARGET OpenMeshCore)
  message(FATAL_ERROR "OpenMesh was found but defines no OpenMeshCore target")
endif()

find_package(embree 3 REQUIRED)        # shadow rays for the ray-cast form factor estimate
find_package(Boost 1.74 REQUIRED)      # Boost.Multiprecision (MPFR evaluation of form factors), Boost.Beast (penumbra view --serve)
find_package(Threads REQUIRED)         # the viewer's HTTP server (a thread a connection)
