// Offscreen pictures: what the camera frames, the colours the map gives, the PNG files, the
// driver's `render` command and `--picture` options. Runs headless (EGL, llvmpipe).

#include "driver_helpers.h"
#include "test_meshes.h"

#include <lapdeform/colormap.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/render.h>
#include <lapdeform/shapes.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace lapdeform {
namespace {

namespace fs = std::filesystem;

// Rasterisers may differ by a unit or two per channel in interpolated colours.
constexpr int kColorTolerance = 3;

const Rgb kWhite{255, 255, 255};

// One renderer for the whole file: creating an EGL context takes tens of milliseconds.
Renderer& renderer()
{
    static Renderer r;
    return r;
}

Panel panel_of(const Mesh& mesh)
{
    return {positions(mesh), triangles(mesh), {}, {}, {}};
}

void expect_color_near(const Rgb& actual, const Rgb& expected, int tolerance)
{
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(actual[c], expected[c], tolerance) << "channel " << c;
}

// A square [−1, 1]² in the z = 0 plane, facing +z, with `value(x)` at its vertices.
Panel square(double left_value, double right_value)
{
    Mesh grid = make_grid(1, 1, 2.0);
    Positions x = positions(grid);
    x.col(0).array() -= 1.0;
    x.col(1).array() -= 1.0;
    Panel p{x, triangles(grid), {}, {}, {}};
    for (Eigen::Index v = 0; v < x.rows(); ++v)
        p.scalar.push_back(x(v, 0) < 0 ? left_value : right_value);
    return p;
}

TEST(Render, SphereCentredShadesTheCentreAndLeavesTheCorners)
{
    Scene scene;
    scene.panels.push_back(panel_of(make_icosphere(3)));
    RenderOptions o;
    o.width = 120;
    o.height = 100;
    const Image image = renderer().render(scene, o);
    ASSERT_EQ(image.width, 120);
    ASSERT_EQ(image.height, 100);
    ASSERT_EQ(image.rgba.size(), 120u * 100u * 4u);
    const Rgb centre = image.at(60, 50);
    EXPECT_NE(centre, kWhite);
    // Lit from the front: the centre is close to the surface colour, not dark.
    EXPECT_GT(centre[0], 150);
    for (const auto& [x, y] : {std::pair{0, 0}, std::pair{119, 0}, std::pair{0, 99}, std::pair{119, 99}})
        EXPECT_EQ(image.at(x, y), kWhite) << x << "," << y;
    // The sphere fills the height but for the margin: the rows just inside it are covered,
    // the rows in the margin are not.
    const int margin = static_cast<int>(o.margin * o.height);
    EXPECT_EQ(image.at(60, margin - 2), kWhite);
    EXPECT_NE(image.at(60, margin + 3), kWhite);
    EXPECT_NE(image.at(60, o.height - margin - 4), kWhite);
}

TEST(Render, UnlitScalarsShowTheColourMapsEnds)
{
    Scene scene;
    scene.panels = {square(0.0, 0.0), square(1.0, 1.0), square(0.0, 1.0)};
    RenderOptions o;
    o.width = 3 * 100 + 110;  // three panels and the colour bar
    o.height = 100;
    o.lighting = false;
    const Image image = renderer().render(scene, o);
    expect_color_near(image.at(50, 50), viridis(0.0), kColorTolerance);
    expect_color_near(image.at(150, 50), viridis(1.0), kColorTolerance);
    // The third square goes from 0 on its left to 1 on its right: the colour map of the
    // interpolated value, not a blend of the two ends' colours.
    const Rgb middle = image.at(250, 50);
    expect_color_near(middle, viridis(0.5), kColorTolerance + 2);
    const Rgb blend{static_cast<std::uint8_t>((viridis(0.0)[0] + viridis(1.0)[0]) / 2),
                    static_cast<std::uint8_t>((viridis(0.0)[1] + viridis(1.0)[1]) / 2),
                    static_cast<std::uint8_t>((viridis(0.0)[2] + viridis(1.0)[2]) / 2)};
    EXPECT_GT(std::abs(middle[0] - blend[0]) + std::abs(middle[1] - blend[1]), 40);
    // The colour bar: viridis 1 at its top row, 0 at its bottom row (drawn exactly).
    const int bar_x = 300 + 8 + 5;
    EXPECT_EQ(image.at(bar_x, 100 / 5), viridis(1.0));
    EXPECT_EQ(image.at(bar_x, 100 - 100 / 5 - 1), viridis(0.0));
}

TEST(Render, HighlightedVerticesTakeTheHighlightColour)
{
    Panel p = square(0.0, 0.0);
    p.scalar.clear();
    for (int v = 0; v < 4; ++v)
        p.highlight.push_back(v);
    Scene scene;
    scene.panels = {p};
    RenderOptions o;
    o.width = o.height = 64;
    o.lighting = false;
    expect_color_near(renderer().render(scene, o).at(32, 32), o.highlight, kColorTolerance);
}

TEST(Render, PanelsShareOneFrame)
{
    // The same sphere twice, and once shifted by +x with a second panel holding the original:
    // equal panels give equal halves; the shifted one is framed with the other.
    Scene same;
    same.panels = {panel_of(make_icosphere(2)), panel_of(make_icosphere(2))};
    RenderOptions o;
    o.width = 200;
    o.height = 100;
    const Image twins = renderer().render(same, o);
    for (int y = 0; y < 100; ++y)
        for (int x = 0; x < 100; ++x)
            ASSERT_EQ(twins.at(x, y), twins.at(x + 100, y)) << x << "," << y;

    Scene moved = same;
    moved.panels[1].positions.col(0).array() += 2.0;
    const Image pair = renderer().render(moved, o);
    // The union spans x ∈ [−1, 3] over 90 of a panel's 100 columns (22.5 pixels a unit), so
    // column c sees x = 1 + (c − 50) / 22.5 in both panels.
    EXPECT_NE(pair.at(20, 50), kWhite);        // x ≈ −0.33: the first sphere
    EXPECT_EQ(pair.at(60, 50), kWhite);        // x ≈ 1.44: beside it
    EXPECT_EQ(pair.at(100 + 40, 50), kWhite);  // x ≈ 0.56: beside the shifted sphere
    EXPECT_NE(pair.at(100 + 80, 50), kWhite);  // x ≈ 2.33: the shifted sphere
}

TEST(Render, FramePointsSetTheFramingWhateverThePanelsHold)
{
    // The 2 × 1 rectangle at x ∈ [1, 3], framed by points spanning x ∈ [0, 4]: 90 pixels of a
    // 100-pixel column over 4 units, 22.5 a unit, centred on x = 2. Moving the rectangle keeps
    // that framing (the poses of one drag share it); a non-finite point is refused.
    Mesh rect = make_grid(2, 1, 1.0);
    Positions x = positions(rect);
    x.col(0).array() += 1.0;
    Scene scene;
    scene.panels = {Panel{x, triangles(rect), {}, {}, {}}};
    scene.frame = Positions(2, 3);
    scene.frame << 0.0, 0.0, 0.0, 4.0, 1.0, 0.0;
    RenderOptions o;
    o.width = 100;
    o.height = 100;
    const Framing f = framing(scene, o);
    EXPECT_DOUBLE_EQ(f.scale, 22.5);
    EXPECT_NEAR(f.pixel(Vec3(1.0, 0.0, 0.0)).x(), 5.0 + 22.5, 1e-12);
    scene.panels[0].positions.col(0).array() += 0.5;
    scene.panels[0].positions.col(2).array() += 3.0;  // out of the points' depth: still drawn
    const Framing moved = framing(scene, o);
    EXPECT_DOUBLE_EQ(moved.scale, f.scale);
    EXPECT_EQ(moved.centre, f.centre);
    EXPECT_NEAR(std::abs(moved.depth_centre), 1.5, 1e-12) << "the depth range spans the panels";
    EXPECT_GE(moved.depth, 1.5);
    scene.frame(0, 0) = std::nan("");
    EXPECT_THROW(framing(scene, o), InvalidInput);
}

TEST(Render, FramingSaysWhereEachPointIsDrawn)
{
    // A 2 × 1 rectangle at x ∈ [1, 3], y ∈ [0, 1] in two panels of 100 × 100 pixels: with the
    // default margin of 5 %, its width fills 90 pixels, 45 a unit, centred in each column.
    Mesh rect = make_grid(2, 1, 1.0);
    Positions x = positions(rect);
    x.col(0).array() += 1.0;
    Scene scene;
    scene.panels = {Panel{x, triangles(rect), {}, {}, {}}, Panel{x, triangles(rect), {}, {}, {}}};
    RenderOptions o;
    o.width = 200;
    o.height = 100;
    o.lighting = false;
    o.samples = 1;
    const Framing f = framing(scene, o);
    EXPECT_DOUBLE_EQ(f.scale, 45.0);
    EXPECT_EQ(f.column(1), (std::pair<int, int>{100, 200}));
    const Eigen::Vector2d low = f.pixel(Vec3(1.0, 0.0, 0.0), 1), high = f.pixel(Vec3(3.0, 1.0, 0.0), 1);
    EXPECT_NEAR(low.x(), 105.0, 1e-12);
    EXPECT_NEAR(low.y(), 72.5, 1e-12);
    EXPECT_NEAR(high.x(), 195.0, 1e-12);
    EXPECT_NEAR(high.y(), 27.5, 1e-12);
    EXPECT_LT((f.plane(f.pixel(Vec3(2.5, 0.25, 7.0), 1), 1) - Eigen::Vector2d(2.5, 0.25)).norm(), 1e-12);
    // The picture agrees: the pixels just inside the corners are the surface, just outside not.
    const Image image = renderer().render(scene, o);
    expect_color_near(image.at(106, 71), o.surface, kColorTolerance);
    expect_color_near(image.at(194, 28), o.surface, kColorTolerance);
    EXPECT_EQ(image.at(103, 50), kWhite);
    EXPECT_EQ(image.at(150, 74), kWhite);
    EXPECT_EQ(image.at(150, 25), kWhite);
    expect_color_near(image.at(6, 71), o.surface, kColorTolerance);  // panel 0, the same place
}

TEST(Render, ViewsPointTheCameraAsDocumented)
{
    // A sphere at +x, highlighted, and one at −x: from the front (+z) the highlighted one is on
    // the right; from behind (azimuth 180) on the left; from the side (+x) in the middle, in front.
    Mesh a = make_icosphere(2);
    Positions pa = positions(a);
    Panel left = panel_of(a), right = panel_of(a);
    left.positions.col(0).array() -= 2.0;
    right.positions.col(0).array() += 2.0;
    Panel both{Positions(2 * pa.rows(), 3), Triangles(2 * left.faces.rows(), 3), {}, {}, {}};
    both.positions << right.positions, left.positions;
    both.faces << right.faces, (left.faces.array() + static_cast<int>(pa.rows())).matrix();
    for (int v = 0; v < pa.rows(); ++v)
        both.highlight.push_back(v);
    Scene scene;
    scene.panels = {both};
    RenderOptions o;
    o.width = 200;
    o.height = 100;
    o.lighting = false;
    const auto orange = [&](const Rgb& c) { return std::abs(c[0] - o.highlight[0]) <= kColorTolerance &&
                                                   std::abs(c[1] - o.highlight[1]) <= kColorTolerance; };
    o.view = parse_view("front");
    Image image = renderer().render(scene, o);
    EXPECT_TRUE(orange(image.at(160, 50)));
    EXPECT_FALSE(orange(image.at(40, 50)));
    o.view = parse_view("180,0");
    image = renderer().render(scene, o);
    EXPECT_TRUE(orange(image.at(40, 50)));
    o.view = parse_view("side");
    image = renderer().render(scene, o);
    EXPECT_TRUE(orange(image.at(100, 50)));
}

TEST(Render, ParseView)
{
    EXPECT_EQ(parse_view("side").azimuth, 90.0);
    EXPECT_EQ(parse_view("top").elevation, 90.0);
    const View v = parse_view("30,-20.5");
    EXPECT_EQ(v.azimuth, 30.0);
    EXPECT_EQ(v.elevation, -20.5);
    EXPECT_THROW(parse_view("up"), InvalidInput);
    EXPECT_THROW(parse_view("0,91"), InvalidInput);
    EXPECT_THROW(parse_view("0,"), InvalidInput);
}

TEST(Render, ParsePictureSize)
{
    const PictureSize size = parse_picture_size("800,400");
    EXPECT_EQ(size.width, 800);
    EXPECT_EQ(size.height, 400);
    // The bounds are those the renderer takes, both included.
    EXPECT_EQ(parse_picture_size("16,8192").width, 16);
    EXPECT_EQ(parse_picture_size("16,8192").height, 8192);
    for (const char* bad : {"15,100", "100,8193", "-100,100", "800", "800,", ",400", "800,400,1",
                            "800, 400", "+800,400", "800x400", "1e3,400", ""})
        EXPECT_THROW(parse_picture_size(bad), InvalidInput) << bad;
    try
    {
        parse_picture_size("10,10");
        ADD_FAILURE() << "a picture of 10 x 10 pixels was accepted";
    }
    catch (const InvalidInput& e)
    {
        EXPECT_STREQ(e.what(), "size '10,10': expected W,H in pixels, each in [16, 8192]");
    }
}

TEST(Render, DefaultPictureSizeGivesEachPanelItsSquareAndTheLegendItsStrip)
{
    const Mesh sphere = make_icosphere(1);
    Scene scene;
    scene.panels = {panel_of(sphere), panel_of(sphere)};
    PictureSize size = default_picture_size(scene);
    EXPECT_EQ(size.width, 2 * kDefaultPanelPixels);
    EXPECT_EQ(size.height, kDefaultPanelPixels);
    // The framing agrees: each column is the panel's square.
    RenderOptions o;
    o.width = size.width;
    o.height = size.height;
    EXPECT_DOUBLE_EQ(framing(scene, o).column_width, kDefaultPanelPixels);
    // A scalar on one panel brings the legend, whose strip is added, not taken from the panels.
    scene.panels[1].scalar.assign(static_cast<std::size_t>(sphere.n_vertices()), 0.5);
    size = default_picture_size(scene);
    o.width = size.width;
    EXPECT_GT(size.width, 2 * kDefaultPanelPixels);
    EXPECT_EQ(size.height, kDefaultPanelPixels);
    const Framing f = framing(scene, o);
    EXPECT_DOUBLE_EQ(f.column_width, kDefaultPanelPixels);
    EXPECT_EQ(f.plot_width, 2 * kDefaultPanelPixels);
}

TEST(Render, InvalidScenesAreRefused)
{
    Scene scene;
    EXPECT_THROW(renderer().render(scene), InvalidInput);
    scene.panels = {square(0.0, 1.0)};
    scene.panels[0].scalar.pop_back();
    EXPECT_THROW(renderer().render(scene), InvalidInput);
    scene.panels = {square(0.0, 1.0)};
    scene.panels[0].faces(0, 0) = 99;
    EXPECT_THROW(renderer().render(scene), InvalidInput);
    scene.panels = {square(0.0, 1.0)};
    scene.legend.lo = scene.legend.hi;
    EXPECT_THROW(renderer().render(scene), InvalidInput);
    scene.legend = {};
    RenderOptions tiny;
    tiny.width = 8;
    EXPECT_THROW(renderer().render(scene, tiny), InvalidInput);
}

TEST(Render, MissingEglDeviceIsAClearError)
{
    ContextOptions o;
    o.device = 999;
    try
    {
        Renderer r(o);
        FAIL() << "a context on EGL device 999";
    }
    catch (const RenderError& e)
    {
        EXPECT_NE(std::string(e.what()).find("EGL device 999 does not exist"), std::string::npos)
            << e.what();
    }
}

TEST(Render, UsingTheCurrentContextNeedsOne)
{
    // A new thread has no current context.
    std::string message;
    std::thread([&] {
        try
        {
            Renderer r(ContextOptions{-1, true});
        }
        catch (const RenderError& e)
        {
            message = e.what();
        }
    }).join();
    EXPECT_NE(message.find("no OpenGL 3.3 context is current"), std::string::npos) << message;
}

TEST(Render, DescriptionNamesTheRendererAndPlatform)
{
    EXPECT_NE(renderer().description().find(" on EGL "), std::string::npos) << renderer().description();
}

TEST(Render, PngRoundTripIsExact)
{
    Scene scene;
    scene.panels = {panel_of(make_icosphere(2)), square(0.0, 1.0)};
    scene.panels[1].title = "field 0-1";
    RenderOptions o;
    o.width = 333;  // odd sizes: no row padding hides in the files
    o.height = 97;
    o.wireframe = true;
    const Image image = renderer().render(scene, o);
    const fs::path path = fs::temp_directory_path() / "lapdeform_render_round_trip.png";
    write_png(path, image);
    const Image back = read_png(path);
    fs::remove(path);
    EXPECT_EQ(back.width, image.width);
    EXPECT_EQ(back.height, image.height);
    EXPECT_TRUE(back.rgba == image.rgba);
    EXPECT_THROW(read_png(fs::temp_directory_path() / "lapdeform_no_such.png"), IoError);
}

// Pixels of `image` in [x0, x1) × [y0, y1) that are not the background.
int ink(const Image& image, int x0, int y0, int x1, int y1, const Rgb& background = kWhite)
{
    int count = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x)
            count += image.at(x, y) != background;
    return count;
}

