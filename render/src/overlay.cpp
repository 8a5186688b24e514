#include "detail/overlay.h"

#include <algorithm>
#include <array>
#include <cstdio>

namespace lapdeform::detail {

namespace {

const Rgb kInk{40, 40, 48};

// Text sizes in pixels per em: the largest that fits its room, down to the smallest (which is
// then clipped by the picture's edge).
constexpr int kTitlePixels = 16;
constexpr int kLegendPixels = 13;
constexpr int kSmallestPixels = 9;

int fitting_size(Font& font, std::string_view text, int room, int largest)
{
    int pixels = largest;
    while (pixels > kSmallestPixels && font.width(text, pixels) > room)
        --pixels;
    return pixels;
}

}  // namespace

void fill_rect(Image& image, int x, int y, int w, int h, const Rgb& color)
{
    const int x0 = std::max(x, 0), x1 = std::min(x + w, image.width);
    const int y0 = std::max(y, 0), y1 = std::min(y + h, image.height);
    for (int row = y0; row < y1; ++row)
        for (int col = x0; col < x1; ++col)
        {
            std::uint8_t* p = &image.rgba[(static_cast<std::size_t>(row) * image.width + col) * 4];
            p[0] = color[0];
            p[1] = color[1];
            p[2] = color[2];
            p[3] = 255;
        }
}

void draw_title(Image& image, Font& font, int x, int y, int room, std::string_view text)
{
    font.draw(image, x, y, fitting_size(font, text, room, kTitlePixels), text, kInk);
}

std::string format_value(double value)
{
    std::array<char, 32> text{};
    std::snprintf(text.data(), text.size(), "%.3g", value);
    return text.data();
}

void draw_legend(Image& image, Font& font, int x0, int width, const Legend& legend)
{
    const int top = image.height / 5, bottom = image.height - image.height / 5;
    const int bar_x = x0 + 8, bar_w = std::max(8, width / 6);
    // The frame, then viridis from hi at the top row to lo at the bottom row.
    fill_rect(image, bar_x - 1, top - 1, bar_w + 2, bottom - top + 2, kInk);
    for (int y = top; y < bottom; ++y)
    {
        const double t = bottom - top > 1 ? static_cast<double>(bottom - 1 - y) / (bottom - top - 1) : 0.0;
        fill_rect(image, bar_x, y, bar_w, 1, viridis(t));
    }
    // The end values beside the bar, level with its ends; the label above it.
    const int label_x = bar_x + bar_w + 4, room = x0 + width - label_x;
    const std::string hi = format_value(legend.hi), lo = format_value(legend.lo);
    const int hi_pixels = fitting_size(font, hi, room, kLegendPixels);
    const int lo_pixels = fitting_size(font, lo, room, kLegendPixels);
    font.draw(image, label_x, top, hi_pixels, hi, kInk);
    font.draw(image, label_x, bottom - font.line_height(lo_pixels), lo_pixels, lo, kInk);
    const int label_pixels = fitting_size(font, legend.label, width - 8, kLegendPixels);
    font.draw(image, x0 + 4, top - 6 - font.line_height(label_pixels), label_pixels, legend.label, kInk);
}

}  // namespace lapdeform::detail
