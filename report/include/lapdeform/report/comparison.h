#pragma once
/// \file comparison.h
/// The rows of a comparison (`lapdeform::compare`) as `lapdeform compare` prints and records
/// them: a table in Markdown or CSV whose metric columns are the tabulated entries of
/// `metric_columns()`, and a JSON record.

#include <lapdeform/compare.h>
#include <lapdeform/volumetric_graph.h>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace lapdeform::report {

/// How `comparison_table` writes its cells.
enum class TableFormat
{
    Markdown,  ///< cells as `cell` gives them (five digits), "n/a" where a metric does not apply
    Csv,       ///< ten significant digits, an empty cell where a metric does not apply
};

/// The rows as a table: a header of scheme, interp, method, the tabulated metric columns,
/// setup_ms and pose_ms (Markdown adds the rule line, the metrics and timings right-aligned),
/// then one line per row; every line ends in '\n'.
/// \param names the weighting's name of each row as the front end gave it ("cotan-clamped")
/// \throw InvalidInput naming `comparison_table` when `names` does not have one entry per row.
std::string comparison_table(const ComparisonTable& table, const std::vector<std::string>& names,
                             TableFormat format);

/// The line that says what every row of `table` shares, after the table: "Same handle (|H|
/// vertices), fixed set (|F|), strength field (DISTANCE, FALLOFF) and soft-constraint weight (W)
/// for every row; metrics as in lapdeform/metrics.h; pose_ms is the median of N solves.", ending
/// in '\n'; the field and the weight are the first row's (every row's), W as `cell` gives it, N
/// the protocol's `timed_poses`.
/// \throw InvalidInput naming `comparison_legend` when the table has no row.
std::string comparison_legend(const ComparisonTable& table, const ComparisonEdit& edit,
                              const ComparisonOptions& protocol);

/// The JSON record of a comparison: the input's name, the edit's sizes, the options every row
/// shares (each entry of `options_json` on which all rows agree: the strength field's, the
/// solver's, handle_weight as the rows settled on it, …), the graph's statistics (null without
/// one), and per row its names, its metrics, its swept volume and its timings.
/// \param rest  the mesh every row deformed
/// \param edit  the edit every row made (its handle and fixed set)
/// \param graph the graph of the volumetric rows, or null
/// \param names as for `comparison_table`
/// \throw InvalidInput naming `comparison_json` when the table has no row, `names` does not
///        have one entry per row or a row does not hold #V positions
///        (`ComparisonOptions::keep_positions`).
nlohmann::json comparison_json(const std::string& input, const Mesh& rest,
                               const ComparisonEdit& edit, const VolumetricGraph* graph,
                               const ComparisonTable& table, const std::vector<std::string>& names);

}  // namespace lapdeform::report