// A small sphere in the middle of the panel, so that the top strip [0, 40) holds only the
// title; the same for the legend strip's rows above the bar (which starts at a fifth of the
// height).
struct Labelled
{
    static constexpr int width = 400, height = 200, strip = 40;
    RenderOptions options;
    Labelled()
    {
        options.width = width;
        options.height = height;
        options.margin = 0.4;
    }
    Image titled(const std::string& title)
    {
        Scene scene;
        scene.panels.push_back(panel_of(make_icosphere(1)));
        scene.panels[0].title = title;
        return renderer().render(scene, options);
    }
    Image legend(const std::string& label)
    {
        Scene scene;
        scene.panels = {square(0.0, 1.0)};
        scene.legend.label = label;
        return renderer().render(scene, options);
    }
    static int title_ink(const Image& image) { return ink(image, 0, 0, width, strip); }
    // The legend strip's rows above the bar (which starts at height / 5 = 40).
    static int label_ink(const Image& image) { return ink(image, width - 110, 0, width, strip - 2); }
};

// Enough covered pixels for a glyph at the title's size (a period covers about 4).
constexpr int kGlyphInk = 3;

TEST(RenderText, TitlesAndLabelsDrawInkInTheirBoxes)
{
    Labelled l;
    EXPECT_EQ(Labelled::title_ink(l.titled("")), 0);
    const Image a = l.titled("α = 15°, [0, 1]");
    const Image b = l.titled("α = 16°, [0, 1]");
    EXPECT_GT(Labelled::title_ink(a), 15 * kGlyphInk);
    EXPECT_NE(a.rgba, b.rgba);
    // Below the strip the pictures agree: the title draws only in its box.
    const auto below = static_cast<std::ptrdiff_t>(Labelled::strip) * Labelled::width * 4;
    EXPECT_TRUE(std::equal(a.rgba.begin() + below, a.rgba.end(), b.rgba.begin() + below));

    EXPECT_EQ(Labelled::label_ink(l.legend("")), 0);
    const Image c = l.legend("α = 15°");
    EXPECT_GT(Labelled::label_ink(c), 5 * kGlyphInk);
    EXPECT_NE(c.rgba, l.legend("β = 15°").rgba);
}

