#include <lapdeform/report/records.h>

#include <lapdeform/options/option_table.h>
#include <lapdeform/timing.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

namespace lapdeform::report {

nlohmann::json metrics_json(const DeformationMetrics& m)
{
    nlohmann::json j = nlohmann::json::object();
    for (const MetricColumn& c : metric_columns())
    {
        const double v = c.value(m);
        if (std::isnan(v))
            j[c.name] = nullptr;
        else if (c.count)
            j[c.name] = static_cast<long long>(v);
        else
            j[c.name] = v;
    }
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
    return {{"handle", sums[Handle] / volume},
            {"fixed", sums[Fixed] / volume},
            {"free", sums[Free] / volume}};
}

nlohmann::json options_json(const DeformationOptions& o)
{
    nlohmann::json j = nlohmann::json::object();
    for (const options::OptionSpec& s : options::option_table())
    {
        if (!s.print)
            continue;
        const std::string text = s.print(o);
        const std::string key(s.key);
        switch (s.kind)
        {
        case options::ValueKind::Switch: j[key] = text == "true"; break;
        case options::ValueKind::Real: j[key] = options::parse_number(s.flag, text); break;
        case options::ValueKind::Integer: j[key] = std::stoi(text); break;
        case options::ValueKind::Choice:
        case options::ValueKind::Falloff: j[key] = text; break;
        }
    }
    return j;
}

nlohmann::json graph_json(const GraphStatistics& s)
{
    const auto reached = [](const OffsetReached& r) {
        return nlohmann::json{
            {"min", r.min}, {"mean", r.mean}, {"max", r.max}, {"target_mean", r.target_mean}};
    };
    return {{"surface_points", s.surface_points},
            {"inner_points", s.inner_points},
            {"lattice_points", s.lattice_points},
            {"outer_points", s.outer_points},
            {"edges", s.edges},
            {"components", s.components},
            {"lattice_spacing", s.lattice_spacing},
            {"undone_steps", s.undone_steps},
            {"inner_offset_reached", reached(s.inner)},
            {"outer_offset_reached", reached(s.outer)},
            {"build_ms", s.build_ms}};
}

std::string graph_summary(const GraphStatistics& s)
{
    return std::to_string(s.surface_points) + " surface, " + std::to_string(s.inner_points) +
           " inner-shell, " + std::to_string(s.lattice_points) + " lattice, " +
           std::to_string(s.outer_points) + " outer-shell points; " + std::to_string(s.edges) +
           " edges; " + std::to_string(s.components) +
           (s.components == 1 ? " component" : " components") + "; built in " +
           format_ms(s.build_ms);
}

std::string cell(double value)
{
    if (std::isnan(value))
        return "n/a";
    char text[32];
    std::snprintf(text, sizeof text, "%.5g", value);
    return text;
}

}  // namespace lapdeform::report
