// `lapdeform view`: an interactive session in a window (GLFW + Dear ImGui). Every pose change is
// a back-substitution on the existing factorisation (Deformer::deform); a change of handle,
// fixed set or options rebuilds the Deformer. The mesh is drawn by lapdeform::render in the
// window's own OpenGL context, so the window shows exactly what `lapdeform render` writes.

#include "arguments.h"
#include "commands.h"
#include "edit.h"
#include "output.h"

#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/names.h>
#include <lapdeform/render.h>
#include <lapdeform/selection.h>

#define GL_GLEXT_PROTOTYPES 1
#include <GLFW/glfw3.h>
#include <GL/glext.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

namespace lapdeform::cli {

namespace {

constexpr int kWindowWidth = 1280;
constexpr int kWindowHeight = 720;
constexpr float kPanelWidth = 380.0f;  // the controls, at the left; the mesh fills the rest
constexpr int kMaxRefinements = 1000;  // the refinements control's range: beyond, a typing slip

struct ViewArguments
{
    EditArguments edit;
    std::string script;
};

/// Everything the user can change, in the words of the `deform` command line.
struct Session
{
    std::string input;
    std::vector<std::string> handle;  // SEL words, their union is the handle
    std::vector<std::string> fixed;
    Vec3 axis = Vec3::UnitX();
    double degrees = 0.0;
    Vec3 translation = Vec3::Zero();
    std::string pivot = "origin";
    DeformationOptions options;
    bool show_field = true;
    View view{30.0, 20.0};

    /// The `lapdeform deform` command line of the current edit.
    std::string command_line(const std::string& output) const
    {
        std::ostringstream c;
        c << "lapdeform deform " << input << " -o " << output;
        for (const auto& h : handle)
            c << " --handle " << h;
        for (const auto& f : fixed)
            c << " --fixed " << f;
        const auto triple = [](const Vec3& v) {
            return format_exact(v.x()) + ',' + format_exact(v.y()) + ',' + format_exact(v.z());
        };
        if (degrees != 0.0)
            c << " --rotate " << triple(axis) << ':' << format_exact(degrees);
        if (pivot != "origin")
            c << " --pivot " << pivot;
        if (!translation.isZero())
            c << " --translate " << triple(translation);
        c << ' ' << option_flags(options);
        return c.str();
    }
};

/// The loaded mesh, its factorised deformer and the current pose.
class Model
{
  public:
    Model(MeshFile file, Session session) : file_(std::move(file)), session_(std::move(session))
    {
        faces_ = triangles(file_.mesh);
        rest_ = positions(file_.mesh);
        current_ = rest_;
        refactor();
    }

    Session& session() { return session_; }
    const MeshFile& file() const { return file_; }
    const Positions& current() const { return current_; }
    const VertexIndices& handle() const { return handle_; }
    double setup_ms() const { return setup_ms_; }
    double solve_ms() const { return solve_ms_; }
    const PoseStatistics& statistics() const { return statistics_; }
    const std::string& status() const { return status_; }

    /// Rebuilds the Deformer: new handle, fixed set or options. On a bad selection the previous
    /// session stays and the status line says why.
    void refactor()
    {
        try
        {
            VertexIndices handle = selection(session_.handle), fixed = selection(session_.fixed);
            const auto start = Clock::now();
            auto deformer = std::make_unique<Deformer>(file_.mesh, session_.options);
            if (!handle.empty())
                deformer->set_constraints(handle, fixed);
            setup_ms_ = milliseconds_since(start);
            deformer_ = std::move(deformer);
            handle_ = std::move(handle);
            status_ = "factorised in " + format_ms(setup_ms_);
        }
        catch (const Error& e)
        {
            status_ = e.what();
        }
        pose();
    }

    /// The session's refinement options, on the existing factorisation (`pose()` shows them).
    void apply_refinement()
    {
        if (deformer_)
            deformer_->set_refinement(session_.options.rotation_iterations,
                                      session_.options.rotation_tolerance);
    }

    /// A new pose on the existing factorisation.
    void pose()
    {
        if (handle_.empty() || !deformer_)
        {
            current_ = rest_;
            return;
        }
        try
        {
            const auto start = Clock::now();
            current_ = deformer_->deform(transform(), &statistics_);
            solve_ms_ = milliseconds_since(start);
        }
        catch (const Error& e)
        {
            status_ = e.what();
        }
    }

