// `lapdeform batch MANIFEST [--shard I/N] [--report FILE.json]`: a manifest's edits in one process
// (lapdeform::batch), one line per edit on stderr.

#include "commands.h"
#include "output.h"

#include <lapdeform/batch.h>

#include <lapdeform/mesh_io.h>

#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>

namespace lapdeform::cli {

namespace {

struct BatchArguments
{
    std::string manifest;
    std::string shard = "0/1";
    std::string report;
    bool quiet = false;
};

void run(const BatchArguments& a)
{
    const batch::Shard shard = batch::parse_shard("--shard", a.shard);
    if (!a.report.empty())
    {
        // Checked before any edit runs, as every command checks its outputs.
        if (std::filesystem::path(a.report).extension() != ".json")
            throw InvalidInput("--report " + quote(a.report) + ": the report is written as JSON (.json)");
        if (const auto refused = output_refusal(a.report, a.manifest, false, "--report"))
            throw InvalidInput(*refused);
    }
    const auto start = Clock::now();
    const batch::Manifest manifest = batch::read_manifest(a.manifest);
    const auto groups = batch::group_edits(manifest);
    std::size_t counts[3] = {0, 0, 0};
    const auto results = batch::run_manifest(manifest, shard, [&](const batch::EditResult& r) {
        ++counts[static_cast<int>(r.status)];
        const std::string where = printable(a.manifest) + ":" + std::to_string(r.line);
        if (r.status == batch::Status::Error)
            std::cerr << "error    " << where << ": " << r.error << '\n';
        else if (!a.quiet)
            std::cerr << (r.status == batch::Status::Ok ? "ok       " : "skipped  ") << where << " -> "
                      << r.output.string() << '\n';
    });
    std::size_t shard_groups = 0;
    for (std::size_t g = 0; g < groups.size(); ++g)
        shard_groups += batch::in_shard(g, shard) ? 1 : 0;
    const double total_ms = milliseconds_since(start);
    if (!a.quiet)
        std::cerr << "batch    " << results.size() << " edits in " << shard_groups << " groups (shard " << a.shard
                  << "): " << counts[0] << " ok, " << counts[2] << " skipped, " << counts[1] << " failed in "
                  << format_ms(total_ms) << '\n';
    if (!a.report.empty())
    {
        nlohmann::json edits = nlohmann::json::array();
        for (const batch::EditResult& r : results)
            edits.push_back(batch::to_json(r));
        const nlohmann::json report = {
            {"manifest", a.manifest},
            {"shard", a.shard},
            {"groups", shard_groups},
            {"counts", {{"ok", counts[0]}, {"skipped", counts[2]}, {"error", counts[1]}}},
            {"total_ms", total_ms},
            {"edits", edits},
        };
        write_atomically(a.report, [&](std::ostream& out) { out << format_json(report); });
    }
    if (counts[1] > 0)
    {
        std::cerr << "lapdeform: batch: " << counts[1] << " of " << results.size() << " edits failed\n";
        throw ExitStatus{1};
    }
}

}  // namespace

void add_batch_command(CLI::App& app)
{
    auto args = std::make_shared<BatchArguments>();
    CLI::App* cmd = app.add_subcommand(
        "batch", "Run a manifest of edits (JSON Lines), one factorisation per mesh, constraint set and options.");
    cmd->footer(
        "Each line: {\"input\": PATH, \"output\": PATH, \"options\": {\"handle\": \"group:head\", \"rotate\": "
        "\"x:15\", \"weights\": \"cotan\", ...}} with deform's long options (without the dashes, '-' as '_') "
        "and values. Relative paths resolve against the manifest's folder. An edit whose outputs are newer than "
        "its input is skipped; a failing edit is reported and the others go on; the exit status is 1 when any "
        "failed. See docs/batch.md.");
    cmd->add_option("manifest", args->manifest, "The manifest (.jsonl)")->required();
    cmd->add_option("--shard", args->shard,
                    "Run only the slice I of N (0 <= I < N) of the manifest's groups, e.g. a job array's index")
        ->capture_default_str();
    cmd->add_option("--report", args->report, "Write every edit's result (status, output, timings) as JSON");
    cmd->add_flag("-q,--quiet", args->quiet, "Only errors on stderr");
    cmd->callback([args] { run(*args); });
}

}  // namespace lapdeform::cli
