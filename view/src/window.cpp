// The viewer's window (GLFW + Dear ImGui). Every pose change is a back-substitution on the
// existing factorisation; a change of handle, fixed set or options factorises again (see the
// model). The mesh is drawn by lapdeform::render in the window's own OpenGL context, so the
// window shows exactly what `lapdeform render` writes.

#include <lapdeform/view/window.h>

#include <lapdeform/outputs.h>
#include <lapdeform/timing.h>
#include <lapdeform/options/names.h>
#include <lapdeform/options/option_table.h>

#include <lapdeform/errors.h>
#include <lapdeform/render.h>

#define GL_GLEXT_PROTOTYPES 1
#include <GLFW/glfw3.h>
#include <GL/glext.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

namespace lapdeform::view {

using options::format_number;

namespace {

constexpr int kWindowWidth = 1280;
constexpr int kWindowHeight = 720;
constexpr float kPanelWidth = 380.0f;  // the controls, at the left; the mesh fills the rest

/// The picture of the model, uploaded to a texture the window draws behind the controls.
class MeshView
{
  public:
    MeshView() : renderer_(ContextOptions{-1, true}) { glGenTextures(1, &texture_); }
    ~MeshView() { glDeleteTextures(1, &texture_); }
    MeshView(const MeshView&) = delete;
    MeshView& operator=(const MeshView&) = delete;

    /// Draws the current pose, framed by `frame` when it holds points (a drag in progress), by
    /// the pose itself otherwise.
    void draw(const Model& model, int width, int height, const Positions& frame)
    {
        Scene scene;
        scene.panels = {model.panel()};
        scene.frame = frame;
        scene.legend.label = "strength";
        RenderOptions o;
        o.width = std::max(width, 16);
        o.height = std::max(height, 16);
        o.view = model.session().view;
        const Image image = renderer_.render(scene, o);
        framing_ = lapdeform::framing(scene, o);
        glBindTexture(GL_TEXTURE_2D, texture_);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width, image.height, 0, GL_RGBA,
                     GL_UNSIGNED_BYTE, image.rgba.data());
        size_ = {static_cast<float>(image.width), static_cast<float>(image.height)};
    }

    void show(float x) const
    {
        ImGui::GetBackgroundDrawList()->AddImage(
            reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(texture_)), ImVec2(x, 0.0f),
            ImVec2(x + size_.x, size_.y));
    }

    /// Where the last picture put the scene, its pixels counted from the picture's corner.
    const Framing& framing() const { return framing_; }

  private:
    Renderer renderer_;
    Framing framing_;
    GLuint texture_ = 0;
    ImVec2 size_{0.0f, 0.0f};
};

template <class Enum>
bool combo(const char* label, Enum& value, std::initializer_list<Enum> values)
{
    bool changed = false;
    if (ImGui::BeginCombo(label, std::string(to_string(value)).c_str()))
    {
        for (Enum v : values)
            if (ImGui::Selectable(std::string(to_string(v)).c_str(), v == value))
            {
                changed = v != value;
                value = v;
            }
        ImGui::EndCombo();
    }
    return changed;
}

/// What a left drag on the mesh does.
enum class MouseMode
{
    Orbit,        // turns the camera
    DrawCurve,    // a stroke that picks a control curve
    DragTargets,  // moves the curve's target point nearest the press
    DrawShape,    // the curve's new shape, matched by arc length
};

/// What the controls keep between frames besides the session.
struct Controls
{
    std::string save_path;
    std::string message;                         // the last save's outcome
    std::array<float, 4> sphere{0, 0, 0, 0.1f};  // the sphere brush: centre and radius
    MouseMode mouse = MouseMode::Orbit;
    std::vector<ImVec2> stroke;                  // the stroke being drawn, window pixels
    int dragged = -1;                            // the target point being dragged, or −1
    Positions held_frame;                        // while it is dragged: the pose the drag
                                                 // started from, which frames the picture
};

// Pixels within which a press grabs a target point.
constexpr float kGrabPixels = 10.0f;

bool same_view(const View& a, const View& b)
{
    return a.azimuth == b.azimuth && a.elevation == b.elevation;
}

/// The screen-plane point (right·p, up·p) drawn at window pixel `at`, the mesh's picture
/// starting at column `left`.
Eigen::Vector2d plane_at(const MeshView& view, ImVec2 at, float left)
{
    return view.framing().plane(Eigen::Vector2d(at.x - left, at.y));
}

