#pragma once
/// \file colormap.h
/// A perceptual colour map for per-vertex scalars (strength fields, distortions).

#include <array>
#include <cstdint>
#include <vector>

namespace lapdeform {

using Rgb = std::array<std::uint8_t, 3>;

/// Matplotlib's viridis (van der Walt & Smith, 2015): perceptually uniform, monotone in
/// lightness, readable in grey scale and by colour-blind viewers; dark purple at 0, yellow at 1.
/// Interpolated linearly between its colours at t = 0, 0.1, …, 1.
/// \param t clamped to [0, 1]; NaN maps to 0
Rgb viridis(double t);

/// viridis((v − lo) / (hi − lo)) for every value; all at 0 when hi ≤ lo.
std::vector<Rgb> viridis(const std::vector<double>& values, double lo, double hi);

}  // namespace lapdeform
