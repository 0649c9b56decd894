cmake_minimum_required(VERSION 3.25)
project(treemesh VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Finite-element meshes from balanced quadtrees and octrees")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TREEMESH_BUILD_TESTS "Build the test suite" ON)
option(TREEMESH_BUILD_BENCH "Build treemesh-bench (needs CGAL and Google Benchmark)" ON)
option(TREEMESH_BUILD_APPS "Build the treemesh command-line tool" ON)
option(TREEMESH_BUILD_EXAMPLES "Build examples/cpp (run as tests)" ON)
option(TREEMESH_BUILD_PYTHON "Build the Python module (pip install . sets this; needs nanobind)" OFF)
option(TREEMESH_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang; scripts/fuzz)" OFF)
option(TREEMESH_MPI "Build the distributed 3D mesher treemesh-mpi (needs MPI and p4est: libopenmpi-dev, libp4est-dev)" OFF)
option(TREEMESH_SANITIZE "Build our own targets with AddressSanitizer + UndefinedBehaviorSanitizer (scripts/test --sanitize)" OFF)

include(GNUInstallDirs)

# Dependencies (Debian packages; scripts/install-deps installs them).
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOImage RenderingFreeType)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(CLI11 REQUIRED)
# oneTBB (Debian libtbb-dev): the deterministic parallel stages (lib/treemesh/core/parallel.h).
find_package(TBB REQUIRED COMPONENTS tbb)
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
find_library(TETGEN_LIBRARY NAMES tet REQUIRED)
add_library(treemesh_tetgen INTERFACE)
target_include_directories(treemesh_tetgen INTERFACE ${TETGEN_INCLUDE_DIR})
target_link_libraries(treemesh_tetgen INTERFACE ${TETGEN_LIBRARY})
target_compile_definitions(treemesh_tetgen INTERFACE TETLIBRARY)

# The distributed mesher (TREEMESH_MPI): MPI and p4est/libsc (Debian's p4est 2.2 ships neither a
# pkg-config nor a CMake file).
if(TREEMESH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  find_path(P4EST_INCLUDE_DIR p8est.h PATH_SUFFIXES p4est REQUIRED)
  find_library(P4EST_LIBRARY NAMES p4est REQUIRED)
  find_library(SC_LIBRARY NAMES sc REQUIRED)
  find_program(MPIEXEC_EXECUTABLE NAMES mpirun mpiexec REQUIRED)
endif()

# Warnings for our own targets only.
add_library(treemesh_warnings INTERFACE)
target_compile_options(treemesh_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
# Sanitizers, for the same targets (library, CLI, tests, examples, bench): every target of ours
# links treemesh_warnings. The third-party libraries stay as Debian built them. -O1 (after the
# build type's -O3, so it wins): the level ASan's documentation recommends, and it compiles our
# CGAL-heavy sources about 2.5 times faster than -O3 with the instrumentation on. -g1: line
# tables, so that the reports name file and line at little cost in build time.
if(TREEMESH_SANITIZE)
  set(treemesh_sanitize_flags -fsanitize=address,undefined -fno-sanitize-recover=undefined
      -fno-omit-frame-pointer -O1 -g1)
  target_compile_options(treemesh_warnings INTERFACE ${treemesh_sanitize_flags})
  target_link_options(treemesh_warnings INTERFACE -fsanitize=address,undefined)
endif()

set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# The fuzz build (scripts/fuzz, its own build directory): everything compiled by clang with
# coverage for libFuzzer and AddressSanitizer + UndefinedBehaviorSanitizer; any UB report aborts,
# so that libFuzzer records it as a crash. The harnesses link libFuzzer (tests/fuzz).
if(TREEMESH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TREEMESH_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -O1 -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(lib)
if(TREEMESH_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(TREEMESH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(TREEMESH_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(TREEMESH_FUZZ)
  add_subdirectory(tests/fuzz)
  # Only the harnesses and what they need (tests/fuzz/CMakeLists.txt) are built there.
  set_target_properties(treemesh PROPERTIES EXCLUDE_FROM_ALL ON)
endif()
if(TREEMESH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(TREEMESH_BUILD_EXAMPLES)
    add_subdirectory(examples/cpp)
  endif()
endif()

# Package config so that find_package(treemesh) works downstream.
include(CMakePackageConfigHelpers)
install(EXPORT treemeshTargets NAMESPACE treemesh::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/treemesh)
configure_package_config_file(cmake/treemeshConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/treemeshConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/treemesh)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/treemeshConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/treemeshConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/treemeshConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/treemesh)