/// The window pixel where the screen-plane point `s` is drawn.
ImVec2 pixel_of(const MeshView& view, const Eigen::Vector2d& s, float left)
{
    const Mat3& r = view.framing().rotation;
    const Eigen::Vector2d px =
        view.framing().pixel(Vec3(s.x() * r.row(0).transpose() + s.y() * r.row(1).transpose()));
    return ImVec2(static_cast<float>(px.x()) + left, static_cast<float>(px.y()));
}

void curve_controls(Model& model, Controls& ui)
{
    int mode = static_cast<int>(ui.mouse);
    ImGui::RadioButton("turn the camera", &mode, static_cast<int>(MouseMode::Orbit));
    ImGui::RadioButton("draw a curve on the mesh", &mode, static_cast<int>(MouseMode::DrawCurve));
    ImGui::RadioButton("drag its targets", &mode, static_cast<int>(MouseMode::DragTargets));
    ImGui::RadioButton("draw its new shape", &mode, static_cast<int>(MouseMode::DrawShape));
    ui.mouse = static_cast<MouseMode>(mode);
    StrokeOptions stroke = model.session().stroke;
    bool band = stroke.pick == StrokePick::Band;
    if (ImGui::Checkbox("band (every vertex near the stroke)", &band))
    {
        stroke.pick = band ? StrokePick::Band : StrokePick::Thin;
        model.set_stroke(stroke);
    }
    float reach = static_cast<float>(model.session().reach);
    if (ImGui::SliderFloat("drag reach", &reach, 0.0f, 1.0f, "%.2f of the curve"))
        model.set_reach(std::clamp(static_cast<double>(reach), 0.0, 1.0));
    if (model.curve().empty())
        return;
    ImGui::TextWrapped("curve of %zu vertices, off its targets by max %s, rms %s", model.curve().size(),
                format_number(model.curve_max_error()).c_str(), format_number(model.curve_rms_error()).c_str());
    if (!same_view(model.session().view, model.curve_view()) && ImGui::Button("back to the curve's view"))
        model.set_view(model.curve_view());
    if (ImGui::Button("leave curve mode"))
        model.clear_curve();
}

// A left drag on the mesh, as `ui.mouse` says.
void mouse_on_mesh(Model& model, Controls& ui, const MeshView& view)
{
    const ImGuiIO& io = ImGui::GetIO();
    const bool curve_view = !model.curve().empty() && same_view(model.session().view, model.curve_view());
    const bool drawing = ui.mouse == MouseMode::DrawCurve || (ui.mouse == MouseMode::DrawShape && curve_view);
    if (ui.mouse == MouseMode::Orbit || (ui.mouse == MouseMode::DragTargets && !curve_view) ||
        (ui.mouse == MouseMode::DrawShape && !curve_view))
    {
        if (!io.WantCaptureMouse && ImGui::IsMouseDragging(ImGuiMouseButton_Left))
            model.orbit(-io.MouseDelta.x * 0.4, io.MouseDelta.y * 0.4);
        return;
    }
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left) && !io.WantCaptureMouse)
    {
        ui.stroke.assign(1, io.MousePos);
        ui.dragged = -1;
        if (ui.mouse == MouseMode::DragTargets)
        {
            float best = kGrabPixels;
            for (Eigen::Index k = 0; k < model.curve_targets().rows(); ++k)
            {
                const ImVec2 p = pixel_of(view, model.curve_targets().row(k).transpose(), kPanelWidth);
                const float d = std::hypot(p.x - io.MousePos.x, p.y - io.MousePos.y);
                if (d < best)
                {
                    best = d;
                    ui.dragged = static_cast<int>(k);
                }
            }
            // The picture keeps its framing while the target moves, so the point stays under
            // the pointer; it is framed again on release.
            if (ui.dragged >= 0)
                ui.held_frame = model.current();
        }
        return;
    }
    if (ui.stroke.empty())
        return;
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left))
    {
        const ImVec2 last = ui.stroke.back();
        if (std::hypot(io.MousePos.x - last.x, io.MousePos.y - last.y) < 2.0f)
            return;
        ui.stroke.push_back(io.MousePos);
        const Eigen::Vector2d at = plane_at(view, io.MousePos, kPanelWidth);
        if (ui.dragged >= 0 && at.allFinite())
            model.set_curve_target(ui.dragged, at);
        return;
    }
    // Released: a drawn stroke or shape is applied once, whole.
    if (drawing && ui.stroke.size() >= 2)
    {
        Polyline points(static_cast<Eigen::Index>(ui.stroke.size()), 2);
        for (std::size_t k = 0; k < ui.stroke.size(); ++k)
            points.row(static_cast<Eigen::Index>(k)) = plane_at(view, ui.stroke[k], kPanelWidth).transpose();
        if (ui.mouse == MouseMode::DrawCurve)
        {
            model.pick_curve(points);
            if (model.ok())
                ui.mouse = MouseMode::DragTargets;
        }
        else
            model.set_curve_shape(points);
    }
    ui.stroke.clear();
    ui.dragged = -1;
    ui.held_frame.resize(0, 3);
}

