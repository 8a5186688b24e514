#include "detail/framing.h"
#include "detail/overlay.h"

#include <lapdeform/render.h>

#include <Eigen/Geometry>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>

namespace lapdeform {

namespace {

// Devices tried at most; Mesa offers a software device and one per DRM node.
constexpr int kMaxDevices = 16;

constexpr const char* kCannotDraw = "cannot draw the picture: ";

[[noreturn]] void fail(const std::string& what) { throw RenderError(kCannotDraw + what); }

const char* egl_error_name(EGLint code)
{
    switch (code)
    {
    case EGL_NOT_INITIALIZED:
        return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
        return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
        return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
        return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
        return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
        return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
        return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
        return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
        return "EGL_BAD_PARAMETER";
    default:
        return "EGL error";
    }
}

std::string egl_error() { return egl_error_name(eglGetError()); }

bool has_extension(const char* list, std::string_view name)
{
    if (list == nullptr)
        return false;
    const std::string_view all(list);
    for (std::size_t pos = 0; (pos = all.find(name, pos)) != std::string_view::npos; pos += name.size())
    {
        const std::size_t end = pos + name.size();
        if ((pos == 0 || all[pos - 1] == ' ') && (end == all.size() || all[end] == ' '))
            return true;
    }
    return false;
}

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 color;
layout(location = 3) in float value;
uniform mat4 view_projection;
uniform mat3 view_rotation;
out vec3 view_normal;
out vec3 vertex_color;
out float vertex_value;
void main()
{
    gl_Position = view_projection * vec4(position, 1.0);
    view_normal = view_rotation * normal;
    vertex_color = color;
    vertex_value = value;
}
)";

// Scalars are mapped per fragment (a 1D viridis texture over the interpolated value), so a
// coarse triangle shows the colours of the values between its corners, not a blend of the
// corners' colours; a negative value selects the vertex colour (no scalar, or highlighted).
// Two-sided Lambert shading: a head light and a key light from the upper left. The wireframe
// pass draws in a flat dark colour.
const char* kFragmentShader = R"(#version 330 core
in vec3 view_normal;
in vec3 vertex_color;
in float vertex_value;
uniform bool flat_color;
uniform bool lighting;
uniform vec3 line_color;
uniform sampler1D colormap;
out vec4 fragment;
void main()
{
    if (flat_color)
    {
        fragment = vec4(line_color, 1.0);
        return;
    }
    const float texels = 256.0;
    vec3 base = vertex_value < 0.0
        ? vertex_color
        : texture(colormap, (0.5 + vertex_value * (texels - 1.0)) / texels).rgb;
    if (!lighting)
    {
        fragment = vec4(base, 1.0);
        return;
    }
    vec3 n = normalize(view_normal);
    if (!gl_FrontFacing)
        n = -n;
    const vec3 key = normalize(vec3(-0.45, 0.6, 0.65));
    float light = 0.22 + 0.5 * max(n.z, 0.0) + 0.38 * max(dot(n, key), 0.0);
    fragment = vec4(min(base * light, vec3(1.0)), 1.0);
}
)";

// Texels of the colour map texture.
constexpr int kColormapTexels = 256;

GLuint compile(GLenum kind, const char* source)
{
    const GLuint shader = glCreateShader(kind);
    glShaderSource(shader, 1, &source, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE)
    {
        std::array<char, 1024> log{};
        glGetShaderInfoLog(shader, static_cast<GLsizei>(log.size()), nullptr, log.data());
        glDeleteShader(shader);
        fail(std::string("shader does not compile: ") + log.data());
    }
    return shader;
}

void check_gl(const char* step)
{
    if (const GLenum code = glGetError(); code != GL_NO_ERROR)
        fail(std::string("OpenGL error ") + std::to_string(code) + " in " + step);
}

