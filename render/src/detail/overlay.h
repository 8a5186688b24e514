#pragma once
// What render draws into the picture after OpenGL: panel titles and the colour bar, with a
// built-in 5 × 7 bitmap font, so pictures need no font files.

#include <lapdeform/render.h>

#include <string>
#include <string_view>

namespace lapdeform::detail {

/// Fills the rectangle [x, x + w) × [y, y + h), clipped to the image.
void fill_rect(Image& image, int x, int y, int w, int h, const Rgb& color);

/// \return the width in pixels of `text` drawn at `scale` (6 × scale per character).
int text_width(std::string_view text, int scale);

/// Draws `text` with its top left at (x, y), each font pixel a `scale` × `scale` square.
/// Letters are drawn upper case; digits and `.,:+-_/()=|%` have glyphs; any other character
/// leaves a blank.
void draw_text(Image& image, int x, int y, int scale, std::string_view text, const Rgb& color);

/// Three significant digits, as the colour bar labels its ends ("0", "0.5", "1.23e+03").
std::string format_value(double value);

/// Draws the colour bar of `legend` in the strip [x0, x0 + width) × [0, height): viridis from
/// `lo` at the bottom to `hi` at the top, the end values beside it and the label above it.
void draw_legend(Image& image, int x0, int width, const Legend& legend);

}  // namespace lapdeform::detail
