#include "output.h"

#include <nlohmann/json.hpp>

namespace lapdeform::cli {

std::string format_json(const nlohmann::json& json)
{
    return json.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + '\n';
}

void write_json(Outputs& outputs, const std::filesystem::path& target, const nlohmann::json& json)
{
    outputs.write_stream(target, [&](std::ostream& out) { out << format_json(json); });
}

}  // namespace lapdeform::cli
