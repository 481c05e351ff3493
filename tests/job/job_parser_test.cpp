#include "job/job_parser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "job/suggest.h"
#include "tests/test_paths.h"

namespace pba {
namespace {

namespace fs = std::filesystem;

const std::string kJobs = std::string(PBA_SOURCE_DIR) + "/tests/jobs";

// The message of the InputError that parsing `text` throws ("" when nothing is thrown).
std::string error_of(const std::string& text, const std::string& path = "jobs/t.toml") {
  try {
    parse_job(text, path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Expects "jobs/t.toml:LINE:COLUMN: <message>".
void expect_error(const std::string& text, int line, int column, const std::string& message) {
  const std::string expected =
      "jobs/t.toml:" + std::to_string(line) + ":" + std::to_string(column) + ": " + message;
  EXPECT_EQ(error_of(text), expected) << "job:\n" << text;
}

void expect_vec(const Vec3d& actual, const Vec3d& expected) {
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(actual[i], expected[i]) << "component " << i;
}

// === The sample from the issue

TEST(JobParser, SampleBeamParsesToExactValues) {
  const std::string path = kJobs + "/sample_beam.toml";
  const JobSpec job = load_job(path);
  EXPECT_EQ(job.path, path);

  EXPECT_EQ(job.simulation.duration, 2.0);
  EXPECT_EQ(job.simulation.time_step, 0.0);
  EXPECT_EQ(job.simulation.cfl, 0.5);
  expect_vec(job.simulation.gravity, {0.0, -9.81, 0.0});
  EXPECT_EQ(job.simulation.seed, 7u);

  ASSERT_EQ(job.objects.size(), 1u);
  const ObjectSpec& o = job.objects[0];
  EXPECT_EQ(o.loc.str(), path + ":8:1");
  EXPECT_EQ(o.name, "beam");
  EXPECT_EQ(o.shape, ShapeKind::Box);
  EXPECT_EQ(o.size, (std::vector<double>{1.0, 0.1, 0.1}));
  EXPECT_EQ(o.mesh, "");
  expect_vec(o.position, {0.5, 0.5, 0.0});
  expect_vec(o.rotation, {0, 0, 0});
  expect_vec(o.velocity, {0, 0, 0});
  expect_vec(o.angular_velocity, {0, 0, 0});
  EXPECT_EQ(o.phyxel_spacing, 0.02);
  EXPECT_EQ(o.neighbors, 16);
  expect_vec(o.color, {0.85, 0.55, 0.30});
  EXPECT_EQ(o.material.density, 1000.0);
  EXPECT_EQ(o.material.young, 1.0e7);
  EXPECT_EQ(o.material.poisson, 0.3);
  EXPECT_EQ(o.material.volume_stiffness, 0.0);
  EXPECT_EQ(o.material.damping, 0.02);
  EXPECT_EQ(o.material.hourglass, 0.0);
  ASSERT_EQ(o.pins.size(), 1u);
  expect_vec(o.pins[0].min, {-0.01, 0.4, -0.1});
  expect_vec(o.pins[0].max, {0.05, 0.6, 0.1});

  ASSERT_EQ(job.colliders.size(), 1u);
  const ColliderSpec& c = job.colliders[0];
  EXPECT_EQ(c.loc.str(), path + ":32:1");
  EXPECT_EQ(c.type, ColliderKind::Plane);
  expect_vec(c.point, {0, 0, 0});
  expect_vec(c.normal, {0, 1, 0});
  EXPECT_EQ(c.friction, 0.5);
  EXPECT_EQ(c.restitution, 0.0);
  EXPECT_FALSE(c.temperature.has_value());

  expect_vec(job.camera.position, {0.5, 0.6, 2.5});
  expect_vec(job.camera.target, {0.5, 0.4, 0.0});
  EXPECT_EQ(job.camera.fov, 40.0);

  EXPECT_EQ(job.render.width, 1280);
  EXPECT_EQ(job.render.height, 720);
  EXPECT_EQ(job.render.fps, 30);
  EXPECT_EQ(job.output.video, "out/beam.mp4");  // as written, relative to the working dir
  EXPECT_EQ(job.output.frames, "");
  EXPECT_EQ(job.frame_count(), 61);
}

// === Defaults

TEST(JobParser, DefaultsApplyWhenKeysAreAbsent) {
  const JobSpec job = parse_job("[[object]]\n", "t.toml");
  const SimulationSpec sim;
  EXPECT_EQ(job.simulation.duration, sim.duration);
  EXPECT_EQ(job.simulation.time_step, sim.time_step);
  EXPECT_EQ(job.simulation.cfl, sim.cfl);
  expect_vec(job.simulation.gravity, sim.gravity);
  EXPECT_EQ(job.simulation.seed, sim.seed);
  EXPECT_EQ(job.simulation.air_temperature, sim.air_temperature);

  ASSERT_EQ(job.objects.size(), 1u);
  const ObjectSpec& o = job.objects[0];
  const ObjectSpec def;
  EXPECT_EQ(o.name, "object0");
  EXPECT_EQ(o.shape, def.shape);
  EXPECT_EQ(o.size, def.size);
  EXPECT_EQ(o.scale, def.scale);
  expect_vec(o.position, def.position);
  EXPECT_EQ(o.phyxel_spacing, def.phyxel_spacing);
  EXPECT_EQ(o.neighbors, def.neighbors);
  EXPECT_EQ(o.surfel_spacing, def.surfel_spacing);
  expect_vec(o.color, def.color);
  const MaterialSpec mat;
  EXPECT_EQ(o.material.density, mat.density);
  EXPECT_EQ(o.material.young, mat.young);
  EXPECT_EQ(o.material.poisson, mat.poisson);
  EXPECT_EQ(o.material.damping, mat.damping);
  EXPECT_TRUE(o.pins.empty());
  EXPECT_TRUE(job.colliders.empty());

  const CameraSpec cam;
  expect_vec(job.camera.position, cam.position);
  expect_vec(job.camera.target, cam.target);
  expect_vec(job.camera.up, cam.up);
  EXPECT_EQ(job.camera.fov, cam.fov);

  // No [[light]]: one default light, its direction normalised.
  ASSERT_EQ(job.lights.size(), 1u);
  const LightSpec light;
  const double n = std::sqrt(0.16 + 1.0 + 0.36);
  expect_vec(job.lights[0].direction,
             {light.direction[0] / n, light.direction[1] / n, light.direction[2] / n});
  EXPECT_EQ(job.lights[0].intensity, light.intensity);

  const RenderSpec render;
  EXPECT_EQ(job.render.width, render.width);
  EXPECT_EQ(job.render.height, render.height);
  EXPECT_EQ(job.render.fps, render.fps);
  EXPECT_EQ(job.render.ground, render.ground);
  EXPECT_EQ(job.render.shadows, render.shadows);
  EXPECT_EQ(job.render.view, render.view);
  EXPECT_EQ(job.render.phyxel_color, render.phyxel_color);

  const OutputSpec out;
  EXPECT_EQ(job.output.video, "");  // neither video nor frames: the job only simulates
  EXPECT_EQ(job.output.frames, "");
  EXPECT_EQ(job.output.codec, out.codec);
  EXPECT_EQ(job.output.crf, out.crf);
  EXPECT_EQ(job.output.preset, out.preset);
}

TEST(JobParser, DefaultNamesCountObjects) {
  const JobSpec job = parse_job("[[object]]\n[[object]]\nname = \"b\"\n[[object]]\n", "t.toml");
  ASSERT_EQ(job.objects.size(), 3u);
  EXPECT_EQ(job.objects[0].name, "object0");
  EXPECT_EQ(job.objects[1].name, "b");
  EXPECT_EQ(job.objects[2].name, "object2");
}

// === Types

TEST(JobParser, IntegersAreAcceptedForFloats) {
  const JobSpec job = parse_job(
      "[simulation]\nduration = 3\ngravity = [0, -10, 0]\n[[object]]\nsize = 1\n"
      "shape = \"sphere\"\n[object.material]\nyoung = 10000000\npoisson = 0\n",
      "t.toml");
  EXPECT_EQ(job.simulation.duration, 3.0);
  expect_vec(job.simulation.gravity, {0, -10, 0});
  EXPECT_EQ(job.objects[0].size, std::vector<double>{1.0});
  EXPECT_EQ(job.objects[0].material.young, 1.0e7);
  EXPECT_EQ(job.objects[0].material.poisson, 0.0);
}

TEST(JobParser, FloatsAreRejectedForIntegers) {
  expect_error("[[object]]\nneighbors = 16.0\n", 2, 13,
               "object[0].neighbors: expected an integer in [6, 64], got 16.0");
  expect_error("[simulation]\nseed = 7.5\n[[object]]\n", 2, 8,
               "simulation.seed: expected an integer >= 0, got 7.5");
}

TEST(JobParser, WrongTypesNameWhatTheyGot) {
  expect_error("[[object]]\nposition = \"origin\"\n", 2, 12,
               "object[0].position: expected an array of 3 numbers, got string \"origin\"");
  expect_error("[[object]]\nposition = [1, 2, 3, 4]\n", 2, 12,
               "object[0].position: expected an array of 3 numbers, got an array of 4 elements");
  expect_error("[[object]]\nposition = [1, [2], 3]\n", 2, 16,
               "object[0].position[1]: expected a number, got an array of 1 element");
  expect_error("[[object]]\nname = 3\n", 2, 8,
               "object[0].name: expected a non-empty string, got 3");
  expect_error("[[object]]\n[render]\nshadows = 1\n", 3, 11,
               "render.shadows: expected true or false, got 1");
  expect_error("[[object]]\nshape = 1979-05-27\n", 2, 9,
               "object[0].shape: expected one of \"box\", \"sphere\", \"cylinder\", \"torus\", "
               "\"capsule\", \"mesh\", got a date");
  expect_error("camera = 1\n[[object]]\n", 1, 10, "camera: expected a table, got 1");
}

TEST(JobParser, NanAndInfAreRejectedEverywhere) {
  expect_error("[simulation]\ngravity = [0, -inf, 0]\n[[object]]\n", 2, 15,
               "simulation.gravity[1]: expected a finite number, got -inf");
  expect_error("[simulation]\ntime_step = nan\n[[object]]\n", 2, 13,
               "simulation.time_step: expected a finite number, got nan");
  expect_error("[[object]]\n[[collider]]\ntemperature = +inf\n", 3, 15,
               "collider[0].temperature: expected a finite number, got inf");
  expect_error("[[object]]\nshape = \"sphere\"\nsize = inf\n", 3, 8,
               "object[0].size: expected a finite number, got inf");
}

// === Ranges and per-rule messages with their line and column

TEST(JobParser, OutOfRangeMessagesPointAtTheValue) {
  expect_error("\n[[object]]\n[object.material]\n\npoisson = 0.5\n", 5, 11,
               "object[0].material.poisson: expected a number in [0, 0.5), got 0.5");
  expect_error("[[object]]\n[object.material]\nyoung = -1.0e7\n", 3, 9,
               "object[0].material.young: expected a number > 0, got -1e+07");
  expect_error("[[object]]\n[object.material]\nvolume_stiffness = -1\n", 3, 20,
               "object[0].material.volume_stiffness: expected a number >= 0, got -1");
  expect_error("[[object]]\n[object.material]\nhourglass = -1\n", 3, 13,
               "object[0].material.hourglass: expected a number >= 0, got -1");
  expect_error("[[object]]\nsurfel_spacing = -0.1\n", 2, 18,
               "object[0].surfel_spacing: expected a number >= 0, got -0.1");
  expect_error("[simulation]\ncfl = 0.95\n[[object]]\n", 2, 7,
               "simulation.cfl: expected a number in (0, 0.9], got 0.95");
  expect_error("[simulation]\nair_temperature = 0\n[[object]]\n", 2, 19,
               "simulation.air_temperature: expected a number in (0, 1e+06], got 0");
  expect_error("[[object]]\n[[object]]\nneighbors = 65\n", 3, 13,
               "object[1].neighbors: expected an integer in [6, 64], got 65");
  expect_error("[[object]]\n[render]\nheight = 8193\n", 3, 10,
               "render.height: expected an integer in [16, 8192], got 8193");
}

TEST(JobParser, MissingRequiredKeyPointsAtItsTable) {
  expect_error("[[object]]\n\n[[collider]]\ntype = \"box\"\nmax = [1, 1, 1]\n", 3, 1,
               "collider[0].min: missing required key, expected an array of 3 numbers");
  expect_error("[[object]]\nshape = \"torus\"\n", 1, 1,
               "object[0].size: missing required key, expected an array of 2 numbers [major "
               "radius, minor radius]");
}

TEST(JobParser, UnknownKeysSuggestTheClosestKnownKey) {
  expect_error("[simulation]\nduraton = 1\n[[object]]\n", 2, 1,
               "simulation.duraton: unknown key; did you mean 'duration'?");
  expect_error("[[object]]\nphyxel_spacng = 0.01\n", 2, 1,
               "object[0].phyxel_spacng: unknown key; did you mean 'phyxel_spacing'?");
  expect_error("[[object]]\n[[object.pins]]\nmin = [0, 0, 0]\n", 2, 10,
               "object[0].pins: unknown table; did you mean 'pin'?");
  expect_error("[[object]]\n[camera]\nfov = 40\nfocus = 1\n", 4, 1,
               "camera.focus: unknown key (known keys here: position, target, up, fov)");
  expect_error("[[object]]\n[[lights]]\n", 2, 3, "lights: unknown table; did you mean 'light'?");
  expect_error("[[object]]\n[[collider]]\ntype = \"sphere\"\nradius = 1\nnormal = [0, 1, 0]\n", 5,
               1,
               "collider[0].normal: unknown key for a sphere collider (known keys here: type, "
               "center, radius, friction, restitution, temperature, heat_transfer)");
}

TEST(JobParser, UnknownKeysAreReportedInFileOrder) {
  // toml++ sorts keys by name; the report must name the first one in the file.
  expect_error(
      "[[object]]\nzzz = 1\naaa = 2\n", 2, 1,
      "object[0].zzz: unknown key (known keys "
      "here: name, shape, mesh, scale, size, position, rotation, velocity, angular_velocity, "
      "phyxel_spacing, neighbors, surfel_spacing, surface, color, material, pin)");
}

TEST(JobParser, EnumsListTheAllowedValues) {
  expect_error("[[object]]\n[[collider]]\ntype = \"Plane\"\n", 3, 8,
               "collider[0].type: expected one of \"plane\", \"box\", \"sphere\", got string "
               "\"Plane\"; did you mean \"plane\"?");
}

TEST(JobParser, SyntaxErrorsCarryTheirPosition) {
  const std::string e = error_of("[[object]]\nname = \"beam\n");
  EXPECT_EQ(e.rfind("jobs/t.toml:2:", 0), 0u) << e;
  EXPECT_NE(e.find("TOML syntax error: "), std::string::npos) << e;
  const std::string dup = error_of("[[object]]\nname = \"a\"\nname = \"b\"\n");
  EXPECT_EQ(dup.rfind("jobs/t.toml:3:8: TOML syntax error: ", 0), 0u) << dup;
  EXPECT_NE(dup.find("cannot redefine existing string 'name'"), std::string::npos) << dup;
}

TEST(JobParser, ObjectsAreRequiredAndUnique) {
  expect_error("", 1, 1, "object: expected at least one [[object]] table, got none");
  expect_error("object = []\n", 1, 10,
               "object: expected an array of tables (write [[object]]), "
               "got an array of 0 elements");
  expect_error("[[object]]\nname = \"a\"\n[[object]]\nname = \"b\"\n[[object]]\nname = \"a\"\n", 6,
               8,
               "object[2].name: expected a unique object name, got \"a\" (also the name of "
               "object[0])");
}

TEST(JobParser, ShapesCheckTheirSize) {
  const JobSpec job = parse_job(
      "[[object]]\nshape = \"cylinder\"\nsize = [0.1, 0.5]\n"
      "[[object]]\nshape = \"torus\"\nsize = [0.3, 0.1]\n"
      "[[object]]\nshape = \"capsule\"\nsize = [0.1, 0.2]\n"
      "[[object]]\nshape = \"sphere\"\nsize = [0.25]\n",
      "t.toml");
  EXPECT_EQ(job.objects[0].size, (std::vector<double>{0.1, 0.5}));
  EXPECT_EQ(job.objects[1].size, (std::vector<double>{0.3, 0.1}));
  EXPECT_EQ(job.objects[2].size, (std::vector<double>{0.1, 0.2}));
  EXPECT_EQ(job.objects[3].size, std::vector<double>{0.25});
  expect_error("[[object]]\nshape = \"torus\"\nsize = [0.1, 0.1]\n", 3, 8,
               "object[0].size: expected [major, minor] with minor < major, got [0.1, 0.1]");
  expect_error("[[object]]\nshape = \"capsule\"\nsize = [0, 0.1]\n", 3, 8,
               "object[0].size: expected a radius > 0, got 0");
  expect_error("[[object]]\nshape = \"box\"\nsize = 0.1\n", 3, 8,
               "object[0].size: expected an array of 3 numbers (extents x, y, z), got 0.1");
  expect_error("[[object]]\nshape = \"sphere\"\nsize = -0.1\n", 3, 8,
               "object[0].size: expected a number > 0, got -0.1");
  expect_error("[[object]]\nshape = \"cylinder\"\nsize = [0.1, 0.2]\nscale = 2\n", 4, 9,
               "object[0].scale: expected no scale (only for shape = \"mesh\"; use size), got "
               "shape \"cylinder\"");
}

// === Paths

TEST(JobParser, MeshPathsResolveAgainstTheJobFile) {
  const std::string path = kJobs + "/good/mesh_tetra.toml";
  const JobSpec job = load_job(path);
  const fs::path expected = fs::absolute(kJobs + "/meshes/tetra.obj").lexically_normal();
  ASSERT_EQ(job.objects.size(), 2u);
  EXPECT_EQ(job.objects[0].shape, ShapeKind::Mesh);
  EXPECT_EQ(job.objects[0].mesh, expected.string());
  EXPECT_TRUE(fs::path(job.objects[0].mesh).is_absolute());
  EXPECT_TRUE(job.objects[0].size.empty());
  EXPECT_EQ(job.objects[0].scale, 2.0);
  // Output paths stay as written.
  EXPECT_EQ(job.output.video, "out/tetra.MKV");
  EXPECT_EQ(job.output.frames, "out/tetra_frames");
}

TEST(JobParser, RelativeJobPathAnchorsRelativeMesh) {
  // A relative job path: the mesh is found relative to its directory, not the working dir.
  const fs::path saved = fs::current_path();
  fs::current_path(PBA_SOURCE_DIR);
  std::string mesh;
  try {
    mesh = parse_job("[[object]]\nshape = \"mesh\"\nmesh = \"meshes/tetra.obj\"\n",
                     "tests/jobs/inline.toml")
               .objects[0]
               .mesh;
  } catch (...) {
    fs::current_path(saved);
    throw;
  }
  fs::current_path(saved);
  EXPECT_EQ(mesh, (fs::path(PBA_SOURCE_DIR) / "tests/jobs/meshes/tetra.obj").lexically_normal());
}

TEST(JobParser, ComplexJobValues) {
  const JobSpec job = load_job(kJobs + "/good/mesh_tetra.toml");
  EXPECT_EQ(job.simulation.seed, 0u);
  EXPECT_EQ(job.simulation.cfl, 0.9);
  EXPECT_EQ(job.objects[1].name, "object1");
  EXPECT_EQ(job.objects[1].shape, ShapeKind::Torus);
  ASSERT_EQ(job.objects[1].pins.size(), 2u);
  expect_vec(job.objects[1].pins[1].min, {0.5, -1, -1});
  ASSERT_EQ(job.colliders.size(), 3u);
  expect_vec(job.colliders[0].normal, {0, 1, 0});  // normalised
  EXPECT_EQ(job.colliders[1].type, ColliderKind::Box);
  EXPECT_EQ(job.colliders[1].restitution, 1.0);
  EXPECT_EQ(job.colliders[2].type, ColliderKind::Sphere);
  EXPECT_EQ(job.colliders[2].radius, 0.25);
  EXPECT_EQ(job.colliders[2].temperature, 400.0);
  ASSERT_EQ(job.lights.size(), 2u);
  const double s = std::sqrt(0.5);
  expect_vec(job.lights[1].direction, {s, -s, 0});
  EXPECT_EQ(job.lights[1].intensity, 0.0);
  EXPECT_EQ(job.render.width, 641);  // odd is fine for ffv1
  EXPECT_EQ(job.render.view, RenderView::Phyxels);
  EXPECT_EQ(job.render.phyxel_color, "detJ");
  EXPECT_FALSE(job.render.ground);
  EXPECT_EQ(job.output.codec, "ffv1");
  EXPECT_EQ(job.output.preset, "veryslow");
}

TEST(JobParser, MissingJobFileIsAnInputError) {
  const std::string path = kJobs + "/no_such_job.toml";
  try {
    load_job(path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": cannot read job file", 0), 0u) << e.what();
  }
  EXPECT_THROW(load_job(kJobs), InputError);  // a directory
}

// === Corpora

// Every tests/jobs/bad/*.toml starts with "# expect: <fragment>"; loading it must throw an
// InputError that starts with "<path>:<line>:<column>: " and contains the fragment.
TEST(JobParserCorpus, BadJobsFailWithTheirMessage) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kJobs + "/bad")) {
    if (entry.path().extension() != ".toml") continue;
    ++count;
    const std::string path = entry.path().string();
    SCOPED_TRACE(path);
    std::ifstream in(path);
    std::string first;
    std::getline(in, first);
    const std::string tag = "# expect: ";
    ASSERT_EQ(first.rfind(tag, 0), 0u) << "first line must be '# expect: ...'";
    const std::string fragment = first.substr(tag.size());
    ASSERT_FALSE(fragment.empty());
    std::string second;
    std::getline(in, second);
    if (second.rfind("# stage: scene", 0) == 0) {
      // A rule of the scene (meshes, sampling, memory): the parser must accept the job;
      // tests/app/cli_test.cpp checks that validate and render refuse it.
      EXPECT_NO_THROW(load_job(path));
      continue;
    }
    try {
      load_job(path);
      ADD_FAILURE() << "no error thrown";
    } catch (const InputError& e) {
      const std::string message = e.what();
      ASSERT_EQ(message.rfind(path + ":", 0), 0u) << message;
      EXPECT_TRUE(std::regex_search(message.substr(path.size()), std::regex("^:\\d+:\\d+: ")))
          << message;
      EXPECT_NE(message.find(fragment), std::string::npos)
          << "message: " << message << "\nfragment: " << fragment;
    }
  }
  EXPECT_GE(count, 30);
}

TEST(JobParserCorpus, GoodJobsParse) {
  int count = 0;
  const bool have_bunny = fs::exists(fs::path(PBA_SOURCE_DIR) / "assets/bunny.obj");
  for (const auto& entry : fs::directory_iterator(kJobs + "/good")) {
    if (entry.path().extension() != ".toml") continue;
    ++count;
    const std::string path = entry.path().string();
    SCOPED_TRACE(path);
    if (entry.path().filename() == "bunny_drop.toml" && !have_bunny) {
      // assets/bunny.obj comes from the geometry work; until then the mesh must be missing.
      try {
        load_job(path);
        ADD_FAILURE() << "no error thrown";
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("expected an existing mesh file"), std::string::npos)
            << e.what();
      }
      continue;
    }
    EXPECT_NO_THROW(load_job(path));
  }
  EXPECT_GE(count, 3);
}

// === Suggestions

TEST(JobSuggest, EditDistance) {
  EXPECT_EQ(edit_distance("young", "young"), 0u);
  EXPECT_EQ(edit_distance("yong", "young"), 1u);
  EXPECT_EQ(edit_distance("yuong", "young"), 2u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
}

TEST(JobSuggest, ClosestMatchWithinTwoEdits) {
  const std::vector<std::string> keys = {"density", "young", "poisson"};
  EXPECT_EQ(closest_match("yung", keys), "young");
  EXPECT_EQ(closest_match("densty", keys), "density");
  EXPECT_FALSE(closest_match("stiffness", keys).has_value());
}

}  // namespace
}  // namespace pba
