// simulate --export DIR --surfels: the surface as PLY point clouds plus the series files
// ParaView opens as time series, read back by Python's own parsers (json, struct): an
// independent reader of the formats, not pba's.
#include "pipeline/surfel_export.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "e2e_util.h"

namespace pba {
namespace {

using e2e::describe;
using e2e::TempDir;

const std::string kSphere = e2e::source_dir() + "/tests/golden/sphere_drop.toml";

// Checks every file named in SERIES and prints "ok FRAMES VERTICES-OF-FIRST".
const char* kReader = R"PY(
import json, struct, sys, os, math
series = sys.argv[1]
s = json.load(open(series))
assert s["file-series-version"] == "1.0", s
files = s["files"]
times = [f["time"] for f in files]
assert times == sorted(times) and len(set(times)) == len(times), times
counts = []
for f in files:
    data = open(os.path.join(os.path.dirname(series), f["name"]), "rb").read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    head = data[:end].decode("ascii").splitlines()
    assert head[0] == "ply" and head[1] == "format binary_little_endian 1.0", head
    assert head[2].startswith("comment pba "), head
    n = int([l for l in head if l.startswith("element vertex")][0].split()[2])
    props = [l.split()[1:] for l in head if l.startswith("property")]
    kind = os.path.basename(f["name"]).split("_")[0]
    if kind == "surfels":
        assert props == [["float", p] for p in ["x", "y", "z", "nx", "ny", "nz", "radius"]] + \
            [["uchar", c] for c in ["red", "green", "blue"]] + [["ushort", "body"]], props
        rec = struct.Struct("<7f3BH")
        assert len(data) - end == n * rec.size, (len(data) - end, n)
        for i in range(n):
            x, y, z, nx, ny, nz, r, red, green, blue, body = rec.unpack_from(data, end + i * rec.size)
            assert body == 0 or body == 65535, body  # the sphere, or the ground's surfels
            assert abs(math.sqrt(nx * nx + ny * ny + nz * nz) - 1) < 1e-4, (i, nx, ny, nz)
            assert 0 < r < 0.05, r
            assert all(map(math.isfinite, (x, y, z)))
    counts.append(n)
print("ok", len(files), counts[0])
)PY";

std::string run_python(const std::string& script, const std::string& arg) {
  const std::string cmd = "python3 " + script + " " + arg + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return "popen failed";
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int rc = pclose(p);
  return rc == 0 ? out : "exit " + std::to_string(rc) + ": " + out;
}

TEST(SurfelExport, PythonReadsThePlyFramesAndTheSeries) {
  if (std::system("python3 -c pass >/dev/null 2>&1") != 0) GTEST_SKIP() << "no python3";
  TempDir tmp;
  const std::string dir = tmp.file("export");
  const e2e::ProcessResult r =
      e2e::run_pba({"simulate", kSphere, "--export", dir, "--surfels", "--quiet"}, tmp.path());
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const std::string script = tmp.file("read.py");
  e2e::write_text(script, kReader);
  const std::string s = run_python(script, dir + "/surfels.ply.series");
  ASSERT_EQ(s.rfind("ok 5 ", 0), 0u) << s;
  EXPECT_GT(std::stoi(s.substr(5)), 500) << "surfels in frame 0: " << s;
  EXPECT_EQ(run_python(script, dir + "/phyxels.ply.series").rfind("ok 5 ", 0), 0u);
  const std::string series = e2e::read_text(dir + "/surfels.ply.series");
  EXPECT_NE(series.find("{\"name\": \"surfels_00004.ply\", \"time\": 0.1333"), std::string::npos)
      << series;
}

TEST(SurfelExport, NormalAndRadiusFromTheAxes) {
  TempDir tmp;
  SplatFrame f;
  f.centers = {{1, 2, 3}};
  f.axis_u = {{0.02f, 0, 0}};
  f.axis_v = {{0, 0, -0.005f}};     // u x v = +y; area radius sqrt(0.02 * 0.005) = 0.01
  f.colors = {{1, 0, 0.2158605f}};  // linear 0.2159 -> sRGB 128 / 255
  write_surfel_ply(tmp.file("s.ply"), f, {7});
  const std::string b = e2e::read_text(tmp.file("s.ply"));
  const std::size_t end = b.find("end_header\n") + 11;
  ASSERT_EQ(b.size() - end, 33u);
  float v[7];
  std::memcpy(v, b.data() + end, sizeof v);
  EXPECT_EQ(v[0], 1);
  EXPECT_EQ(v[3], 0);
  EXPECT_EQ(v[4], 1);
  EXPECT_EQ(v[5], 0);
  EXPECT_NEAR(v[6], 0.01, 1e-7);
  EXPECT_EQ(static_cast<unsigned char>(b[end + 28]), 255);
  EXPECT_EQ(static_cast<unsigned char>(b[end + 29]), 0);
  EXPECT_EQ(static_cast<unsigned char>(b[end + 30]), 128);
  std::uint16_t body = 0;
  std::memcpy(&body, b.data() + end + 31, 2);
  EXPECT_EQ(body, 7);
}

}  // namespace
}  // namespace pba
