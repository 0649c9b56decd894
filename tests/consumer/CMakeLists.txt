# A tiny downstream project: proves that an installed treemesh works with find_package.
cmake_minimum_required(VERSION 3.25)
project(treemesh_consumer LANGUAGES CXX)
find_package(treemesh 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE treemesh::treemesh)