TEST(RenderText, GreekDegreesBracketsAndLowerCaseHaveGlyphsOfTheirOwn)
{
    Labelled l;
    const std::vector<std::string> texts{"α", "°", "[", "]", "x", "X", "a", "ä"};
    std::vector<Image> images;
    for (const std::string& text : texts)
    {
        images.push_back(l.titled(text));
        EXPECT_GE(Labelled::title_ink(images.back()), kGlyphInk) << text;
    }
    for (std::size_t i = 0; i < texts.size(); ++i)
        for (std::size_t j = i + 1; j < texts.size(); ++j)
            EXPECT_NE(images[i].rgba, images[j].rgba) << texts[i] << " and " << texts[j];
}

TEST(RenderText, MissingFontIsAnErrorNamingIt)
{
    Labelled l;
    l.options.font = fs::temp_directory_path() / "lapdeform_no_such_font.ttf";
    try
    {
        l.titled("α");
        FAIL() << "a title drawn without its font";
    }
    catch (const IoError& e)
    {
        EXPECT_NE(std::string(e.what()).find("lapdeform_no_such_font.ttf"), std::string::npos) << e.what();
    }
    // A picture without text needs no font.
    EXPECT_EQ(Labelled::title_ink(l.titled("")), 0);
    // A file that is not a font.
    l.options.font = fs::temp_directory_path() / "lapdeform_not_a_font.ttf";
    {
        std::ofstream(l.options.font) << "not a font\n";
    }
    EXPECT_THROW(l.titled("α"), IoError);
    fs::remove(l.options.font);
}

