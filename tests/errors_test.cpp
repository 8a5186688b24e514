// The messages' one-line rule: what the user or a file gave is escaped and bounded wherever a
// message quotes it, and a refusal that does not fit in memory names the options that shrink it
// in each front end's spelling.

#include "temp_dir.h"

#include "detail/constrained_system.h"

#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/options/edit_table.h>
#include <lapdeform/options/option_table.h>
#include <lapdeform/selection.h>
#include <lapdeform/shapes.h>

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace lapdeform;
using lapdeform::test::TempDir;

// A line break, a carriage return and a raw control byte, as a user's text or a file may hold.
const std::string kHostile = std::string("a\nb\rc") + '\x01' + "d";

// Whether `message` is one line of printable text: no byte below 0x20, no DEL.
// No ASCII control byte, no C1 control, no U+2028 or U+2029: what `printable` escapes.
bool one_line(const std::string& message)
{
    for (std::size_t k = 0; k < message.size(); ++k)
    {
        const auto byte = [&](std::size_t i) { return i < message.size() ? static_cast<unsigned char>(message[i]) : 0u; };
        if (byte(k) < 0x20 || byte(k) == 0x7f || (byte(k) == 0xc2 && byte(k + 1) >= 0x80 && byte(k + 1) < 0xa0) ||
            (byte(k) == 0xe2 && byte(k + 1) == 0x80 && (byte(k + 2) == 0xa8 || byte(k + 2) == 0xa9)))
            return false;
    }
    return true;
}

std::string refusal(const std::function<void()>& action)
{
    try
    {
        action();
    }
    catch (const Error& e)
    {
        return e.what();
    }
    ADD_FAILURE() << "accepted";
    return {};
}

TEST(Printable, EscapesControlBytesAndKeepsText)
{
    EXPECT_EQ(printable("plain text, with 'quotes' and a C:\\path"), "plain text, with 'quotes' and a C:\\path");
    EXPECT_EQ(printable(kHostile), "a\\nb\\rc\\x01d");
    EXPECT_EQ(printable(std::string("tab\there") + '\x7f' + '\x1b'), "tab\\there\\x7F\\x1B");
    EXPECT_EQ(printable(std::string("nul") + '\0' + "end"), "nul\\x00end");
    EXPECT_EQ(quote(kHostile), "'a\\nb\\rc\\x01d'");
}

TEST(Printable, KeepsValidUtf8AndEscapesEveryInvalidByte)
{
    // α (2 bytes), € (3), 😀 (4): kept as they are.
    EXPECT_EQ(printable("\xCE\xB1 \xE2\x82\xAC \xF0\x9F\x98\x80"), "\xCE\xB1 \xE2\x82\xAC \xF0\x9F\x98\x80");
    EXPECT_EQ(printable("\xFF"), "\\xFF");                 // never in UTF-8
    EXPECT_EQ(printable("\x80x"), "\\x80x");               // a continuation byte alone
    EXPECT_EQ(printable("\xC0\x80"), "\\xC0\\x80");        // an overlong NUL
    EXPECT_EQ(printable("\xE2\x82"), "\\xE2\\x82");        // a sequence cut short
    EXPECT_EQ(printable("\xED\xA0\x80"), "\\xED\\xA0\\x80"); // a UTF-16 surrogate
    EXPECT_EQ(printable("\xF4\x90\x80\x80"), "\\xF4\\x90\\x80\\x80"); // beyond U+10FFFF
    // Valid, but line breaks to some readers: NEL, another C1 control, U+2028 and U+2029.
    EXPECT_EQ(printable("a\xC2\x85" "b\xC2\x9F"), "a\\u0085b\\u009F");
    EXPECT_EQ(printable("\xE2\x80\xA8|\xE2\x80\xA9"), "\\u2028|\\u2029");
    EXPECT_EQ(printable("\xC2\xA0\xE2\x80\xA6"), "\xC2\xA0\xE2\x80\xA6");  // a no-break space, an ellipsis
}

TEST(Printable, CutsLongTextAtACharacterWithAnEllipsis)
{
    const std::string ellipsis = "\xE2\x80\xA6";
    EXPECT_EQ(printable(std::string(10, 'x'), 10), std::string(10, 'x'));
    EXPECT_EQ(printable(std::string(11, 'x'), 10), std::string(10, 'x') + ellipsis);
    // 'x' then three-byte characters: the cut never splits one, nor an escape.
    std::string euros = "x";
    for (int k = 0; k < 5; ++k)
        euros += "\xE2\x82\xAC";
    EXPECT_EQ(printable(euros, 8), "x\xE2\x82\xAC\xE2\x82\xAC" + ellipsis);
    EXPECT_EQ(printable("ab\ncd", 3), "ab" + ellipsis);
    const std::string long_text(100000, 'y');
    EXPECT_LE(printable(long_text).size(), 160 + ellipsis.size());
}

TEST(OneLine, ASelectionQuotedInARefusal)
{
    const std::string message = refusal([] { (void)parse_selection("sphere:" + kHostile); });
    EXPECT_TRUE(one_line(message)) << message;
    EXPECT_NE(message.find("sphere:a\\nb\\rc\\x01d"), std::string::npos) << message;

    const Shape bar = make_bar();
    const std::string group = refusal([&] { (void)select_vertices("group:" + kHostile, bar.mesh, bar.groups); });
    EXPECT_TRUE(one_line(group)) << group;
    EXPECT_NE(group.find("no group 'a\\nb\\rc\\x01d'"), std::string::npos) << group;

    // An id file's token, too large for an index and ending in a control byte (found by fuzz_ids).
    std::istringstream ids("99999999999999999999999\x0e\n");
    const std::string id = refusal([&] { (void)read_vertex_ids(ids, "ids.txt", 10); });
    EXPECT_TRUE(one_line(id)) << id;
    EXPECT_NE(id.find("ids.txt: line 1: vertex index 99999999999999999999999\\x0E out of range"),
              std::string::npos) << id;
}

