#pragma once
/// @file ply_scalar.h
/// PLY scalar types, shared by the point and surface readers: names, sizes, and loading one
/// binary value of either endianness as a double (exact for every PLY type, on any host).

#include <bit>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace treemesh::io::detail {

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

/// The type of a PLY type name (both the classic and the sized spellings), or nothing.
inline std::optional<PlyType> ply_type(std::string_view s) {
  struct Name {
    const char* name;
    PlyType type;
  };
  static constexpr Name table[] = {
      {"char", PlyType::Int8},     {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
      {"uint8", PlyType::UInt8},   {"short", PlyType::Int16},     {"int16", PlyType::Int16},
      {"ushort", PlyType::UInt16}, {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
      {"int32", PlyType::Int32},   {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
      {"float", PlyType::Float32}, {"float32", PlyType::Float32}, {"double", PlyType::Float64},
      {"float64", PlyType::Float64}};
  for (const auto& n : table)
    if (s == n.name) return n.type;
  return std::nullopt;
}

/// The classic name of a type ("char" .. "double").
inline const char* ply_type_name(PlyType t) {
  switch (t) {
    case PlyType::Int8: return "char";
    case PlyType::UInt8: return "uchar";
    case PlyType::Int16: return "short";
    case PlyType::UInt16: return "ushort";
    case PlyType::Int32: return "int";
    case PlyType::UInt32: return "uint";
    case PlyType::Float32: return "float";
    case PlyType::Float64: return "double";
  }
  return "?";
}

/// Bytes of one value.
inline std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::Int8: case PlyType::UInt8: return 1;
    case PlyType::Int16: case PlyType::UInt16: return 2;
    case PlyType::Int32: case PlyType::UInt32: case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 0;
}

inline bool ply_integral(PlyType t) { return t != PlyType::Float32 && t != PlyType::Float64; }

/// One binary value at p as a double; `big_endian` is the file's byte order.
inline double ply_load(const unsigned char* p, PlyType t, bool big_endian) {
  const std::size_t n = ply_size(t);
  std::uint64_t u = 0;
  for (std::size_t i = 0; i < n; ++i) {  // most significant byte first
    const unsigned char byte = big_endian ? p[i] : p[n - 1 - i];
    u = (u << 8) | byte;
  }
  switch (t) {
    case PlyType::Int8: return static_cast<std::int8_t>(u);
    case PlyType::UInt8: return static_cast<std::uint8_t>(u);
    case PlyType::Int16: return static_cast<std::int16_t>(u);
    case PlyType::UInt16: return static_cast<std::uint16_t>(u);
    case PlyType::Int32: return static_cast<std::int32_t>(u);
    case PlyType::UInt32: return static_cast<std::uint32_t>(u);
    case PlyType::Float32: return std::bit_cast<float>(static_cast<std::uint32_t>(u));
    case PlyType::Float64: return std::bit_cast<double>(u);
  }
  return 0;
}

}  // namespace treemesh::io::detail
