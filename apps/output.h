#pragma once
// What the driver's commands share for their output: paths, all-or-nothing writes, timing and
// formatting.

#include <lapdeform/options/edit_table.h>
#include <lapdeform/options/option_table.h>

#include <nlohmann/json_fwd.hpp>

#include <chrono>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

namespace lapdeform::cli {

using Clock = std::chrono::steady_clock;

/// Milliseconds from `start` to now.
double milliseconds_since(Clock::time_point start);

/// "12.34 ms" or "1.234 s".
std::string format_ms(double ms);

/// `value` with six significant digits ("%.6g").
std::string format_number(double value);

using options::format_exact;  ///< the shortest text that reads back as exactly the value

/// `json` as the driver writes it: indented by two spaces, with a final newline; bytes that are
/// not UTF-8 (a file name in Latin-1) become U+FFFD, so that a record never fails on a name.
std::string format_json(const nlohmann::json& json);

/// The median of `values` (the mean of the middle two for an even count); 0 when empty.
double median(std::vector<double> values);

using options::frame_paths;  ///< the output files of an edit of N frames

/// The files one command writes, checked before any work and written all or none.
///
/// `add` checks a target: not the input (also through links and `..`), not a directory, in an
/// existing directory, not named twice. `write` writes a target's content into a hidden
/// temporary file beside it; `commit` renames every written file over its target. Files
/// staged but not committed are removed when the object goes, so a failure half-way leaves the
/// previous outputs as they were.
class Outputs
{
  public:
    explicit Outputs(std::filesystem::path input) : input_(std::move(input)) {}
    ~Outputs();
    Outputs(const Outputs&) = delete;
    Outputs& operator=(const Outputs&) = delete;

    /// Checks `target`, named by `option` in errors; `mesh` also requires a mesh extension.
    /// \throw InvalidInput naming `option` and `target`.
    void add(const std::filesystem::path& target, const char* option, bool mesh);

    /// Writes `target` (which `add` accepted) until `commit`: `writer` is given the temporary
    /// file to write instead.
    /// \throw IoError as `writer` does, naming `target` rather than the temporary file.
    void write(const std::filesystem::path& target,
               const std::function<void(const std::filesystem::path&)>& writer);

    /// `write` for text: `writer` is given a stream into the temporary file.
    /// \throw IoError naming `target` when the file cannot be written; what `writer` throws
    ///        passes through.
    void write_stream(const std::filesystem::path& target,
                      const std::function<void(std::ostream&)>& writer);

    /// `write_stream` of `format_json(json)`.
    /// \throw IoError naming `target`.
    void write_json(const std::filesystem::path& target, const nlohmann::json& json);

    /// Renames every staged file over its target.
    /// \throw IoError naming the target a rename fails for.
    void commit();

  private:
    std::filesystem::path stage(const std::filesystem::path& target);

    std::filesystem::path input_;
    std::vector<std::filesystem::path> targets_;
    std::vector<std::pair<std::filesystem::path, std::filesystem::path>> staged_;  // temp, target
};

}  // namespace lapdeform::cli
