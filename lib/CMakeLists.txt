# The treemesh library: one module per pipeline step (docs/architecture.md).
add_library(treemesh SHARED
  treemesh/tree/orthtree.cpp
  treemesh/tree/direction.cpp
  treemesh/tree/neighbour.cpp
  treemesh/tree/balance.cpp
  treemesh/tree/validate.cpp
  treemesh/tree/query.cpp
  treemesh/io/atomic_file.cpp
  treemesh/io/point_reader.cpp
  treemesh/io/text_tokens.cpp
  treemesh/io/vtu_tree_writer.cpp
  treemesh/io/poly_reader.cpp
  treemesh/io/surface_reader.cpp
  treemesh/io/mesh_writer.cpp
  treemesh/mesh/pslg_build.cpp
  treemesh/mesh/pslg_check.cpp
  treemesh/mesh/surface_check.cpp
  treemesh/mesh/input_domain.cpp
  treemesh/mesh/feature_refine.cpp
  treemesh/mesh/quad_templates.cpp
  treemesh/mesh/mesh2d.cpp
  treemesh/mesh/octilinear.cpp
  treemesh/mesh/quality.cpp
  treemesh/mesh/conformity.cpp
  treemesh/mesh/respects_input.cpp
  treemesh/mesh/input_angles.cpp
  treemesh/lattice/bcc_lattice.cpp
  treemesh/stuffing/stuffing.cpp
  treemesh/mesh/surface_index.cpp
  treemesh/mesh/mesh3d.cpp
  treemesh/peers/tetgen_peer.cpp
)
add_library(treemesh::treemesh ALIAS treemesh)
target_compile_features(treemesh PUBLIC cxx_std_20)
set_target_properties(treemesh PROPERTIES CXX_EXTENSIONS OFF VERSION ${PROJECT_VERSION}
                      SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(treemesh PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(treemesh PRIVATE ${VTK_LIBRARIES} CGAL::CGAL $<BUILD_INTERFACE:treemesh_tetgen>
                      $<BUILD_INTERFACE:treemesh_warnings>)

install(TARGETS treemesh EXPORT treemeshTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY treemesh DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
