#pragma once
// Parsing of the driver's option values. Every error is an InvalidInput that names the option
// and the value, so it prints as one line.

#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>
#include <lapdeform/options/option_table.h>
#include <lapdeform/report/records.h>

#include <string>
#include <string_view>

namespace lapdeform::cli {

using options::falloff_name;
using options::option_flags;
using options::parse_enum;
using options::parse_falloff;
using options::parse_number;
using options::parse_rotation;
using options::parse_vec3;
using options::Rotation;
using report::options_json;  ///< the options as the driver's JSON records name them

}  // namespace lapdeform::cli
