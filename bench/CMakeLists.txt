# treemesh-bench: ours against the peers (CGAL) in the same run; prints JSON lines.
add_executable(treemesh_bench treemesh_bench.cpp bench_mesh2d.cpp)
set_target_properties(treemesh_bench PROPERTIES OUTPUT_NAME treemesh-bench)
target_link_libraries(treemesh_bench PRIVATE treemesh::treemesh CGAL::CGAL treemesh_warnings)
install(TARGETS treemesh_bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
target_compile_definitions(treemesh_bench PRIVATE TREEMESH_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
