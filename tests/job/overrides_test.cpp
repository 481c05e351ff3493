// --set, -o and --png-dir: overrides replace job keys before the job is checked, with the same
// rules and messages naming the option.
#include "job/overrides.h"

#include <gtest/gtest.h>

#include "job/job_parser.h"

namespace pba {
namespace {

const char* kJob =
    "[[object]]\nname = \"a\"\n[[object]]\nname = \"b\"\nposition = [1, 0, 0]\n"
    "[object.material]\nyoung = 1e5\n[render]\nwidth = 320\nheight = 240\n"
    "[output]\nvideo = \"out.mp4\"\n";

std::string error_of(const std::vector<std::string>& sets) {
  std::vector<Override> o;
  try {
    for (const std::string& s : sets) o.push_back(parse_set_option(s));
    parse_job(kJob, "job.toml", o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

JobSpec with(const std::vector<std::string>& sets) {
  std::vector<Override> o;
  for (const std::string& s : sets) o.push_back(parse_set_option(s));
  return parse_job(kJob, "job.toml", o);
}

TEST(Overrides, ReplaceCreateAndIndex) {
  const JobSpec j =
      with({"render.width=640", "object[1].material.young=2e6", "object[0].material.poisson=0.25",
            "camera.fov=30", "simulation.gravity=[0, -1.62, 0]", "output.video=other.mp4"});
  EXPECT_EQ(j.render.width, 640);
  EXPECT_EQ(j.render.height, 240);
  EXPECT_DOUBLE_EQ(j.objects[1].material.young, 2e6);
  EXPECT_DOUBLE_EQ(j.objects[0].material.young, MaterialSpec{}.young);
  EXPECT_DOUBLE_EQ(j.objects[0].material.poisson, 0.25);
  EXPECT_DOUBLE_EQ(j.camera.fov, 30);
  EXPECT_DOUBLE_EQ(j.simulation.gravity[1], -1.62);
  EXPECT_EQ(j.output.video, "other.mp4");  // bare text is a string
  EXPECT_EQ(j.keys.at("render.width"), "640");
  EXPECT_EQ(j.keys.at("object[1].material.young"), "2000000");
  // Later wins.
  EXPECT_EQ(with({"render.width=640", "render.width=800"}).render.width, 800);
}

TEST(Overrides, ErrorsNameTheOptionInTheJobFileFormat) {
  EXPECT_EQ(error_of({"render.width=abc"}),
            "--set render.width=abc: render.width: expected an integer in [16, 8192], got string "
            "\"abc\"");
  EXPECT_EQ(error_of({"render.width=64.5"}),
            "--set render.width=64.5: render.width: expected an integer in [16, 8192], got 64.5");
  EXPECT_NE(error_of({"object[0].material.young=-1"})
                .find("--set object[0].material.young=-1: "
                      "object[0].material.young: expected"),
            std::string::npos);
  EXPECT_NE(error_of({"render.widht=640"}).find("--set render.widht=640: render.widht"),
            std::string::npos);
  EXPECT_EQ(error_of({"object[2].name=\"c\""}),
            "--set object[2].name=\"c\": object[2]: the job has 2 [[object]] tables");
  EXPECT_NE(error_of({"render.width"}).find("expected key.path=value"), std::string::npos);
  EXPECT_NE(error_of({"render..width=1"}).find("expected a key path"), std::string::npos);
  EXPECT_NE(error_of({"render.width[0]=1"}).find("must be a key"), std::string::npos);
  EXPECT_NE(error_of({"object.name=1"}).find("object is not a table"), std::string::npos);
}

TEST(Overrides, OnlyTheReplacementOutputIsChecked) {
  // The job's video cannot be written; -o replaces it, so the job is fine.
  const std::string bad = "[[object]]\n[output]\nvideo = \"/dev/null/x.mp4\"\n";
  EXPECT_THROW(parse_job(bad, "job.toml"), InputError);
  Override o{"output.video", "ok.mp4", "-o ok.mp4"};
  EXPECT_EQ(parse_job(bad, "job.toml", {o}).output.video, "ok.mp4");
  Override erase{"output.video", "", "-o", true};
  EXPECT_EQ(parse_job(bad, "job.toml", {erase}).output.video, "");
  Override wrong{"output.video", "/dev/null/y.mp4", "-o /dev/null/y.mp4"};
  try {
    parse_job(bad, "job.toml", {wrong});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("-o /dev/null/y.mp4: output.video: ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace pba
