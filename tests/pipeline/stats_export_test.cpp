// Run statistics (--stats JSON) and the phyxel PLY export (simulate --export) through the
// binary: the keys and their values, the stages a job composes, and the exported point clouds
// against the rest sampling the library produces for the same job.
#include <gtest/gtest.h>

#include <cstring>
#include <regex>
#include <sstream>
#include <string>

#include "e2e_util.h"
#include "job/job_parser.h"
#include "pipeline/phyxel_export.h"
#include "pipeline/scene_builder.h"

namespace pba {
namespace {

using e2e::describe;
using e2e::TempDir;
namespace fs = std::filesystem;

// A small ball thrown sideways over the ground: 6 frames at 30 fps.
std::string ball_job(double damping) {
  std::ostringstream o;
  o << "[simulation]\nduration = 0.1667\n"
    << "[[object]]\nshape = \"sphere\"\nsize = [0.08]\nposition = [0.0, 0.2, 0.0]\n"
    << "velocity = [0.3, 0.0, -0.2]\nphyxel_spacing = 0.025\nneighbors = 12\n"
    << "[object.material]\nyoung = 3.0e4\ndamping = " << damping << "\n"
    << "[[collider]]\ntype = \"plane\"\n"
    << "[camera]\nposition = [0.0, 0.25, 0.6]\ntarget = [0.0, 0.1, 0.0]\n"
    << "[render]\nwidth = 64\nheight = 48\nfps = 30\n";
  return o.str();
}
constexpr int kFrames = 6;

// Minimal JSON reading for the flat stats object: `"key": number` at the top level and
// `"key": {...}` objects of numbers.
bool has_key(const std::string& json, const std::string& key) {
  return json.find("\"" + key + "\":") != std::string::npos;
}
double number(const std::string& json, const std::string& key) {
  std::smatch m;
  const std::regex re("\"" + key + "\": (-?[0-9.eE+-]+)[,\n}]");
  if (!std::regex_search(json, m, re)) {
    ADD_FAILURE() << "no number for '" << key << "' in:\n" << json;
    return -1;
  }
  return std::stod(m[1]);
}
std::map<std::string, double> object(const std::string& json, const std::string& key) {
  std::map<std::string, double> out;
  std::smatch m;
  if (!std::regex_search(json, m, std::regex("\"" + key + "\": \\{([^}]*)\\}"))) {
    ADD_FAILURE() << "no object '" << key << "' in:\n" << json;
    return out;
  }
  const std::string body = m[1];
  const std::regex entry("\"([a-z_]+)\": (-?[0-9.eE+-]+)");
  for (auto it = std::sregex_iterator(body.begin(), body.end(), entry);
       it != std::sregex_iterator(); ++it)
    out[(*it)[1]] = std::stod((*it)[2]);
  return out;
}

std::size_t phyxel_count(const std::string& job) {
  return build_scene(load_job(job)).objects.at(0).phyxels;
}

TEST(Stats, RenderWritesAllKeys) {
  TempDir tmp;
  const std::string job = tmp.file("ball.toml"), stats = tmp.file("stats.json");
  e2e::write_text(job, ball_job(0.0));
  const e2e::ProcessResult r = e2e::run_pba(
      {"render", job, "--png-dir", tmp.file("png"), "--stats", stats, "--quiet"}, tmp.path());
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  ASSERT_TRUE(fs::exists(stats));
  const std::string json = e2e::read_text(stats);
  SCOPED_TRACE(json);
  EXPECT_EQ(json.front(), '{');
  EXPECT_EQ(json.find_last_not_of(" \n"), json.rfind('}'));
  for (const char* k : {"phyxels", "neighbors_mean", "substeps", "phyxel_steps", "wall_seconds",
                        "stages", "pipeline", "overlap_ratio"})
    EXPECT_TRUE(has_key(json, k)) << k;
  for (const char* k :
       {"phyxels", "neighbors_mean", "substeps", "phyxel_steps", "wall_seconds", "overlap_ratio"})
    EXPECT_GT(number(json, k), 0) << k;

  const double phyxels = number(json, "phyxels"), substeps = number(json, "substeps");
  EXPECT_EQ(phyxels, static_cast<double>(phyxel_count(job)));
  EXPECT_EQ(number(json, "phyxel_steps"), phyxels * substeps);
  EXPECT_EQ(number(json, "frames"), kFrames);
  EXPECT_GE(substeps, kFrames - 1) << "at least one substep per frame interval";
  EXPECT_GE(number(json, "neighbors_mean"), 6);

  const auto stages = object(json, "stages");
  for (const char* k : {"elastic", "integrate", "colliders", "surfels"}) {
    ASSERT_TRUE(stages.count(k)) << "stage " << k;
    EXPECT_GE(stages.at(k), 0) << k;
  }
  EXPECT_GT(stages.at("elastic"), 0);
  EXPECT_EQ(stages.count("damping"), 0u) << "an undamped job composes no damping stage";
  const auto pipeline = object(json, "pipeline");
  for (const char* k : {"simulate", "render", "encode"}) {
    ASSERT_TRUE(pipeline.count(k)) << "pipeline stage " << k;
    EXPECT_GT(pipeline.at(k), 0) << k;
  }
}

TEST(Stats, DampedJobHasDampingStage) {
  TempDir tmp;
  const std::string job = tmp.file("ball.toml"), stats = tmp.file("stats.json");
  e2e::write_text(job, ball_job(0.01));
  const e2e::ProcessResult r =
      e2e::run_pba({"simulate", job, "--stats", stats, "--quiet"}, tmp.path());
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const std::string json = e2e::read_text(stats);
  const auto stages = object(json, "stages");
  ASSERT_TRUE(stages.count("damping")) << json;
  EXPECT_GT(stages.at("damping"), 0) << json;
  EXPECT_GT(number(json, "phyxels"), 0) << json;
}

// --- PLY export ---------------------------------------------------------------------------

struct Ply {
  std::string format;
  std::size_t vertices = 0;
  std::vector<std::string> properties;  // "type name"
  std::size_t header_bytes = 0;
  std::string data;
};

Ply read_ply(const std::string& path) {
  Ply p;
  const std::string bytes = e2e::read_text(path);
  const std::size_t end = bytes.find("end_header\n");
  if (bytes.rfind("ply\n", 0) != 0 || end == std::string::npos) {
    ADD_FAILURE() << path << ": not a PLY header";
    return p;
  }
  p.header_bytes = end + std::strlen("end_header\n");
  std::istringstream header(bytes.substr(0, end));
  std::string line;
  while (std::getline(header, line)) {
    std::istringstream l(line);
    std::string word;
    l >> word;
    if (word == "format") {
      std::string fmt, version;
      l >> fmt >> version;
      p.format = fmt + " " + version;
    } else if (word == "element") {
      std::string name;
      l >> name >> p.vertices;
      EXPECT_EQ(name, "vertex") << path;
    } else if (word == "property") {
      std::string type, name;
      l >> type >> name;
      p.properties.push_back(type + " " + name);
    }
  }
  p.data = bytes.substr(p.header_bytes);
  return p;
}

// Vertex record: 8 little-endian floats and the body index (uchar).
constexpr std::size_t kRecord = 8 * 4 + 1;
float field(const Ply& p, std::size_t vertex, int k) {
  float v;
  std::memcpy(&v, p.data.data() + vertex * kRecord + 4 * k, 4);
  return v;
}

TEST(PlyExport, EveryFrameWithRestStateAtFrameZero) {
  TempDir tmp;
  const std::string job = tmp.file("ball.toml"), stats = tmp.file("stats.json");
  e2e::write_text(job, ball_job(0.0));
  const fs::path dir = tmp.path() / "ply";
  const e2e::ProcessResult r = e2e::run_pba(
      {"simulate", job, "--export", dir.string(), "--stats", stats, "--quiet"}, tmp.path());
  ASSERT_EQ(r.exit_code, 0) << describe(r);

  // the manifest of a complete export and ParaView's time series index
  std::string expected_names = "phyxels.json phyxels.ply.series";
  for (int k = 0; k < kFrames; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "phyxels_%05d.ply", k);
    expected_names += " " + std::string(name);
  }
  ASSERT_EQ(e2e::join(e2e::list_dir(dir)), expected_names);