using RenderDriver = test::DriverTest;

TEST_F(RenderDriver, DeformPictureIsBeforeAndAfter)
{
    const test::Outcome r = run("deform creature.obj -o raised.obj --handle group:head --rotate x:-15 "
                                "--preset report --picture raised.png --picture-view side -q");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Image image = read_png(dir_ / "raised.png");
    EXPECT_EQ(image.width, 2 * 400 + 110);
    EXPECT_EQ(image.height, 400);
}

TEST_F(RenderDriver, APictureWithoutAViewLooksAlongTheRotationAxis)
{
    const test::Outcome r = run("deform creature.obj -o out.obj --handle group:head --rotate x:-15 --picture p.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // The x axis: the camera at azimuth 90° (from +x), elevation 0.
    EXPECT_NE(r.err.find("picture  before and after, viewed from 90,0 -> p.png"), std::string::npos) << r.err;
    const test::Outcome given = run("deform creature.obj -o out.obj --handle group:head --rotate x:-15 "
                                    "--picture p.png --picture-view top");
    EXPECT_NE(given.err.find("viewed from top -> p.png"), std::string::npos) << given.err;
}

TEST_F(RenderDriver, RenderDrawsAFieldWithItsLegend)
{
    ASSERT_EQ(run("field creature.obj --handle group:head --falloff sigmoid -o field.ply -q").exit_code, 0);
    const test::Outcome r =
        run("render creature.obj -o field.png --field field.ply --view 60,20 --size 300,200 "
            "--highlight group:tail --titles creature -q");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Image image = read_png(dir_ / "field.png");
    EXPECT_EQ(image.width, 300);
    EXPECT_EQ(image.height, 200);
    EXPECT_EQ(image.at(300 - 110 + 13, 200 / 5), viridis(1.0));
}

TEST_F(RenderDriver, RenderRefusesWithOneLine)
{
    for (const auto& [args, needle] :
         {std::pair{"render creature.obj -o out.jpg", "PNG"},
          std::pair{"render creature.obj -o out.png --view up", "--view/--size"},
          std::pair{"render creature.obj -o out.png --size 10", "--view/--size"},
          std::pair{"render creature.obj -o out.png --field creature.obj", "quality"},
          std::pair{"render creature.obj -o out.png --scalar curvature", "--scalar"},
          std::pair{"render creature.obj -o out.png --titles a,b", "--titles"},
          std::pair{"deform creature.obj -o out.obj --handle group:head --picture out.gif", "PNG"}})
    {
        SCOPED_TRACE(args);
        const test::Outcome r = run(args);
        EXPECT_NE(r.exit_code, 0);
        EXPECT_EQ(r.stderr_lines(), 1) << r.err;
        EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(dir_ / "out.png"));
        EXPECT_FALSE(fs::exists(dir_ / "out.obj"));
    }
}

}  // namespace
}  // namespace lapdeform
