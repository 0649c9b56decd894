#pragma once
// Where the tests find the checkout, ../shared and the CLI. The absolute paths are compiled into
// tests/support/paths.cpp alone (tests/CMakeLists.txt): as compile definitions of every test
// source they made each of them a ccache miss in a clone at another path.

namespace treemesh::testing {

const char* source_dir();  ///< the checkout (PROJECT_SOURCE_DIR)
const char* shared_dir();  ///< PROJECT_SOURCE_DIR/../shared (the corpus; may be absent)
const char* cli_path();    ///< the treemesh CLI built with the tests

}  // namespace treemesh::testing
