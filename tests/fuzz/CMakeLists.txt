# libFuzzer harnesses (TREEMESH_FUZZ, scripts/fuzz): one executable per tests/fuzz/fuzz_*.cpp,
# named after it, linking libFuzzer's main and the sanitizers (the top-level CMakeLists.txt adds
# -fsanitize=fuzzer-no-link,address,undefined to everything compiled in this build).
#
# What the readers need of the library, as a static library of its own: the readers' modules
# (core, geometry, io, surface and the quality measures the .vtu writer shares), so that the fuzz
# build compiles a third of the library rather than all of it (the meshers are not fuzzed here).
file(GLOB TREEMESH_FUZZ_LIB_SOURCES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/lib/treemesh/geometry/*.cpp ${PROJECT_SOURCE_DIR}/lib/treemesh/io/*.cpp
     ${PROJECT_SOURCE_DIR}/lib/treemesh/surface/*.cpp)
add_library(treemesh_fuzz_lib STATIC ${TREEMESH_FUZZ_LIB_SOURCES}
            ${PROJECT_SOURCE_DIR}/lib/treemesh/check/quality.cpp)
target_compile_features(treemesh_fuzz_lib PUBLIC cxx_std_20)
target_include_directories(treemesh_fuzz_lib PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(treemesh_fuzz_lib PUBLIC ${VTK_LIBRARIES} CGAL::CGAL Eigen3::Eigen
                      PRIVATE treemesh_warnings)

add_library(treemesh_fuzz_harness STATIC harness.cpp)
target_link_libraries(treemesh_fuzz_harness PUBLIC treemesh_fuzz_lib PRIVATE treemesh_warnings)

file(GLOB TREEMESH_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src IN LISTS TREEMESH_FUZZ_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE treemesh_fuzz_harness treemesh_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
# The CLI's number checks (cli_support.cpp) for fuzz_cli_sizes.
target_sources(fuzz_cli_sizes PRIVATE ${PROJECT_SOURCE_DIR}/apps/treemesh/cli_support.cpp)
target_include_directories(fuzz_cli_sizes PRIVATE ${PROJECT_SOURCE_DIR}/apps/treemesh)
target_link_libraries(fuzz_cli_sizes PRIVATE CLI11::CLI11)
