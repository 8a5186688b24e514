// The README shows the library example as it is compiled, the headers cite sections of
// docs/method.md that exist, and the commands of the README and the driver guide run as written:
// documents and code must not drift apart.

#include "driver_helpers.h"
#include "temp_dir.h"

#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace
{

using lapdeform::test::read_text;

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
        for (std::sregex_iterator m(text.begin(), text.end(), citation), end; m != end;
             ++m, ++citations)
            EXPECT_TRUE(anchors.count((*m)[1]))
                << entry.path().filename().string() << " cites docs/method.md#" << (*m)[1]
                << ", which docs/method.md does not have";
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

// --- the documents' commands, run as a user runs them -----------------------------------------

// A command block: a Markdown block indented by four spaces, outside fences, that starts with a
// command (not a synopsis or a sample of output); `line` is its first line in the document.
struct CommandBlock
{
    int line = 0;
    std::string text;
};

bool starts_with(const std::string& s, const std::string& prefix)
{
    return s.rfind(prefix, 0) == 0;
}

bool is_command(const std::string& first_line)
{
    for (const char* prefix : {"build/apps/lapdeform ", "scripts/", ".ci/", "python3 ", "cmake ",
                               "printf ", "xvfb-run ", "mkdir ", "LAPDEFORM_MESHES="})
        if (starts_with(first_line, prefix))
            return true;
    return false;
}

std::vector<CommandBlock> command_blocks(const std::string& markdown)
{
    std::vector<CommandBlock> blocks;
    std::istringstream lines(markdown);
    bool fenced = false;
    bool after_blank = true;
    CommandBlock current;
    int number = 0;
    auto finish = [&]
    {
        if (!current.text.empty() && is_command(current.text))
            blocks.push_back(current);
        current = {};
    };
    for (std::string line; std::getline(lines, line);)
    {
        ++number;
        if (starts_with(line, "```"))
            fenced = !fenced;
        const bool indented = !fenced && starts_with(line, "    ");
        if (indented && (after_blank || !current.text.empty()))
        {
            if (current.text.empty())
                current.line = number;
            current.text += line.substr(4) + "\n";
        }
        else
            finish();
        after_blank = line.find_first_not_of(' ') == std::string::npos;
    }
    finish();
    return blocks;
}

// The shell's commands of a block: its lines with their `\` continuations joined, each split at
// ` && `.
std::vector<std::string> commands_of(const CommandBlock& block)
{
    std::vector<std::string> commands;
    std::string logical;
    std::istringstream lines(block.text);
    for (std::string line; std::getline(lines, line);)
    {
        if (!line.empty() && line.back() == '\\')
        {
            logical += line.substr(0, line.size() - 1);
            continue;
        }
        logical += line;
        for (std::size_t start = 0;;)
        {
            const std::size_t end = logical.find(" && ", start);
            commands.push_back(logical.substr(start, end - start));
            if (end == std::string::npos)
                break;
            start = end + 4;
        }
        logical.clear();
    }
    return commands;
}

bool is_executable(const std::filesystem::path& p)
{
    return std::filesystem::is_regular_file(p) && ::access(p.c_str(), X_OK) == 0;
}

// The set-up commands, which install packages, build or run for many minutes, are checked for
// their shape: what they name exists. \return whether `command` is one (`reason` says what is
// wrong with it, empty when it holds).
bool is_setup(const std::string& command, const std::filesystem::path& root, std::string& reason)
{
    static const std::regex script(
        R"(^(?:LAPDEFORM_MESHES=\S+ )?((?:scripts|\.ci)/[A-Za-z0-9_-]+)(?: build)?$)");
    static const std::regex configure(R"(^cmake -S \. -B build( -D\S+)*$)");
    static const std::regex build(R"(^cmake --build build( -j2)?$)");
    static const std::regex venv(R"(^python3 -m venv --system-site-packages \.venv$)");
    static const std::regex pip(R"(^\.venv/bin/pip install --no-build-isolation \.$)");
    std::smatch m;
    if (std::regex_match(command, m, script))
    {
        if (!is_executable(root / m[1].str()))
            reason = m[1].str() + " is not an executable of the checkout";
        return true;
    }
    if (std::regex_match(command, configure) || std::regex_match(command, build))
    {
        if (!std::filesystem::exists(root / "CMakeLists.txt"))
            reason = "the checkout has no CMakeLists.txt";
        return true;
    }
    if (std::regex_match(command, venv) || std::regex_match(command, pip))
    {
        if (!std::filesystem::exists(root / "pyproject.toml"))
            reason = "the checkout has no pyproject.toml";
        return true;
    }
    return false;
}

// Runs every command block of `document` (relative to the checkout) in order, in a directory laid
// out as a checkout beside `../shared/meshes`: `meshes`, `scripts` and `examples` of the source
// tree, `build` the build tree, and `../shared/meshes` the directory LAPDEFORM_MESHES names. A
// block that reads the shared meshes is skipped when they are absent, one that draws when the
// driver was built without the renderer or the viewer (or xvfb-run is missing).
void run_command_blocks(const std::string& document, std::size_t expected_blocks)
{
    const std::filesystem::path root(LAPDEFORM_SOURCE_DIR);
    const std::vector<CommandBlock> blocks = command_blocks(read_text(root / document));
    ASSERT_GE(blocks.size(), expected_blocks)
        << document << " has fewer command blocks than it had";

    lapdeform::test::TempDir sandbox;
    const std::filesystem::path checkout = sandbox / "lapdeform";
    std::filesystem::create_directories(checkout);
    for (const char* entry : {"meshes", "scripts", "examples"})
        std::filesystem::create_directory_symlink(root / entry, checkout / entry);
    std::filesystem::create_directory_symlink(LAPDEFORM_BINARY_DIR, checkout / "build");
    const char* meshes = std::getenv("LAPDEFORM_MESHES");
    const bool have_meshes =
        meshes != nullptr && *meshes != '\0' && std::filesystem::is_directory(meshes);
    if (have_meshes)
    {
        std::filesystem::create_directories(sandbox / "shared");
        std::filesystem::create_directory_symlink(std::filesystem::absolute(meshes),
                                                  sandbox / "shared/meshes");
    }
    const std::string help = lapdeform::test::run_driver(checkout, "--help").out;
    const bool can_render = help.find("render") != std::string::npos;
    const bool can_view = help.find("(unavailable in this build)") == std::string::npos &&
                          std::system("command -v xvfb-run > /dev/null 2>&1") == 0;

    int ran = 0;
    for (const CommandBlock& block : blocks)
    {
        const std::string where = document + ":" + std::to_string(block.line);
        if (!have_meshes && block.text.find("../shared/meshes") != std::string::npos)
        {
            std::cout << "[ SKIPPED  ] " << where
                      << ": needs ../shared/meshes (set LAPDEFORM_MESHES)\n";
            continue;
        }
        if ((!can_render && block.text.find("lapdeform render") != std::string::npos) ||
            (!can_view && block.text.find("lapdeform view") != std::string::npos))
        {
            std::cout << "[ SKIPPED  ] " << where
                      << ": this build cannot draw (or xvfb-run is missing)\n";
            continue;
        }
        for (const std::string& command : commands_of(block))
        {
            std::string reason;
            if (is_setup(command, root, reason))
            {
                EXPECT_TRUE(reason.empty()) << where << ": `" << command << "`: " << reason;
                continue;
            }
            // The renderer's drivers keep allocations past exit (see tests/CMakeLists.txt): a
            // sanitized build's commands run without the leak check, which proves nothing here.
            const std::filesystem::path log = sandbox / "output.txt";
            const std::string shell = "cd '" + checkout.string() +
                                      "' && LSAN_OPTIONS=detect_leaks=0 sh -c '" +
                                      std::regex_replace(command, std::regex("'"), "'\\''") +
                                      "' > '" + log.string() + "' 2>&1 < /dev/null";
            const int status = std::system(shell.c_str());
            const std::string output = read_text(log);
            const bool succeeded = WIFEXITED(status) && WEXITSTATUS(status) == 0;
            EXPECT_TRUE(succeeded)
                << where << ": `" << command << "` failed:\n"
                << output.substr(output.size() > 2000 ? output.size() - 2000 : 0);
            ++ran;
        }
    }
    if (ran == 0)
        GTEST_SKIP() << document << ": no command block could run here";
}

// Every command of the README runs as written (and a set-up command names what exists).
TEST(Readme, EveryCommandBlockRuns)
{
    run_command_blocks("README.md", 4);
}

// The driver guide's examples run as written, in order, each on what the ones before it wrote.
TEST(Readme, TheDriverGuidesCommandsRun)
{
    run_command_blocks("docs/driver.md", 6);
}

} // namespace
