#pragma once
// What the driver's commands share for their output: all-or-nothing writes (lapdeform/outputs.h),
// timing (lapdeform/timing.h) and the formatting of numbers and JSON.

#include <lapdeform/options/edit_table.h>
#include <lapdeform/options/option_table.h>
#include <lapdeform/outputs.h>
#include <lapdeform/timing.h>

#include <nlohmann/json_fwd.hpp>

#include <filesystem>
#include <string>

namespace lapdeform::cli {

using options::format_exact;   ///< the shortest text that reads back as exactly the value
using options::format_number;  ///< six significant digits

/// `json` as the driver writes it: indented by two spaces, with a final newline; bytes that are
/// not UTF-8 (a file name in Latin-1) become U+FFFD, so that a record never fails on a name.
std::string format_json(const nlohmann::json& json);

/// Stages `format_json(json)` for `target` in `outputs` (which `add` accepted).
/// \throw IoError naming `target`.
void write_json(Outputs& outputs, const std::filesystem::path& target, const nlohmann::json& json);

using options::frame_paths;  ///< the output files of an edit of N frames

}  // namespace lapdeform::cli
