#pragma once
/// \file records.h
/// The library's results as the front ends record them: JSON objects keyed by the names of
/// `metric_columns()` and of the option table, and the numbers of a table cell. The driver's
/// reports (`deform --report`, `compare --json`, `bench --json`) are made of these.

#include <lapdeform/deformation.h>
#include <lapdeform/metrics.h>
#include <lapdeform/volumetric_graph.h>

#include <nlohmann/json.hpp>

#include <string>

namespace lapdeform::report {

/// The metrics as a JSON object, one member per entry of `metric_columns()` under its name:
/// counts as integers, NaN (the volume ratio of an open mesh) as null, the others as numbers.
nlohmann::json metrics_json(const DeformationMetrics& m);

/// What the surface swept (`swept_volumes`), summed over the faces with every corner in
/// `handle`, over those with every corner in `fixed` and over the others, each divided by the
/// rest volume V, as {"handle", "fixed", "free"}: their sum is V'/V − 1. Null when the rest mesh
/// is not closed or V = 0.
/// \param deformed #V × 3 positions
/// \pre `handle` and `fixed` are vertex indices of `rest` and do not overlap
/// \throw InvalidInput when `deformed` does not have one row per vertex (a closed mesh's).
nlohmann::json swept_volume_json(const Mesh& rest, const Positions& deformed,
                                 const VertexIndices& handle, const VertexIndices& fixed);

/// The deformation options as JSON, every entry of the option table that prints under its key
/// (`options::option_table()`): switches as booleans, reals and integers as numbers, choices
/// and falloffs as their names.
nlohmann::json options_json(const DeformationOptions& o);

/// The volumetric graph's statistics as a JSON object (points by kind, edges, components,
/// lattice spacing in mesh units, undone steps, the offsets each shell reached, build_ms).
nlohmann::json graph_json(const GraphStatistics& statistics);

/// The statistics as one line: "N surface, N inner-shell, N lattice, N outer-shell points; E
/// edges; C components; built in T" (T as `format_ms` gives it).
std::string graph_summary(const GraphStatistics& statistics);

/// `value` in a table cell: 5 significant digits (printf's %.5g), "n/a" for NaN.
std::string cell(double value);

}  // namespace lapdeform::report
