# A tiny downstream project: proves that an installed treemesh works with find_package, and that
# each installed header compiles alone.
cmake_minimum_required(VERSION 3.25)
project(treemesh_consumer LANGUAGES CXX)
find_package(treemesh 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE treemesh::treemesh)
# Every installed header on its own (run_consumer.cmake writes one source per header).
if(HEADER_LIST)
  include(${HEADER_LIST})
  add_library(installed_headers OBJECT ${TREEMESH_HEADER_SOURCES})
  target_link_libraries(installed_headers PRIVATE treemesh::treemesh)
endif()
