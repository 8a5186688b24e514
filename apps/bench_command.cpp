// `lapdeform bench`: the setup and per-pose times and the peak memory of one edit, measured alike
// on every mesh. One configuration per process, so that the peak memory is the configuration's.

#include "arguments.h"
#include "commands.h"
#include "edit.h"
#include "output.h"

#include <lapdeform/benchmark.h>
#include <lapdeform/errors.h>
#include <lapdeform/options/names.h>
#include <lapdeform/report/run_records.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>

namespace lapdeform::cli {

namespace {

struct BenchArguments
{
    EditArguments edit;
    int poses = BenchmarkOptions{}.poses;
    int repetitions = BenchmarkOptions{}.repetitions;
    std::string json;
};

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

// Each repetition's session as deform opens it, so that a refusal reads as deform's does.
SessionSetup driver_session(const Edit& edit, const DeformationOptions& options,
                            const std::string& input)
{
    return [&edit, &options, &input](ProgressSink* progress) {
        Deformer deformer =
            options::open_session(edit.file.mesh, options, input, options::Naming::Flag, progress);
        try
        {
            deformer.set_constraints(edit.handle, edit.fixed, edit.region);
        }
        catch (const InvalidInput& e)
        {
            throw InvalidInput(std::string("--handle/--fixed: ") + e.what());
        }
        return deformer;
    };
}

void run(const BenchArguments& a, const CLI::App& command)
{
    Log log(a.edit.quiet);
    const DeformationOptions options = deformation_options(a.edit);
    BenchmarkOptions protocol;
    protocol.poses = a.poses;
    protocol.repetitions = a.repetitions;
    try
    {
        validate(protocol);
    }
    catch (const InvalidOption& e)
    {
        throw InvalidInput("--" + e.field() + ": " + e.reason());
    }
    Outputs outputs(a.edit.input);
    if (!a.json.empty())
        outputs.add(a.json, "--json", false);

    const Edit edit = load_edit(a.edit, log);
    const Mesh& mesh = edit.file.mesh;
    protocol.on_repetition = [&](const BenchmarkRepetition& r) {
        log.line("bench    repetition " + std::to_string(r.index + 1) + "/" +
                 std::to_string(a.repetitions) + ": setup " + format_ms(r.setup_ms) +
                 ", last pose " + format_ms(r.last_pose_ms));
    };
    const BenchmarkResult b =
        benchmark(driver_session(edit, options, a.edit.input), edit.transform, protocol, &log);

    const report::BenchmarkRun run{a.edit.input, edit.handle.size(), edit.fixed.size(), options,
                                   protocol,     edit.load_ms,       arguments_json(command)};
    std::fputs(report::benchmark_figures(mesh, run, b).c_str(), stdout);
    if (!a.json.empty())
        write_json(outputs, a.json, report::benchmark_json(mesh, run, b));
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
