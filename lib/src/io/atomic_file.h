#pragma once
// Writing a file through a temporary next to it: every write, the fsync and the close checked,
// then the rename; the temporaries are named so that a signal handler and later runs can find
// them (the rule is in mesh_io.h, at write_atomically).

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>

namespace lapdeform::io {

/// Writes `path` by calling `write` on a binary stream into a new temporary file beside it,
/// then flushes, fsyncs, closes and renames it over `path`. Messages name `name`, never the
/// temporary. Removes stale temporaries of dead lapdeform processes in the same directory first.
/// \throw IoError when the temporary cannot be created, a write, the fsync, the close or the
///        rename fails (the temporary is then removed); what `write` throws passes through.
void write_file_atomically(const std::filesystem::path& path, const std::string& name,
                           const std::function<void(std::ostream&)>& write);

/// \return the process id in `filename` when it is the name of a temporary of
///         `write_file_atomically` (".NAME.lapdeform-PID-N.tmp"), 0 otherwise.
long temporary_owner(const std::string& filename);

}  // namespace lapdeform::io
