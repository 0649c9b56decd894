find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable; every tests/<module>/test_*.cpp is a suite.
file(GLOB TREEMESH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp)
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
gtest_discover_tests(treemesh_tests DISCOVERY_TIMEOUT 60)

# A downstream project that uses find_package(treemesh) against an installed copy.
add_test(NAME consumer_find_package
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)

# The .vtu files read back by an independent reader (meshio; scripts/install-deps installs it).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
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
  set_tests_properties(duct_fem_exact_boundary PROPERTIES SKIP_RETURN_CODE 77)
  # Every .vtu kind (and the .pvd collections) opened by ParaView's own pvbatch; skipped unless
  # ParaView is already installed (installing it removes libvtk9-dev).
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
