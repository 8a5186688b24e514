#include <lapdeform/report/run_records.h>

#include <lapdeform/errors.h>
#include <lapdeform/metrics.h>
#include <lapdeform/options/names.h>
#include <lapdeform/options/option_table.h>
#include <lapdeform/report/records.h>
#include <lapdeform/selection.h>
#include <lapdeform/timing.h>

#include <cstdio>

namespace lapdeform::report {

namespace {

nlohmann::json vector_json(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// The record's "options": the deformation options and the edit's own (selections, transform).
nlohmann::json edit_json(const DeformationOptions& o, const DeformationRun& run)
{
    const HandleTransform& t = run.transform;
    const options::EditWords& w = run.words;
    nlohmann::json j = options_json(o);
    j.update({
        {"preset", run.preset.empty() ? "none" : run.preset},
        {"roi", w.roi},
        {"handle", w.handle},
        {"fixed", w.fixed},
        {"rotate_axis", vector_json(t.rotation.axis())},
        {"rotate_degrees", t.rotation.angle() * 180.0 / EIGEN_PI},
        {"pivot", vector_json(t.pivot)},
        {"translate", vector_json(t.translation)},
        {"non_manifold", options::find_edit_key("non_manifold")->print(w)},
        {"frames", w.frames},
    });
    return j;
}

}  // namespace

nlohmann::json deformation_json(const Deformer& deformer, const DeformationRun& run)
{
    const Mesh& mesh = deformer.mesh();
    if (run.last.rows() != static_cast<Eigen::Index>(mesh.n_vertices()) || run.last.cols() != 3)
        throw InvalidInput("deformation_json: the last pose has " +
                           std::to_string(run.last.rows()) + " rows for " +
                           std::to_string(mesh.n_vertices()) + " vertices");
    const DeformationOptions& options = deformer.options();
    const VertexIndices& handle = deformer.handle();
    Positions targets(handle.size(), 3);
    for (std::size_t k = 0; k < handle.size(); ++k)
        targets.row(k) =
            run.transform.apply(point(mesh, Mesh::VertexHandle(handle[k]))).transpose();
    const LaplacianMatrix& lap = deformer.laplacian();
    const RunTimings& time = run.timings;
    return {
        {"input", run.input},
        {"outputs", run.outputs},
        {"vertices", mesh.n_vertices()},
        {"faces", mesh.n_faces()},
        {"handle_count", handle.size()},
        {"fixed_count", deformer.fixed().size()},
        {"region_count", run.region.empty() ? mesh.n_vertices() : run.region.size()},
        {"options", edit_json(options, run)},
        {"graph", deformer.graph() ? graph_json(deformer.graph()->statistics) : nlohmann::json()},
        {"solver",
         {{"backend", to_string(deformer.solver().kind())},
          {"ordering", to_string(deformer.solver().ordering())},
          {"unknowns", deformer.unknowns()},
          {"factor_nonzeros", deformer.solver().factor_nonzeros()}}},
        {"laplacian",
         {{"degenerate_triangles", lap.degenerate_triangles},
          {"negative_cotangent_weights", lap.negative_weights},
          {"zero_rows", lap.zero_rows.size()}}},
        {"refinement", options.rotation_iterations > 0
                           ? nlohmann::json{{"iterations", run.statistics.iterations},
                                            {"last_step", run.statistics.last_step}}
                           : nlohmann::json()},
        {"volume_solves",
         options.preserve_volume ? nlohmann::json(run.statistics.volume_solves) : nlohmann::json()},
        {"strength",
         {{"max_distance", deformer.strength().max_distance},
          {"unreachable", deformer.strength().unreachable}}},
        {"timings_ms",
         {{"load", time.load_ms},
          {"setup", time.setup_ms},
          {"deform_median", median(time.pose_ms)},
          {"deform", time.pose_ms},
          {"write", time.write_ms}}},
        {"metrics", metrics_json(measure_deformation(mesh, run.last, handle, targets))},
        {"swept_volume", swept_volume_json(mesh, run.last, handle, deformer.fixed())},
    };
}

nlohmann::json curve_json(const CurveDeformer& session, const CurveRun& run)
{
    const std::vector<double>& pose_ms = run.timings.pose_ms;
    if (pose_ms.size() != run.frames.size())
        throw InvalidInput("curve_json: " + std::to_string(pose_ms.size()) + " pose times for " +
                           std::to_string(run.frames.size()) + " frames");
    const Deformer& deformer = session.deformer();
    const Mesh& mesh = deformer.mesh();
    VertexIndices curve;
    for (const VertexIndices& c : session.curves())
        curve.insert(curve.end(), c.begin(), c.end());
    const CurveWords& w = run.words;
    nlohmann::json o = options_json(session.options().deformation);
    o.update({{"curve", w.curve},
              {"view", w.view},
              {"scale", w.scale},
              {"match", w.match},
              {"fixed", w.fixed},
              {"stroke_radius", w.stroke_radius},
              {"stroke_pick", w.stroke_pick}});
    nlohmann::json frames = nlohmann::json::array();
    for (std::size_t k = 0; k < run.frames.size(); ++k)
    {
        const CurveFrame& f = run.frames[k];
        frames.push_back({{"target", f.target},
                          {"output", f.output},
                          {"pose_ms", pose_ms[k]},
                          {"max_error", f.max_error},
                          {"rms_error", f.rms_error}});
    }
    return {{"input", run.input},
            {"vertices", mesh.n_vertices()},
            {"faces", mesh.n_faces()},
            {"curve", curve},
            {"fixed_count", deformer.fixed().size()},
            {"options", o},
            {"solver",
             {{"backend", to_string(deformer.solver().kind())},
              {"unknowns", deformer.unknowns()},
              {"factorizations", session.statistics().factorizations}}},
            {"timings_ms",
             {{"load", run.timings.load_ms},
              {"setup", run.timings.setup_ms},
              {"pose_median", median(pose_ms)},
              {"pose", pose_ms}}},
            {"frames", frames}};
}

nlohmann::json benchmark_json(const Mesh& mesh, const BenchmarkRun& run,
                              const BenchmarkResult& result)
{
    const BenchmarkResult& b = result;
    return {
        {"input", run.input},
        {"vertices", mesh.n_vertices()},
        {"faces", mesh.n_faces()},
        {"handle_count", run.handle_count},
        {"fixed_count", run.fixed_count},
        {"configuration", options_json(run.options)},
        {"arguments", run.arguments},
        {"repetitions", run.protocol.repetitions},
        {"poses", run.protocol.poses},
        {"timings_ms",
         {{"load", run.load_ms},
          {"setup", b.setup_ms},
          {"pose", b.pose_ms},
          {"setup_median", b.setup.median_ms},
          {"setup_min", b.setup.min_ms},
          {"setup_max", b.setup.max_ms},
          {"pose_median", b.pose.median_ms},
          {"pose_min", b.pose.min_ms},
          {"pose_max", b.pose.max_ms}}},
        {"memory_mib",
         {{"peak_rss", b.peak_rss_mib},
          {"loaded_rss", b.loaded_rss_mib},
          {"peak_above_loaded", b.peak_rss_mib - b.loaded_rss_mib}}},
    };
}

std::string benchmark_figures(const Mesh& mesh, const BenchmarkRun& run,
                              const BenchmarkResult& result)
{
    std::string text;
    const auto figure = [&text](const char* name, const std::string& value) {
        char padded[32];
        std::snprintf(padded, sizeof padded, "%-22s ", name);
        text += padded + value + '\n';
    };
    const auto count = [&](const char* name, std::size_t n) { figure(name, std::to_string(n)); };
    const auto number = [&](const char* name, double x) {
        figure(name, options::format_number(x));
    };
    const BenchmarkResult& b = result;
    figure("input", run.input);
    count("vertices", mesh.n_vertices());
    count("faces", mesh.n_faces());
    count("handle", run.handle_count);
    count("fixed", run.fixed_count);
    figure("longest_axis", std::string(1, "xyz"[slab_coordinate(SlabAxis::Longest, mesh)]));
    figure("configuration", options::option_flags(run.options));
    count("repetitions", static_cast<std::size_t>(run.protocol.repetitions));
    count("poses", static_cast<std::size_t>(run.protocol.poses));
    number("load_ms", run.load_ms);
    number("setup_median_ms", b.setup.median_ms);
    number("setup_min_ms", b.setup.min_ms);
    number("setup_max_ms", b.setup.max_ms);
    number("pose_median_ms", b.pose.median_ms);
    number("pose_min_ms", b.pose.min_ms);
    number("pose_max_ms", b.pose.max_ms);
    number("peak_rss_mib", b.peak_rss_mib);
    number("loaded_rss_mib", b.loaded_rss_mib);
    number("peak_above_loaded_mib", b.peak_rss_mib - b.loaded_rss_mib);
    return text;
}

}  // namespace lapdeform::report
