// Encoder throughput at 1280x720: frames/s for h264 (crf 18, presets medium and veryfast) and
// ffv1, on a synthetic moving image. Each iteration encodes a whole clip, flush and trailer
// included, so the figure is what a render pays per frame.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "util/image.h"
#include "video/video_encoder.h"

extern "C" {
#include <libavutil/log.h>
}

namespace {

constexpr int kWidth = 1280, kHeight = 720, kFrames = 30;

// Soft colour waves plus a moving hard-edged disc: some detail, some motion.
pba::Image moving_frame(int t) {
  pba::Image img(kWidth, kHeight);
  const double k = 2 * M_PI;
  const double cx = 200 + 25.0 * t, cy = 360 + 120 * std::sin(t * 0.2);
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      std::uint8_t* p = img.pixel(x, y);
      const bool disc = (x - cx) * (x - cx) + (y - cy) * (y - cy) < 100 * 100;
      p[0] = disc ? 230 : static_cast<std::uint8_t>(128 + 90 * std::sin(k * (x + 8.0 * t) / 320));
      p[1] = disc ? 200 : static_cast<std::uint8_t>(128 + 90 * std::cos(k * (y + 4.0 * t) / 180));
      p[2] = disc ? 40 : static_cast<std::uint8_t>(128 + 60 * std::sin(k * (x + y) / 500.0));
      p[3] = 255;
    }
  return img;
}

const std::vector<pba::Image>& frames() {
  static const std::vector<pba::Image> f = [] {
    std::vector<pba::Image> v;
    for (int t = 0; t < kFrames; ++t) v.push_back(moving_frame(t));
    return v;
  }();
  return f;
}

void encode(benchmark::State& state, const std::string& codec, const std::string& preset,
            int threads = 0) {
  av_log_set_level(AV_LOG_ERROR);
  const auto& clip = frames();
  const std::string ext = codec == "ffv1" ? ".mkv" : ".mp4";
  pba::VideoSettings s;
  s.path = (std::filesystem::temp_directory_path() /
            ("pba_encode_bench_" + std::to_string(::getpid()) + ext))
               .string();
  s.width = kWidth;
  s.height = kHeight;
  s.fps = 30;
  s.codec = codec;
  s.crf = 18;
  s.preset = preset;
  s.threads = threads;
  std::uintmax_t bytes = 0;
  for (auto _ : state) {
    pba::VideoEncoder enc(s);
    for (const auto& f : clip) enc.write(f);
    enc.finish();
    bytes = std::filesystem::file_size(s.path);
  }
  std::filesystem::remove(s.path);
  state.counters["frames/s"] =
      benchmark::Counter(double(kFrames) * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["kB/frame"] = double(bytes) / kFrames / 1000.0;
  state.counters["cores"] = std::thread::hardware_concurrency();
}

void BM_h264_medium(benchmark::State& s) {
  encode(s, "h264", "medium");
}
void BM_h264_veryfast(benchmark::State& s) {
  encode(s, "h264", "veryfast");
}
void BM_ffv1(benchmark::State& s) {
  encode(s, "ffv1", "");
}
void BM_ffv1_1thread(benchmark::State& s) {
  encode(s, "ffv1", "", 1);
}
void BM_h264_medium_1thread(benchmark::State& s) {
  encode(s, "h264", "medium", 1);
}

BENCHMARK(BM_h264_medium)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_h264_veryfast)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ffv1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ffv1_1thread)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_h264_medium_1thread)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