// The stroke being drawn and, in the curve's view, its target points over the mesh.
void curve_overlay(const Model& model, const Controls& ui, const MeshView& view)
{
    ImDrawList* draw = ImGui::GetForegroundDrawList();
    const ImU32 stroke_colour = IM_COL32(30, 110, 220, 255), target_colour = IM_COL32(200, 30, 60, 255);
    const bool drawing = ui.mouse == MouseMode::DrawCurve || ui.mouse == MouseMode::DrawShape;
    for (std::size_t k = 1; drawing && k < ui.stroke.size(); ++k)
        draw->AddLine(ui.stroke[k - 1], ui.stroke[k], stroke_colour, 2.0f);
    if (model.curve().empty() || !same_view(model.session().view, model.curve_view()))
        return;
    const Polyline& targets = model.curve_targets();
    for (Eigen::Index k = 0; k < targets.rows(); ++k)
    {
        const ImVec2 p = pixel_of(view, targets.row(k).transpose(), kPanelWidth);
        if (k > 0)
            draw->AddLine(pixel_of(view, targets.row(k - 1).transpose(), kPanelWidth), p, target_colour, 1.5f);
        draw->AddCircleFilled(p, static_cast<int>(k) == ui.dragged ? 6.0f : 3.5f, target_colour);
    }
}

void handle_controls(Model& model, Controls& ui)
{
    const Session& s = model.session();
    const std::string current = s.handle.empty() ? "(none)" : s.handle.front();
    if (ImGui::BeginCombo("group", current.c_str()))
    {
        for (const auto& g : model.file().groups.names)
            if (ImGui::Selectable(g.c_str(), current == "group:" + g))
                model.set_handle({"group:" + g});
        ImGui::EndCombo();
    }
    auto& sphere = ui.sphere;
    ImGui::InputFloat4("sphere x,y,z,r", sphere.data());
    if (ImGui::Button("use sphere"))
    {
        std::ostringstream spec;
        spec << "sphere:" << sphere[0] << ',' << sphere[1] << ',' << sphere[2] << ',' << sphere[3];
        model.set_handle({spec.str()});
    }
    ImGui::Text("%zu handle vertices", model.handle().size());
}

void pose_controls(Model& model)
{
    const Session& s = model.session();
    std::array<float, 3> axis{float(s.axis.x()), float(s.axis.y()), float(s.axis.z())};
    float degrees = static_cast<float>(s.degrees);
    std::array<float, 3> t{float(s.translation.x()), float(s.translation.y()), float(s.translation.z())};
    if (ImGui::InputFloat3("axis", axis.data()))
        model.set_rotation(Vec3(axis[0], axis[1], axis[2]), s.degrees);
    if (ImGui::SliderFloat("angle", &degrees, -180.0f, 180.0f, "%.1f deg"))
        model.set_rotation(s.axis, degrees);
    if (ImGui::DragFloat3("translate", t.data(), 0.01f))
        model.set_translation(Vec3(t[0], t[1], t[2]));
    bool centroid = s.pivot == "centroid";
    if (ImGui::Checkbox("pivot at the handle's centroid", &centroid))
        model.set_pivot(centroid ? "centroid" : "origin");
}

