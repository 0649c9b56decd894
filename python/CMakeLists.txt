# The Python extension treemesh._core (nanobind), installed with libtreemesh beside it in the
# wheel's treemesh/ package (component "python": pyproject.toml installs only that).
find_package(Python 3.9 COMPONENTS Interpreter Development.Module REQUIRED)
if(NOT nanobind_ROOT)
  execute_process(COMMAND ${Python_EXECUTABLE} -m nanobind --cmake_dir
                  OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
endif()
find_package(nanobind CONFIG REQUIRED)

nanobind_add_module(_core NB_STATIC
  src/module.cpp src/errors.cpp src/bind_mesh.cpp src/bind_tree.cpp)
target_link_libraries(_core PRIVATE treemesh::treemesh treemesh_warnings)
target_include_directories(_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# The library sits next to the module in the wheel; one file, no version symlinks (a wheel
# cannot hold symlinks).
set_target_properties(_core PROPERTIES INSTALL_RPATH "$ORIGIN")
set_property(TARGET treemesh PROPERTY VERSION)
set_property(TARGET treemesh PROPERTY SOVERSION)
install(TARGETS _core LIBRARY DESTINATION treemesh COMPONENT python)
install(TARGETS treemesh LIBRARY DESTINATION treemesh COMPONENT python)
