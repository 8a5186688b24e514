#pragma once
/// \file run_records.h
/// The records of an editing run as the front ends write them (`deform --report`, `curve
/// --report`, `bench --json`): what the session set up, what the edit asked for, what the poses
/// measured and how long each step took, as one JSON object (keys as `records.h` names them);
/// and bench's figures as text.

#include <lapdeform/benchmark.h>
#include <lapdeform/curve.h>
#include <lapdeform/deformation.h>
#include <lapdeform/options/edit_table.h>
#include <lapdeform/transform.h>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace lapdeform::report {

/// How long the steps of a run took, in milliseconds.
struct RunTimings
{
    double load_ms = 0.0;         ///< reading the mesh; default 0
    double setup_ms = 0.0;        ///< the session's construction and constraints; default 0
    std::vector<double> pose_ms;  ///< each pose's solve, in pose order; default none
    double write_ms = 0.0;        ///< writing the poses' files; default 0
};

/// A deformation run as `deformation_json` records it, beside the session that made it.
struct DeformationRun
{
    std::string input;                 ///< the mesh file, as given
    std::vector<std::string> outputs;  ///< the poses' files, in pose order
    std::string preset;                ///< the preset the options started from; "" for none
    options::EditWords words;          ///< the edit's words (selections, frames, policy), as given
    VertexIndices region;              ///< the region given to `set_constraints`; empty: every
                                       ///< vertex
    HandleTransform transform;         ///< the handle's motion of the last pose
    Positions last;                    ///< the last pose, #V × 3
    PoseStatistics statistics;         ///< the last pose's refinement and volume solves
    RunTimings timings;
};

/// The record of `deformer`'s run `run`:
/// - "input", "outputs", "vertices", "faces", "handle_count" and "fixed_count" (the session's
///   sets), "region_count" (#V for an empty region);
/// - "options": `options_json(deformer.options())` with the edit's own: "preset" ("none" for
///   none), "roi", "handle", "fixed" (the selections' words), "rotate_axis" (a unit vector),
///   "rotate_degrees", "pivot", "translate" (of `run.transform`), "non_manifold", "frames";
/// - "graph": `graph_json` of the session's volumetric graph, null without one (`Method::Surface`);
/// - "solver" {backend, ordering, unknowns, factor_nonzeros}, "laplacian" {degenerate_triangles,
///   negative_cotangent_weights, zero_rows (their count)}, "strength" {max_distance, unreachable};
/// - "refinement" {iterations, last_step} when `rotation_iterations` > 0, "volume_solves" when
///   `preserve_volume`, null otherwise;
/// - "timings_ms" {load, setup, deform_median, deform (each pose), write};
/// - "metrics": `metrics_json` of `run.last` against the handle's targets (its rest positions
///   moved by `run.transform`), "swept_volume": `swept_volume_json` of the session's sets.
/// \pre `deformer.set_constraints` was called with `run.region`
/// \throw InvalidInput naming `deformation_json` when `run.last` does not have one row per mesh
///        vertex.
nlohmann::json deformation_json(const Deformer& deformer, const DeformationRun& run);

/// A curve run's words as given, which its record's "options" repeats.
struct CurveWords
{
    std::string curve;               ///< the control curve ("path:I,J,K", "ids:FILE", …)
    std::string view;                ///< the plane of 2D targets ("front", "AZ,EL")
    std::string scale;               ///< the local transforms' scaling ("on", "clamped:MIN,MAX")
    std::string match;               ///< how a target's points meet the curve (a `CurveMatch`)
    std::vector<std::string> fixed;  ///< the fixed set's selections
    double stroke_radius = 0.0;      ///< a stroke's screen distance, mesh units; default 0
    std::string stroke_pick;         ///< a stroke's vertices (a `StrokePick`)
};

/// One posed frame of a curve run.
struct CurveFrame
{
    std::string target;      ///< the target polyline's file
    std::string output;      ///< the frame's mesh file
    double max_error = 0.0;  ///< `CurvePose::max_error`, mesh units; default 0
    double rms_error = 0.0;  ///< `CurvePose::rms_error`, mesh units; default 0
};

/// A curve run as `curve_json` records it, beside the session that made it.
struct CurveRun
{
    std::string input;               ///< the mesh file, as given
    CurveWords words;
    std::vector<CurveFrame> frames;  ///< in pose order
    RunTimings timings;              ///< `pose_ms` one per frame; `write_ms` not recorded
};

/// The record of `session`'s run `run`: "input", "vertices", "faces", "curve" (the session's
/// curves' vertices, concatenated in order), "fixed_count" (the session's fixed set, without
/// the vertices on a curve), "options" (`options_json` of the session's deformation options with
/// the words: "curve", "view", "scale", "match", "fixed", "stroke_radius", "stroke_pick"),
/// "solver" {backend, unknowns, factorizations}, "timings_ms" {load, setup, pose_median, pose},
/// and "frames": per frame {target, output, pose_ms (`run.timings.pose_ms`), max_error,
/// rms_error}.
/// \throw InvalidInput naming `curve_json` when `run.timings.pose_ms` does not have one entry
///        per frame.
nlohmann::json curve_json(const CurveDeformer& session, const CurveRun& run);

/// A benchmarked edit as `benchmark_json` and `benchmark_figures` record it, beside the mesh
/// and what `benchmark` measured.
struct BenchmarkRun
{
    std::string input;             ///< the mesh file, as given
    std::size_t handle_count = 0;  ///< |H|; default 0
    std::size_t fixed_count = 0;   ///< |F|; default 0
    DeformationOptions options;    ///< the sessions' options; default as `DeformationOptions`
    BenchmarkOptions protocol;     ///< the counts the protocol ran with (its callback unused)
    double load_ms = 0.0;          ///< reading the mesh; default 0
    /// The front end's own words for the configuration, recorded as given; default {}.
    nlohmann::json arguments = nlohmann::json::object();
};

/// The record of a benchmark: "input", "vertices", "faces", "handle_count", "fixed_count",
/// "configuration" (`options_json`), "arguments" (`run.arguments`), "repetitions", "poses",
/// "timings_ms" {load, setup (each), pose (each), setup_median, setup_min, setup_max,
/// pose_median, pose_min, pose_max} and "memory_mib" {peak_rss, loaded_rss, peak_above_loaded}.
nlohmann::json benchmark_json(const Mesh& mesh, const BenchmarkRun& run,
                              const BenchmarkResult& result);

/// The same figures as lines "NAME VALUE" (the name padded to 22 columns), one per figure:
/// input, vertices, faces, handle, fixed, longest_axis (x, y or z), configuration (the flags
/// that reproduce it, `options::option_flags`), repetitions, poses, load_ms, the setup's and the
/// pose's median, min and max (`*_ms`), peak_rss_mib, loaded_rss_mib and
/// peak_above_loaded_mib; numbers in six significant digits (`options::format_number`).
std::string benchmark_figures(const Mesh& mesh, const BenchmarkRun& run,
                              const BenchmarkResult& result);

}  // namespace lapdeform::report
