#pragma once
// What the driver's commands share: output paths, safe writes, timing and formatting.

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace lapdeform::cli {

using Clock = std::chrono::steady_clock;

/// Milliseconds from `start` to now.
double milliseconds_since(Clock::time_point start);

/// "12.34 ms" or "1.234 s".
std::string format_ms(double ms);

/// The median of `values` (the mean of the middle two for an even count); 0 when empty.
double median(std::vector<double> values);

/// `output` itself for one frame; for N > 1, "name_0007.ext" with as many digits as N − 1 needs
/// (at least three).
std::vector<std::filesystem::path> frame_paths(const std::filesystem::path& output, int frames);

/// Throws InvalidInput naming `option` when `output` is the input file (also through links),
/// or is a directory.
void check_output_path(const std::filesystem::path& output, const std::filesystem::path& input,
                       const char* option);

/// Writes `text` to `path` through a temporary file and a rename.
void write_text(const std::filesystem::path& path, const std::string& text);

}  // namespace lapdeform::cli
