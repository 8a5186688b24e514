#include <lapdeform/options/names.h>

#include <array>

namespace lapdeform {

namespace {

template <class Enum>
struct Entry
{
    Enum value;
    std::string_view name;
    std::string_view description;
};

template <class Enum, std::size_t N>
using Table = std::array<Entry<Enum>, N>;

constexpr Table<Weighting, 4> weighting_names{
    {{Weighting::Uniform, "uniform", "w = 1, the report's"},
     {Weighting::Cotangent, "cotan", "cotangent weights, the paper's"},
     {Weighting::MeanValue, "mean-value", "Floater's mean-value weights, not symmetric"},
     {Weighting::IntrinsicDelaunay, "intrinsic",
      "cotangent weights of the intrinsic Delaunay triangulation, Bobenko & Springborn 2007: "
      "non-negative, sound on slivers"}}};
constexpr Table<Normalization, 2> normalization_names{
    {{Normalization::None, "none", "raw weights"}, {Normalization::Row, "row", "diagonal 1"}}};
constexpr Table<DegenerateTriangles, 2> degenerate_names{
    {{DegenerateTriangles::Skip, "skip", "no weight from degenerate triangles"},
     {DegenerateTriangles::Error, "error", "refuse the mesh"}}};
constexpr Table<DistanceKind, 3> distance_names{
    {{DistanceKind::Hops, "hops", "BFS, the report's"},
     {DistanceKind::Geodesic, "geodesic", "Dijkstra over edge lengths"},
     {DistanceKind::Harmonic, "harmonic", "Laplace solve, 1 on the handle, 0 on the fixed set or the far region"}}};
constexpr Table<FalloffKind, 4> falloff_names{
    {{FalloffKind::Linear, "linear", "1 − t"},
     {FalloffKind::Sigmoid, "sigmoid", "sigmoid:A,B, the report's 56,12 by default"},
     {FalloffKind::Smoothstep, "smoothstep", "C¹, flat at both ends"},
     {FalloffKind::None, "none", "the full transform everywhere"}}};
constexpr Table<Interpolation, 2> interpolation_names{
    {{Interpolation::MatrixBlend, "blend", "s·A + (1−s)·I, the report's"},
     {Interpolation::Slerp, "slerp", "rotation by quaternion slerp, stretch linearly"}}};
constexpr Table<SolverKind, 5> solver_names{
    {{SolverKind::Auto, "auto", "the fastest Cholesky this build has: CHOLMOD with SuiteSparse"},
     {SolverKind::Cholesky, "cholesky", "Eigen SimplicialLDLT"},
     {SolverKind::LU, "lu",
      "UMFPACK's multifrontal LU (Eigen's SparseLU without SuiteSparse), the report's factorisation"},
     {SolverKind::Cholmod, "cholmod", "CHOLMOD supernodal LLᵀ"},
     {SolverKind::CholmodSimplicial, "cholmod-simplicial", "CHOLMOD LDLᵀ"}}};
constexpr Table<Method, 2> method_names{
    {{Method::Surface, "surface", "the surface Laplacian alone"},
     {Method::Volumetric, "vgl", "the Volumetric Graph Laplacian: a graph term inside a closed mesh keeps its volume"}}};
constexpr Table<ConstraintMode, 2> constraint_names{
    {{ConstraintMode::Soft, "soft", "weighted terms, as in the report"},
     {ConstraintMode::Hard, "hard", "handle and fixed set held exactly, eliminated"}}};
constexpr Table<Ordering, 3> ordering_names{
    {{Ordering::Auto, "auto", "AMD, and METIS too where it pays: volumetric graphs of some size"},
     {Ordering::AMD, "amd", ""},
     {Ordering::METIS, "metis", "nested dissection; CHOLMOD back ends only"}}};
constexpr Table<GraphWeighting, 2> graph_weighting_names{
    {{GraphWeighting::InverseLength, "inverse-length", "1/length"}, {GraphWeighting::Uniform, "uniform", ""}}};
constexpr Table<GraphEnergy, 2> graph_energy_names{
    {{GraphEnergy::Laplacian, "laplacian", "the paper's: graph Laplacian coordinates"},
     {GraphEnergy::Edges, "edges", "graph edge vectors: stiffer, a sparser factor"}}};
constexpr Table<StrokePick, 2> stroke_pick_names{
    {{StrokePick::Thin, "thin", "one visible vertex a step along the stroke"},
     {StrokePick::Band, "band", "every visible vertex within the radius"}}};
constexpr Table<CurveMatch, 2> curve_match_names{
    {{CurveMatch::ArcLength, "arc-length", "a polyline of any length, resampled by arc length"},
     {CurveMatch::Vertices, "vertices", "one point per curve vertex, as it is"}}};

template <class Enum>
constexpr auto& table();
template <>
constexpr auto& table<Weighting>() { return weighting_names; }
template <>
constexpr auto& table<Normalization>() { return normalization_names; }
template <>
constexpr auto& table<DegenerateTriangles>() { return degenerate_names; }
template <>
constexpr auto& table<DistanceKind>() { return distance_names; }
template <>
constexpr auto& table<FalloffKind>() { return falloff_names; }
template <>
constexpr auto& table<Interpolation>() { return interpolation_names; }
template <>
constexpr auto& table<SolverKind>() { return solver_names; }
template <>
constexpr auto& table<Ordering>() { return ordering_names; }
template <>
constexpr auto& table<ConstraintMode>() { return constraint_names; }
template <>
constexpr auto& table<Method>() { return method_names; }
template <>
constexpr auto& table<GraphWeighting>() { return graph_weighting_names; }
template <>
constexpr auto& table<GraphEnergy>() { return graph_energy_names; }
template <>
constexpr auto& table<StrokePick>() { return stroke_pick_names; }
template <>
constexpr auto& table<CurveMatch>() { return curve_match_names; }

template <class Enum>
std::string_view name_in_table(Enum value)
{
    for (const auto& entry : table<Enum>())
        if (entry.value == value)
            return entry.name;
    return "?";
}

}  // namespace

std::string_view to_string(Weighting value) { return name_in_table(value); }
std::string_view to_string(Normalization value) { return name_in_table(value); }
std::string_view to_string(DegenerateTriangles value) { return name_in_table(value); }
std::string_view to_string(DistanceKind value) { return name_in_table(value); }
std::string_view to_string(FalloffKind value) { return name_in_table(value); }
std::string_view to_string(Interpolation value) { return name_in_table(value); }
std::string_view to_string(SolverKind value) { return name_in_table(value); }
std::string_view to_string(Ordering value) { return name_in_table(value); }
std::string_view to_string(ConstraintMode value) { return name_in_table(value); }
std::string_view to_string(Method value) { return name_in_table(value); }
std::string_view to_string(GraphWeighting value) { return name_in_table(value); }
std::string_view to_string(GraphEnergy value) { return name_in_table(value); }
std::string_view to_string(StrokePick value) { return name_in_table(value); }
std::string_view to_string(CurveMatch value) { return name_in_table(value); }

template <class Enum>
std::optional<Enum> from_string(std::string_view name)
{
    for (const auto& entry : table<Enum>())
        if (entry.name == name)
            return entry.value;
    return std::nullopt;
}

template <class Enum>
std::string names_of()
{
    std::string names;
    for (const auto& entry : table<Enum>())
        names += (names.empty() ? "" : "|") + std::string(entry.name);
    return names;
}

template <class Enum>
std::vector<EnumName> enum_names()
{
    std::vector<EnumName> names;
    for (const auto& entry : table<Enum>())
        names.push_back({entry.name, entry.description});
    return names;
}

template std::optional<Weighting> from_string<Weighting>(std::string_view);
template std::optional<Normalization> from_string<Normalization>(std::string_view);
template std::optional<DegenerateTriangles> from_string<DegenerateTriangles>(std::string_view);
template std::optional<DistanceKind> from_string<DistanceKind>(std::string_view);
template std::optional<FalloffKind> from_string<FalloffKind>(std::string_view);
template std::optional<Interpolation> from_string<Interpolation>(std::string_view);
template std::optional<SolverKind> from_string<SolverKind>(std::string_view);
template std::optional<Ordering> from_string<Ordering>(std::string_view);
template std::optional<ConstraintMode> from_string<ConstraintMode>(std::string_view);
template std::optional<Method> from_string<Method>(std::string_view);
template std::optional<GraphWeighting> from_string<GraphWeighting>(std::string_view);
template std::optional<GraphEnergy> from_string<GraphEnergy>(std::string_view);
template std::optional<StrokePick> from_string<StrokePick>(std::string_view);
template std::optional<CurveMatch> from_string<CurveMatch>(std::string_view);
template std::string names_of<Weighting>();
template std::string names_of<Normalization>();
template std::string names_of<DegenerateTriangles>();
template std::string names_of<DistanceKind>();
template std::string names_of<FalloffKind>();
template std::string names_of<Interpolation>();
template std::string names_of<SolverKind>();
template std::string names_of<Ordering>();
template std::string names_of<ConstraintMode>();
template std::string names_of<Method>();
template std::string names_of<GraphWeighting>();
template std::string names_of<GraphEnergy>();
template std::string names_of<StrokePick>();
template std::string names_of<CurveMatch>();
template std::vector<EnumName> enum_names<Weighting>();
template std::vector<EnumName> enum_names<Normalization>();
template std::vector<EnumName> enum_names<DegenerateTriangles>();
template std::vector<EnumName> enum_names<DistanceKind>();
template std::vector<EnumName> enum_names<FalloffKind>();
template std::vector<EnumName> enum_names<Interpolation>();
template std::vector<EnumName> enum_names<SolverKind>();
template std::vector<EnumName> enum_names<Ordering>();
template std::vector<EnumName> enum_names<ConstraintMode>();
template std::vector<EnumName> enum_names<Method>();
template std::vector<EnumName> enum_names<GraphWeighting>();
template std::vector<EnumName> enum_names<GraphEnergy>();
template std::vector<EnumName> enum_names<StrokePick>();
template std::vector<EnumName> enum_names<CurveMatch>();

}  // namespace lapdeform
