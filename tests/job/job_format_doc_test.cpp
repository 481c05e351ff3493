// docs/job-format.md must list every key the parser knows, and its defaults must be the
// defaults of job_spec.h: both are checked by feeding the documentation back to the parser.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "job/job_parser.h"
#include "tests/test_paths.h"

namespace pba {
namespace {

struct DocRow {
  std::string key;
  std::string default_cell;
};

// Section heading ("[simulation]", "[[object]]") -> its table rows, in document order.
using DocTables = std::vector<std::pair<std::string, std::vector<DocRow>>>;

DocTables read_doc_tables() {
  std::ifstream in(std::string(PBA_SOURCE_DIR) + "/docs/job-format.md");
  EXPECT_TRUE(in) << "docs/job-format.md missing";
  DocTables tables;
  const std::regex heading("^### `(\\[.*\\])`");
  // | `key` | type | unit | default | allowed | meaning |
  const std::regex row("^\\| `([a-z_]+)` \\|[^|]*\\|[^|]*\\| ([^|]*) \\|");
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, heading)) {
      tables.push_back({m[1], {}});
    } else if (!tables.empty() && std::regex_search(line, m, row)) {
      tables.back().second.push_back({m[1], m[2]});
    }
  }
  return tables;
}

std::string section_name(const std::string& heading) {
  std::string s = heading;
  s.erase(std::remove(s.begin(), s.end(), '['), s.end());
  s.erase(std::remove(s.begin(), s.end(), ']'), s.end());
  return s;
}

// Every field of a JobSpec, for comparing two of them.
std::string dump(const JobSpec& job) {
  std::ostringstream s;
  s.precision(17);
  auto v = [&](const Vec3d& x) { s << x[0] << ',' << x[1] << ',' << x[2] << ' '; };
  const auto& sim = job.simulation;
  s << sim.duration << ' ' << sim.time_step << ' ' << sim.cfl << ' ' << sim.seed << ' '
    << sim.air_temperature << ' ' << sim.air_heat_transfer << ' ';
  v(sim.gravity);
  for (const auto& o : job.objects) {
    s << "\nobject " << o.name << ' ' << static_cast<int>(o.shape) << ' ' << o.mesh << ' '
      << o.scale << ' ' << o.phyxel_spacing << ' ' << o.neighbors << ' ' << o.surfel_spacing << ' ';
    for (double x : o.size) s << x << ' ';
    v(o.position), v(o.rotation), v(o.velocity), v(o.angular_velocity), v(o.color);
    const auto& m = o.material;
    s << m.density << ' ' << m.young << ' ' << m.poisson << ' ' << m.volume_stiffness << ' '
      << m.damping << ' ' << m.hourglass << ' ' << o.pins.size();
    if (m.plasticity)
      s << " plastic " << m.plasticity->yield << ' ' << m.plasticity->creep << ' '
        << m.plasticity->max << ' ' << m.plasticity->flow;
    if (m.heat)
      s << " heat " << m.heat->conductivity << ' ' << m.heat->heat_capacity << ' '
        << m.heat->temperature;
    if (m.melting)
      s << " melting " << m.melting->start << ' ' << m.melting->end << ' '
        << m.melting->liquid_stiffness << ' ' << m.melting->viscosity << ' '
        << m.melting->bulk_modulus;
  }
  for (const auto& c : job.colliders) {
    s << "\ncollider " << static_cast<int>(c.type) << ' ';
    v(c.point), v(c.normal), v(c.min), v(c.max), v(c.center);
    s << c.radius << ' ' << c.friction << ' ' << c.restitution << ' ' << c.temperature.value_or(-1)
      << ' ' << c.heat_transfer;
  }
  s << "\ncamera ";
  v(job.camera.position), v(job.camera.target), v(job.camera.up);
  s << job.camera.fov;
  for (const auto& l : job.lights) {
    s << "\nlight ";
    v(l.direction), v(l.color);
    s << l.intensity;
  }
  const auto& r = job.render;
  s << "\nrender " << r.width << ' ' << r.height << ' ' << r.fps << ' ' << r.ground << ' '
    << r.shadows << ' ' << static_cast<int>(r.view) << ' ' << r.phyxel_color << ' ';
  v(r.background);
  const auto& out = job.output;
  s << "\noutput " << out.video << '|' << out.frames << '|' << out.codec << ' ' << out.crf << ' '
    << out.preset;
  return s.str();
}

