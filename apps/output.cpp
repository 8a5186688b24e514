#include "output.h"

#include <nlohmann/json.hpp>

#include <cstdio>

namespace lapdeform::cli {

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

void write_json(Outputs& outputs, const std::filesystem::path& target, const nlohmann::json& json)
{
    outputs.write_stream(target, [&](std::ostream& out) { out << format_json(json); });
}

}  // namespace lapdeform::cli
