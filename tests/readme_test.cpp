// The README shows the library example as it is compiled: the two must not drift apart.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

std::string read_text(const std::filesystem::path& p)
{
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

TEST(Readme, ShowsTheCompiledExampleVerbatim)
{
    const std::filesystem::path root(LAPDEFORM_SOURCE_DIR);
    const std::string example = read_text(root / "examples/bend_bar.cpp");
    ASSERT_FALSE(example.empty());
    EXPECT_NE(read_text(root / "README.md").find("```cpp\n" + example + "```"), std::string::npos)
        << "paste examples/bend_bar.cpp into README.md";
}

}  // namespace
