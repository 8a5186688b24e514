#pragma once
// The rows of `lapdeform compare` as the command prints and records them.

#include "edit.h"

#include <lapdeform/compare.h>
#include <lapdeform/volumetric_graph.h>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace lapdeform::cli {

enum class TableFormat
{
    Markdown,  ///< cells as `cell` gives them (five digits), "n/a" where a metric does not apply
    Csv,       ///< ten significant digits, an empty cell where a metric does not apply
};

/// The rows as a table: a header of scheme, interp, method, the metric columns, setup_ms and
/// pose_ms, then one line per row.
/// \param names the weighting's name of each row as the command line gave it ("cotan-clamped")
std::string comparison_table(const ComparisonTable& table, const std::vector<std::string>& names,
                             TableFormat format);

/// The JSON record of a comparison: the edit, the options every row shares (the handle weight
/// the rows settled on), the graph's statistics (null without one), and per row its names, its
/// metrics, its swept volume and its timings.
/// \pre the rows hold their positions (`ComparisonOptions::keep_positions`)
nlohmann::json comparison_json(const std::string& input, const Edit& edit, const DeformationOptions& options,
                               const VolumetricGraph* graph, const ComparisonTable& table,
                               const std::vector<std::string>& names);

}  // namespace lapdeform::cli
