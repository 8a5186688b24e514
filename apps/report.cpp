#include "report.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <vector>

namespace lapdeform::cli {

const std::vector<MetricColumn>& metric_columns()
{
    static const std::vector<MetricColumn> columns{
        {"handle_rms", "RMS handle error / bbox diagonal",
         [](const DeformationMetrics& m) { return m.handle_error_rms; }},
        {"handle_max", "max handle error / bbox diagonal",
         [](const DeformationMetrics& m) { return m.handle_error_max; }},
        {"detail", "detail residual (clamped-cotangent reference, rotation-aware), relative",
         [](const DeformationMetrics& m) { return m.detail_residual; }},
        {"volume", "volume ratio V'/V (n/a: open mesh)",
         [](const DeformationMetrics& m) {
             return m.volume_ratio ? *m.volume_ratio : std::numeric_limits<double>::quiet_NaN();
         }},
        {"edge_mean", "mean |l'/l - 1|", [](const DeformationMetrics& m) { return m.edge_distortion_mean; }},
        {"edge_max", "max |l'/l - 1|", [](const DeformationMetrics& m) { return m.edge_distortion_max; }},
        {"area_mean", "mean |log A'/A|", [](const DeformationMetrics& m) { return m.area_distortion_mean; }},
        {"area_max", "max |log A'/A|", [](const DeformationMetrics& m) { return m.area_distortion_max; }},
        {"angle_deg", "mean angle change, degrees",
         [](const DeformationMetrics& m) { return m.angle_distortion_mean_degrees; }},
        {"arap", "ARAP energy / sum w |e|^2", [](const DeformationMetrics& m) { return m.arap_energy; }},
        {"flipped", "triangles turned over",
         [](const DeformationMetrics& m) { return static_cast<double>(m.flipped_triangles); }},
    };
    return columns;
}

nlohmann::json metrics_json(const DeformationMetrics& m)
{
    nlohmann::json j;
    for (const auto& c : metric_columns())
    {
        const double v = c.value(m);
        j[c.name] = std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v);
    }
    j["collapsed"] = m.collapsed_triangles;
    j["negative_cotangent_share"] = m.negative_cotangent_share;
    return j;
}

nlohmann::json swept_volume_json(const Mesh& rest, const Positions& deformed,
                                 const VertexIndices& handle, const VertexIndices& fixed)
{
    const Positions P = positions(rest);
    const double volume = is_closed(rest) ? signed_volume(rest, P) : 0.0;
    if (volume == 0.0)
        return nullptr;
    enum Part : std::size_t { Free, Handle, Fixed };
    std::vector<Part> part(rest.n_vertices(), Free);
    for (int v : handle)
        part[static_cast<std::size_t>(v)] = Handle;
    for (int v : fixed)
        part[static_cast<std::size_t>(v)] = Fixed;
    const Eigen::VectorXd swept = swept_volumes(rest, P, deformed);
    std::array<double, 3> sums{};  // by Part
    for (auto f : rest.faces())
    {
        std::optional<Part> common;  // of the face's corners, Free where they differ
        for (auto v : rest.fv_range(f))
        {
            const Part p = part[static_cast<std::size_t>(v.idx())];
            common = !common || *common == p ? p : Free;
        }
        sums[*common] += swept(f.idx());
    }
    return {{"handle", sums[Handle] / volume}, {"fixed", sums[Fixed] / volume}, {"free", sums[Free] / volume}};
}

std::string cell(double value)
{
    if (std::isnan(value))
        return "n/a";
    char text[32];
    std::snprintf(text, sizeof text, "%.5g", value);
    return text;
}

}  // namespace lapdeform::cli
