// Skeleton take costs, each next to a baseline measured in the same run:
// - reading 01_01.bvh (2752 frames x 38 joints) through read_skeleton vs assimp's ReadFile alone
//   (the cost of the pre-scan, key checks and resampling on top of assimp's parse);
// - world_pose of every frame into caller buffers vs the allocating convenience overload and vs
//   copying the frame's local transforms (the memory traffic floor).
#include <cstring>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/scene.h>
#include <benchmark/benchmark.h>

#include "formats/skeleton_reader.hpp"
#include "tests/test_support.hpp"

namespace {

const std::string& take_path() {
    static const std::string path = mimic::test::debian_bvh("01_01.bvh");
    return path;
}

const mimic::SkeletonTake& take() {
    static const mimic::SkeletonTake t = mimic::read_skeleton(take_path());
    return t;
}

void BM_AssimpReadFileBaseline(benchmark::State& state) {
    for (auto _ : state) {
        Assimp::Importer importer;
        importer.SetPropertyInteger(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, 1);
        benchmark::DoNotOptimize(importer.ReadFile(take_path(), 0));
    }
}
BENCHMARK(BM_AssimpReadFileBaseline)->Unit(benchmark::kMillisecond);

void BM_ReadSkeleton(benchmark::State& state) {
    for (auto _ : state) benchmark::DoNotOptimize(mimic::read_skeleton(take_path()));
}
BENCHMARK(BM_ReadSkeleton)->Unit(benchmark::kMillisecond);

void BM_CopyLocalsBaseline(benchmark::State& state) {
    const auto& t = take();
    std::vector<double> frame(t.joint_count() * mimic::SkeletonTake::kStride);
    for (auto _ : state)
        for (std::size_t f = 0; f < t.frame_count(); ++f) {
            std::memcpy(frame.data(), &t.local_data()[f * frame.size()], frame.size() * sizeof(double));
            benchmark::DoNotOptimize(frame.data());
        }
    state.SetItemsProcessed(std::int64_t(state.iterations() * t.frame_count()));
}
BENCHMARK(BM_CopyLocalsBaseline)->Unit(benchmark::kMicrosecond);

void BM_WorldPoseBuffers(benchmark::State& state) {
    const auto& t = take();
    std::vector<Eigen::Vector3d> p(t.joint_count());
    std::vector<Eigen::Quaterniond> q(t.joint_count());
    for (auto _ : state)
        for (std::size_t f = 0; f < t.frame_count(); ++f) {
            t.world_pose(f, p, q);
            benchmark::DoNotOptimize(p.data());
        }
    state.SetItemsProcessed(std::int64_t(state.iterations() * t.frame_count()));
}
BENCHMARK(BM_WorldPoseBuffers)->Unit(benchmark::kMicrosecond);

void BM_WorldPoseAllocating(benchmark::State& state) {
    const auto& t = take();
    for (auto _ : state)
        for (std::size_t f = 0; f < t.frame_count(); ++f) benchmark::DoNotOptimize(t.world_pose(f));
    state.SetItemsProcessed(std::int64_t(state.iterations() * t.frame_count()));
}
BENCHMARK(BM_WorldPoseAllocating)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
