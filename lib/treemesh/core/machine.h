#pragma once
/// @file machine.h
/// Facts about the machine the library runs on (for default resource limits).

#include <cstddef>

namespace treemesh {

/// Physical memory in bytes (sysconf), or 0 when the system does not say.
std::size_t physical_memory_bytes();

}  // namespace treemesh
