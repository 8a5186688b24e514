// Where a picture's meshes go: the camera of a view, the checks of a scene, the picture's size
// (given as W,H or from its panels), and the framing that fits one orthographic camera to every
// panel.

#include "detail/framing.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>

namespace lapdeform
{

namespace
{

constexpr int kMinSize = 16;
constexpr int kMaxSize = 8192;

void validate(const Scene& scene, const RenderOptions& options)
{
    if (scene.panels.empty())
        throw InvalidInput("the picture has no panel");
    if (options.width < kMinSize || options.width > kMaxSize || options.height < kMinSize ||
        options.height > kMaxSize)
        throw InvalidInput("the picture size " + std::to_string(options.width) + "x" +
                           std::to_string(options.height) + " is not within [16, 8192]");
    if (!(options.margin >= 0.0 && options.margin < 0.5))
        throw InvalidInput("the picture margin must be in [0, 0.5)");
    bool scalars = false;
    for (std::size_t k = 0; k < scene.panels.size(); ++k)
    {
        const Panel& p = scene.panels[k];
        const std::string name = "panel " + std::to_string(k);
        const Eigen::Index n = p.positions.rows();
        if (n == 0 || p.faces.rows() == 0)
            throw InvalidInput(name + " has no vertex or no triangle");
        if (!p.positions.allFinite())
            throw InvalidInput(name + " has a non-finite coordinate");
        if (p.faces.minCoeff() < 0 || p.faces.maxCoeff() >= n)
            throw InvalidInput(name + " has a triangle index out of range");
        for (int v : p.highlight)
            if (v < 0 || v >= n)
                throw InvalidInput(name + " highlights vertex " + std::to_string(v) +
                                   ", out of range");
        if (!p.scalar.empty() && p.scalar.size() != static_cast<std::size_t>(n))
            throw InvalidInput(name + " has " + std::to_string(p.scalar.size()) +
                               " scalar values for " + std::to_string(n) + " vertices");
        scalars = scalars || !p.scalar.empty();
    }
    if (scalars && !(std::isfinite(scene.legend.lo) && std::isfinite(scene.legend.hi) &&
                     scene.legend.lo < scene.legend.hi))
        throw InvalidInput("the legend range must be finite and increasing");
    if (!scene.frame.allFinite())
        throw InvalidInput("the framing points have a non-finite coordinate");
}

// `text` as a number of pixels, or -1 when it is not a whole integer (a negative one is out of
// range as well).
int parse_pixels(std::string_view text)
{
    int value = 0;
    const char* end = text.data() + text.size();
    const auto [at, error] = std::from_chars(text.data(), end, value);
    return error == std::errc() && at == end ? value : -1;
}

// The legend is drawn when any panel has a scalar.
bool has_legend(const Scene& scene)
{
    return std::any_of(scene.panels.begin(), scene.panels.end(),
                       [](const Panel& p) { return !p.scalar.empty(); });
}

} // namespace

PictureSize default_picture_size(const Scene& scene)
{
    return {kDefaultPanelPixels * static_cast<int>(scene.panels.size()) +
                (has_legend(scene) ? detail::kLegendWidth : 0),
            kDefaultPanelPixels};
}

PictureSize parse_picture_size(std::string_view text)
{
    const std::size_t comma = text.find(',');
    PictureSize size{-1, -1};
    if (comma != std::string_view::npos)
        size = {parse_pixels(text.substr(0, comma)), parse_pixels(text.substr(comma + 1))};
    if (size.width < kMinSize || size.height < kMinSize || size.width > kMaxSize ||
        size.height > kMaxSize)
        throw InvalidInput("size " + quote(text) + ": expected W,H in pixels, each in [16, 8192]");
    return size;
}

Framing framing(const Scene& scene, const RenderOptions& options)
{
    validate(scene, options);
    const int columns = static_cast<int>(scene.panels.size());
    Framing f;
    f.plot_width = options.width - (has_legend(scene) ? detail::kLegendWidth : 0);
    if (f.plot_width < columns * kMinSize)
        throw InvalidInput(std::to_string(options.width) +
                           " pixels are too narrow for " + std::to_string(columns) + " panels");
    f.column_width = static_cast<double>(f.plot_width) / columns;
    f.height = options.height;
    f.rotation = view_rotation(options.view);
    // The extent of every vertex in camera coordinates.
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 hi = -lo;
    const auto extend = [&](const Positions& points, Vec3& low, Vec3& high) {
        const Eigen::MatrixX3d camera = points * f.rotation.transpose();
        low = low.cwiseMin(camera.colwise().minCoeff().transpose());
        high = high.cwiseMax(camera.colwise().maxCoeff().transpose());
    };
    for (const Panel& p : scene.panels)
        extend(p.positions, lo, hi);
    if (scene.frame.rows() > 0)
    {
        // The given points frame the picture across; the depth keeps the panels' range too.
        Vec3 frame_lo = Vec3::Constant(std::numeric_limits<double>::infinity());
        Vec3 frame_hi = -frame_lo;
        extend(scene.frame, frame_lo, frame_hi);
        lo.head<2>() = frame_lo.head<2>();
        hi.head<2>() = frame_hi.head<2>();
        lo.z() = std::min(lo.z(), frame_lo.z());
        hi.z() = std::max(hi.z(), frame_hi.z());
    }
    const Vec3 size = hi - lo;
    const double extent = std::max({size.x(), size.y(), 1e-12});
    // Pixels per unit: the scene fits the column both ways (a flat scene seen edge-on is framed
    // by its other extent).
    const double usable = 1.0 - 2.0 * options.margin;
    f.scale = std::min(usable * f.column_width / std::max(size.x(), 1e-6 * extent),
                       usable * f.height / std::max(size.y(), 1e-6 * extent));
    f.centre = ((lo + hi) / 2.0).head<2>();
    f.depth_centre = (lo.z() + hi.z()) / 2.0;
    f.depth = std::max(size.z(), extent) * 0.5 + extent * 0.01;
    return f;
}

std::pair<int, int> Framing::column(int panel) const
{
    const int x0 = static_cast<int>(std::lround(panel * column_width));
    const int x1 = static_cast<int>(std::lround((panel + 1) * column_width));
    return {x0, x1};
}

Eigen::Vector2d Framing::pixel(const Vec3& p, int panel) const
{
    const auto [x0, x1] = column(panel);
    const Eigen::Vector2d c = (rotation * p).head<2>() - centre;
    // OpenGL's viewport maps the column's whole pixels, the projection its real width.
    return {x0 + 0.5 * (x1 - x0) * (1.0 + 2.0 * scale * c.x() / column_width),
            0.5 * height - scale * c.y()};
}

Eigen::Vector2d Framing::plane(const Eigen::Vector2d& pixel, int panel) const
{
    const auto [x0, x1] = column(panel);
    const double nx = (pixel.x() - x0) / (0.5 * (x1 - x0)) - 1.0;
    return centre +
           Eigen::Vector2d(nx * column_width / (2.0 * scale), (0.5 * height - pixel.y()) / scale);
}

Eigen::Matrix4d detail::view_projection(const Framing& f)
{
    Eigen::Matrix4d projection = Eigen::Matrix4d::Identity();
    projection(0, 0) = 2.0 * f.scale / f.column_width;
    projection(1, 1) = 2.0 * f.scale / f.height;
    projection(2, 2) = -1.0 / f.depth; // nearer the camera (larger z) is smaller depth
    Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
    view.topLeftCorner<3, 3>() = f.rotation;
    view.topRightCorner<3, 1>() = -Vec3(f.centre.x(), f.centre.y(), f.depth_centre);
    return projection * view;
}

} // namespace lapdeform