    std::vector<double> strength() const
    {
        return deformer_ && !handle_.empty() ? deformer_->strength().strength : std::vector<double>{};
    }

    Panel panel() const
    {
        Panel p{current_, faces_, {}, handle_, {}};
        if (session_.show_field)
            p.scalar = strength();
        return p;
    }

  private:
    VertexIndices selection(const std::vector<std::string>& specs) const
    {
        VertexIndices all;
        for (const auto& spec : specs)
        {
            const VertexIndices v = select_vertices(spec, file_.mesh, file_.groups);
            all.insert(all.end(), v.begin(), v.end());
        }
        std::sort(all.begin(), all.end());
        all.erase(std::unique(all.begin(), all.end()), all.end());
        return all;
    }

    HandleTransform transform() const
    {
        Vec3 pivot = Vec3::Zero();
        if (session_.pivot == "centroid")
        {
            for (int i : handle_)
                pivot += rest_.row(i).transpose();
            pivot /= static_cast<double>(handle_.size());
        }
        else if (session_.pivot != "origin")
            pivot = parse_vec3("pivot", session_.pivot);
        const Vec3 axis = session_.axis.norm() > 0.0 ? session_.axis : Vec3(Vec3::UnitX());
        return HandleTransform::rotation_about(axis, session_.degrees, pivot, session_.translation);
    }

    MeshFile file_;
    Session session_;
    Triangles faces_;
    Positions rest_, current_;
    VertexIndices handle_;
    std::unique_ptr<Deformer> deformer_;
    double setup_ms_ = 0.0, solve_ms_ = 0.0;
    PoseStatistics statistics_;  // of the current pose
    std::string status_;
};

/// One line of a `--script` file applied to the model; returns false on `quit`.
struct ScriptAction
{
    std::optional<std::string> screenshot;
    int fps_frames = 0;
    bool quit = false;
};

ScriptAction apply_line(Model& model, const std::string& line, int number, const std::string& file)
{
    std::istringstream in(line);
    std::string word, value;
    in >> word;
    std::getline(in >> std::ws, value);
    Session& s = model.session();
    ScriptAction action;
    const std::string where = file + " line " + std::to_string(number) + ": ";
    try
    {
        if (word.empty() || word[0] == '#')
            return action;
        if (word == "rotate")
        {
            const Rotation r = parse_rotation("rotate", value);
            s.axis = r.axis;
            s.degrees = r.degrees;
            model.pose();
        }
        else if (word == "translate")
        {
            s.translation = parse_vec3("translate", value);
            model.pose();
        }
        else if (word == "pivot")
        {
            s.pivot = value;
            model.pose();
        }
        else if (word == "handle" || word == "fixed")
        {
            auto& list = word == "handle" ? s.handle : s.fixed;
            list.clear();
            if (value != "none")
                list.push_back(value);
            model.refactor();
        }
        else if (word == "weights")
        {
            s.options.laplacian.weighting = parse_enum<Weighting>("weights", value);
            model.refactor();
        }
        else if (word == "distance")
        {
            s.options.strength.distance = parse_enum<DistanceKind>("distance", value);
            model.refactor();
        }
        else if (word == "falloff")
        {
            s.options.strength.falloff = parse_falloff("falloff", value);
            model.refactor();
        }
        else if (word == "interp")
        {
            s.options.interpolation = parse_enum<Interpolation>("interp", value);
            model.refactor();
        }
        else if (word == "refine")
        {
            // "refine N [TOLERANCE]": the tolerance is 0 (every iteration) unless given.
            std::istringstream words(value);
            std::string iterations, tolerance, extra;
            words >> iterations >> tolerance >> extra;
            const double n = parse_number("refine", iterations);
            const double t = tolerance.empty() ? 0.0 : parse_number("refine", tolerance);
            if (!extra.empty() || n != std::floor(n) || n < 0 || n > kMaxRefinements || t < 0.0)
                throw InvalidInput("refine '" + value + "': expected N [TOLERANCE], N a whole number in [0, " +
                                   std::to_string(kMaxRefinements) + "], the tolerance ≥ 0");
            s.options.rotation_iterations = static_cast<int>(n);
            s.options.rotation_tolerance = t;
            model.apply_refinement();
            model.pose();
        }
        else if (word == "field")
            s.show_field = value != "off";
        else if (word == "view")
            s.view = parse_view(value);
        else if (word == "print")
            std::cout << s.command_line("OUTPUT.obj") << '\n';
        else if (word == "screenshot")
            action.screenshot = value;
        else if (word == "fps")
            action.fps_frames = std::max(1, std::stoi(value));
        else if (word == "quit")
            action.quit = true;
        else
            throw InvalidInput("unknown command '" + word + "'");
    }
    catch (const Error& e)
    {
        throw InvalidInput(where + e.what());
    }
    catch (const std::logic_error&)
    {
        throw InvalidInput(where + "'" + value + "' is not a number");
    }
    if (!model.status().empty() && model.status().rfind("factorised", 0) != 0)
        throw InvalidInput(where + model.status());
    return action;
}

/// The picture of the model, uploaded to a texture the window draws behind the controls.
class MeshView
{
  public:
    MeshView() : renderer_(ContextOptions{-1, true}) { glGenTextures(1, &texture_); }
    ~MeshView() { glDeleteTextures(1, &texture_); }
    MeshView(const MeshView&) = delete;
    MeshView& operator=(const MeshView&) = delete;

