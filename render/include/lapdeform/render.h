#pragma once
/// \file render.h
/// Offscreen pictures of meshes: panels side by side under one camera, shaded by OpenGL through
/// EGL without a display (Mesa's llvmpipe renders on a machine without a GPU or an X server),
/// with per-vertex scalars in viridis and a colour bar, highlighted vertices and wireframe.
///
/// This is the optional `lapdeform::render` library; the core library never links OpenGL.

#include <lapdeform/camera.h>
#include <lapdeform/colormap.h>
#include <lapdeform/errors.h>
#include <lapdeform/types.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lapdeform {

/// No OpenGL context could be made (no EGL device or display, no OpenGL 3.3 core profile), or
/// OpenGL failed while drawing.
class RenderError : public Error
{
  public:
    using Error::Error;
};

/// Triangles as rows of three vertex indices (#F × 3).
using Triangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// \return the triangles of `mesh`, each face's vertices in its half-edge order.
/// \pre every face of `mesh` is a triangle
Triangles triangles(const Mesh& mesh);

/// An RGBA picture, 8 bits a channel, rows from the top.
struct Image
{
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba;  ///< width × height × 4 bytes

    /// \return the colour at column `x`, row `y` (0 is the top row), without its alpha.
    /// \pre 0 ≤ x < width, 0 ≤ y < height
    Rgb at(int x, int y) const;
};

/// One mesh of a scene.
struct Panel
{
    Positions positions;          ///< #V × 3
    Triangles faces;              ///< #F × 3, indices into `positions`
    std::vector<double> scalar;   ///< #V values shown through viridis over the scene's range,
                                  ///< or empty for the plain surface colour
    VertexIndices highlight;      ///< vertices drawn in the highlight colour (e.g. the handle)
    std::string title;            ///< UTF-8, drawn at the panel's top left (shrunk to fit)
};

/// A colour bar for the scalars of every panel.
struct Legend
{
    double lo = 0.0;    ///< value at the bottom of the bar (viridis 0)
    double hi = 1.0;    ///< value at the top (viridis 1)
    std::string label;  ///< UTF-8, drawn above the bar (shrunk to fit), e.g. "strength"
};

/// What `render` draws.
struct Scene
{
    std::vector<Panel> panels;  ///< side by side, left to right, in equal columns
    Legend legend;              ///< drawn when any panel has a scalar
    /// Points (k × 3) whose extent across the view sets the framing instead of the panels' own,
    /// so that the poses of one edit can be drawn in one framing (an interactive drag); the depth
    /// range still spans the panels, so nothing is clipped. Empty (the default): the panels'.
    Positions frame;
};

/// How `render` draws a scene.
struct RenderOptions
{
    int width = 800;                     ///< pixels of the whole picture, legend included; default 800
    int height = 400;                    ///< pixels; default 400
    View view;                           ///< default front
    bool wireframe = false;              ///< draw the edges over the shading; default off
    bool lighting = true;                ///< false: the colours exactly, unshaded; default on
    Rgb background{255, 255, 255};       ///< default white
    Rgb surface{200, 200, 205};          ///< colour of a panel without a scalar; default light grey
    Rgb highlight{235, 110, 40};         ///< colour of highlighted vertices; default orange
    double margin = 0.05;                ///< free border around the framed meshes, as a share of a
                                         ///< panel's size; default 0.05
    int samples = 4;                     ///< multisampling (antialiasing) samples; 1 turns it off
    /// TrueType or OpenType font of the titles and the legend (any font FreeType reads);
    /// default empty: `default_font()`. Only a picture with text needs it.
    std::filesystem::path font;
};

/// A picture's size in pixels, as `RenderOptions::width` and `height` take it.
struct PictureSize
{
    int width = 0;   ///< pixels
    int height = 0;  ///< pixels
};

/// Pixels of a panel's side in a picture whose size is not given (`default_picture_size`).
inline constexpr int kDefaultPanelPixels = 400;

/// \return the size of a picture of `scene` when none is given: a square of
///         `kDefaultPanelPixels` a side for each panel, side by side, widened by the legend's
///         strip (110 pixels) when the legend is drawn (when any panel has a scalar).
PictureSize default_picture_size(const Scene& scene);

/// Parses a picture's size "W,H": two decimal integers (no sign, no space), each within
/// [16, 8192] as `Renderer::render` takes them; e.g. "800,400" is 800 wide, 400 high.
/// \throw InvalidInput naming `text` ("size '10,10': expected W,H in pixels, each in
///        [16, 8192]") on anything else.
PictureSize parse_picture_size(std::string_view text);

/// \return the font pictures are labelled with unless `RenderOptions::font` names another: the
///         file the build was configured with (CMake's `LAPDEFORM_FONT`; by default DejaVu Sans
///         where Debian's fonts-dejavu-core installs it).
std::filesystem::path default_font();

