#pragma once
// A real root of a cubic near a start, for the volume constraint's per-part multipliers.

#include <Eigen/Core>

namespace lapdeform::detail {

/// A real root of c₀ + c₁μ + c₂μ² + c₃μ³ near `start`: where Newton's method from `start`
/// converges, its root; where it does not (it can cycle, as on μ³ − 2μ + 2 from 0), a root
/// bisected in the first interval with a sign change among [start − h, start] and
/// [start, start + h], h doubling from 2⁻²⁰·max(1, |start|). Exact to a few ulps of the root or
/// of the cubic's terms.
/// \return NaN where the search finds no sign change (a quadratic or constant without a real
///         root) or a coefficient or `start` is not finite
double cubic_root(const Eigen::Vector4d& c, double start);

}  // namespace lapdeform::detail
