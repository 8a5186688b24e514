#include <lapdeform/outputs.h>

#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>

#include <unistd.h>

#include <algorithm>

namespace lapdeform {

namespace fs = std::filesystem;

fs::path resolved_path(const fs::path& p)
{
    std::error_code ec;
    const fs::path absolute = fs::absolute(p, ec).lexically_normal();
    fs::path r = fs::weakly_canonical(absolute, ec);
    return ec ? absolute : r;
}

Outputs::~Outputs()
{
    for (const auto& [temp, target] : staged_)
    {
        std::error_code ec;
        fs::remove(temp, ec);
    }
}

std::optional<std::string> output_refusal(const fs::path& target, const fs::path& input, bool mesh,
                                          const std::string& what)
{
    const std::string where = what + " " + quote(target.string());
    std::error_code ec;
    const fs::path full = resolved_path(target);
    if (full == resolved_path(input) || (fs::exists(target, ec) && fs::equivalent(target, input, ec)))
        return where + ": is the input file; lapdeform never overwrites its input";
    if (fs::is_directory(target, ec))
        return where + ": is a directory";
    const fs::path directory = full.parent_path();
    if (!fs::is_directory(directory, ec))
        return where + ": the directory " + printable(directory.string()) + " does not exist";
    if (mesh && !has_mesh_extension(target))
        return where + ": unknown mesh extension (expected .obj, .off, .ply or .stl)";
    return std::nullopt;
}

void Outputs::add(const fs::path& target, const char* option, bool mesh)
{
    if (const std::optional<std::string> refused = output_refusal(target, input_, mesh, option))
        throw InvalidInput(*refused);
    const fs::path full = resolved_path(target);
    if (std::find(targets_.begin(), targets_.end(), full) != targets_.end())
        throw InvalidInput(std::string(option) + " " + quote(target.string()) + ": is also another output of this command");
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
    // writer refuses (a write that fails, or a value it cannot write), as it is or as a message
    // escapes it.
    const auto named = [&](const Error& e) {
        std::string message = e.what();
        const std::string path = temp.string(), name = temp.filename().string();
        for (const auto& [hidden, shown] :
             {std::pair{path, target.string()}, std::pair{printable(path), printable(target.string())},
              std::pair{name, target.filename().string()}, std::pair{printable(name), printable(target.filename().string())}})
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

}  // namespace lapdeform
