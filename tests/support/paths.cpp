#include "support/paths.h"

namespace treemesh::testing {

const char* source_dir() { return TREEMESH_SOURCE_DIR; }
const char* shared_dir() { return TREEMESH_SHARED_DIR; }
const char* cli_path() { return TREEMESH_CLI; }

}  // namespace treemesh::testing
