// Hostile inputs that must be refused quickly, with a short message that names the file, the
// place and what was exceeded: huge files of NUL bytes (sparse, so the test writes nothing),
// huge polygons, megabyte-long values and keys, absurd numbers. The small cases are in
// tests/jobs/bad (one rule per file); these need generated or huge inputs.
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "../pipeline/e2e_util.h"
#include "geometry/mesh_loader.h"
#include "job/job_parser.h"
#include "pipeline/scene_builder.h"
#include "sim/simulator.h"
#include "util/error.h"

namespace pba {
namespace {

using e2e::TempDir;
namespace fs = std::filesystem;

// A file of `bytes` NUL bytes that takes no space (a hole).
std::string sparse_file(const TempDir& tmp, const std::string& name, std::uintmax_t bytes) {
  const std::string path = tmp.file(name);
  { std::ofstream(path, std::ios::binary); }
  fs::resize_file(path, bytes);
  return path;
}

// The message of the InputError `f` throws ("" and a failure if it throws none).
template <typename F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError thrown";
  return "";
}

TEST(HostileInput, HalfAGigabyteJobFileIsRefusedUnread) {
  TempDir tmp;
  const std::string path = sparse_file(tmp, "nul.toml", 512u << 20);
  const std::string m = input_error([&] { load_job(path); });
  EXPECT_EQ(m.rfind(path + ": cannot read job file: it has 536870912 bytes, more than the limit "
                           "of 16777216",
                    0),
            0u)
      << m;
}

TEST(HostileInput, HalfAGigabyteOfNulBytesIsNotAMesh) {
  TempDir tmp;
  const std::string obj = sparse_file(tmp, "nul.obj", 512u << 20);
  std::string m = input_error([&] { load_mesh(obj); });
  EXPECT_EQ(m.rfind(obj + ":1:1: NUL byte in an OBJ file", 0), 0u) << m;
  const std::string ply = sparse_file(tmp, "nul.ply", 512u << 20);
  m = input_error([&] { load_mesh(ply); });
  EXPECT_EQ(m.rfind(ply + ":1:1: not a PLY file", 0), 0u) << m;
}

TEST(HostileInput, HugeObjPolygonIsRefusedBeforeTriangulation) {
  // 100,000 corners took about 55 s to triangulate (quadratic ear clipping).
  TempDir tmp;
  const std::string path = tmp.file("disc.obj");
  std::string text, face = "f";
  for (int i = 0; i < 100000; ++i) {
    text += "v " + std::to_string(std::cos(i * 6.283185307 / 100000)) + " 0 " +
            std::to_string(std::sin(i * 6.283185307 / 100000)) + "\n";
    face += " " + std::to_string(i + 1);
  }
  e2e::write_text(path, text + face + "\n");
  const std::string m = input_error([&] { load_mesh(path); });
  EXPECT_EQ(m.rfind(path + ":100001:1: polygon has more than 1024 vertices", 0), 0u) << m;
}

std::string parse_error(const std::string& text) {
  return input_error([&] { parse_job(text, "/jobs/hostile.toml"); });
}

TEST(HostileInput, FourMegabyteValueIsShortenedInTheMessage) {
  const std::string value(4u << 20, 'x');
  const std::string m = parse_error("[[object]]\nshape = \"" + value + "\"\n");
  EXPECT_LT(m.size(), 400u) << m.substr(0, 400);
  EXPECT_NE(m.find("/jobs/hostile.toml:2:9: object[0].shape:"), std::string::npos) << m;
  EXPECT_NE(m.find("xxx... (4194304 bytes)\""), std::string::npos) << m;
}

TEST(HostileInput, OneMegabyteKeyIsShortenedInTheMessage) {
  const std::string key(1u << 20, 'k');
  const std::string m = parse_error("[[object]]\n" + key + " = 1\n");
  EXPECT_LT(m.size(), 600u) << m.substr(0, 600);
  EXPECT_EQ(m.rfind("/jobs/hostile.toml:2:1: object[0].kkk", 0), 0u) << m.substr(0, 200);
  EXPECT_NE(m.find("k... (1048576 bytes): unknown key"), std::string::npos) << m;
}

TEST(HostileInput, NulInAKeyIsEscapedNotACutMessage) {
  const std::string m = parse_error("[[object]]\n\"a\\u0000b\" = 1\n");
  EXPECT_NE(m.find("object[0].a\\u0000b: unknown key"), std::string::npos) << m;
}

TEST(HostileInput, MeshErrorNamesTheJobPlaceAndKey) {
  TempDir tmp;
  const std::string job = tmp.file("mesh.toml");
  const std::string mesh = e2e::source_dir() + "/tests/geometry/data/cube_nan.obj";
  e2e::write_text(job, "[simulation]\nduration = 0.1\n\n[[object]]\nshape = \"mesh\"\nmesh = \"" +
                           mesh + "\"\n");
  const std::string m = input_error([&] { build_scene(load_job(job), false); });
  EXPECT_EQ(m.rfind(job + ":6:8: object[0].mesh: " + mesh + ":7:1: vertex coordinate 'nan'", 0), 0u)
      << m;
}

TEST(HostileInput, GiganticBoxNamesTheObjectAndPrintsNoHundredDigitNumber) {
  TempDir tmp;
  const std::string job = tmp.file("box.toml");
  e2e::write_text(job,
                  "[[object]]\nshape = \"box\"\nsize = [1e200, 1e-100, 1e-100]\n"
                  "phyxel_spacing = 0.1\nsurfel_spacing = 1e60\n");
  const std::string m = input_error([&] { build_scene(load_job(job), false); });
  EXPECT_EQ(m.rfind(job + ":1:1: object 'object0': ", 0), 0u) << m;
  EXPECT_FALSE(std::regex_search(m, std::regex("[0-9]{20}"))) << m;
}

TEST(HostileInput, StepTooSmallForAnyCountIsAnErrorNotOneSubstep) {
  // A CFL step of ~1e-150 s: ceil(span / dt) does not fit a long; converting it was undefined
  // behaviour and ran one substep per frame.
  TempDir tmp;
  const std::string job = tmp.file("stiff.toml");
  e2e::write_text(job,
                  "[[object]]\nshape = \"sphere\"\nsize = 0.1\nphyxel_spacing = 0.04\n"
                  "[object.material]\nyoung = 1e300\n");
  Simulator sim(build_scene(load_job(job), false).sim);
  try {
    sim.advance_to(1.0 / 30);
    ADD_FAILURE() << "no error; substeps run: " << sim.substeps();
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("substeps to advance"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pba
