#pragma once
// A built-in 5 x 7 pixel font for the plot labels (printable ASCII 32-126).

namespace ballast::io::report {

/// Glyph cell of the font, pixels (5 x 7 glyph plus one column and one row of spacing).
inline constexpr int glyph_width = 5;
inline constexpr int glyph_height = 7;
inline constexpr int glyph_advance = 6;

/// True where glyph `c` has ink at column `x` (0..4), row `y` (0..6, from the top). Characters
/// outside 32-126 draw as '?'.
bool glyph_pixel(char c, int x, int y);

}  // namespace ballast::io::report
