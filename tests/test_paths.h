#pragma once
/// \file test_paths.h
/// Where the tests find the shared third-party meshes, which are not part of the repository.

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>

/// What a test prints when it skips because a shared mesh is not available.
inline constexpr const char* shared_meshes_hint =
    "set LAPDEFORM_MESHES to the directory of the shared test meshes";

/// \return the path of the shared mesh `name` when the environment variable LAPDEFORM_MESHES
///         names a directory holding it; nothing otherwise (callers then GTEST_SKIP()).
inline std::optional<std::filesystem::path> shared_mesh(const std::string& name)
{
    const char* dir = std::getenv("LAPDEFORM_MESHES");
    if (dir == nullptr || *dir == '\0')
        return std::nullopt;
    std::filesystem::path path = std::filesystem::path(dir) / name;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        return std::nullopt;
    return path;
}
