#pragma once
/// @file export.h
/// TREEMESH_API marks the public API of libtreemesh (docs/api.md, "Symbols"). The library is
/// compiled with hidden visibility (-fvisibility=hidden -fvisibility-inlines-hidden), so that
/// only what carries this mark is exported: the free functions and function templates declared
/// in the installed headers, the classes with members defined in the library, and the exception
/// classes of core/error.h (their typeinfo too, so that `catch` works across the library
/// boundary). Header-only code (inline functions, templates defined in headers, aggregates) is
/// compiled by each user and needs no mark.

#if defined(__GNUC__) || defined(__clang__)
#define TREEMESH_API __attribute__((visibility("default")))
#else
#define TREEMESH_API
#endif
