#include <lapdeform/colormap.h>

#include <algorithm>
#include <cmath>

namespace lapdeform {

namespace {

// viridis at t = k / 10, k = 0 … 10 (matplotlib's _viridis_data, rounded to bytes).
constexpr std::array<std::array<double, 3>, 11> kViridis{{{68, 1, 84},
                                                          {72, 36, 117},
                                                          {65, 68, 135},
                                                          {53, 95, 141},
                                                          {42, 120, 142},
                                                          {33, 145, 140},
                                                          {34, 168, 132},
                                                          {68, 191, 112},
                                                          {122, 209, 81},
                                                          {189, 223, 38},
                                                          {253, 231, 37}}};

}  // namespace

Rgb viridis(double t)
{
    t = std::isnan(t) ? 0.0 : std::clamp(t, 0.0, 1.0);
    const double x = t * 10.0;
    const int k = std::min(static_cast<int>(x), 9);
    const double u = x - k;
    Rgb rgb;
    for (int c = 0; c < 3; ++c)
        rgb[c] = static_cast<std::uint8_t>(
            std::lround((1.0 - u) * kViridis[k][c] + u * kViridis[k + 1][c]));
    return rgb;
}

std::vector<Rgb> viridis(const std::vector<double>& values, double lo, double hi)
{
    std::vector<Rgb> colors(values.size());
    for (std::size_t i = 0; i < values.size(); ++i)
        colors[i] = viridis(hi > lo ? (values[i] - lo) / (hi - lo) : 0.0);
    return colors;
}

}  // namespace lapdeform