/// Area-weighted vertex normals (the cross products' sum), unit length or zero.
Eigen::MatrixX3f vertex_normals(const Panel& p)
{
    Eigen::MatrixX3d n = Eigen::MatrixX3d::Zero(p.positions.rows(), 3);
    for (Eigen::Index f = 0; f < p.faces.rows(); ++f)
    {
        const Vec3 a = p.positions.row(p.faces(f, 0)), b = p.positions.row(p.faces(f, 1)),
                   c = p.positions.row(p.faces(f, 2));
        const Vec3 area = (b - a).cross(c - a);
        for (int k = 0; k < 3; ++k)
            n.row(p.faces(f, k)) += area.transpose();
    }
    for (Eigen::Index v = 0; v < n.rows(); ++v)
        if (const double len = n.row(v).norm(); len > 0.0)
            n.row(v) /= len;
    return n.cast<float>();
}

/// Per vertex: r, g, b of the surface or highlight colour, and the scalar mapped to [0, 1] (or
/// −1 where the colour applies).
Eigen::MatrixX4f vertex_colors(const Panel& p, const Scene& scene, const RenderOptions& o)
{
    const auto unit = [](const Rgb& c) {
        return Eigen::RowVector4f(c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f, -1.0f);
    };
    Eigen::MatrixX4f colors(p.positions.rows(), 4);
    colors.rowwise() = unit(o.surface);
    if (!p.scalar.empty())
        for (Eigen::Index v = 0; v < colors.rows(); ++v)
            colors(v, 3) = static_cast<float>(std::clamp(
                (p.scalar[static_cast<std::size_t>(v)] - scene.legend.lo) / (scene.legend.hi - scene.legend.lo),
                0.0, 1.0));
    for (int v : p.highlight)
        colors.row(v) = unit(o.highlight);
    return colors;
}

}  // namespace

struct Renderer::Impl
{
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
    std::string platform;
    GLuint program = 0;
    GLuint vao = 0;
    GLuint colormap = 0;
    bool external = false;  // the caller's context: neither made nor destroyed here
    std::unique_ptr<detail::Font> font;  // loaded by the first picture with text, kept for the next

    detail::Font& font_for(const std::filesystem::path& file)
    {
        if (!font || font->file() != file)
        {
            font.reset();
            font = std::make_unique<detail::Font>(file);
        }
        return *font;
    }

    explicit Impl(const ContextOptions& options) : external(options.use_current)
    {
        if (external)
            check_current();
        else
            open(options);
        try
        {
            program = link_program();
            glGenVertexArrays(1, &vao);
            colormap = colormap_texture();
            check_gl("setup");
        }
        catch (...)
        {
            close();
            throw;
        }
    }

    ~Impl() { close(); }
    Impl(const Impl&) = delete;
    Impl& operator=(const Impl&) = delete;

