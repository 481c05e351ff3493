#include "app/sweep.h"

#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/child_process.h"
#include "app/slurm.h"
#include "app/sweep_collect.h"
#include "app/thread_plan.h"
#include "job/job_parser.h"
#include "job/job_variant.h"
#include "pipeline/atomic_write.h"
#include "util/error.h"
#include "util/interrupt.h"
#include "util/output_paths.h"

namespace pba {

namespace fs = std::filesystem;

namespace {

std::string no_tabs(std::string s) {
  for (char& c : s)
    if (c == '\t' || c == '\n') c = ' ';
  return s;
}

std::string manifest_text(const SweepOptions& o, const std::vector<SweepVariant>& vs) {
  std::string m = "# pba sweep 1\n# job " + fs::absolute(o.job).string() + "\n";
  for (const Override& s : o.sets) m += "# set " + no_tabs(s.key + "=" + s.value) + "\n";
  m += "index\tvariant";
  for (const Vary& v : o.varies) m += "\t" + no_tabs(v.key);
  m += "\n";
  for (const SweepVariant& v : vs) {
    m += std::to_string(v.index) + "\t" + v.variant.name;
    for (const Override& x : v.variant.overrides) m += "\t" + no_tabs(x.value);
    m += "\n";
  }
  return m;
}

void write_status(const std::string& dir, const std::string& status, const std::string& error) {
  write_file_atomically(dir + "/status", status + "\n" + (error.empty() ? "" : error + "\n"),
                        "the variant's status");
}

// Clears what an earlier run of the variant left and returns the command that runs it.
std::vector<std::string> start_variant(const std::string& dir, int threads) {
  fs::remove(dir + "/status");
  fs::remove(dir + "/stats.json");
  return {self_executable(),   "simulate",  dir + "/job.toml",       "--stats",
          dir + "/stats.json", "--threads", std::to_string(threads), "--quiet"};
}

void record_exit(const std::string& dir, int code) {
  write_status(dir, code == 0 ? "ok" : "failed " + std::to_string(code),
               code == 0 ? "" : last_message(dir + "/log.txt"));
}

}  // namespace

std::vector<SweepVariant> prepare_sweep(const SweepOptions& o) {
  const std::vector<Variant> variants = expand_variants(o.varies);
  std::vector<SweepVariant> out;
  std::vector<std::vector<Override>> overrides;  // per variant: --set, then its values
  std::string first_error;
  for (std::size_t i = 0; i < variants.size(); ++i) {
    SweepVariant v{static_cast<int>(i), variants[i], o.dir + "/" + variants[i].name, "", false};
    std::vector<Override>& all = overrides.emplace_back(o.sets);
    all.insert(all.end(), v.variant.overrides.begin(), v.variant.overrides.end());
    try {
      load_job(o.job, all);  // messages name the --vary value
    } catch (const InputError& e) {
      v.error = e.what();
      if (first_error.empty()) first_error = v.error;
    }
    out.push_back(std::move(v));
  }
  if (first_error.size() &&
      std::all_of(out.begin(), out.end(), [](auto& v) { return v.error.size(); }))
    throw InputError(first_error + (out.size() > 1 ? " (and every other variant)" : ""));

  if (const std::string problem = output_dir_problem(o.dir); !problem.empty())
    throw InputError("-o " + o.dir + ": " + problem);
  fs::create_directories(o.dir);
  for (SweepVariant& v : out) {
    fs::create_directories(v.dir);
    const std::string job_path = v.dir + "/job.toml";
    const std::string text = v.error.empty() ? variant_job_text(o.job, overrides[v.index]) : "";
    const bool same = !text.empty() && read_small_file(job_path) == text;
    if (!same) {
      // Another job than the one that ran here: its results no longer count.
      for (const char* f : {"status", "stats.json", "log.txt", "job.toml"})
        fs::remove(v.dir + "/" + f);
      if (!text.empty()) write_file_atomically(job_path, text, "the variant's job file");
    }
    if (!v.error.empty()) {
      write_status(v.dir, "invalid", v.error);
      continue;
    }
    parse_job(text, job_path);  // the written file reads back as a valid job
    v.complete = read_small_file(v.dir + "/status").rfind("ok\n", 0) == 0;
  }
  write_file_atomically(o.dir + "/manifest.tsv", manifest_text(o, out), "the sweep manifest");
  return out;
}

int run_sweep_variant(const std::string& dir, int threads) {
  std::vector<ChildTask> t{{start_variant(dir, threads), dir + "/log.txt", nullptr}};
  int code = 1;
  t[0].done = [&](int c) { record_exit(dir, code = c); };
  run_children(t, 1);
  return code;
}

int run_sweep(const SweepOptions& o) {
  const std::vector<SweepVariant> vs = prepare_sweep(o);
  defer_interrupts();
  std::vector<const SweepVariant*> todo;
  std::size_t complete = 0, invalid = 0;
  for (const SweepVariant& v : vs) {
    complete += v.complete;
    invalid += !v.error.empty();
    if (v.error.empty() && !v.complete) todo.push_back(&v);
  }
  if (!o.quiet)
    std::fprintf(stderr, "pba: sweep of %zu variants into %s: %zu to run, %zu complete%s\n",
                 vs.size(), o.dir.c_str(), todo.size(), complete,
                 invalid ? (", " + std::to_string(invalid) + " invalid").c_str() : "");
  if (o.slurm) return submit_sweep(o.dir, vs, todo, o.cpus, o.quiet);

  const int cores = omp_get_num_procs();
  const int jobs = o.jobs > 0 ? o.jobs : cores;
  const int threads = o.threads > 0 ? o.threads : pool_threads(jobs, cores);
  std::vector<ChildTask> tasks;
  for (const SweepVariant* v : todo) {
    const std::string dir = v->dir;
    const std::string name = v->variant.name;
    tasks.push_back({start_variant(dir, threads), dir + "/log.txt", [dir, name, &o](int code) {
                       record_exit(dir, code);
                       if (!o.quiet)
                         std::fprintf(stderr, "pba: sweep: %s %s\n", name.c_str(),
                                      code == 0
                                          ? "done"
                                          : ("failed (exit " + std::to_string(code) + ")").c_str());
                     }});
  }
  run_children(tasks, jobs);
  return report_sweep(o.dir, o.quiet);
}

int run_sweep_task(const std::string& dir, int index, int threads) {
  std::istringstream in(read_small_file(dir + "/manifest.tsv"));
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t tab = line.find('\t');
    if (line.empty() || line[0] == '#' || tab == std::string::npos) continue;
    if (line.substr(0, tab) != std::to_string(index)) continue;
    const std::size_t end = line.find('\t', tab + 1);
    return run_sweep_variant(dir + "/" + line.substr(tab + 1, end - tab - 1), threads);
  }
  throw InputError(dir + "/manifest.tsv: no variant " + std::to_string(index) +
                   " (is DIR a prepared sweep?)");
}

}  // namespace pba