void scheme_controls(Model& model)
{
    DeformationOptions o = model.session().options;
    // Every combo is drawn every frame (no short-circuit), and any of them factorises again.
    bool scheme = combo("weights", o.laplacian.weighting,
                        {Weighting::Uniform, Weighting::Cotangent, Weighting::MeanValue,
                         Weighting::IntrinsicDelaunay});
    scheme |= combo("distance", o.strength.distance,
                    {DistanceKind::Hops, DistanceKind::Geodesic, DistanceKind::Harmonic});
    scheme |= combo("falloff", o.strength.falloff.kind,
                    {FalloffKind::Linear, FalloffKind::Sigmoid, FalloffKind::Smoothstep, FalloffKind::None});
    scheme |= combo("interp", o.interpolation, {Interpolation::MatrixBlend, Interpolation::Slerp});
    if (scheme)
        model.set_options(o);
    // The refinement keeps the factorisation: a new pose shows it.
    int iterations = o.rotation_iterations;
    if (ImGui::InputInt("refinements", &iterations, 1, 10, ImGuiInputTextFlags_EnterReturnsTrue))
        model.set_refinement(std::clamp(iterations, 0, kMaxRefinements), o.rotation_tolerance);
    double tolerance = o.rotation_tolerance;
    if (ImGui::InputDouble("tolerance", &tolerance, 0.0, 0.0, "%.2g", ImGuiInputTextFlags_EnterReturnsTrue) &&
        tolerance >= 0.0 && std::isfinite(tolerance))
        model.set_refinement(o.rotation_iterations, tolerance);
    ImGui::Text("setup %s, solve %s", format_ms(model.setup_ms()).c_str(), format_ms(model.solve_ms()).c_str());
    if (o.rotation_iterations > 0)
        ImGui::Text("%d refinements, last step %s", model.statistics().iterations,
                    format_number(model.statistics().last_step).c_str());
    ImGui::TextWrapped("%s", model.status().c_str());
}

/// Draws the controls; each acts on the model as it changes.
void controls(Model& model, Controls& ui)
{
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(kPanelWidth, static_cast<float>(kWindowHeight)));
    ImGui::Begin("lapdeform", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize);
    ImGui::TextWrapped("%s: %zu vertices", model.session().input.c_str(), model.file().mesh.n_vertices());
    if (ImGui::CollapsingHeader("Handle", ImGuiTreeNodeFlags_DefaultOpen))
        handle_controls(model, ui);
    if (ImGui::CollapsingHeader("Pose", ImGuiTreeNodeFlags_DefaultOpen))
        pose_controls(model);
    if (ImGui::CollapsingHeader("Curve", ImGuiTreeNodeFlags_DefaultOpen))
        curve_controls(model, ui);
    if (ImGui::CollapsingHeader("Scheme", ImGuiTreeNodeFlags_DefaultOpen))
        scheme_controls(model);
    bool show_field = model.session().show_field;
    if (ImGui::Checkbox("strength field colours", &show_field))
        model.set_show_field(show_field);
    if (ImGui::Button("print the driver command"))
        std::cout << model.command_line(ui.save_path) << std::endl;
    std::array<char, 512> path{};
    std::copy_n(ui.save_path.begin(), std::min(ui.save_path.size(), path.size() - 1), path.begin());
    if (ImGui::InputText("file", path.data(), path.size()))
        ui.save_path = path.data();
    if (ImGui::Button("save the mesh"))
    {
        try
        {
            model.save(ui.save_path);
            ui.message = "saved " + ui.save_path;
        }
        catch (const Error& e)
        {
            ui.message = e.what();
        }
    }
    ImGui::TextWrapped("%s", ui.message.c_str());
    ImGui::TextWrapped("Drag on the mesh to turn the camera, or as the Curve section says.");
    ImGui::End();
}

Image screenshot(int width, int height)
{
    Image image;
    image.width = width;
    image.height = height;
    std::vector<std::uint8_t> bottom_up(static_cast<std::size_t>(width) * height * 4);
    glReadBuffer(GL_BACK);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
    image.rgba.resize(bottom_up.size());
    const std::size_t row = static_cast<std::size_t>(width) * 4;
    for (int y = 0; y < height; ++y)
        std::copy_n(bottom_up.begin() + static_cast<std::ptrdiff_t>((height - 1 - y) * row), row,
                    image.rgba.begin() + static_cast<std::ptrdiff_t>(y * row));
    return image;
}

