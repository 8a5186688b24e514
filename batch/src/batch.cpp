#include <lapdeform/batch.h>

#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/outputs.h>
#include <lapdeform/timing.h>
#include <lapdeform/transform.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <new>
#include <optional>
#include <set>

namespace lapdeform::batch {

namespace fs = std::filesystem;

namespace {

fs::path against(const fs::path& folder, const std::string& path)
{
    const fs::path p = fs::u8path(path);
    return (p.is_absolute() || folder.empty() ? p : folder / p).lexically_normal();
}

// A value of `options` as the driver would spell it on its command line.
std::string spelled(const std::string& key, const nlohmann::json& value)
{
    if (value.is_string())
        return value.get<std::string>();
    if (value.is_boolean())
        return value.get<bool>() ? "true" : "false";
    if (value.is_number_integer())
        return value.dump();
    if (value.is_number_float())
        return options::format_exact(value.get<double>());
    throw InvalidInput(key + ": expected a string, a number or a boolean, not " + value.dump());
}

// The message of a JSON parse error without the library's "[json.exception.…] " prefix.
std::string json_reason(const nlohmann::json::exception& e)
{
    const std::string what = e.what();
    const auto end = what.find("] ");
    return end == std::string::npos ? what : what.substr(end + 2);
}

std::vector<std::string> every_key()
{
    std::vector<std::string> keys;
    for (const options::EditWordSpec& s : options::edit_table())
        keys.emplace_back(s.key);
    for (const options::OptionSpec& s : options::option_table())
        keys.emplace_back(s.key);
    return keys;
}

void read_options(const nlohmann::json& object, EditRequest& r)
{
    if (!object.is_object())
        throw InvalidInput("options: expected an object of the driver's options, not " + object.dump());
    for (const auto& [key, value] : object.items())
    {
        const options::EditWordSpec* word = options::find_edit_key(key);
        if (word != nullptr)
        {
            std::vector<std::string>& texts = r.words[key];
            if (word->repeatable && value.is_array())
                for (const nlohmann::json& each : value)
                    texts.push_back(spelled(key, each));
            else
                texts.push_back(spelled(key, value));
        }
        else if (options::find_key(key) != nullptr)
            r.given[key] = spelled(key, value);
        else
            throw InvalidInput("options: unknown option " + quote(key) + options::did_you_mean(key, every_key()));
    }
    r.edit = options::edit_words_from(r.words, "deform", options::Naming::Key);
    r.options = options::options_from(r.given, "deform", options::Naming::Key);
}

// The files an edit's selections name (`ids:FILE`, the `sel` file) resolve against the manifest's
// folder, as its input and output do.
void root_selection_files(const fs::path& folder, options::EditWords& edit)
{
    for (std::vector<std::string>* selections : {&edit.handle, &edit.fixed, &edit.roi})
        for (std::string& s : *selections)
            if (s.rfind("ids:", 0) == 0)
                s = "ids:" + against(folder, s.substr(4)).string();
    if (!edit.sel.empty())
        edit.sel = against(folder, edit.sel).string();
}

std::string sorted_join(std::vector<std::string> texts)
{
    std::sort(texts.begin(), texts.end());
    texts.erase(std::unique(texts.begin(), texts.end()), texts.end());
    std::string joined;
    for (const std::string& t : texts)
        joined += t + '\x1e';
    return joined;
}

// Equal for two requests when one factorisation serves both: the same file read alike, the same
// selections, the same options (as the flags that reproduce them).
std::string group_key(const EditRequest& r)
{
    const char separator = '\x1f';
    return resolved_path(r.input).string() + separator + options::find_edit_key("non_manifold")->print(r.edit) +
           separator + sorted_join(r.edit.handle) + separator + sorted_join(r.edit.fixed) + separator +
           sorted_join(r.edit.roi) + separator + (r.edit.sel.empty() ? "" : resolved_path(r.edit.sel).string()) +
           separator + options::option_flags(r.options);
}

// Every output there and written after the input was (last) changed.
bool up_to_date(const std::vector<fs::path>& outputs, const fs::path& input)
{
    std::error_code ec;
    const auto input_time = fs::last_write_time(input, ec);
    if (ec)
        return false;
    for (const fs::path& p : outputs)
    {
        const auto time = fs::last_write_time(p, ec);
        if (ec || !(time > input_time))
            return false;
    }
    return true;
}

// One line for whatever an edit's run threw.
std::string reason(const std::exception_ptr& thrown)
{
    try
    {
        std::rethrow_exception(thrown);
    }
    catch (const TooLargeError& e)
    {
        return options::too_large_message(e, options::Naming::Key);  // the manifest's keys
    }
    catch (const Error& e)
    {
        return e.what();
    }
    catch (const std::bad_alloc&)
    {
        return "out of memory (a large factorisation shrinks with constraints=hard or a roi)";
    }
    catch (const std::exception& e)
    {
        return std::string("internal error: ") + e.what();
    }
}

EditResult result_of(const EditRequest& r)
{
    EditResult result;
    result.index = r.index;
    result.line = r.line;
    result.input = r.input;
    result.output = r.output;
    if (!r.output.empty())
        result.frames = options::frame_paths(r.output, r.edit.frames);
    return result;
}

}  // namespace

EditRequest parse_edit(std::string_view text, std::size_t line, const fs::path& folder)
{
    EditRequest r;
    r.line = line;
    r.text = std::string(text);
    try
    {
        nlohmann::json j;
        try
        {
            j = nlohmann::json::parse(text);
        }
        catch (const nlohmann::json::exception& e)
        {
            throw InvalidInput("not JSON: " + json_reason(e));
        }
        if (!j.is_object())
            throw InvalidInput("expected an object {\"input\": …, \"output\": …, \"options\": {…}}");
        for (const auto& [key, value] : j.items())
            if (key != "input" && key != "output" && key != "options")
                throw InvalidInput("unknown key " + quote(key) + " (an edit has input, output and options)" +
                                   options::did_you_mean(key, {"input", "output", "options"}));
        for (const char* key : {"input", "output"})
            if (!j.contains(key) || !j[key].is_string() || j[key].get<std::string>().empty())
                throw InvalidInput(std::string(key) + ": expected the path of a mesh file");
        r.input = against(folder, j["input"].get<std::string>());
        r.output = against(folder, j["output"].get<std::string>());
        read_options(j.contains("options") ? j["options"] : nlohmann::json::object(), r);
        root_selection_files(folder, r.edit);
        r.group_key = group_key(r);
    }
    catch (const InvalidInput& e)
    {
        r.error = e.what();
    }
    return r;
}

Manifest parse_manifest(std::istream& in, const fs::path& folder)
{
    Manifest m;
    m.folder = folder;
    std::string text;
    for (std::size_t line = 1; std::getline(in, text); ++line)
    {
        if (line == 1 && text.rfind("\xEF\xBB\xBF", 0) == 0)
            text.erase(0, 3);
        if (!text.empty() && text.back() == '\r')
            text.pop_back();
        if (text.find_first_not_of(" \t") == std::string::npos)
            continue;
        EditRequest r = parse_edit(text, line, folder);
        r.index = m.edits.size();
        m.edits.push_back(std::move(r));
    }
    // An output written twice, or over an input another edit reads, would depend on the order
    // the groups run in.
    std::map<fs::path, std::size_t> written;
    std::set<fs::path> inputs;
    for (const EditRequest& r : m.edits)
        if (r.error.empty())
            inputs.insert(resolved_path(r.input));
    for (EditRequest& r : m.edits)
    {
        if (!r.error.empty())
            continue;
        for (const fs::path& p : options::frame_paths(r.output, r.edit.frames))
        {
            const fs::path full = resolved_path(p);
            if (const auto earlier = written.find(full); earlier != written.end())
            {
                r.error = "output " + quote(p.string()) + ": is also the output of line " + std::to_string(earlier->second);
                break;
            }
            if (inputs.count(full) != 0)
            {
                r.error = "output " + quote(p.string()) + ": is the input of an edit; lapdeform never overwrites an input";
                break;
            }
            written.emplace(full, r.line);
        }
    }
    return m;
}

Manifest read_manifest(const fs::path& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw IoError(printable(path.string()) + ": cannot read the manifest");
    Manifest m = parse_manifest(in, path.parent_path());
    if (in.bad())
        throw IoError(printable(path.string()) + ": cannot read the manifest");
    return m;
}

std::vector<std::vector<std::size_t>> group_edits(const Manifest& manifest)
{
    std::vector<std::vector<std::size_t>> groups;
    std::map<std::string, std::size_t> position;
    for (const EditRequest& r : manifest.edits)
    {
        if (!r.error.empty())
            continue;
        const auto [at, added] = position.emplace(r.group_key, groups.size());
        if (added)
            groups.emplace_back();
        groups[at->second].push_back(r.index);
    }
    return groups;
}

Shard parse_shard(std::string_view option, std::string_view text)
{
    const auto fail = [&] {
        throw InvalidInput(std::string(option) + " " + quote(text) + ": expected I/N with 0 <= I < N");
    };
    const std::size_t slash = text.find('/');
    if (slash == std::string_view::npos)
        fail();
    Shard s;
    const std::string_view i = text.substr(0, slash);
    const std::string_view n = text.substr(slash + 1);
    const auto a = std::from_chars(i.data(), i.data() + i.size(), s.index);
    const auto b = std::from_chars(n.data(), n.data() + n.size(), s.count);
    if (i.empty() || n.empty() || a.ec != std::errc() || a.ptr != i.data() + i.size() || b.ec != std::errc() ||
        b.ptr != n.data() + n.size() || s.count < 1 || s.index < 0 || s.index >= s.count)
        fail();
    return s;
}

bool in_shard(std::size_t k, const Shard& shard)
{
    return k % static_cast<std::size_t>(shard.count) == static_cast<std::size_t>(shard.index);
}

std::string_view to_string(Status status)
{
    switch (status)
    {
        case Status::Ok: return "ok";
        case Status::Error: return "error";
        case Status::Skipped: return "skipped";
    }
    return "error";
}

EditResult refused(const EditRequest& request)
{
    EditResult result = result_of(request);
    result.error = request.error;
    return result;
}

std::vector<EditResult> run_group(const std::vector<EditRequest>& requests)
{
    std::vector<EditResult> results;
    std::vector<std::size_t> pending;  // of `results`, still to run
    for (const EditRequest& r : requests)
    {
        EditResult result = result_of(r);
        for (const fs::path& p : result.frames)
            if (const auto why = output_refusal(p, r.input, true, "output"))
            {
                result.error = *why;
                break;
            }
        if (result.error.empty())
        {
            if (up_to_date(result.frames, r.input))
                result.status = Status::Skipped;
            else
                pending.push_back(results.size());
        }
        results.push_back(std::move(result));
    }
    if (pending.empty())
        return results;

    const EditRequest& first = requests[pending.front()];
    const auto fail_pending = [&](const std::string& why) {
        for (std::size_t k : pending)
            results[k].error = why;
    };
    MeshFile file;
    std::optional<Deformer> deformer;
    options::ResolvedEdit placed;
    double load_ms = 0.0;
    double setup_ms = 0.0;
    try
    {
        auto start = Clock::now();
        ReadOptions read;
        read.non_manifold = first.edit.non_manifold;
        file = read_mesh(first.input, read);
        placed = options::resolve_edit(first.edit, file, first.options, first.input.string(), options::Naming::Key);
        load_ms = milliseconds_since(start);
        start = Clock::now();
        deformer.emplace(options::open_session(file.mesh, first.options, first.input.string(), options::Naming::Key));
        try
        {
            deformer->set_constraints(placed.handle, placed.fixed, placed.region);
        }
        catch (const InvalidInput& e)
        {
            throw InvalidInput(std::string("handle/fixed/roi: ") + e.what());
        }
        setup_ms = milliseconds_since(start);
    }
    catch (...)
    {
        fail_pending(reason(std::current_exception()));
        return results;
    }

    Mesh posed = file.mesh;
    const Positions rest = positions(file.mesh);
    for (std::size_t k : pending)
    {
        const EditRequest& r = requests[k];
        EditResult& result = results[k];
        result.group_size = pending.size();
        result.load_ms = load_ms;
        result.setup_ms = setup_ms;
        try
        {
            const HandleTransform transform = HandleTransform::rotation_about(
                r.edit.rotate.axis, r.edit.rotate.degrees, r.edit.pivot.at(rest, placed.handle), r.edit.translate);
            const int frames = r.edit.frames;
            for (int f = 0; f < frames; ++f)
            {
                const double u = frames == 1 ? 1.0 : static_cast<double>(f) / (frames - 1);
                auto start = Clock::now();
                set_positions(posed, deformer->deform(partial_transform(transform, u)));
                result.deform_ms += milliseconds_since(start);
                start = Clock::now();
                write_mesh(result.frames[static_cast<std::size_t>(f)], posed, file);
                result.write_ms += milliseconds_since(start);
            }
            result.status = Status::Ok;
        }
        catch (...)
        {
            result.error = reason(std::current_exception());
        }
    }
    return results;
}

std::vector<EditResult> run_manifest(const Manifest& manifest, const Shard& shard,
                                     const std::function<void(const EditResult&)>& on_result)
{
    std::vector<EditResult> results;
    if (shard.index == 0)
        for (const EditRequest& r : manifest.edits)
            if (!r.error.empty())
            {
                results.push_back(refused(r));
                if (on_result)
                    on_result(results.back());
            }
    const auto groups = group_edits(manifest);
    for (std::size_t g = 0; g < groups.size(); ++g)
    {
        if (!in_shard(g, shard))
            continue;
        std::vector<EditRequest> requests;
        for (std::size_t i : groups[g])
            requests.push_back(manifest.edits[i]);
        for (EditResult& result : run_group(requests))
        {
            if (on_result)
                on_result(result);
            results.push_back(std::move(result));
        }
    }
    std::sort(results.begin(), results.end(),
              [](const EditResult& a, const EditResult& b) { return a.index < b.index; });
    return results;
}

nlohmann::json to_json(const EditResult& r)
{
    nlohmann::json j = {
        {"line", r.line},
        {"input", r.input.string()},
        {"output", r.output.string()},
        {"status", std::string(to_string(r.status))},
    };
    if (r.status == Status::Error)
        j["error"] = r.error;
    if (r.frames.size() > 1)
    {
        std::vector<std::string> frames;
        for (const fs::path& p : r.frames)
            frames.push_back(p.string());
        j["frames"] = frames;
    }
    j["group_size"] = r.group_size;
    j["timings_ms"] = {{"load", r.load_ms}, {"setup", r.setup_ms}, {"deform", r.deform_ms}, {"write", r.write_ms}};
    return j;
}

}  // namespace lapdeform::batch