    void close()
    {
        if (external)
        {
            release_objects();
            return;
        }
        if (context != EGL_NO_CONTEXT)
        {
            eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context);
            release_objects();
            eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            eglDestroyContext(display, context);
            context = EGL_NO_CONTEXT;
        }
        if (display != EGL_NO_DISPLAY)
        {
            eglTerminate(display);
            display = EGL_NO_DISPLAY;
        }
    }

    void release_objects()
    {
        if (program != 0)
            glDeleteProgram(program);
        if (vao != 0)
            glDeleteVertexArrays(1, &vao);
        if (colormap != 0)
            glDeleteTextures(1, &colormap);
        program = vao = colormap = 0;
    }

    void check_current()
    {
        platform = "the caller's context";
        GLint major = 0, minor = 0;
        if (glGetString(GL_VERSION) != nullptr)
        {
            glGetIntegerv(GL_MAJOR_VERSION, &major);
            glGetIntegerv(GL_MINOR_VERSION, &minor);
        }
        if (major * 10 + minor < 33)
            fail("no OpenGL 3.3 context is current on this thread");
    }

    // The first candidate display that initialises and gives an OpenGL 3.3 core context: the
    // EGL device asked for, or every device in turn and then Mesa's surfaceless platform.
    // Neither needs a window system.
    void open(const ContextOptions& options)
    {
        const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
        const auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
            eglGetProcAddress("eglGetPlatformDisplayEXT"));
        if (get_platform_display == nullptr)
            fail("EGL has no eglGetPlatformDisplayEXT (EGL_EXT_platform_base); are libegl1 and "
                 "Mesa's libegl-mesa0 installed?");
        std::vector<EGLDeviceEXT> devices;
        const auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(
            eglGetProcAddress("eglQueryDevicesEXT"));
        if (has_extension(client, "EGL_EXT_platform_device") && query_devices != nullptr)
        {
            devices.resize(kMaxDevices);
            EGLint count = 0;
            if (query_devices(kMaxDevices, devices.data(), &count) != EGL_TRUE)
                count = 0;
            devices.resize(static_cast<std::size_t>(count));
        }
        if (options.device >= static_cast<int>(devices.size()))
            fail("EGL device " + std::to_string(options.device) + " does not exist (" +
                 std::to_string(devices.size()) + " found)");

        std::string reason = "no EGL device and no EGL_MESA_platform_surfaceless";
        const auto attempt = [&](EGLenum kind, void* native, const std::string& name) {
            platform = name;
            display = get_platform_display(kind, native, nullptr);
            if (display == EGL_NO_DISPLAY || eglInitialize(display, nullptr, nullptr) != EGL_TRUE)
            {
                reason = name + " does not initialise (" + egl_error() + ")";
                display = EGL_NO_DISPLAY;
                return false;
            }
            try
            {
                create_context();
                return true;
            }
            catch (const RenderError& e)
            {
                reason = e.what();
                close();
                return false;
            }
        };
        if (options.device >= 0)
        {
            if (attempt(EGL_PLATFORM_DEVICE_EXT, devices[static_cast<std::size_t>(options.device)],
                        "EGL device " + std::to_string(options.device)))
                return;
            throw RenderError(reason);
        }
        for (std::size_t k = 0; k < devices.size(); ++k)
            if (attempt(EGL_PLATFORM_DEVICE_EXT, devices[k], "EGL device " + std::to_string(k)))
                return;
        if (has_extension(client, "EGL_MESA_platform_surfaceless") &&
            attempt(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, "EGL surfaceless platform"))
            return;
        throw RenderError(reason.rfind(kCannotDraw, 0) == 0 ? reason : kCannotDraw + reason +
                          "; install Mesa's libegl-mesa0 and libgl1-mesa-dri");
    }

    void create_context()
    {
        if (!has_extension(eglQueryString(display, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context"))
            fail(platform + " has no EGL_KHR_surfaceless_context");
        if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE)
            fail(platform + " offers no desktop OpenGL (" + egl_error() + ")");
        // No window and no pbuffer is drawn to (a framebuffer object is), but a config must
        // name a surface type: EGL's default is a window.
        const EGLint config_attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                            EGL_OPENGL_BIT, EGL_NONE};
        EGLConfig config = nullptr;
        EGLint count = 0;
        if (eglChooseConfig(display, config_attributes, &config, 1, &count) != EGL_TRUE || count < 1)
            fail(platform + " has no OpenGL config (" + egl_error() + ")");
        const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                             EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                             EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
        context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attributes);
        if (context == EGL_NO_CONTEXT)
            fail(platform + " gives no OpenGL 3.3 core context (" + egl_error() + ")");
        make_current();
    }

    void make_current() const
    {
        if (external)
            return;
        if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) != EGL_TRUE)
            fail("cannot make the OpenGL context current (" + egl_error() + ")");
    }

    static GLuint colormap_texture()
    {
        std::vector<std::uint8_t> texels;
        for (int k = 0; k < kColormapTexels; ++k)
        {
            const Rgb c = viridis(static_cast<double>(k) / (kColormapTexels - 1));
            texels.insert(texels.end(), {c[0], c[1], c[2], 255});
        }
        GLuint texture = 0;
        glGenTextures(1, &texture);
        glBindTexture(GL_TEXTURE_1D, texture);
        glTexImage1D(GL_TEXTURE_1D, 0, GL_RGBA8, kColormapTexels, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                     texels.data());
        glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        return texture;
    }

    static GLuint link_program()
    {
        const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader);
        const GLuint fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
        const GLuint p = glCreateProgram();
        glAttachShader(p, vs);
        glAttachShader(p, fs);
        glLinkProgram(p);
        glDeleteShader(vs);
        glDeleteShader(fs);
        GLint ok = GL_FALSE;
        glGetProgramiv(p, GL_LINK_STATUS, &ok);
        if (ok != GL_TRUE)
        {
            glDeleteProgram(p);
            fail("the shader program does not link");
        }
        return p;
    }
};

