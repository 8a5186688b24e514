#pragma once
/// \file
/// Wall-clock timing as the library's measurements and the front ends report it: compare's
/// rows, the batch runner's timings, the driver's phase lines.

#include <chrono>
#include <string>
#include <vector>

namespace lapdeform {

/// The clock of every timing lapdeform reports: monotonic, not the time of day.
using Clock = std::chrono::steady_clock;

/// Milliseconds from `start` to now.
double milliseconds_since(Clock::time_point start);

/// The median of `values`: the middle one for an odd count, the mean of the middle two for an
/// even count, 0 for none.
double median(std::vector<double> values);

/// `ms` as a reader takes it in: "12.34 ms" below a second, "1.234 s" from one.
std::string format_ms(double ms);

}  // namespace lapdeform
