#include "output.h"

#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdio>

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

std::string format_number(double value)
{
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", value);
    return text;
}

std::string format_json(const nlohmann::json& json)
{
    return json.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + '\n';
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

namespace {

// The path with `.`, `..` and links resolved as far as it exists.
fs::path resolved(const fs::path& p)
{
    std::error_code ec;
    const fs::path absolute = fs::absolute(p, ec).lexically_normal();
    fs::path r = fs::weakly_canonical(absolute, ec);
    return ec ? absolute : r;
}

}  // namespace

Outputs::~Outputs()
{
    for (const auto& [temp, target] : staged_)
    {
        std::error_code ec;
        fs::remove(temp, ec);
    }
}

void Outputs::add(const fs::path& target, const char* option, bool mesh)
{
    const std::string where = std::string(option) + " " + quote(target.string());
    std::error_code ec;
    const fs::path full = resolved(target);
    if (full == resolved(input_) || (fs::exists(target, ec) && fs::equivalent(target, input_, ec)))
        throw InvalidInput(where + ": is the input file; lapdeform never overwrites its input");
    if (fs::is_directory(target, ec))
        throw InvalidInput(where + ": is a directory");
    const fs::path directory = full.parent_path();
    if (!fs::is_directory(directory, ec))
        throw InvalidInput(where + ": the directory " + printable(directory.string()) + " does not exist");
    if (mesh && !has_mesh_extension(target))
        throw InvalidInput(where + ": unknown mesh extension (expected .obj, .off, .ply or .stl)");
    if (std::find(targets_.begin(), targets_.end(), full) != targets_.end())
        throw InvalidInput(where + ": is also another output of this command");
    targets_.push_back(full);
}

fs::path Outputs::stage(const fs::path& target)
{
    // Hidden, beside the target (so the rename stays on one file system), with the target's
    // extension last (so the mesh writer still knows the format).
    fs::path temp = target;
    temp.replace_filename("." + target.filename().string() + ".lapdeform-" +
                          std::to_string(::getpid()) + target.extension().string());
    staged_.emplace_back(temp, target);
    return temp;
}

void Outputs::write(const fs::path& target, const std::function<void(const fs::path&)>& writer)
{
    const fs::path temp = stage(target);
    // The user named the target; the temporary file is an implementation detail, whatever the
    // writer refuses (a write that fails, or a value it cannot write).
    const auto named = [&](const Error& e) {
        std::string message = e.what();
        for (const auto& [hidden, shown] : {std::pair{temp.string(), target.string()},
                                            std::pair{temp.filename().string(), target.filename().string()}})
            for (auto at = message.find(hidden); at != std::string::npos; at = message.find(hidden, at))
            {
                message.replace(at, hidden.size(), shown);
                at += shown.size();
            }
        return message;
    };
    try
    {
        writer(temp);
    }
    catch (const IoError& e)
    {
        throw IoError(named(e));
    }
    catch (const InvalidInput& e)
    {
        throw InvalidInput(named(e));
    }
}

void Outputs::write_stream(const fs::path& target, const std::function<void(std::ostream&)>& writer)
{
    write(target, [&](const fs::path& to) { write_atomically(to, writer); });
}

void Outputs::write_json(const fs::path& target, const nlohmann::json& json)
{
    write_stream(target, [&](std::ostream& out) { out << format_json(json); });
}

void Outputs::commit()
{
    for (auto it = staged_.begin(); it != staged_.end();)
    {
        std::error_code ec;
        fs::rename(it->first, it->second, ec);
        if (ec)
            throw IoError(printable(it->second.string()) + ": cannot write: " + ec.message());
        it = staged_.erase(it);
    }
}

}  // namespace lapdeform::cli
