#include "app/sweep_collect.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "pipeline/atomic_write.h"
#include "util/error.h"

namespace pba {

namespace {

std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string f; std::getline(in, f, '\t');) out.push_back(f);
  return out;
}

// RFC 4180: a field with a comma, quote or line break is quoted, quotes doubled.
std::string csv(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

struct Row {
  std::vector<std::string> fields;
  bool ok = false;
};

Row variant_row(const std::string& dir, const std::vector<std::string>& m) {
  const std::string vdir = dir + "/" + m[1];
  std::istringstream status(read_small_file(vdir + "/status"));
  std::string head, error;
  std::getline(status, head);
  std::getline(status, error);
  std::string state = head.empty() ? "pending" : head, code;
  if (head.rfind("failed ", 0) == 0) state = "failed", code = head.substr(7);
  if (head == "ok") code = "0";
  Row r;
  r.ok = state == "ok";
  r.fields.assign(m.begin() + 1, m.end());
  for (const std::string& f : {state, code, error}) r.fields.push_back(f);
  const std::string stats = r.ok ? read_small_file(vdir + "/stats.json") : "";
  for (const char* k : kSweepStats) r.fields.push_back(json_number(stats, k));
  return r;
}

std::vector<std::vector<std::string>> manifest_rows(const std::string& dir) {
  const std::string text = read_small_file(dir + "/manifest.tsv");
  if (text.rfind("# pba sweep 1\n", 0) != 0)
    throw InputError(dir + "/manifest.tsv: missing or not a pba sweep manifest");
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') rows.push_back(split_tabs(line));
  return rows;  // rows[0] is the header
}

}  // namespace

std::string read_small_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return in ? s.str() : std::string();
}

std::string last_message(const std::string& log_path) {
  std::istringstream in(read_small_file(log_path));
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  for (const std::string prefix : {"pba: ", "error: "})
    if (last.rfind(prefix, 0) == 0) last = last.substr(prefix.size());
  return last;
}

std::string json_number(const std::string& json, const std::string& key) {
  const std::string tag = "\n  \"" + key + "\": ";
  const std::size_t at = json.find(tag);
  if (at == std::string::npos) return "";
  const std::size_t start = at + tag.size();
  const std::size_t end = json.find_first_of(",\n}", start);
  return json.substr(start, end - start);
}

int collect_sweep(const std::string& dir) {
  const auto rows = manifest_rows(dir);
  std::string out;
  std::vector<std::string> header(rows[0].begin() + 1, rows[0].end());
  for (const char* h : {"status", "exit_code", "error"}) header.push_back(h);
  for (const char* k : kSweepStats) header.push_back(k);
  for (std::size_t i = 0; i < header.size(); ++i) out += (i ? "," : "") + csv(header[i]);
  out += "\n";
  int not_ok = 0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const Row row = variant_row(dir, rows[r]);
    not_ok += !row.ok;
    for (std::size_t i = 0; i < row.fields.size(); ++i) out += (i ? "," : "") + csv(row.fields[i]);
    out += "\n";
  }
  write_file_atomically(dir + "/results.csv", out, "the sweep results");
  return not_ok;
}

int report_sweep(const std::string& dir, bool quiet) {
  const int not_ok = collect_sweep(dir);
  const auto rows = manifest_rows(dir);
  if (!quiet) {
    for (std::size_t r = 1; r < rows.size(); ++r) {
      const Row row = variant_row(dir, rows[r]);
      const std::size_t n = rows[r].size() - 1;  // fields before status
      if (!row.ok)
        std::fprintf(stderr, "pba: sweep: %s: %s%s%s\n", rows[r][1].c_str(), row.fields[n].c_str(),
                     row.fields[n + 2].empty() ? "" : ": ", row.fields[n + 2].c_str());
    }
    std::fprintf(stderr, "pba: sweep: %zu of %zu variants ok: %s/results.csv\n",
                 rows.size() - 1 - not_ok, rows.size() - 1, dir.c_str());
  }
  return not_ok == 0 ? 0 : 1;
}

}  // namespace pba
