#pragma once
// A fresh directory for one test, removed with everything in it afterwards.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

namespace lapdeform::test {

class TempDir
{
  public:
    /// A directory named after the running test, the process and a random number, so tests
    /// run in parallel (and forked children) never share one.
    TempDir()
    {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        std::random_device entropy;
        path_ = std::filesystem::temp_directory_path() /
                ("lapdeform_" + std::string(info->name()) + "_" + std::to_string(::getpid()) + "_" +
                 std::to_string(entropy()));
        std::filesystem::create_directories(path_);
    }
    ~TempDir()
    {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

    /// \return the names of the files in the directory, sorted.
    std::vector<std::string> entries() const
    {
        std::vector<std::string> names;
        for (const auto& e : std::filesystem::directory_iterator(path_))
            names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }

  private:
    std::filesystem::path path_;
};

}  // namespace lapdeform::test
