#pragma once
// What the file-reading fuzz targets share: a temporary file per process, rewritten with each
// input, because the readers take a path (they map or read the whole file themselves).

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

namespace lapdeform::fuzz {

/// \return the path of this process's temporary file with `extension`, holding `data`.
inline std::filesystem::path write_input(const std::uint8_t* data, std::size_t size,
                                         const std::string& extension)
{
    static const std::filesystem::path dir = std::filesystem::temp_directory_path();
    const std::filesystem::path path =
        dir / ("lapdeform_fuzz_" + std::to_string(::getpid()) + extension);
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (file == nullptr || (size > 0 && std::fwrite(data, 1, size, file) != size))
        std::abort();  // the fuzzing machine, not the input, is broken
    std::fclose(file);
    return path;
}

/// Removes the temporary files when the process ends normally.
struct Cleanup
{
    ~Cleanup()
    {
        for (const char* extension : {".obj", ".off", ".ply", ".stl"})
        {
            std::error_code ec;
            std::filesystem::remove(std::filesystem::temp_directory_path() /
                                        ("lapdeform_fuzz_" + std::to_string(::getpid()) + extension),
                                    ec);
        }
    }
};

}  // namespace lapdeform::fuzz
