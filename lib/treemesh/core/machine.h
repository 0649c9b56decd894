#pragma once
/// @file machine.h
/// Facts about the machine the library runs on (for default resource limits).

#include <cstddef>

#include "treemesh/core/export.h"

namespace treemesh {

/// Physical memory in bytes (sysconf), or 0 when the system does not say.
TREEMESH_API std::size_t physical_memory_bytes();

}  // namespace treemesh
