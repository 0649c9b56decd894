# examples/cpp: short programs on the public API (docs/api.md), each run as a test: the program
# checks its own claims (validators, area, angles, read-back, convergence rate) and exits 0 only
# when they hold.
foreach(ex balance_quadtree mesh_pslg mesh_surface poisson)
  add_executable(example_${ex} ${ex}.cpp)
  target_link_libraries(example_${ex} PRIVATE treemesh::treemesh treemesh_warnings)
endforeach()
set(out ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME example_balance_quadtree COMMAND example_balance_quadtree ${out}/quadtree.vtu)
add_test(NAME example_mesh_pslg COMMAND example_mesh_pslg ${out}/plate.vtu)
add_test(NAME example_mesh_surface
         COMMAND example_mesh_surface ${PROJECT_SOURCE_DIR}/meshes/duct.obj ${out}/duct.msh)
add_test(NAME example_poisson COMMAND example_poisson)
