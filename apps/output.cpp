#include "output.h"

#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>

#include <algorithm>
#include <cstdio>
#include <ostream>

namespace lapdeform::cli {

namespace fs = std::filesystem;

double milliseconds_since(Clock::time_point start)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::string format_ms(double ms)
{
    char text[32];
    if (ms < 1000.0)
        std::snprintf(text, sizeof text, "%.2f ms", ms);
    else
        std::snprintf(text, sizeof text, "%.3f s", ms / 1000.0);
    return text;
}

double median(std::vector<double> values)
{
    if (values.empty())
        return 0.0;
    const std::size_t mid = values.size() / 2;
    std::nth_element(values.begin(), values.begin() + mid, values.end());
    if (values.size() % 2 == 1)
        return values[mid];
    const double upper = values[mid];
    return 0.5 * (upper + *std::max_element(values.begin(), values.begin() + mid));
}

std::vector<fs::path> frame_paths(const fs::path& output, int frames)
{
    if (frames <= 1)
        return {output};
    int digits = 3;
    for (int n = frames - 1; n >= 1000; n /= 10)
        ++digits;
    std::vector<fs::path> paths;
    for (int k = 0; k < frames; ++k)
    {
        std::string number = std::to_string(k);
        number.insert(0, static_cast<std::size_t>(digits) - number.size(), '0');
        fs::path p = output;
        p.replace_filename(output.stem().string() + "_" + number + output.extension().string());
        paths.push_back(p);
    }
    return paths;
}

void check_output_path(const fs::path& output, const fs::path& input, const char* option)
{
    std::error_code ec;
    const bool same = fs::weakly_canonical(output, ec) == fs::weakly_canonical(input, ec) ||
                      (fs::exists(output, ec) && fs::equivalent(output, input, ec));
    if (same)
        throw InvalidInput(std::string(option) + " '" + output.string() +
                           "': is the input file; lapdeform never overwrites its input");
    if (fs::is_directory(output, ec))
        throw InvalidInput(std::string(option) + " '" + output.string() + "': is a directory");
}

void write_text(const fs::path& path, const std::string& text)
{
    write_atomically(path, [&](std::ostream& out) { out << text; });
}

}  // namespace lapdeform::cli
