add_executable(treemesh_cli treemesh/main.cpp treemesh/cmd_tree.cpp treemesh/cmd_mesh.cpp
  treemesh/cmd_quality.cpp treemesh/quality_summary.cpp
  treemesh/cmd_mesh3d.cpp treemesh/cmd_compare.cpp treemesh/mesh_options.cpp treemesh/cli_support.cpp)
set_target_properties(treemesh_cli PROPERTIES OUTPUT_NAME treemesh)
target_link_libraries(treemesh_cli PRIVATE treemesh::treemesh CLI11::CLI11 treemesh_warnings)
install(TARGETS treemesh_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
