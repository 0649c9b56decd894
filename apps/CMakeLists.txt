# One file per subcommand (cmd_*.cpp) plus shared CLI support.
file(GLOB TREEMESH_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/treemesh/*.cpp)
add_executable(treemesh_cli ${TREEMESH_CLI_SOURCES})
set_target_properties(treemesh_cli PROPERTIES OUTPUT_NAME treemesh)
target_link_libraries(treemesh_cli PRIVATE treemesh::treemesh CLI11::CLI11 treemesh_warnings)
install(TARGETS treemesh_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# treemesh-mpi (TREEMESH_MPI): the distributed 3D mesher, started with mpirun.
if(TREEMESH_MPI)
  file(GLOB TREEMESH_MPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/treemesh-mpi/*.cpp)
  # cli_support: the serial CLI's exit codes, error mapping and option checks, shared.
  add_executable(treemesh_mpi ${TREEMESH_MPI_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/treemesh/cli_support.cpp)
  set_target_properties(treemesh_mpi PROPERTIES OUTPUT_NAME treemesh-mpi)
  target_link_libraries(treemesh_mpi PRIVATE treemesh_distributed CLI11::CLI11 treemesh_warnings)
  install(TARGETS treemesh_mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