/// Where the OpenGL context comes from.
struct ContextOptions
{
    /// Index into the EGL devices (EGL_EXT_device_enumeration), or −1 for the default: the first
    /// device that gives an OpenGL 3.3 core context, then Mesa's surfaceless platform.
    int device = -1;
    /// Draw with the OpenGL 3.3 (or later) context current on the calling thread, e.g. a
    /// window's, instead of making one; the caller keeps it current while the Renderer lives.
    /// Default: false.
    bool use_current = false;
};

/// A headless OpenGL 3.3 core context on an EGL device (EGL_EXT_platform_device) or Mesa's
/// surfaceless platform (or the caller's context, see `ContextOptions::use_current`), drawing
/// into a framebuffer object (no window, no pbuffer, no X). It is made current on the thread
/// that renders; use one Renderer per thread.
class Renderer
{
  public:
    /// Creates the EGL display and OpenGL context and compiles the shaders.
    /// \throw RenderError saying which step failed (no EGL device, no display, no config, no
    ///        OpenGL 3.3 core context, a shader that does not compile; with `use_current`, no
    ///        current context of version 3.3 or later).
    explicit Renderer(const ContextOptions& options = {});
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    /// \return the GL_RENDERER string of the context (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)")
    ///         and the EGL platform it was made on.
    std::string description() const;

    /// Draws `scene`: every panel framed by one orthographic camera fitted to the union of all
    /// panels' vertices, so that before and after compare pixel for pixel; Lambert shading with
    /// a head light and a key light, two-sided; scalars mapped per pixel (the colour of the
    /// interpolated value); the legend on a strip (110 pixels) at the right.
    /// \throw InvalidInput when the scene has no panel, a panel has no vertex or triangle, an
    ///        index is out of range, a coordinate is not finite, a scalar array is not #V long, the
    ///        legend range is not finite and increasing, or the size is not within [16, 8192].
    /// \throw IoError naming the font when the scene has a title or a legend and the font
    ///        (`RenderOptions::font`, or `default_font()`) does not exist or is not a font.
    /// \throw RenderError when OpenGL fails.
    Image render(const Scene& scene, const RenderOptions& options = {});

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// Where `Renderer::render` draws a scene: the one orthographic camera fitted to every panel's
/// vertices, and the pixels of each panel's column. Pixel coordinates are continuous: x to the
/// right from the picture's left edge, y down from its top edge, pixel (i, j) covering
/// [i, i+1) × [j, j+1).
struct Framing
{
    Mat3 rotation = Mat3::Identity(); ///< rows: the camera's right, up and towards axes
    Eigen::Vector2d centre = Eigen::Vector2d::Zero(); ///< camera-plane point (right·p, up·p)
                                                      ///< drawn at the centre of every column
    double depth_centre = 0.0; ///< towards·p at the middle of the depth range
    double depth = 1.0;        ///< half the depth range the camera keeps, mesh units
    double scale = 1.0;        ///< pixels per mesh unit
    double column_width = 0.0; ///< pixels of a panel's column (the plot's width / panels)
    int plot_width = 0;        ///< pixels of the panels together (the legend's strip excluded)
    int height = 0;            ///< pixels

    /// \return the first pixel column of panel `panel` and the one past its last.
    std::pair<int, int> column(int panel) const;
    /// \return where the point `p` (world coordinates) is drawn in panel `panel`.
    Eigen::Vector2d pixel(const Vec3& p, int panel = 0) const;
    /// \return the camera-plane coordinates (right·p, up·p) drawn at `pixel` of panel `panel`:
    ///         the inverse of `pixel` up to the depth it drops.
    Eigen::Vector2d plane(const Eigen::Vector2d& pixel, int panel = 0) const;
};

/// \return the framing `Renderer::render(scene, options)` draws with (no OpenGL is needed).
/// \throw InvalidInput as `Renderer::render` does for the scene, the options and the width.
Framing framing(const Scene& scene, const RenderOptions& options = {});

/// `Renderer(context).render(scene, options)`: a one-off picture.
Image render_scene(const Scene& scene, const RenderOptions& options = {},
                   const ContextOptions& context = {});

/// Writes `image` as an 8-bit RGB PNG (alpha dropped; compression level 9) through a temporary
/// file renamed over `path`.
/// \throw IoError naming `path` on any failure; InvalidInput when `image` is empty or its buffer
///        is not width × height × 4 bytes.
void write_png(const std::filesystem::path& path, const Image& image);

/// Reads an 8-bit or 16-bit PNG of any colour type into RGBA (16-bit channels are reduced to 8).
/// \throw IoError naming `path` when it cannot be opened or is not a valid PNG.
Image read_png(const std::filesystem::path& path);

}  // namespace lapdeform
