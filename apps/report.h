#pragma once
// Deformation metrics as the driver prints and records them.

#include <lapdeform/metrics.h>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace lapdeform::cli {

/// One metric: its column name, its unit or normalisation, and how to read it off.
struct MetricColumn
{
    const char* name;
    const char* meaning;
    double (*value)(const DeformationMetrics&);  ///< NaN where it does not apply
};

/// The metrics in the order tables show them.
const std::vector<MetricColumn>& metric_columns();

/// The metrics as a JSON object (volume_ratio null for an open mesh).
nlohmann::json metrics_json(const DeformationMetrics& m);

/// `value` in a table cell: 5 significant digits, "n/a" for NaN.
std::string cell(double value);

}  // namespace lapdeform::cli