    void draw(const Model& model, Session& session, int width, int height)
    {
        Scene scene;
        scene.panels = {model.panel()};
        scene.legend.label = "strength";
        RenderOptions o;
        o.width = std::max(width, 16);
        o.height = std::max(height, 16);
        o.view = session.view;
        const Image image = renderer_.render(scene, o);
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

  private:
    Renderer renderer_;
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

/// What the controls keep between frames besides the session.
struct Controls
{
    std::string save_path;
    std::string message;                       // the last save's outcome
    std::array<float, 4> sphere{0, 0, 0, 0.1f};  // the sphere brush: centre and radius
};

/// Draws the controls; returns what changed: 1 a pose, 2 the factorisation.
int controls(Model& model, Controls& ui)
{
    std::string& save_path = ui.save_path;
    std::string& message = ui.message;
    Session& s = model.session();
    int change = 0;
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(kPanelWidth, static_cast<float>(kWindowHeight)));
    ImGui::Begin("lapdeform", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize);
    ImGui::TextWrapped("%s: %zu vertices", s.input.c_str(), model.file().mesh.n_vertices());
    if (ImGui::CollapsingHeader("Handle", ImGuiTreeNodeFlags_DefaultOpen))
    {
        const auto& groups = model.file().groups.names;
        const std::string current = s.handle.empty() ? "(none)" : s.handle.front();
        if (ImGui::BeginCombo("group", current.c_str()))
        {
            for (const auto& g : groups)
                if (ImGui::Selectable(g.c_str(), current == "group:" + g))
                {
                    s.handle = {"group:" + g};
                    change = 2;
                }
            ImGui::EndCombo();
        }
        auto& sphere = ui.sphere;
        ImGui::InputFloat4("sphere x,y,z,r", sphere.data());
        if (ImGui::Button("use sphere"))
        {
            std::ostringstream spec;
            spec << "sphere:" << sphere[0] << ',' << sphere[1] << ',' << sphere[2] << ',' << sphere[3];
            s.handle = {spec.str()};
            change = 2;
        }
        ImGui::Text("%zu handle vertices", model.handle().size());
    }
    if (ImGui::CollapsingHeader("Pose", ImGuiTreeNodeFlags_DefaultOpen))
    {
        std::array<float, 3> axis{float(s.axis.x()), float(s.axis.y()), float(s.axis.z())};
        float degrees = static_cast<float>(s.degrees);
        std::array<float, 3> t{float(s.translation.x()), float(s.translation.y()), float(s.translation.z())};
        if (ImGui::InputFloat3("axis", axis.data()))
        {
            s.axis = Vec3(axis[0], axis[1], axis[2]);
            change = std::max(change, 1);
        }
        if (ImGui::SliderFloat("angle", &degrees, -180.0f, 180.0f, "%.1f deg"))
        {
            s.degrees = degrees;
            change = std::max(change, 1);
        }
        if (ImGui::DragFloat3("translate", t.data(), 0.01f))
        {
            s.translation = Vec3(t[0], t[1], t[2]);
            change = std::max(change, 1);
        }
        bool centroid = s.pivot == "centroid";
        if (ImGui::Checkbox("pivot at the handle's centroid", &centroid))
        {
            s.pivot = centroid ? "centroid" : "origin";
            change = std::max(change, 1);
        }
    }
    if (ImGui::CollapsingHeader("Scheme", ImGuiTreeNodeFlags_DefaultOpen))
    {
        auto& o = s.options;
        // Every combo is drawn every frame (no short-circuit), and any of them refactors.
        bool scheme = combo("weights", o.laplacian.weighting,
                            {Weighting::Uniform, Weighting::Cotangent, Weighting::MeanValue,
                             Weighting::IntrinsicDelaunay});
        scheme |= combo("distance", o.strength.distance,
                        {DistanceKind::Hops, DistanceKind::Geodesic, DistanceKind::Harmonic});
        scheme |= combo("falloff", o.strength.falloff.kind,
                        {FalloffKind::Linear, FalloffKind::Sigmoid, FalloffKind::Smoothstep,
                         FalloffKind::None});
        scheme |= combo("interp", o.interpolation, {Interpolation::MatrixBlend, Interpolation::Slerp});
        if (scheme)
            change = 2;
        // The refinement keeps the factorisation: a new pose shows it.
        bool refinement = false;
        int iterations = o.rotation_iterations;
        if (ImGui::InputInt("refinements", &iterations, 1, 10, ImGuiInputTextFlags_EnterReturnsTrue))
        {
            o.rotation_iterations = std::clamp(iterations, 0, kMaxRefinements);
            refinement = true;
        }
        double tolerance = o.rotation_tolerance;
        if (ImGui::InputDouble("tolerance", &tolerance, 0.0, 0.0, "%.2g", ImGuiInputTextFlags_EnterReturnsTrue) &&
            tolerance >= 0.0 && std::isfinite(tolerance))
        {
            o.rotation_tolerance = tolerance;
            refinement = true;
        }
        if (refinement)
        {
            model.apply_refinement();
            change = std::max(change, 1);
        }
        ImGui::Text("setup %s, solve %s", format_ms(model.setup_ms()).c_str(),
                    format_ms(model.solve_ms()).c_str());
        if (o.rotation_iterations > 0)
            ImGui::Text("%d refinements, last step %s", model.statistics().iterations,
                        format_number(model.statistics().last_step).c_str());
        ImGui::TextWrapped("%s", model.status().c_str());
    }
    ImGui::Checkbox("strength field colours", &s.show_field);
    if (ImGui::Button("print the deform command"))
        std::cout << s.command_line(save_path) << std::endl;
    std::array<char, 512> path{};
    std::copy_n(save_path.begin(), std::min(save_path.size(), path.size() - 1), path.begin());
    if (ImGui::InputText("file", path.data(), path.size()))
        save_path = path.data();
    if (ImGui::Button("save the mesh"))
    {
        try
        {
            Outputs outputs(s.input);
            outputs.add(save_path, "save", true);
            Mesh result = model.file().mesh;
            set_positions(result, model.current());
            outputs.write(save_path, [&](const auto& to) { write_mesh(to, result, model.file().groups); });
            outputs.commit();
            message = "saved " + save_path;
        }
        catch (const Error& e)
        {
            message = e.what();
        }
    }
    ImGui::TextWrapped("%s", message.c_str());
    ImGui::TextWrapped("Drag on the mesh to turn the camera.");
    ImGui::End();
    return change;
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

void run(const ViewArguments& a, const CLI::App& command)
{
    const Log log(a.edit.quiet);
    Session session;
    session.input = a.edit.input;
    session.handle = a.edit.handle;
    session.fixed = a.edit.fixed;
    session.options = deformation_options(a.edit, command);
    if (!a.edit.rotate.empty())
    {
        const Rotation r = parse_rotation("--rotate", a.edit.rotate);
        session.axis = r.axis;
        session.degrees = r.degrees;
    }
    if (!a.edit.translate.empty())
        session.translation = parse_vec3("--translate", a.edit.translate);
    session.pivot = a.edit.pivot;
    std::vector<std::string> script;
    if (!a.script.empty())
    {
        std::ifstream in(a.script);
        if (!in)
            throw IoError(a.script + ": cannot open the script");
        for (std::string line; std::getline(in, line);)
            script.push_back(line);
    }

    Edit edit = load_edit(a.edit, log);  // checks the selections as deform does
    Model model(std::move(edit.file), session);
    if (model.status().rfind("factorised", 0) != 0)
        throw InvalidInput("--handle/--fixed: " + model.status());
    log.line("setup    " + model.status());

    Window window;
    Gui gui(window.get());
    MeshView view;
    Controls ui;
    ui.save_path = std::filesystem::path(a.edit.input).stem().string() + "_edited.obj";
    bool dirty = true;
    std::size_t next_line = 0;
    int fps_left = 0, fps_total = 0;
    Clock::time_point fps_start;
    std::vector<double> fps_solves;
    while (!glfwWindowShouldClose(window.get()))
    {
        glfwPollEvents();
        std::optional<std::string> shot;
        bool quit = false;
        if (fps_left > 0)
        {
            // A new pose every frame: the measured rate is that of an edit being dragged.
            Session& s = model.session();
            s.degrees += 0.5;
            model.pose();
            fps_solves.push_back(model.solve_ms());
            dirty = true;
        }
        else if (!a.script.empty())
        {
            if (next_line < script.size())
            {
                const ScriptAction action =
                    apply_line(model, script[next_line], static_cast<int>(next_line) + 1, a.script);
                ++next_line;
                shot = action.screenshot;
                quit = action.quit;
                if (action.fps_frames > 0)
                {
                    fps_left = fps_total = action.fps_frames;
                    fps_solves.clear();
                    fps_start = Clock::now();
                }
                dirty = true;
            }
            else
                quit = true;
        }

        int width = 0, height = 0;
        glfwGetFramebufferSize(window.get(), &width, &height);
        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        const int change = controls(model, ui);
        if (change == 2)
            model.refactor();
        else if (change == 1)
            model.pose();
        const ImGuiIO& io = ImGui::GetIO();
        if (!io.WantCaptureMouse && ImGui::IsMouseDragging(ImGuiMouseButton_Left))
        {
            Session& s = model.session();
            s.view.azimuth -= io.MouseDelta.x * 0.4;
            s.view.elevation = std::clamp(s.view.elevation + io.MouseDelta.y * 0.4, -89.0, 89.0);
            dirty = true;
        }
        dirty = dirty || change != 0;
        const int view_width = width - static_cast<int>(kPanelWidth);
        if (dirty)
            view.draw(model, model.session(), view_width, height);
        dirty = false;
        view.show(kPanelWidth);
        ImGui::Render();
        glViewport(0, 0, width, height);
        glClearColor(1.0f, 1.0f, 1.0f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT);
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        if (shot)
        {
            Outputs outputs(a.edit.input);
            outputs.add(*shot, "screenshot", false);
            outputs.write(*shot, [&](const auto& to) { write_png(to, screenshot(width, height)); });
            outputs.commit();
            log.line("view     screenshot " + *shot);
        }
        glfwSwapBuffers(window.get());
        if (fps_left > 0 && --fps_left == 0)
        {
            const double seconds = milliseconds_since(fps_start) / 1000.0;
            std::cout << "view: " << fps_total << " frames, each a new pose solved and drawn, in "
                      << seconds << " s: " << fps_total / seconds << " frames per second (solve median "
                      << format_ms(median(fps_solves)) << ", " << model.file().mesh.n_vertices()
                      << " vertices, " << model.file().mesh.n_faces() << " faces, " << view_width
                      << "x" << height << " pixels)" << std::endl;
        }
        if (quit && fps_left == 0)
            break;
    }
}

}  // namespace

void add_view_command(CLI::App& app)
{
    auto args = std::make_shared<ViewArguments>();
    CLI::App* cmd = app.add_subcommand(
        "view", "Edit interactively in a window: pick the handle, pose it, switch schemes.");
    cmd->footer("Pose changes re-solve on the existing factorisation; handle and scheme changes "
                "refactor (the time is shown). --script FILE runs one command a frame: rotate "
                "AXIS:DEG, translate DX,DY,DZ, pivot P, handle SEL|none, fixed SEL|none, weights W, "
                "distance D, falloff F, interp I, refine N [TOLERANCE], field on|off, view VIEW, "
                "print, fps N, screenshot FILE.png, quit.\n"
                "Example: xvfb-run -s '-screen 0 1280x720x24' lapdeform view creature.obj "
                "--handle group:head --script edit.txt");
    add_edit_options(*cmd, args->edit);
    cmd->get_option("--handle")->required(false);
    cmd->add_option("--script", args->script,
                    "Run these commands, one a frame, then quit (for tests and measurements)");
    cmd->callback([args, cmd] { run(*args, *cmd); });
}

}  // namespace lapdeform::cli
