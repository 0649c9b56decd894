find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable; every tests/<module>/test_*.cpp is a suite.
file(GLOB TREEMESH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp)
list(FILTER TREEMESH_TEST_SOURCES EXCLUDE REGEX "/distributed/")  # the MPI tests, below
add_executable(treemesh_tests ${TREEMESH_TEST_SOURCES} support/paths.cpp)
target_link_libraries(treemesh_tests PRIVATE treemesh::treemesh TBB::tbb GTest::gtest GTest::gtest_main
                      treemesh_warnings)
target_include_directories(treemesh_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The absolute paths go to support/paths.cpp alone (support/paths.h): as definitions of every
# test source they would make each one a ccache miss in a clone at another path.
set_property(SOURCE support/paths.cpp PROPERTY COMPILE_DEFINITIONS
  TREEMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TREEMESH_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  TREEMESH_CLI="$<TARGET_FILE:treemesh_cli>")
add_dependencies(treemesh_tests treemesh_cli)
# Label `slow`: the tests that ran longer than 10 s each in the sanitizer build (scripts/test
# --sanitize, docs/reliability.md "Sanitizers"): these 36 gtest cases and three script tests
# below, 1827 of the 2397 s of test time there. CI's sanitizer stage runs `-LE slow`; the normal
# build and `scripts/test --sanitize` run everything. A test renamed without this list falls
# into the other discovery below, so it still runs everywhere.
set(TREEMESH_SLOW_TESTS
  MeshLimits.EstimateAfterBalanceIsCloseToTheMesh
  MeshLimits.TetLimitBetweenEstimateAndCountRefusesAfterStuffing
  MeshLimits.TetLimitBelowTheEstimateRefusesBeforeTheLattice
  MeshLimits.MemoryLimitBelowTheEstimateRefuses
  CliMesh.resource_limits_refuse_with_the_estimate_and_write_nothing
  CliMesh.point_set_3d_box_domain_and_points_as_vertices
  CliMesh.point_set_3d_inside_a_surface_and_bad_options
  CliMesh.exact_boundary_on_the_duct_names_its_groups_and_reports_the_contract
  CliThreads.ExactDuctIsTheSameForEveryThreadCount
  CliThreads.TorusVtuIsTheSameForEveryThreadCount
  CliThreads.TorusMshIsTheSameForEveryThreadCount
  Threads.SmoothedTorusIsTheSameForEveryThreadCount
  Threads.ExactBoundaryDuctIsTheSameForEveryThreadCount
  Threads.GradedTorusIsTheSameForEveryThreadCount
  Threads.QualityAndFidelityAreTheSameForEveryThreadCount
  TetSmoothing.tori_in_code_and_from_file
  TetSmoothing.pushed_interior_vertices_come_back
  TetSmoothing.graded_sphere
  TetSmoothing.random_blobs
  TetSmoothing.sphere_min_dihedral_rises
  Mesh3d.the_smoothing_option_raises_the_minimum_and_keeps_the_rest
  Mesh3d.one_region_per_solid_largest_first
  Mesh3d.a_plate_thinner_than_a_cell_is_repaired_to_a_manifold_boundary
  Mesh3d.a_nested_component_is_a_cavity
  Mesh3dPoints.the_box_is_meshed_exactly_and_graded_around_the_points
  PointVertices.separate_clusters_give_separate_cavities_and_boundary_points_are_skipped
  PointVertices.smoothing_moves_only_the_cavity_steiner_vertices
  ExactBoundary.a_faceted_cylinder_keeps_its_rim_loops
  ExactBoundary.is_deterministic
  ExactBoundary.the_bracket_keeps_every_corner_curve_and_face
  ExactBoundary.the_rotated_duct_keeps_its_corners_and_group_names
  FemDirichletGroups.the_rotated_duct_is_exact_only_with_the_exact_boundary
  FemCurvedBoundary.sphere_midpoints_on_the_surface_tets_valid_volume_closer
  TetFlips.on_a_roughened_stuffed_mesh_keep_everything_but_mend_tets
  SurfaceCorpus.every_surface_reads_and_is_closed
  BalanceTest/1.validator_agrees_with_brute_force_over_leaf_pairs  # the 3D one
  Bundled/Invariance.*  # stop 13: 8 s in the Release build
  Stuffing.random_spheres_and_tori_hold_every_guarantee)
list(JOIN TREEMESH_SLOW_TESTS ":" slow_filter)
gtest_discover_tests(treemesh_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${slow_filter}"
                     PROPERTIES LABELS slow)
gtest_discover_tests(treemesh_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-${slow_filter}")
# The long versions of property tests (TREEMESH_SLOW=1 makes them draw more cases; the suite
# runs each with a few).
add_test(NAME stuffing_random_shapes_200
         COMMAND treemesh_tests --gtest_filter=Stuffing.random_spheres_and_tori_hold_every_guarantee)
set_tests_properties(stuffing_random_shapes_200 PROPERTIES LABELS slow ENVIRONMENT TREEMESH_SLOW=1
                     TIMEOUT 900)

# A downstream project that uses find_package(treemesh) against an installed copy.
add_test(NAME consumer_find_package
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)

# The .vtu files read back by an independent reader (meshio; scripts/install-deps installs it).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  # No pipeline stage includes a later one (docs/architecture.md, "Module map").
  add_test(NAME module_layers
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/core/check_module_layers.py
                   ${PROJECT_SOURCE_DIR})
  add_test(NAME tree_vtu_read_by_meshio
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_tree_vtu.py
                   $<TARGET_FILE:treemesh_cli> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/vtu_check)
  # The exact boundary end to end: the rotated duct through meshio into scikit-fem, Laplace with
  # Dirichlet data on its named groups, the linear solution to 1e-9 (skipped without scikit-fem).
  add_test(NAME duct_fem_exact_boundary
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_duct_fem.py
                   $<TARGET_FILE:treemesh_cli> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/duct_fem)
  set_tests_properties(duct_fem_exact_boundary PROPERTIES SKIP_RETURN_CODE 77 LABELS slow)
  # Every .vtu kind (and the .pvd collections) opened by ParaView's own pvbatch; skipped unless
  # ParaView is installed (scripts/install-deps installs it without python3-paraview).
  add_test(NAME outputs_open_in_paraview
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_paraview.py
                   $<TARGET_FILE:treemesh_cli> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/paraview_check)
  set_tests_properties(outputs_open_in_paraview PROPERTIES SKIP_RETURN_CODE 77)
  # The Python package: pip install . into a fresh venv, then pytest python/tests (and the
  # examples); skipped without nanobind / scikit-build-core (scripts/install-deps installs them).
  add_test(NAME python_package COMMAND ${PROJECT_SOURCE_DIR}/scripts/python_test)
  set_tests_properties(python_package PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900
                       ENVIRONMENT "PYTHON=${Python3_EXECUTABLE};TREEMESH_CLI=$<TARGET_FILE:treemesh_cli>")
  # `treemesh mesh` in every format (and ../shared/tools/check_mesh.py on the .vtu, if present).
  add_test(NAME mesh_files_read_by_meshio
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_mesh_files.py
                   $<TARGET_FILE:treemesh_cli> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/mesh_files_check)
  # Outputs are never half-written: treemesh mesh killed (SIGKILL) at times spread over its
  # output stage leaves no file or the complete set (io/atomic_file.h).
  add_test(NAME killed_run_leaves_no_output
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_kill_output.py
                   $<TARGET_FILE:treemesh_cli> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/kill_output_check)
  # The binary 3D outputs (raw and zlib .vtu, binary and ASCII .msh) through meshio, our reader
  # and ../shared/tools/check_mesh.py (if present).
  add_test(NAME mesh3d_binary_files_read_by_meshio
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_mesh3d_files.py
                   $<TARGET_FILE:treemesh_cli> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/mesh3d_files_check)
  set_tests_properties(killed_run_leaves_no_output mesh3d_binary_files_read_by_meshio
                       PROPERTIES LABELS slow)
endif()

# Under TREEMESH_SANITIZE (scripts/test --sanitize) two tests build their own, uninstrumented copy
# and so check nothing the sanitizers could see; they run in the normal build:
# - consumer_find_package compiles a downstream project without -fsanitize against the installed
#   (instrumented) library: the ASan runtime would not come first in its library list;
# - python_package pip-builds its own module in a fresh venv and loads it into the (uninstrumented)
#   interpreter.
if(TREEMESH_SANITIZE)
  set_tests_properties(consumer_find_package PROPERTIES DISABLED TRUE)
  if(Python3_Interpreter_FOUND)
    set_tests_properties(python_package PROPERTIES DISABLED TRUE)
  endif()
endif()

# The distributed mesher's tests (TREEMESH_MPI; label mpi): one executable with an MPI main,
# run by mpirun on 1, 2 and 3 ranks (3 on 2 cores: --oversubscribe). Each case compares with
# the serial library linked into the same executable.
if(TREEMESH_MPI)
  file(GLOB TREEMESH_MPI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/distributed/*.cpp)
  add_executable(treemesh_mpi_tests ${TREEMESH_MPI_TEST_SOURCES} support/paths.cpp)
  target_link_libraries(treemesh_mpi_tests PRIVATE treemesh_distributed GTest::gtest
                        treemesh_warnings)
  target_include_directories(treemesh_mpi_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  foreach(np 1 2 3)
    add_test(NAME mpi_np${np}
             COMMAND ${MPIEXEC_EXECUTABLE} -n ${np} --oversubscribe $<TARGET_FILE:treemesh_mpi_tests>)
    # Open MPI refuses root without these (CI containers run as root).
    set_tests_properties(mpi_np${np} PROPERTIES LABELS mpi TIMEOUT 600 ENVIRONMENT
      "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endforeach()
  # treemesh-mpi end to end: pieces, .pvtu, ids, exit codes (meshio reads the pieces back).
  if(TARGET treemesh_mpi AND Python3_Interpreter_FOUND)
    add_test(NAME mpi_cli
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/distributed/check_mpi_cli.py
                     ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:treemesh_mpi> ${PROJECT_SOURCE_DIR}
                     ${CMAKE_CURRENT_BINARY_DIR}/mpi_cli)
    set_tests_properties(mpi_cli PROPERTIES LABELS mpi TIMEOUT 300 SKIP_RETURN_CODE 77)
  endif()
endif()
