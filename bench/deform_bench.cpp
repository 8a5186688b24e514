// Setup and per-pose times of the report's head edit, with the report's system and with the
// paper's defaults, on the report's tiger (from LAPDEFORM_MESHES) and the generated creature.
//
//   build/bench/lapdeform_bench --benchmark_repetitions=15 --benchmark_report_aggregates_only=true
//
// Setup is assembly + analysis + factorisation (Deformer construction and set_constraints);
// a new handle is `set_constraints` again in a session, which reuses the symbolic analysis while
// the unknowns stay the same (always, for soft constraints on the whole mesh); a pose is one
// `deform` call: T_i, the right-hand side and the back-substitution. Freed memory stays in the
// process, as in the driver (apps/main.cpp): otherwise each setup's timing would include the
// kernel faulting the previous session's workspaces in again (tiger, report: 0.9–1.5 ms).

#include <lapdeform/deformation.h>
#include <lapdeform/mesh_io.h>
#include <lapdeform/selection.h>
#include <lapdeform/shapes.h>

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace {

using namespace lapdeform;

struct Scene
{
    Mesh mesh;
    VertexIndices handle;
};

std::optional<Scene> tiger()
{
    const char* dir = std::getenv("LAPDEFORM_MESHES");
    if (!dir)
        return std::nullopt;
    const std::filesystem::path path = std::filesystem::path(dir) / "tiger.obj";
    if (!std::filesystem::exists(path))
        return std::nullopt;
    MeshFile file = read_mesh(path);
    VertexIndices head = select_vertices("group:object11", file.mesh, file.groups);
    return Scene{std::move(file.mesh), std::move(head)};
}

Scene creature()
{
    Shape shape = make_creature();
    VertexIndices head = select_vertices("group:head", shape.mesh, shape.groups);
    return Scene{std::move(shape.mesh), std::move(head)};
}

const HandleTransform kRaise = HandleTransform::rotation_about({1, 0, 0}, -15);

DeformationOptions options_for(bool report)
{
    return report ? DeformationOptions::report() : DeformationOptions{};
}

void setup(benchmark::State& state, const Scene& scene, bool report)
{
    for (auto _ : state)
    {
        Deformer deformer(scene.mesh, options_for(report));
        deformer.set_constraints(scene.handle);
        benchmark::DoNotOptimize(deformer);
    }
    state.counters["vertices"] = static_cast<double>(scene.mesh.n_vertices());
}

void new_handle(benchmark::State& state, const Scene& scene, bool report)
{
    Deformer deformer(scene.mesh, options_for(report));
    deformer.set_constraints(scene.handle);
    for (auto _ : state)
        deformer.set_constraints(scene.handle);
    state.counters["vertices"] = static_cast<double>(scene.mesh.n_vertices());
}

void pose(benchmark::State& state, const Scene& scene, bool report)
{
    Deformer deformer(scene.mesh, options_for(report));
    deformer.set_constraints(scene.handle);
    for (auto _ : state)
    {
        Positions x = deformer.deform(kRaise);
        benchmark::DoNotOptimize(x.data());
    }
    state.counters["vertices"] = static_cast<double>(scene.mesh.n_vertices());
}

void register_scene(const std::string& name, const Scene& scene)
{
    for (bool report : {true, false})
    {
        const std::string system = report ? "report" : "paper";
        benchmark::RegisterBenchmark(("setup/" + name + "/" + system).c_str(),
                                     [&scene, report](benchmark::State& s) { setup(s, scene, report); })
            ->Unit(benchmark::kMillisecond);
        benchmark::RegisterBenchmark(("new-handle/" + name + "/" + system).c_str(),
                                     [&scene, report](benchmark::State& s) { new_handle(s, scene, report); })
            ->Unit(benchmark::kMillisecond);
        benchmark::RegisterBenchmark(("pose/" + name + "/" + system).c_str(),
                                     [&scene, report](benchmark::State& s) { pose(s, scene, report); })
            ->Unit(benchmark::kMillisecond);
    }
}

}  // namespace

int main(int argc, char** argv)
{
#if defined(__GLIBC__)  // the driver's thresholds (apps/main.cpp, keep_freed_memory)
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
    static const Scene generated = creature();
    static const std::optional<Scene> report_tiger = tiger();
    register_scene("creature", generated);
    if (report_tiger)
        register_scene("tiger", *report_tiger);
    else
        std::cerr << "tiger.obj not found: set LAPDEFORM_MESHES to the shared meshes directory\n";
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv))
        return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