  const Scene scene = build_scene(load_job(job));
  ASSERT_EQ(scene.sim.bodies.size(), 1u);
  const BodySetup& body = scene.sim.bodies[0];
  const std::size_t n = body.rest.size();
  ASSERT_GT(n, 50u);
  EXPECT_NE(e2e::read_text(stats).find("\"phyxels\": " + std::to_string(n) + ","),
            std::string::npos);

  const std::vector<std::string> props = {"float x",  "float y",  "float z",    "float vx",
                                          "float vy", "float vz", "float detJ", "float strain"};
  Ply first;
  for (int k = 0; k < kFrames; ++k) {
    Ply p = read_ply(phyxel_frame_path(dir.string(), k));
    SCOPED_TRACE("frame " + std::to_string(k));
    EXPECT_EQ(p.format, "binary_little_endian 1.0");
    EXPECT_EQ(p.vertices, n);
    ASSERT_GE(p.properties.size(), props.size());
    for (std::size_t i = 0; i < props.size(); ++i) EXPECT_EQ(p.properties[i], props[i]);
    // Beyond the eight: the body index, one uchar (docs of pipeline/phyxel_export.h).
    ASSERT_EQ(p.properties.size(), 9u);
    EXPECT_EQ(p.properties[8], "uchar body");
    ASSERT_EQ(p.data.size(), n * kRecord) << "payload size";
    if (k == 0) first = std::move(p);
  }

  // Frame 0 is the rest state: positions are the rest sampling, velocities the initial
  // velocity, detJ 1 and no strain.
  int wrong_pos = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c)
      wrong_pos += field(first, i, c) != static_cast<float>(body.rest[i][c]);
    EXPECT_FLOAT_EQ(field(first, i, 3), 0.3f);
    EXPECT_FLOAT_EQ(field(first, i, 4), 0.0f);
    EXPECT_FLOAT_EQ(field(first, i, 5), -0.2f);
    EXPECT_NEAR(field(first, i, 6), 1.0, 1e-6) << "detJ of phyxel " << i;
    EXPECT_NEAR(field(first, i, 7), 0.0, 1e-6) << "strain of phyxel " << i;
    EXPECT_EQ(first.data[i * kRecord + 32], 0) << "body index";
  }
  EXPECT_EQ(wrong_pos, 0) << "frame-0 coordinates that differ from the rest sampling";

  // The last frame has moved: falling (gravity) and drifting in +x.
  const Ply last = read_ply(phyxel_frame_path(dir.string(), kFrames - 1));
  double dx = 0, dy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    dx += field(last, i, 0) - field(first, i, 0);
    dy += field(last, i, 1) - field(first, i, 1);
  }
  EXPECT_GT(dx / n, 0.02);   // 0.3 m/s for 1/6 s
  EXPECT_LT(dy / n, -0.05);  // g t^2 / 2 = 0.136 m
}

}  // namespace
}  // namespace pba