TEST(OneLine, AnOptionValueQuotedInARefusal)
{
    for (const char* key : {"handle_weight", "weights", "rotation_iterations", "falloff"})
    {
        SCOPED_TRACE(key);
        const std::string message =
            refusal([&] { (void)options::options_from({{key, kHostile}}, "deform", options::Naming::Flag); });
        EXPECT_TRUE(one_line(message)) << message;
        EXPECT_NE(message.find("'a\\nb\\rc\\x01d'"), std::string::npos) << message;
    }
}

TEST(OneLine, AnObjGroupNameInARefusal)
{
    const TempDir dir;
    // A group whose name holds a control byte: the reader keeps it; a message that lists it
    // escapes it.
    const std::string name = std::string("odd") + '\x01' + "name";
    {
        std::ofstream out(dir / "grouped.obj", std::ios::binary);
        out << "v 0 0 0\nv 1 0 0\nv 0 1 0\ng " << name << "\nf 1 2 3\n";
    }
    const MeshFile file = read_mesh(dir / "grouped.obj");
    ASSERT_EQ(file.groups.names, std::vector<std::string>{name});
    const std::string listed = refusal([&] { (void)file.groups.vertices(file.mesh, "other\nline"); });
    EXPECT_TRUE(one_line(listed)) << listed;
    EXPECT_NE(listed.find("no group 'other\\nline'; the groups are odd\\x01name"), std::string::npos) << listed;

    // The writer refuses a name that would not read back, quoting it on one line.
    FaceGroups groups = file.groups;
    groups.names = {kHostile};
    const std::string written = refusal([&] { write_mesh(dir / "out.obj", file.mesh, groups); });
    EXPECT_TRUE(one_line(written)) << written;
    EXPECT_NE(written.find("group name 'a\\nb\\rc\\x01d' would not read back"), std::string::npos) << written;
}

TEST(OneLine, APathInARefusal)
{
    const TempDir dir;
    const std::filesystem::path missing = dir / ("no" + kHostile + ".obj");
    const std::string read = refusal([&] { (void)read_mesh(missing); });
    EXPECT_TRUE(one_line(read)) << read;
    EXPECT_NE(read.find("noa\\nb\\rc\\x01d.obj: cannot open"), std::string::npos) << read;

    const std::string extension = refusal([&] { (void)read_mesh(dir / ("mesh." + kHostile)); });
    EXPECT_TRUE(one_line(extension)) << extension;

    const std::string ids = refusal([&] {
        const Shape bar = make_bar();
        (void)select_vertices("ids:" + (dir / kHostile).string(), bar.mesh, bar.groups);
    });
    EXPECT_TRUE(one_line(ids)) << ids;
    EXPECT_NE(ids.find("a\\nb\\rc\\x01d"), std::string::npos) << ids;
}

TEST(TooLarge, NamesTheChangesInEachFrontEndsSpelling)
{
    const TooLargeError e("the Cholesky factor needs an estimated 2 GiB",
                          {{"constraints", "hard"}, {"roi", ""}, {"graph_energy", "edges"},
                           {"graph.max_shell_vertices", ""}});
    EXPECT_EQ(std::string(e.what()),
              "the Cholesky factor needs an estimated 2 GiB; it shrinks with constraints = hard, a region "
              "of interest, graph_energy = edges or a smaller graph.max_shell_vertices");
    EXPECT_EQ(options::too_large_message(e, options::Naming::Flag),
              "the Cholesky factor needs an estimated 2 GiB; it shrinks with --constraints hard, --roi SEL, "
              "--graph-energy edges or a smaller --shell-vertices N");
    EXPECT_EQ(options::too_large_message(e, options::Naming::Key),
              "the Cholesky factor needs an estimated 2 GiB; it shrinks with constraints='hard', roi=SEL, "
              "graph_energy='edges' or a smaller shell_vertices");
    EXPECT_EQ(options::too_large_message(TooLargeError("too large", {}), options::Naming::Flag), "too large");
}

// What the Deformer suggests for a factor that does not fit follows its options, and every
// field it names is one the option or edit table can spell.
TEST(TooLarge, SuggestsWhatTheOptionsLeaveToChange)
{
    const auto fields = [](const DeformationOptions& o) {
        std::vector<std::string> named;
        for (const OptionChange& c : detail::shrinking_changes(o))
        {
            named.push_back(c.field + (c.value.empty() ? "" : "=" + c.value));
            EXPECT_TRUE(options::find_field(c.field) != nullptr || options::find_edit_key(c.field) != nullptr)
                << c.field;
        }
        return named;
    };
    DeformationOptions o;
    o.constraints = ConstraintMode::Soft;
    o.method = Method::Surface;
    EXPECT_EQ(fields(o), (std::vector<std::string>{"constraints=hard", "roi"}));
    o.constraints = ConstraintMode::Hard;
    o.method = Method::Volumetric;
    o.graph_energy = GraphEnergy::Laplacian;
    EXPECT_EQ(fields(o), (std::vector<std::string>{"roi", "graph_energy=edges", "graph.max_shell_vertices"}));
    o.graph_energy = GraphEnergy::Edges;
    EXPECT_EQ(fields(o), (std::vector<std::string>{"roi", "graph.max_shell_vertices"}));
}

}  // namespace
