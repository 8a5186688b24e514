// `lapdeform bench`: the setup and per-pose times and the peak memory of one edit, measured alike
// on every mesh. One configuration per process, so that the peak memory is the configuration's.

#include "arguments.h"
#include "commands.h"
#include "edit.h"
#include "output.h"

#include <lapdeform/deformation.h>
#include <lapdeform/errors.h>
#include <lapdeform/options/names.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

namespace lapdeform::cli {

namespace {

// Beyond these a run is a mistake in the arguments, not a measurement.
constexpr int kMaxPoses = 10000;
constexpr int kMaxRepetitions = 1000;

struct BenchArguments
{
    EditArguments edit;
    int poses = 5;
    int repetitions = 3;
    std::string json;
};

constexpr double kKiBPerMiB = 1024.0;

// The process's peak resident set so far, in MiB (Linux reports ru_maxrss in KiB).
double peak_rss_mib()
{
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return static_cast<double>(usage.ru_maxrss) / kKiBPerMiB;
}

// The process's resident set now, in MiB; the peak so far where /proc is not available.
double current_rss_mib()
{
    std::ifstream statm("/proc/self/statm");
    long long total_pages = 0, resident_pages = 0;
    if (!(statm >> total_pages >> resident_pages))
        return peak_rss_mib();
    return static_cast<double>(resident_pages) * static_cast<double>(sysconf(_SC_PAGESIZE)) /
           (kKiBPerMiB * kKiBPerMiB);
}

struct Spread
{
    double median, min, max;
};

Spread spread(const std::vector<double>& values)
{
    const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
    return {median(values), *lo, *hi};
}

// The axis along which the mesh's bounding box is longest (the first on a tie), as slabs
// measure it.
char longest_axis(const Mesh& mesh)
{
    Eigen::AlignedBox<double, 3> box;
    for (auto v : mesh.vertices())
        box.extend(point(mesh, v));
    int axis = 0;
    box.sizes().maxCoeff(&axis);
    return "xyz"[axis];
}

// Every option given on the command line with its words, so that a record names the
// configuration exactly, whatever options the edit takes.
nlohmann::json arguments_json(const CLI::App& command)
{
    nlohmann::json given = nlohmann::json::object();
    for (const CLI::Option* option : command.get_options())
        if (option->count() > 0 && option->get_name() != "--help")
            given[option->get_name()] = option->results();
    return given;
}

void print_figure(const char* name, const std::string& value)
{
    std::printf("%-22s %s\n", name, value.c_str());
}

void print_figure(const char* name, std::size_t count) { print_figure(name, std::to_string(count)); }

void print_figure(const char* name, double value) { print_figure(name, format_number(value)); }

void run(const BenchArguments& a, const CLI::App& command)
{
    Log log(a.edit.quiet);
    const DeformationOptions options = deformation_options(a.edit);
    if (a.poses < 1 || a.poses > kMaxPoses)
        throw InvalidInput("--poses: must be between 1 and " + std::to_string(kMaxPoses));
    if (a.repetitions < 1 || a.repetitions > kMaxRepetitions)
        throw InvalidInput("--repetitions: must be between 1 and " + std::to_string(kMaxRepetitions));
    Outputs outputs(a.edit.input);
    if (!a.json.empty())
        outputs.add(a.json, "--json", false);

    const Edit edit = load_edit(a.edit, log);
    const Mesh& mesh = edit.file.mesh;
    const double loaded_mib = current_rss_mib();

    // Each repetition is a new session: construction and set_constraints are the setup, then
    // the poses sweep the edit from its first step to the full transform, as an interactive
    // drag does. The previous session is gone before the next is built.
    std::vector<double> setup_ms, pose_ms;
    for (int r = 0; r < a.repetitions; ++r)
    {
        auto start = Clock::now();
        Deformer deformer = options::open_session(edit.file.mesh, options, a.edit.input, options::Naming::Flag, &log);
        try
        {
            deformer.set_constraints(edit.handle, edit.fixed, edit.region);
        }
        catch (const InvalidInput& e)
        {
            throw InvalidInput(std::string("--handle/--fixed: ") + e.what());
        }
        setup_ms.push_back(milliseconds_since(start));
        deformer.set_progress(nullptr);  // the poses' times are the solves', with no line drawn
        for (int k = 1; k <= a.poses; ++k)
        {
            const HandleTransform pose = partial_transform(edit.transform, double(k) / a.poses);
            start = Clock::now();
            const Positions x = deformer.deform(pose);
            pose_ms.push_back(milliseconds_since(start));
            if (!x.allFinite())
                throw SolverError("pose " + std::to_string(k) + " is not finite");
        }
        log.line("bench    repetition " + std::to_string(r + 1) + "/" + std::to_string(a.repetitions) +
                 ": setup " + format_ms(setup_ms.back()) + ", last pose " + format_ms(pose_ms.back()));
    }
    const double peak_mib = peak_rss_mib();
    const Spread setup = spread(setup_ms);
    const Spread pose = spread(pose_ms);

    print_figure("input", a.edit.input);
    print_figure("vertices", mesh.n_vertices());
    print_figure("faces", mesh.n_faces());
    print_figure("handle", edit.handle.size());
    print_figure("fixed", edit.fixed.size());
    print_figure("longest_axis", std::string(1, longest_axis(mesh)));
    print_figure("configuration", option_flags(options));  // the flags that reproduce it
    print_figure("repetitions", std::size_t(a.repetitions));
    print_figure("poses", std::size_t(a.poses));
    print_figure("load_ms", edit.load_ms);
    print_figure("setup_median_ms", setup.median);
    print_figure("setup_min_ms", setup.min);
    print_figure("setup_max_ms", setup.max);
    print_figure("pose_median_ms", pose.median);
    print_figure("pose_min_ms", pose.min);
    print_figure("pose_max_ms", pose.max);
    print_figure("peak_rss_mib", peak_mib);
    print_figure("loaded_rss_mib", loaded_mib);
    print_figure("peak_above_loaded_mib", peak_mib - loaded_mib);

    if (!a.json.empty())
    {
        const nlohmann::json record = {
            {"input", a.edit.input},
            {"vertices", mesh.n_vertices()},
            {"faces", mesh.n_faces()},
            {"handle_count", edit.handle.size()},
            {"fixed_count", edit.fixed.size()},
            {"configuration", options_json(options)},
            {"arguments", arguments_json(command)},
            {"repetitions", a.repetitions},
            {"poses", a.poses},
            {"timings_ms",
             {{"load", edit.load_ms},
              {"setup", setup_ms},
              {"pose", pose_ms},
              {"setup_median", setup.median},
              {"setup_min", setup.min},
              {"setup_max", setup.max},
              {"pose_median", pose.median},
              {"pose_min", pose.min},
              {"pose_max", pose.max}}},
            {"memory_mib",
             {{"peak_rss", peak_mib}, {"loaded_rss", loaded_mib}, {"peak_above_loaded", peak_mib - loaded_mib}}},
        };
        write_json(outputs, a.json, record);
    }
    outputs.commit();
}

}  // namespace

void add_bench_command(CLI::App& app)
{
    auto args = std::make_shared<BenchArguments>();
    CLI::App* cmd = app.add_subcommand(
        "bench", "Time one edit: setup (assembly, analysis, factorisation) and poses, and peak memory.");
    cmd->footer(
        "Loads the mesh once, then --repetitions times builds a session (Deformer and "
        "set_constraints: the setup) and poses it --poses times, the transform scaled by "
        "k/poses. Prints one line per figure on stdout: counts, the configuration, medians, "
        "minima and maxima of the setup and per-pose times, the peak resident memory (getrusage) "
        "and its excess over the memory held once the mesh is loaded; on stderr, unless --quiet, "
        "each setup's phases (graph, analysis, factorisation), never the timed poses'. Run one "
        "configuration per process: the peak is the process's.\n"
        "Example: lapdeform bench tiger.obj --handle slab:longest,0.9,1 --fixed slab:longest,0,0.1 "
        "--rotate x:30 --pivot centroid --preset report");
    add_edit_options(*cmd, args->edit);
    cmd->add_option("--poses", args->poses, "Poses per session (at most 10000)")->capture_default_str();
    cmd->add_option("--repetitions", args->repetitions, "Sessions, each set up anew (at most 1000)")
        ->capture_default_str();
    cmd->add_option("--json", args->json, "Also write the figures and every time as JSON");
    cmd->callback([args, cmd] { naming_input(args->edit.input, [&] { run(*args, *cmd); }); });
}

}  // namespace lapdeform::cli
