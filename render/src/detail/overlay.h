#pragma once
// What render draws into the picture after OpenGL: panel titles and the colour bar.

#include "font.h"

#include <lapdeform/render.h>

#include <string>
#include <string_view>

namespace lapdeform::detail {

/// Fills the rectangle [x, x + w) × [y, y + h), clipped to the image.
void fill_rect(Image& image, int x, int y, int w, int h, const Rgb& color);

/// Draws a panel's title (UTF-8) with the top of its line at (x, y), at the largest size that
/// fits `room` pixels (down to a smallest size, then clipped).
void draw_title(Image& image, Font& font, int x, int y, int room, std::string_view text);

/// Three significant digits, as the colour bar labels its ends ("0", "0.5", "1.23e+03").
std::string format_value(double value);

/// Draws the colour bar of `legend` in the strip [x0, x0 + width) × [0, height): viridis from
/// `lo` at the bottom to `hi` at the top, the end values beside it and the label above it.
void draw_legend(Image& image, Font& font, int x0, int width, const Legend& legend);

}  // namespace lapdeform::detail
