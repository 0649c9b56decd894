# The treemesh library: one module per pipeline step (docs/architecture.md).
# Every lib/treemesh/<module>/*.cpp belongs to the library (one module per pipeline step).
# Not distributed/: the MPI mesher is its own library (below, TREEMESH_MPI), so that the serial
# library and CLI never link MPI.
file(GLOB TREEMESH_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/treemesh/*/*.cpp)
list(FILTER TREEMESH_LIB_SOURCES EXCLUDE REGEX "/treemesh/distributed/")
add_library(treemesh SHARED ${TREEMESH_LIB_SOURCES})
add_library(treemesh::treemesh ALIAS treemesh)
target_compile_features(treemesh PUBLIC cxx_std_20)
set_target_properties(treemesh PROPERTIES CXX_EXTENSIONS OFF VERSION ${PROJECT_VERSION}
                      SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(treemesh PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(treemesh PRIVATE ${VTK_LIBRARIES} CGAL::CGAL Eigen3::Eigen TBB::tbb $<BUILD_INTERFACE:treemesh_tetgen>
                      $<BUILD_INTERFACE:treemesh_warnings>)

# Exported symbols: the public API only. Compiled with hidden visibility, so that a symbol is
# exported only if its declaration carries TREEMESH_API (core/export.h: the functions and
# classes of the installed headers, docs/api.md "Symbols"); inline functions stay hidden too.
set_target_properties(treemesh PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# The version script (treemesh.map) then keeps local what the mark cannot: the standard
# library's templates are declared with default visibility (namespace std), so their
# instantiations over default-visible types (std::vector<double>, std::string algorithms, ...)
# compiled into the library would otherwise be exported as weak symbols.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT APPLE)
  target_link_options(treemesh PRIVATE "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/treemesh.map")
  set_property(TARGET treemesh APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/treemesh.map)
endif()

install(TARGETS treemesh EXPORT treemeshTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The public headers only (docs/api.md): not io/detail/ and the io and lattice helpers that only
# the library's sources include. tree/object_tree_nodes.h is installed: it is the base of the
# public templates ObjectOrthtree and LooseOrthtree (namespace tree::detail, not API).
install(DIRECTORY treemesh DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h"
        PATTERN detail EXCLUDE PATTERN distributed EXCLUDE
        PATTERN text_tokens.h EXCLUDE PATTERN ply_header.h EXCLUDE PATTERN ply_scalar.h EXCLUDE
        PATTERN flat_index.h EXCLUDE PATTERN parallel.h EXCLUDE)

# The distributed 3D mesher (docs/distributed.md): p4est 2.2 + MPI (Debian libp4est-dev, which
# ships no pkg-config or CMake file: its headers and libp4est/libsc are found directly). A static
# library of its own on top of the serial one; built only with TREEMESH_MPI.
if(TREEMESH_MPI)
  file(GLOB TREEMESH_DIST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/treemesh/distributed/*.cpp)
  add_library(treemesh_distributed STATIC ${TREEMESH_DIST_SOURCES})
  target_compile_features(treemesh_distributed PUBLIC cxx_std_20)
  set_target_properties(treemesh_distributed PROPERTIES CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON)
  target_include_directories(treemesh_distributed PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(treemesh_distributed SYSTEM PUBLIC ${P4EST_INCLUDE_DIR})
  target_link_libraries(treemesh_distributed PUBLIC treemesh::treemesh MPI::MPI_CXX ${P4EST_LIBRARY}
                        ${SC_LIBRARY} PRIVATE treemesh_warnings)
endif()
