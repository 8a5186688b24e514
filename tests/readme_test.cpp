// The README shows the library example as it is compiled, and the headers cite sections of
// docs/method.md that exist: documents and code must not drift apart.

#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

namespace {

std::string read_text(const std::filesystem::path& p)
{
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// The anchors of docs/method.md: GitHub's ids of its (ASCII) headings (lower case, punctuation
// dropped, spaces as hyphens) and explicit `<a id="…">` ids.
std::set<std::string> method_anchors(const std::string& text)
{
    std::set<std::string> anchors;
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);)
    {
        if (line.rfind('#', 0) == 0)
        {
            const std::size_t start = line.find_first_not_of('#');
            std::string id;
            for (char c : line.substr(start + 1))
                if (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')
                    id += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
                else if (c == ' ')
                    id += '-';
            anchors.insert(id);
        }
        static const std::regex explicit_id("<a id=\"([^\"]+)\">");
        for (std::sregex_iterator m(line.begin(), line.end(), explicit_id), end; m != end; ++m)
            anchors.insert((*m)[1]);
    }
    return anchors;
}

// Headers cite docs/method.md#anchor: every cited section must exist.
TEST(Readme, HeadersCiteSectionsOfTheMethodThatExist)
{
    const std::filesystem::path root(LAPDEFORM_SOURCE_DIR);
    const std::set<std::string> anchors = method_anchors(read_text(root / "docs/method.md"));
    ASSERT_FALSE(anchors.empty());
    static const std::regex citation("docs/method\\.md#([A-Za-z0-9_-]+)");
    int citations = 0;
    for (const auto& entry : std::filesystem::directory_iterator(root / "lib/include/lapdeform"))
    {
        const std::string text = read_text(entry.path());
        for (std::sregex_iterator m(text.begin(), text.end(), citation), end; m != end; ++m, ++citations)
            EXPECT_TRUE(anchors.count((*m)[1])) << entry.path().filename().string() << " cites docs/method.md#"
                                                << (*m)[1] << ", which docs/method.md does not have";
    }
    EXPECT_GT(citations, 0);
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