/// GLFW and its window, released in reverse order.
class Window
{
  public:
    Window()
    {
        glfwSetErrorCallback([](int, const char* text) { last_error() = text; });
        if (glfwInit() != GLFW_TRUE)
            throw Error("view: no window system (" + last_error() + "); is DISPLAY set? (xvfb-run "
                        "runs the viewer without a screen)");
        glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
        glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
        glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
        glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
        window_ = glfwCreateWindow(kWindowWidth, kWindowHeight, "lapdeform view", nullptr, nullptr);
        if (window_ == nullptr)
        {
            glfwTerminate();
            throw Error("view: cannot open an OpenGL 3.3 window (" + last_error() + ")");
        }
        glfwMakeContextCurrent(window_);
        glfwSwapInterval(0);  // frame rates are measured, not capped by the display
    }
    ~Window()
    {
        glfwDestroyWindow(window_);
        glfwTerminate();
    }
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;

    GLFWwindow* get() const { return window_; }

  private:
    static std::string& last_error()
    {
        static std::string text = "no error text";
        return text;
    }
    GLFWwindow* window_ = nullptr;
};

/// Dear ImGui on the window, shut down with it.
class Gui
{
  public:
    explicit Gui(GLFWwindow* window)
    {
        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini in the working directory
        ImGui_ImplGlfw_InitForOpenGL(window, true);
        ImGui_ImplOpenGL3_Init("#version 330");
    }
    ~Gui()
    {
        ImGui_ImplOpenGL3_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
    }
    Gui(const Gui&) = delete;
    Gui& operator=(const Gui&) = delete;
};

// The frames of an `fps N` measurement.
struct FpsMeasurement
{
    int left = 0, total = 0;
    Clock::time_point start;
    std::vector<double> solves;
};

}  // namespace

void run_window(Model& model, const Script* script, const std::function<void(const std::string&)>& note)
{
    Window window;
    Gui gui(window.get());
    MeshView view;
    Controls ui;
    ui.save_path = std::filesystem::path(model.session().input).stem().string() + "_edited.obj";
    bool dirty = true;
    std::size_t next_line = 0;
    FpsMeasurement fps;
    while (!glfwWindowShouldClose(window.get()))
    {
        glfwPollEvents();
        WindowRequest request;
        if (fps.left > 0)
        {
            // A new pose every frame: the measured rate is that of an edit being dragged.
            model.turn(0.5);
            fps.solves.push_back(model.solve_ms());
            dirty = true;
        }
        else if (script != nullptr)
        {
            if (next_line < script->lines.size())
            {
                request = run_line(model, *script, script->lines[next_line++], std::cout);
                if (request.fps_frames > 0)
                    fps = {request.fps_frames, request.fps_frames, Clock::now(), {}};
                dirty = true;
            }
            else
                request.quit = true;
        }

        int width = 0, height = 0;
        glfwGetFramebufferSize(window.get(), &width, &height);
        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        const unsigned long before = model.revision();
        const bool held = ui.held_frame.rows() > 0;
        controls(model, ui);
        mouse_on_mesh(model, ui, view);
        dirty = dirty || model.revision() != before || held != (ui.held_frame.rows() > 0);
        const int view_width = width - static_cast<int>(kPanelWidth);
        if (dirty)
            view.draw(model, view_width, height, ui.held_frame);
        dirty = false;
        view.show(kPanelWidth);
        curve_overlay(model, ui, view);
        ImGui::Render();
        glViewport(0, 0, width, height);
        glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT);
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        if (request.screenshot)
        {
            Outputs outputs(model.session().input);
            outputs.add(*request.screenshot, "screenshot", false);
            outputs.write(*request.screenshot, [&](const auto& to) { write_png(to, screenshot(width, height)); });
            outputs.commit();
            note("view     screenshot " + *request.screenshot);
        }
        glfwSwapBuffers(window.get());
        if (fps.left > 0 && --fps.left == 0)
        {
            const double seconds = milliseconds_since(fps.start) / 1000.0;
            std::cout << "view: " << fps.total << " frames, each a new pose solved and drawn, in "
                      << seconds << " s: " << fps.total / seconds << " frames per second (solve median "
                      << format_ms(median(fps.solves)) << ", " << model.file().mesh.n_vertices()
                      << " vertices, " << model.file().mesh.n_faces() << " faces, " << view_width
                      << "x" << height << " pixels)" << std::endl;
        }
        if (request.quit && fps.left == 0)
            break;
    }
}

}  // namespace lapdeform::view
