// The whole obstacle pipeline on real disparity maps (the KITTI frames of
// scripts/evaluate.sh, matched by xhmap-match), with a preset's pipeline
// options and camera, once per kernel set this CPU runs. Real frames are
// dense, most of their pixels lie in the XH-map's range, and their bands
// (1226 columns in 80 bands: 15.3 columns each) are not whole 32-column
// chunks, which the synthetic frame of xhmap_xh_benchmark does not show.
//
// usage: xhmap_real_frame_benchmark [--benchmark_...] --pipeline PIPELINE.yaml
//          --evaluation EVALUATION.yaml DISPARITY...
// The camera (and its pitch) comes from the evaluation file, the floor mode
// and everything else from the pipeline file, as xhmap-evaluate reads them
// (without its per-frame floor calibration: the pipeline's own floor).

#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "services/common/disparity_io/disparity_io.h"
#include "services/obstacle/evaluation/evaluation_options.h"
#include "services/obstacle/xh/pipeline.h"
#include "services/obstacle/xh/xh_options.h"

namespace xhmap::xh {
namespace {

struct Inputs {
  PipelineOptions pipeline;
  evaluation::EvaluationOptions evaluation;
  std::vector<std::string> paths;
  std::vector<cv::Mat> frames;
};

void BM_RealFrame(benchmark::State& state, const Inputs* in, std::size_t frame, Kernels kernels) {
  PipelineOptions options = in->pipeline;
  options.kernels = kernels;
  Pipeline pipeline(options);
  const geometry::RollPitch tilt = in->evaluation.tilt;
  std::size_t detections = 0;
  for (auto _ : state) {
    const PipelineResult& r = pipeline.Process(in->frames[frame], in->evaluation.camera, tilt);
    detections = r.detections.size();
    benchmark::DoNotOptimize(r.grid.data.data());
  }
  state.counters["detections"] = static_cast<double>(detections);
}

// Our arguments (after benchmark::Initialize took its own); false with a
// message on stderr when they are unusable.
bool ParseArguments(int argc, char** argv, Inputs& in) {
  std::string pipeline_path, evaluation_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--pipeline" || a == "--evaluation") && i + 1 < argc) {
      (a == "--pipeline" ? pipeline_path : evaluation_path) = argv[++i];
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "xhmap_real_frame_benchmark: unknown option %s\n", a.c_str());
      return false;
    } else {
      in.paths.push_back(a);
    }
  }
  if (pipeline_path.empty() || evaluation_path.empty() || in.paths.empty()) {
    std::fprintf(stderr,
                 "usage: xhmap_real_frame_benchmark [--benchmark_...] --pipeline PIPELINE.yaml "
                 "--evaluation EVALUATION.yaml DISPARITY...\n");
    return false;
  }
  try {
    in.pipeline = LoadPipelineOptions(pipeline_path);
    in.evaluation = evaluation::LoadEvaluationOptions(evaluation_path);
    for (const std::string& path : in.paths) in.frames.push_back(io::ReadDisparity(path));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "xhmap_real_frame_benchmark: %s\n", e.what());
    return false;
  }
  return true;
}

}  // namespace
}  // namespace xhmap::xh

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  static xhmap::xh::Inputs inputs;
  if (!xhmap::xh::ParseArguments(argc, argv, inputs)) return 2;
  for (std::size_t f = 0; f < inputs.frames.size(); ++f) {
    for (const xhmap::xh::Kernels k : xhmap::xh::SupportedKernels()) {
      const std::string name = "BM_RealFrame/" +
                               std::filesystem::path(inputs.paths[f]).stem().string() + "/" +
                               xhmap::xh::KernelsName(k);
      benchmark::RegisterBenchmark(name.c_str(), xhmap::xh::BM_RealFrame, &inputs, f, k)
          ->Unit(benchmark::kMicrosecond)
          ->Repetitions(5)
          ->MinTime(0.05);
    }
  }
  std::printf("kernels the services use here (kBest): %s\n",
              xhmap::xh::KernelsName(xhmap::xh::ResolveKernels(xhmap::xh::Kernels::kBest)));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
