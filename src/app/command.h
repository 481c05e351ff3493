// What the command line says, filled by the subcommands' definitions: one struct for pba-core
// (every command, src/app/main.cpp) and pba-sim (simulate and validate, src/app/sim_main.cpp).
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "app/pieces.h"
#include "pipeline/checkpoint.h"
#include "pipeline/figure.h"
#include "pipeline/run_job.h"
#include "tools/stress_suite.h"
#include "video/video_concat.h"

namespace pba {

// Options every job subcommand shares: --set, --threads, --quiet, -n.
struct JobOptions {
  std::string job;
  std::vector<std::string> sets;
  std::string threads = "0";
  bool quiet = false, no_clobber = false;
};

// Everything the command line can say.
struct Command {
  CLI::App *sim = nullptr, *render = nullptr, *validate = nullptr, *cmp = nullptr, *fig = nullptr,
           *str = nullptr, *inf = nullptr, *sweep = nullptr, *sweep_task = nullptr,
           *sweep_collect = nullptr, *concat = nullptr, *pieces = nullptr;
  JobOptions jo;
  std::string stats, export_dir, cache_dir, from_cache;
  bool export_surfels = false;
  bool resume = false;  // simulate, render: --resume, --checkpoint-every
  int checkpoint_every = pba::kDefaultCheckpointEvery;
  std::string frames, video, png_dir;  // render
  pba::RenderOptions ropt;
  std::string img_a, img_b, diff_path;  // compare
  int max_diff = 16,
      threshold = 2;  // defaults: the golden-image tolerance (docs/testing.md)
  double min_psnr = 40, max_fraction = 0.001;
  pba::FigureOptions fopt;
  std::string fig_at, fig_frames, fig_background = "job";
  pba::StressOptions sopt;
  std::vector<std::string> varies;  // sweep
  std::string sweep_dir, jobs = "0", cpus = "0";
  bool slurm = false;
  int task_index = 0;
  std::vector<std::string> concat_inputs;  // concat
  pba::ConcatSettings copt;
  pba::PiecesOptions popt;             // render-pieces
  std::vector<std::string> kept_dirs;  // where an interrupted run may leave finished files
};

}  // namespace pba
