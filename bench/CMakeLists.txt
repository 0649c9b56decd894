# treemesh-bench: ours against the peers (CGAL) in the same run; prints JSON lines.
file(GLOB TREEMESH_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(treemesh_bench ${TREEMESH_BENCH_SOURCES})
set_target_properties(treemesh_bench PROPERTIES OUTPUT_NAME treemesh-bench)
target_link_libraries(treemesh_bench PRIVATE treemesh::treemesh CGAL::CGAL treemesh_warnings)
install(TARGETS treemesh_bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
target_compile_definitions(treemesh_bench PRIVATE TREEMESH_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")

# p4est's balance beside ours in `treemesh-bench balance` (bench_p4est.cpp), when Debian's p4est
# (built with MPI) is installed; the bench builds without it and then reports it as missing.
find_package(MPI QUIET COMPONENTS CXX)
find_path(P4EST_INCLUDE_DIR p8est.h PATH_SUFFIXES p4est)
find_library(P4EST_LIBRARY NAMES p4est)
find_library(SC_LIBRARY NAMES sc)
if(MPI_CXX_FOUND AND P4EST_INCLUDE_DIR AND P4EST_LIBRARY AND SC_LIBRARY)
  target_include_directories(treemesh_bench SYSTEM PRIVATE ${P4EST_INCLUDE_DIR})
  target_link_libraries(treemesh_bench PRIVATE ${P4EST_LIBRARY} ${SC_LIBRARY} MPI::MPI_CXX)
  target_compile_definitions(treemesh_bench PRIVATE TREEMESH_BENCH_P4EST)
  message(STATUS "treemesh-bench: p4est's balance from ${P4EST_LIBRARY}")
else()
  message(STATUS "treemesh-bench: p4est or MPI not found, `balance` runs without p4est")
endif()
