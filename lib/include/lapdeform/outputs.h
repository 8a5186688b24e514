#pragma once
/// \file
/// The files one command writes, checked before any work and each written whole: what the
/// driver, the batch runner and the viewer share, so that an output is either the previous file
/// or the whole new one, and never the input.

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace lapdeform {

/// `path` made absolute, with `.`, `..` and links resolved as far as it exists: two paths that
/// name one file (the input given twice, or through a link) resolve alike.
std::filesystem::path resolved_path(const std::filesystem::path& path);

/// Why `target` cannot be written as an output of a command that reads `input`, or nothing: it
/// is the input (also through links and `..`), a directory, or in a directory that does not
/// exist; with `mesh`, its extension is not one `write_mesh` knows. The reason starts with
/// `what` and the target in quotes ("--output 'a.obj': is a directory").
std::optional<std::string> output_refusal(const std::filesystem::path& target,
                                          const std::filesystem::path& input, bool mesh,
                                          const std::string& what);

/// The files one command writes, checked before any work and each written whole.
///
/// `add` checks a target; `write` writes its content into a hidden temporary file beside it;
/// `commit` renames every written file over its target. Files staged but not committed are
/// removed when the object goes, so a failure while writing leaves every previous output as it
/// was; only a rename that fails inside `commit` leaves the targets renamed before it replaced.
class Outputs
{
  public:
    /// Outputs of a command that reads `input` (the one path no target may resolve to).
    explicit Outputs(std::filesystem::path input) : input_(std::move(input)) {}
    ~Outputs();
    Outputs(const Outputs&) = delete;
    Outputs& operator=(const Outputs&) = delete;

    /// Checks `target` as `output_refusal` does and that no earlier `add` named it; `option`
    /// names it in errors; `mesh` also requires a mesh extension.
    /// \throw InvalidInput naming `option` and `target`.
    void add(const std::filesystem::path& target, const char* option, bool mesh);

    /// Writes `target` (which `add` accepted) until `commit`: `writer` is given the temporary
    /// file to write instead.
    /// \throw IoError or InvalidInput as `writer` does, naming `target` rather than the
    ///        temporary file.
    void write(const std::filesystem::path& target,
               const std::function<void(const std::filesystem::path&)>& writer);

    /// `write` for text: `writer` is given a stream into the temporary file.
    /// \throw IoError naming `target` when the file cannot be written; what `writer` throws
    ///        passes through.
    void write_stream(const std::filesystem::path& target,
                      const std::function<void(std::ostream&)>& writer);

    /// Renames every staged file over its target, in the order they were written.
    /// \throw IoError naming the target a rename fails for (the earlier ones are replaced, it
    ///        and the later ones are not).
    void commit();

  private:
    std::filesystem::path stage(const std::filesystem::path& target);

    std::filesystem::path input_;
    std::vector<std::filesystem::path> targets_;
    std::vector<std::pair<std::filesystem::path, std::filesystem::path>> staged_;  // temp, target
};

}  // namespace lapdeform