namespace {

/// A framebuffer object with colour and depth renderbuffers, deleted with it.
class Framebuffer
{
  public:
    Framebuffer(int width, int height, int samples)
    {
        glGenFramebuffers(1, &fbo_);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
        glGenRenderbuffers(2, rbo_.data());
        glBindRenderbuffer(GL_RENDERBUFFER, rbo_[0]);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rbo_[0]);
        glBindRenderbuffer(GL_RENDERBUFFER, rbo_[1]);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rbo_[1]);
        complete_ = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
    }
    ~Framebuffer()
    {
        glDeleteRenderbuffers(2, rbo_.data());
        glDeleteFramebuffers(1, &fbo_);
    }
    Framebuffer(const Framebuffer&) = delete;
    Framebuffer& operator=(const Framebuffer&) = delete;

    bool complete() const { return complete_; }
    GLuint id() const { return fbo_; }

  private:
    GLuint fbo_ = 0;
    std::array<GLuint, 2> rbo_{};
    bool complete_ = false;
};

/// A panel's vertex and index buffers, deleted with it.
class PanelBuffers
{
  public:
    PanelBuffers(const Panel& p, const Eigen::MatrixX3f& normals, const Eigen::MatrixX4f& colors)
    {
        const Eigen::Index n = p.positions.rows();
        Eigen::Matrix<float, Eigen::Dynamic, kFloats, Eigen::RowMajor> vertices(n, kFloats);
        vertices.leftCols(3) = p.positions.cast<float>();
        vertices.middleCols(3, 3) = normals;
        vertices.rightCols(4) = colors;
        glGenBuffers(2, buffers_.data());
        glBindBuffer(GL_ARRAY_BUFFER, buffers_[0]);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)),
                     vertices.data(), GL_STATIC_DRAW);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers_[1]);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(p.faces.size() * sizeof(int)),
                     p.faces.data(), GL_STATIC_DRAW);
        // position, normal, colour, value
        const std::array<GLint, 4> sizes{3, 3, 3, 1};
        std::size_t offset = 0;
        for (GLuint k = 0; k < sizes.size(); ++k)
        {
            glEnableVertexAttribArray(k);
            glVertexAttribPointer(k, sizes[k], GL_FLOAT, GL_FALSE, kFloats * sizeof(float),
                                  reinterpret_cast<const void*>(offset * sizeof(float)));
            offset += static_cast<std::size_t>(sizes[k]);
        }
        count_ = static_cast<GLsizei>(p.faces.size());
    }
    ~PanelBuffers() { glDeleteBuffers(2, buffers_.data()); }
    PanelBuffers(const PanelBuffers&) = delete;
    PanelBuffers& operator=(const PanelBuffers&) = delete;

    void draw() const { glDrawElements(GL_TRIANGLES, count_, GL_UNSIGNED_INT, nullptr); }

  private:
    static constexpr int kFloats = 10;
    std::array<GLuint, 2> buffers_{};
    GLsizei count_ = 0;
};

}  // namespace

Renderer::Renderer(const ContextOptions& options) : impl_(std::make_unique<Impl>(options)) {}

Renderer::~Renderer() = default;

std::string Renderer::description() const
{
    impl_->make_current();
    const auto* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    return std::string(name != nullptr ? name : "unknown renderer") + " on " + impl_->platform;
}

