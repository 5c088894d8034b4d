#pragma once
// Primvar descriptors: where the values a refinement evaluates live in a
// buffer of doubles, and which rules they follow (OpenSubdiv's
// Osd::BufferDescriptor plus the interpolation kind).
//
// A primvar is `length` doubles per vertex; vertex i's values start at
// buffer[offset + i * stride]. Several primvars may share one interleaved
// buffer: an (x, y, L, a, b, height) vertex is one buffer of stride 6 with
// the descriptors {0, 2, 6, Position}, {2, 3, 6, Colour}, {5, 1, 6, Attribute}.
// The Catmull-Clark steps treat every primvar alike; the special first steps
// (ternary, binary) have separate position and colour rules, and
// multi-resolution edits (subdivide/edit_layer.h) move positions and recolour
// colours.
#include <cstdint>
#include <string>

namespace surf2d {

/// What a primvar is, which decides the rules of the special first steps.
enum class Channel : std::uint8_t {
  Position,   ///< xy (length 2): the geometric rules; edits move it
  Colour,     ///< working-space colour (length 3): the colour rules; edits recolour it
  Attribute,  ///< any other value (height, depth, user data): the colour rules, never edited
};

/// True when the special steps apply their colour rules to `channel`.
inline bool uses_colour_rules(Channel channel) { return channel != Channel::Position; }

struct PrimvarDesc {
  int offset = 0;  ///< doubles before vertex 0's first value
  int length = 0;  ///< values per vertex (>= 1)
  int stride = 0;  ///< doubles from one vertex to the next (>= length)
  Channel channel = Channel::Attribute;

  friend bool operator==(const PrimvarDesc&, const PrimvarDesc&) = default;
};

/// A packed buffer of one primvar: {0, length, length, channel}.
inline PrimvarDesc packed(Channel channel, int length) { return {0, length, length, channel}; }

/// Throws ArgumentError, naming `where`, unless offset >= 0, length >= 1 and
/// stride >= length.
void check_primvar(const PrimvarDesc& desc, const char* where);

}  // namespace surf2d
