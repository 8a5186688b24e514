#include "cubic.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lapdeform::detail {

namespace {

// Newton's method: at most this many steps, done once a step is below this many ulps of the
// root or the cubic's value below this many ulps of its terms' sizes.
constexpr int kNewtonSteps = 100;
constexpr double kNewtonUlps = 8.0;
// The bracket's first half-width, relative to max(1, |start|).
constexpr double kFirstReach = 0x1p-20;

double value(const Eigen::Vector4d& c, double mu)
{
    return ((c[3] * mu + c[2]) * mu + c[1]) * mu + c[0];
}

}  // namespace

double cubic_root(const Eigen::Vector4d& c, double start)
{
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    if (!c.allFinite() || !std::isfinite(start))
        return nan;
    const double tolerance = kNewtonUlps * std::numeric_limits<double>::epsilon();
    double mu = start;
    for (int step = 0; step < kNewtonSteps && std::isfinite(mu); ++step)
    {
        const double f = value(c, mu);
        const double size = std::abs(c[0]) + std::abs(c[1] * mu) + std::abs(c[2] * mu * mu) +
                            std::abs(c[3] * mu * mu * mu);
        if (std::abs(f) <= tolerance * size)
            return mu;  // round-off level: no step can do better
        const double slope = (3.0 * c[3] * mu + 2.0 * c[2]) * mu + c[1];
        if (slope == 0.0 || !std::isfinite(slope))
            break;
        const double delta = f / slope;
        mu -= delta;
        if (std::abs(delta) <= tolerance * std::abs(mu))
            return mu;
    }
    // Newton did not converge: bracket a sign change outwards from the start, then bisect it.
    const double f_start = value(c, start);
    if (f_start == 0.0)
        return start;
    double low = start, high = nan;
    for (double reach = kFirstReach * std::max(1.0, std::abs(start)); std::isfinite(reach);
         reach *= 2.0)
    {
        for (const double candidate : {start - reach, start + reach})
            if (std::isfinite(candidate) &&
                std::signbit(value(c, candidate)) != std::signbit(f_start))
            {
                high = candidate;
                break;
            }
        if (!std::isnan(high))
            break;
    }
    if (std::isnan(high))
        return nan;
    // f(low) has f_start's sign, f(high) the other; the midpoint replaces the end of its sign
    // until the two ends are adjacent doubles.
    while (true)
    {
        const double middle = low + 0.5 * (high - low);  // no overflow near the largest doubles
        if (middle == low || middle == high)
            return middle;
        const double f = value(c, middle);
        if (f == 0.0)
            return middle;
        (std::signbit(f) == std::signbit(f_start) ? low : high) = middle;
    }
}

}  // namespace lapdeform::detail
