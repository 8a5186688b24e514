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

/// What the surface swept (`swept_volumes`), summed over the faces with every corner in
/// `handle`, over those with every corner in `fixed` and over the others, each divided by the
/// rest volume V, as {"handle", "fixed", "free"}: their sum is V'/V − 1. Null when the rest mesh
/// is not closed or V = 0.
/// \pre `handle` and `fixed` do not overlap
nlohmann::json swept_volume_json(const Mesh& rest, const Positions& deformed,
                                 const VertexIndices& handle, const VertexIndices& fixed);

/// `value` in a table cell: 5 significant digits, "n/a" for NaN.
std::string cell(double value);

}  // namespace lapdeform::cli
