#pragma once
/// \file names.h
/// The names of lapdeform's option enums, as the driver spells them and its reports record them
/// (`uniform|cotan|mean-value|intrinsic`, `hops|geodesic|harmonic`, `surface|vgl`, …), each with
/// a one-line description for help texts and the README's option table. The library itself
/// knows no spellings: these are the driver's (and a binding's) words for its enums.

#include <lapdeform/curve.h>
#include <lapdeform/deformation.h>
#include <lapdeform/laplacian.h>
#include <lapdeform/solver.h>
#include <lapdeform/strength_field.h>
#include <lapdeform/transform.h>
#include <lapdeform/volumetric_graph.h>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lapdeform {

std::string_view to_string(Weighting value);
std::string_view to_string(Normalization value);
std::string_view to_string(DegenerateTriangles value);
std::string_view to_string(DistanceKind value);
std::string_view to_string(FalloffKind value);
std::string_view to_string(Interpolation value);
std::string_view to_string(SolverKind value);
std::string_view to_string(Ordering value);
std::string_view to_string(ConstraintMode value);
std::string_view to_string(Method value);
std::string_view to_string(GraphWeighting value);
std::string_view to_string(GraphEnergy value);
std::string_view to_string(StrokePick value);
std::string_view to_string(CurveMatch value);

/// One value of an option enum as the driver spells it.
struct EnumName
{
    std::string_view name;         ///< "mean-value"
    std::string_view description;  ///< a few words for help texts; may be empty
};

/// The enum value called `name`, or nothing.
/// \tparam Enum one of the enums above
template <class Enum>
std::optional<Enum> from_string(std::string_view name);

/// The names of every value of `Enum`, joined by '|' (for messages and help).
template <class Enum>
std::string names_of();

/// Every value of `Enum`, in declaration order.
template <class Enum>
std::vector<EnumName> enum_names();

}  // namespace lapdeform
