#include "graph_options.h"

#include "output.h"

#include <lapdeform/options/option_table.h>

#include <string>

namespace lapdeform::cli {

void add_graph_options(CLI::App& cmd, VolumetricGraphOptions& options)
{
    for (const options::OptionSpec& s : options::option_table())
    {
        if ((s.commands & options::kGraph) == 0)
            continue;
        // A value is set as it is parsed, and a bad one is a parse error like an unknown flag.
        const auto set = [&options, &s](const std::string& text) {
            DeformationOptions o;
            o.graph = options;
            try
            {
                s.set(o, text);
            }
            catch (const InvalidInput& e)
            {
                throw CLI::ValidationError(e.what());
            }
            options = o.graph;
        };
        DeformationOptions shown;
        shown.graph = options;
        std::string help(s.help);
        help += s.choices.empty() ? ", in " + s.range_text() : ": " + names_of<GraphWeighting>();
        cmd.add_option_function<std::string>(std::string(s.flag), set, help)
            ->group(std::string(s.group))
            ->type_name(std::string(s.value_name))
            ->default_str(s.print(shown));
    }
}

}  // namespace lapdeform::cli
