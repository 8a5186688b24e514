#include <lapdeform/report/comparison.h>

#include <lapdeform/report/records.h>

#include <lapdeform/errors.h>
#include <lapdeform/options/names.h>
#include <lapdeform/options/option_table.h>

#include <cmath>
#include <iterator>
#include <sstream>

namespace lapdeform::report {

namespace {

void check_names(const char* function, const ComparisonTable& table,
                 const std::vector<std::string>& names)
{
    if (names.size() != table.rows.size())
        throw InvalidInput(std::string(function) + ": " + std::to_string(names.size()) +
                           " names for " + std::to_string(table.rows.size()) + " rows");
}

}  // namespace

std::string comparison_table(const ComparisonTable& table, const std::vector<std::string>& names,
                             TableFormat format)
{
    check_names("comparison_table", table, names);
    const bool markdown = format == TableFormat::Markdown;
    const auto value = [markdown](double v) {
        if (markdown)
            return cell(v);
        std::ostringstream text;
        text.precision(10);
        if (!std::isnan(v))
            text << v;
        return text.str();
    };
    const auto line = [markdown](const std::vector<std::string>& cells) {
        std::string text = markdown ? "| " : "";
        for (std::size_t k = 0; k < cells.size(); ++k)
            text += (k == 0 ? "" : markdown ? " | " : ",") + cells[k];
        return text + (markdown ? " |\n" : "\n");
    };
    std::vector<std::string> header{"scheme", "interp", "method"};
    for (const MetricColumn& c : metric_columns())
        if (c.tabulated)
            header.emplace_back(c.name);
    header.insert(header.end(), {"setup_ms", "pose_ms"});
    std::string text = line(header);
    if (markdown)
    {
        text += "|---|---|---|";
        for (std::size_t k = 3; k < header.size(); ++k)
            text += "---:|";
        text += '\n';
    }
    for (std::size_t r = 0; r < table.rows.size(); ++r)
    {
        const ComparisonRow& row = table.rows[r];
        std::vector<std::string> cells{names[r], std::string(to_string(row.options.interpolation)),
                                       std::string(to_string(row.options.method))};
        for (const MetricColumn& c : metric_columns())
            if (c.tabulated)
                cells.push_back(value(c.value(row.metrics)));
        cells.insert(cells.end(), {value(row.setup_ms), value(row.pose_ms)});
        text += line(cells);
    }
    return text;
}

std::string comparison_legend(const ComparisonTable& table, const ComparisonEdit& edit,
                              const ComparisonOptions& protocol)
{
    if (table.rows.empty())
        throw InvalidInput("comparison_legend: the table has no row");
    const DeformationOptions& shared = table.rows.front().options;
    return "Same handle (" + std::to_string(edit.handle.size()) + " vertices), fixed set (" +
           std::to_string(edit.fixed.size()) + "), strength field (" +
           std::string(to_string(shared.strength.distance)) + ", " +
           options::falloff_name(shared.strength.falloff) + ") and soft-constraint weight (" +
           cell(shared.handle_weight) + ") for every row; metrics as in lapdeform/metrics.h; " +
           "pose_ms is the median of " + std::to_string(protocol.timed_poses) + " solves.\n";
}

nlohmann::json comparison_json(const std::string& input, const Mesh& rest,
                               const ComparisonEdit& edit, const VolumetricGraph* graph,
                               const ComparisonTable& table,
                               const std::vector<std::string>& names)
{
    check_names("comparison_json", table, names);
    if (table.rows.empty())
        throw InvalidInput("comparison_json: the table has no row");
    nlohmann::json rows = nlohmann::json::array();
    for (std::size_t r = 0; r < table.rows.size(); ++r)
    {
        const ComparisonRow& row = table.rows[r];
        if (row.positions.rows() != static_cast<Eigen::Index>(rest.n_vertices()))
            throw InvalidInput("comparison_json: row " + std::to_string(r) +
                               " holds no positions (ComparisonOptions::keep_positions)");
        rows.push_back({{"scheme", names[r]},
                        {"interp", to_string(row.options.interpolation)},
                        {"method", to_string(row.options.method)},
                        {"metrics", metrics_json(row.metrics)},
                        {"swept_volume",
                         swept_volume_json(rest, row.positions, edit.handle, edit.fixed)},
                        {"timings_ms", {{"setup", row.setup_ms}, {"pose", row.pose_ms}}}});
    }
    nlohmann::json record = {
        {"input", input},
        {"vertices", rest.n_vertices()},
        {"handle_count", edit.handle.size()},
        {"fixed_count", edit.fixed.size()},
        {"graph", graph != nullptr ? graph_json(graph->statistics) : nlohmann::json()},
        {"rows", rows}};
    // The options every row shares: each entry of `options_json` on which the rows agree (the
    // handle weight among them, the one they settled on), beside the record's own entries.
    nlohmann::json shared = options_json(table.rows.front().options);
    for (const ComparisonRow& row : table.rows)
    {
        const nlohmann::json own = options_json(row.options);
        for (auto entry = shared.begin(); entry != shared.end();)
            entry = own.at(entry.key()) == entry.value() ? std::next(entry) : shared.erase(entry);
    }
    for (const auto& entry : shared.items())
        record.emplace(entry.key(), entry.value());
    return record;
}

}  // namespace lapdeform::report