TEST(JobFormatDoc, DocumentedDefaultsMatchJobSpec) {
  // A job that writes every documented default explicitly must equal one that writes none.
  // Skipped: defaults that are not literals (name), or keys of another shape or collider type,
  // or of a pin (a pin needs its box).
  const std::set<std::string> skip = {"object.name", "object.scale", "collider.center",
                                      "object.pin.mirror"};
  const std::regex literal("^`(.+)`$");
  std::string text;
  int written = 0;
  for (const auto& [heading, rows] : read_doc_tables()) {
    std::string body;
    for (const auto& row : rows) {
      std::smatch m;
      if (skip.count(section_name(heading) + "." + row.key) ||
          !std::regex_match(row.default_cell, m, literal))
        continue;
      body += row.key + " = " + m[1].str() + "\n";
      ++written;
    }
    if (!body.empty()) text += heading + "\n" + body;
  }
  EXPECT_GE(written, 45);
  SCOPED_TRACE("job built from the docs:\n" + text);
  const JobSpec documented = parse_job(text, "docs.toml");
  // Empty plasticity, heat and melting tables: the documented job has them (keys written out).
  const JobSpec defaults = parse_job(
      "[[object]]\n[object.material.plasticity]\n[object.material.heat]\n"
      "[object.material.melting]\n[[collider]]\n[[light]]\n",
      "defaults.toml");
  EXPECT_EQ(dump(documented), dump(defaults));
}

TEST(JobFormatDoc, EveryKnownKeyIsDocumented) {
  std::map<std::string, std::set<std::string>> documented;
  for (const auto& [heading, rows] : read_doc_tables())
    for (const auto& row : rows) documented[section_name(heading)].insert(row.key);

  // An unknown key makes the parser list the keys it knows in that table.
  const std::string object = "[[object]]\n";
  const std::vector<std::pair<std::string, std::string>> probes = {
      {"simulation", "[simulation]\nzzzz = 1\n" + object},
      {"object", object + "zzzz = 1\n"},
      {"object.material", object + "[object.material]\nzzzz = 1\n"},
      {"object.material.plasticity", object + "[object.material.plasticity]\nzzzz = 1\n"},
      {"object.material.heat", object + "[object.material.heat]\nzzzz = 1\n"},
      {"object.material.melting", object + "[object.material.melting]\nzzzz = 1\n"},
      {"object.pin", object + "[[object.pin]]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\nzzzz = 1\n"},
      {"collider", object + "[[collider]]\nzzzz = 1\n"},
      {"collider", object + "[[collider]]\ntype = \"box\"\nmin = [0, 0, 0]\nmax = [1, 1, 1]\n"
                            "zzzz = 1\n"},
      {"collider", object + "[[collider]]\ntype = \"sphere\"\nradius = 1\nzzzz = 1\n"},
      {"camera", object + "[camera]\nzzzz = 1\n"},
      {"light", object + "[[light]]\nzzzz = 1\n"},
      {"render", object + "[render]\nzzzz = 1\n"},
      {"output", object + "[output]\nzzzz = 1\n"},
      {"", "zzzz = 1\n" + object},
  };
  int checked = 0;
  for (const auto& [section, job] : probes) {
    SCOPED_TRACE(job);
    std::string message;
    try {
      parse_job(job, "probe.toml");
    } catch (const InputError& e) {
      message = e.what();
    }
    const std::string tag = "(known keys here: ";
    const auto start = message.find(tag);
    ASSERT_NE(start, std::string::npos) << message;
    const auto first = start + tag.size();
    std::stringstream keys(message.substr(first, message.find(')', first) - first));
    std::string key;
    while (std::getline(keys, key, ',')) {
      key.erase(0, key.find_first_not_of(' '));
      ++checked;
      if (section.empty()) {
        // Root keys are the tables themselves.
        EXPECT_TRUE(documented.count(key)) << "table [" << key << "] not documented";
      } else if (key != "material" && key != "pin" && key != "plasticity" && key != "heat" &&
                 key != "melting") {
        EXPECT_TRUE(documented[section].count(key)) << section << "." << key << " not documented";
      }
    }
  }
  EXPECT_GE(checked, 50);
}

}  // namespace
}  // namespace pba
