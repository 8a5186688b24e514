// libFuzzer target: the command line's values as the option table parses them, with no process:
// `--rotate`, `--pivot`, `--translate`, `--falloff`, every numeric range and enum of the table
// (through `options_from`, as the driver and the Python module fill `DeformationOptions`) and
// the selections' "did you mean". What parses must be finite and read back the same from what
// the table writes (`option_flags`, `format_exact`, `falloff_name`); what does not must be an
// InvalidInput of one line that names the option.

#include "one_line.h"

#include <lapdeform/errors.h>
#include <lapdeform/options/option_table.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace
{

using namespace lapdeform;
using Given = std::map<std::string, std::string, std::less<>>;

void check(bool condition)
{
    if (!condition)
        std::abort();
}

// A refusal names the option, on one line whatever the text it quotes holds.
void check_refusal(const Error& e, std::string_view option)
{
    const std::string message = e.what();
    fuzz::check_one_line(message);
    check(message.find(option) != std::string::npos);
}

bool finite(const Vec3& v)
{
    return v.allFinite();
}

// The flags `option_flags` writes, back into key → text (a switch is a flag alone).
Given given_of(const std::string& flags)
{
    Given given;
    std::istringstream words(flags);
    std::vector<std::string> w{std::istream_iterator<std::string>(words), {}};
    for (std::size_t k = 0; k < w.size(); ++k)
    {
        const options::OptionSpec* spec = options::find_flag(w[k]);
        check(spec != nullptr);
        if (spec->kind == options::ValueKind::Switch)
            given[std::string(spec->key)] = "true";
        else
        {
            check(k + 1 < w.size());
            given[std::string(spec->key)] = w[++k];
        }
    }
    return given;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    if (size < 1 || size > 4096)
        return -1;
    const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
    const std::vector<options::OptionSpec>& table = options::option_table();
    try
    {
        switch (data[0] % 7)
        {
        case 0:
        {
            const options::Rotation r = options::parse_rotation("--rotate", text);
            check(finite(r.axis) && r.axis.norm() > 0.0 && std::isfinite(r.degrees));
            break;
        }
        case 1:
        {
            const options::Pivot p = options::parse_pivot("--pivot", text);
            check(finite(p.point));
            break;
        }
        case 2:
            check(finite(options::parse_vec3("--translate", text)));
            break;
        case 3:
        {
            const Falloff f = options::parse_falloff("--falloff", text);
            const Falloff again = options::parse_falloff("--falloff", options::falloff_name(f));
            check(options::falloff_name(again) == options::falloff_name(f));
            break;
        }
        case 4:
        {
            const double x = options::parse_number("--handle-weight", text);
            check(std::isfinite(x));
            check(options::parse_number("--handle-weight", options::format_exact(x)) == x);
            break;
        }
        case 5:
        {
            // Lines "K TEXT": option K of the table (by its index, modulo its size) given TEXT.
            Given given;
            std::istringstream lines(text);
            for (std::string line; std::getline(lines, line) && given.size() < 8;)
            {
                if (line.empty())
                    continue;
                const auto& spec = table[static_cast<unsigned char>(line[0]) % table.size()];
                given[std::string(spec.key)] = line.substr(1);
            }
            std::string command = "deform";
            for (const char* name : {"compare", "bench", "view", "curve"})
                if (text.find(name) != std::string::npos)
                    command = name;
            DeformationOptions parsed;
            try
            {
                parsed = options::options_from(given, command, options::Naming::Flag);
            }
            catch (const Error& e)
            {
                fuzz::check_one_line(e.what());
                check(std::string_view(e.what()).rfind("--", 0) == 0); // starts with the flag
                break;
            }
            // What was accepted validates and reads back from its own flags, or the run stops.
            try
            {
                validate(parsed);
                const std::string flags = options::option_flags(parsed);
                const DeformationOptions again =
                    options::options_from(given_of(flags), command, options::Naming::Flag);
                check(options::option_flags(again) == flags);
            }
            catch (const Error&)
            {
                std::abort();
            }
            break;
        }
        default:
        {
            std::vector<std::string> candidates;
            for (const auto& spec : table)
                candidates.emplace_back(spec.flag);
            const std::string suggestion = options::did_you_mean(text, candidates);
            check(suggestion.empty() || suggestion.find("did you mean '--") != std::string::npos);
            break;
        }
        }
    }
    catch (const InvalidInput& e)
    {
        // Only the parsers of cases 0 to 4 may refuse their text here.
        static constexpr std::string_view names[] = {"--rotate", "--pivot", "--translate",
                                                     "--falloff", "--handle-weight"};
        const std::size_t parser = data[0] % 7;
        check(parser < std::size(names));
        check_refusal(e, names[parser]);
    }
    return 0;
}