Image Renderer::render(const Scene& scene, const RenderOptions& options)
{
    const Framing frame = framing(scene, options);
    const bool has_legend = frame.plot_width < options.width;  // the framing left the legend's strip
    const bool has_title = std::any_of(scene.panels.begin(), scene.panels.end(),
                                       [](const Panel& p) { return !p.title.empty(); });
    // The font first: a missing one fails before any drawing, and a picture without text
    // needs none.
    detail::Font* font = nullptr;
    if (has_legend || has_title)
        font = &impl_->font_for(options.font.empty() ? default_font() : options.font);
    impl_->make_current();
    const int columns = static_cast<int>(scene.panels.size());
    const int plot_width = frame.plot_width;
    const double column_width = frame.column_width;
    const Mat3& rotation = frame.rotation;
    const Eigen::Matrix4f view_projection = detail::view_projection(frame).cast<float>();
    const Eigen::Matrix3f normal_rotation = rotation.cast<float>();

    GLint max_samples = 1;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    const int samples = std::clamp(options.samples, 1, std::max(1, static_cast<int>(max_samples)));
    Framebuffer multisampled(options.width, options.height, samples);
    Framebuffer resolved(options.width, options.height, 0);
    if (!multisampled.complete() || !resolved.complete())
        fail("the framebuffer object is incomplete");
    glBindFramebuffer(GL_FRAMEBUFFER, multisampled.id());
    glViewport(0, 0, options.width, options.height);
    glClearColor(options.background[0] / 255.0f, options.background[1] / 255.0f,
                 options.background[2] / 255.0f, 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);

    glUseProgram(impl_->program);
    glBindVertexArray(impl_->vao);
    glUniformMatrix4fv(glGetUniformLocation(impl_->program, "view_projection"), 1, GL_FALSE,
                       view_projection.data());
    glUniformMatrix3fv(glGetUniformLocation(impl_->program, "view_rotation"), 1, GL_FALSE,
                       normal_rotation.data());
    const GLint flat_color = glGetUniformLocation(impl_->program, "flat_color");
    glUniform1i(glGetUniformLocation(impl_->program, "lighting"), options.lighting ? GL_TRUE : GL_FALSE);
    glUniform1i(glGetUniformLocation(impl_->program, "colormap"), 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_1D, impl_->colormap);
    glUniform3f(glGetUniformLocation(impl_->program, "line_color"), 0.12f, 0.12f, 0.15f);
    for (int k = 0; k < columns; ++k)
    {
        const Panel& p = scene.panels[static_cast<std::size_t>(k)];
        const auto [x0, x1] = frame.column(k);
        glViewport(x0, 0, x1 - x0, options.height);
        const PanelBuffers buffers(p, vertex_normals(p), vertex_colors(p, scene, options));
        glUniform1i(flat_color, GL_FALSE);
        glEnable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(1.0f, 1.0f);
        glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
        buffers.draw();
        if (options.wireframe)
        {
            glUniform1i(flat_color, GL_TRUE);
            glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
            buffers.draw();
            glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
        }
    }
    glBindVertexArray(0);
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDisable(GL_DEPTH_TEST);

    glBindFramebuffer(GL_READ_FRAMEBUFFER, multisampled.id());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolved.id());
    glBlitFramebuffer(0, 0, options.width, options.height, 0, 0, options.width, options.height,
                      GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, resolved.id());
    Image image;
    image.width = options.width;
    image.height = options.height;
    image.rgba.resize(static_cast<std::size_t>(options.width) * options.height * 4);
    std::vector<std::uint8_t> bottom_up(image.rgba.size());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, options.width, options.height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    check_gl("drawing");
    const std::size_t row = static_cast<std::size_t>(options.width) * 4;
    for (int y = 0; y < options.height; ++y)
        std::copy_n(bottom_up.begin() + static_cast<std::ptrdiff_t>((options.height - 1 - y) * row), row,
                    image.rgba.begin() + static_cast<std::ptrdiff_t>(y * row));

    for (int k = 0; k < columns; ++k)
    {
        const std::string& title = scene.panels[static_cast<std::size_t>(k)].title;
        if (!title.empty())
            detail::draw_title(image, *font, frame.column(k).first + 8, 6,
                               static_cast<int>(column_width) - 16, title);
    }
    if (has_legend)
        detail::draw_legend(image, *font, plot_width, detail::kLegendWidth, scene.legend);
    return image;
}

std::filesystem::path default_font() { return LAPDEFORM_DEFAULT_FONT; }

Image render_scene(const Scene& scene, const RenderOptions& options, const ContextOptions& context)
{
    return Renderer(context).render(scene, options);
}

}  // namespace lapdeform
