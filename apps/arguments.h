#pragma once
// Parsing of the driver's option values. Every error is an InvalidInput that names the option
// and the value, so it prints as one line.

#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>
#include <lapdeform/names.h>

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <string_view>

namespace lapdeform::cli {

/// A finite number spelled by the whole of `text`.
double parse_number(std::string_view option, std::string_view text);

/// "X,Y,Z" → vector.
Vec3 parse_vec3(std::string_view option, std::string_view text);

/// A rotation axis and angle, as `--rotate` takes them.
struct Rotation
{
    Vec3 axis = Vec3::UnitX();
    double degrees = 0.0;
};

/// "x:15", "y:-30" or "AX,AY,AZ:DEG".
Rotation parse_rotation(std::string_view option, std::string_view text);

/// "linear", "sigmoid", "sigmoid:A,B", "smoothstep", "none".
Falloff parse_falloff(std::string_view option, std::string_view text);

/// The enum value named `text` (see names.h).
template <class Enum>
Enum parse_enum(std::string_view option, std::string_view text)
{
    if (const auto value = from_string<Enum>(text))
        return *value;
    throw InvalidInput(std::string(option) + " '" + std::string(text) + "': expected " +
                       names_of<Enum>());
}

/// "sigmoid:56,12" for the sigmoid, the kind's name otherwise.
std::string falloff_name(const Falloff& f);

/// The deformation options as the driver's JSON records name them (deform's `--report`, bench's
/// configuration): every choice of `DeformationOptions` but the volumetric graph's parameters.
nlohmann::json options_json(const DeformationOptions& o);

/// The deformation options as `deform`'s flags, every choice spelled out (the volumetric
/// graph's only for `Method::Volumetric`, and only where they differ from the defaults), so
/// that a printed command line reproduces the session: "--weights cotan --normalization row …".
std::string option_flags(const DeformationOptions& o);

}  // namespace lapdeform::cli
