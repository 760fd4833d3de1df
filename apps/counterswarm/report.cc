// `counterswarm report RUN_DIR [RUN_DIR...] [--compare] [--out FILE]`: one self-contained
// HTML file per report (docs/report.md). The page is the viewer bundle (viewer/, built by
// the project's build into <build>/viewer/counterswarm-viewer.js) with the run's data
// inlined as one JSON object:
//
//   { "format": "counterswarm-report", "version": 1, "compare": bool, "generated": UTC,
//     "runs": [ { "name", "path", "kind": "run" | "league",
//                 "meta": {...} | null, "config": [[key, value], ...] | null,
//                 "metrics": [ {"name", "file", "csv": text} ],      // league: one per generation
//                 "eval": {"file", "rows": [...]} | null,
//                 "formation": {"file", "csv": text} | {"file", "error"} | null,  // bench CSV
//                 "league": {...} | null, "tournament": {...} | null,
//                 "replays": [ packed replay | {"file", "error"} ],
//                 "warnings": [text] } ] }
//
// A packed replay is the replay's header (docs/formats.md) with its frames as one
// little-endian float32 array per channel, frame-major (frame, agent, value), XOR-delta'd
// against the previous frame, split into byte planes, zlib-deflated and base64 encoded
// ("encoding": "f32-xor-shuffle-deflate-base64", DeflateFrames below; the page inflates it
// with DecompressionStream): 1.8-2.4 bytes per value against the JSON's ~14. A replay with
// links (replay 1.2: who heard whom) adds "links": {"counts", "senders"}, the same encoding
// of, per frame and agent, how many senders it heard (stride agents), and all the senders'
// indices in that order (stride 0): float32 holds indices exactly (agents <= 10^6 < 2^24).
// `--png DIR` then runs viewer/scripts/export-png.mjs on the written file (ExportPng).
// Every replay is validated by io::LoadReplay first; one that fails is reported (CLI warning
// and an error card in the page) and the rest of the report is still written.
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "command.h"
#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "counterswarm/common/data_dir.h"
#include "counterswarm/io/atomic_file.h"
#include "counterswarm/io/replay.h"
#include "counterswarm/io/run_dir.h"
#include "counterswarm/io/svg_plot.h"

namespace counterswarm::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kBundleName = "counterswarm-viewer.js";

struct ReportOptions {
  std::vector<std::string> run_dirs;
  std::string out;
  bool compare = false;
  bool strict = false;
  std::string viewer;
  std::string png;  // --png DIR: PNGs of the main plots and a replay frame (export-png.mjs)
  int png_frame = -1;
};

std::optional<std::string> ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Base64(const unsigned char* data, size_t n) {
  static constexpr char kTable[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < n; i += 3) {
    const unsigned v = (data[i] << 16) | (data[i + 1] << 8) | data[i + 2];
    out += kTable[(v >> 18) & 63];
    out += kTable[(v >> 12) & 63];
    out += kTable[(v >> 6) & 63];
    out += kTable[v & 63];
  }
  if (i < n) {
    unsigned v = data[i] << 16;
    if (i + 1 < n) v |= data[i + 1] << 8;
    out += kTable[(v >> 18) & 63];
    out += kTable[(v >> 12) & 63];
    out += i + 1 < n ? kTable[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

/// The replays' frame encoding (the page's data.ts decodes it): per channel, the float32
/// values frame-major (frame, agent, value); each value's bits XOR the same value of the
/// previous frame (`stride` = agents x dim values back; exact, and slowly changing values
/// leave mostly zero high bits); the bytes split into 4 planes (byte 0 of every value, then
/// byte 1, ...); zlib-deflated (RFC 1950, the browser's DecompressionStream("deflate"));
/// base64.
constexpr const char* kEncoding = "f32-xor-shuffle-deflate-base64";

std::vector<unsigned char> DeflateFrames(const std::vector<float>& values, size_t stride) {
  const size_t n = values.size();
  std::vector<uint32_t> bits(n);
  std::memcpy(bits.data(), values.data(), n * sizeof(float));
  if (stride > 0) {
    for (size_t i = n; i-- > stride;) bits[i] ^= bits[i - stride];
  }
  std::vector<unsigned char> planes(n * 4);
  for (size_t i = 0; i < n; ++i) {
    const uint32_t v = bits[i];  // little-endian byte k of the float
    for (int k = 0; k < 4; ++k) planes[k * n + i] = static_cast<unsigned char>(v >> (8 * k));
  }
  uLongf size = compressBound(static_cast<uLong>(planes.size()));
  std::vector<unsigned char> out(size);
  const int rc = compress2(out.data(), &size, planes.data(), static_cast<uLong>(planes.size()), 6);
  ThrowUnless(rc == Z_OK, "zlib compress2 failed ({})", rc);
  out.resize(size);
  return out;
}

std::string Base64(const std::vector<unsigned char>& bytes) {
  return Base64(bytes.data(), bytes.size());
}

/// The viewer bundle: --viewer, $COUNTERSWARM_VIEWER, <binary's folder>/viewer/ (the build
/// tree), <data dir>/viewer/ (an install).
fs::path FindBundle(const std::string& flag) {
  std::vector<fs::path> candidates;
  if (!flag.empty()) return flag;
  if (const char* env = std::getenv("COUNTERSWARM_VIEWER"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path() / "viewer" / kBundleName);
  candidates.push_back(DataDir() / "viewer" / kBundleName);
  for (const auto& c : candidates) {
    if (fs::is_regular_file(c)) return c;
  }
  std::string looked;
  for (const auto& c : candidates) looked += "\n  " + c.string();
  throw Error(fmt::format(
      "the report viewer bundle {} was not found; looked in:{}\nbuild it with `cmake --build "
      "build/release --target viewer` (needs node and npm, scripts/install-deps) or pass "
      "--viewer FILE",
      kBundleName, looked));
}

/// An executable named `name` on $PATH (or `name` itself when it holds a '/'); empty if none.
fs::path FindExecutable(const std::string& name) {
  if (name.find('/') != std::string::npos) {
    return access(name.c_str(), X_OK) == 0 ? fs::path(name) : fs::path();
  }
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/local/bin:/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path c = fs::path(dir) / name;
    if (access(c.c_str(), X_OK) == 0 && !fs::is_directory(c)) return c;
  }
  return {};
}

/// --png: viewer/scripts/export-png.mjs (it needs node_modules/playwright-core in the folder
/// above it): $COUNTERSWARM_EXPORT_PNG, an install's <data dir>/viewer/scripts/ (cmake
/// --install puts playwright-core in <data dir>/viewer/node_modules/), the source tree of a
/// build-tree binary (<data dir>/../viewer/scripts/), <binary's folder>/../../viewer/scripts/
/// (build/<name>/counterswarm), <binary's folder>/../viewer/scripts/.
fs::path FindExportScript() {
  constexpr const char* kScript = "export-png.mjs";
  if (const char* env = std::getenv("COUNTERSWARM_EXPORT_PNG"); env && *env) {
    ThrowUnless(fs::is_regular_file(env), "--png: $COUNTERSWARM_EXPORT_PNG={} is not a file",
                env);
    return env;
  }
  std::vector<fs::path> candidates{DataDir() / "viewer" / "scripts" / kScript,
                                   DataDir().parent_path() / "viewer" / "scripts" / kScript};
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back(exe.parent_path().parent_path().parent_path() / "viewer" / "scripts" /
                         kScript);
    candidates.push_back(exe.parent_path().parent_path() / "viewer" / "scripts" / kScript);
  }
  for (const auto& c : candidates) {
    if (fs::is_regular_file(c, ec)) return fs::weakly_canonical(c, ec);
  }
  std::string looked;
  for (const auto& c : candidates) looked += "\n  " + c.string();
  throw Error(fmt::format(
      "--png: the PNG export script {} (viewer/scripts/ of the source tree, or of an "
      "install's data dir) was not found; looked in:{}\nset $COUNTERSWARM_EXPORT_PNG to it",
      kScript, looked));
}

/// --png DIR: runs `node export-png.mjs REPORT DIR [--frame F]` with the headless chromium
/// the browser tests use ($CS_CHROMIUM, else chromium or chromium-browser on $PATH).
struct PngTools {
  fs::path node, chromium, script;
};

PngTools FindPngTools() {
  const char* node_env = std::getenv("COUNTERSWARM_NODE");
  const std::string node_name = node_env && *node_env ? node_env : "node";
  const fs::path node = FindExecutable(node_name);
  ThrowUnless(!node.empty(),
              "--png: node ({}) was not found on $PATH; the PNG export runs the viewer's "
              "headless chromium through node (scripts/install-deps installs nodejs), or set "
              "$COUNTERSWARM_NODE",
              node_name);
  fs::path chromium;
  if (const char* env = std::getenv("CS_CHROMIUM"); env && *env) {
    chromium = FindExecutable(env);
    ThrowUnless(!chromium.empty(), "--png: $CS_CHROMIUM={} is not an executable", env);
  } else {
    for (const char* name : {"chromium", "chromium-browser"}) {
      if (chromium.empty()) chromium = FindExecutable(name);
    }
    ThrowUnless(!chromium.empty(),
                "--png: chromium was not found on $PATH (the PNG export drives headless "
                "chromium; scripts/install-deps installs Debian's chromium), or set "
                "$CS_CHROMIUM");
  }
  const fs::path script = FindExportScript();
  const fs::path playwright = script.parent_path().parent_path() / "node_modules" /
                              "playwright-core";
  ThrowUnless(fs::is_directory(playwright),
              "--png: {} is missing (the export needs the viewer's npm package "
              "playwright-core: build the viewer target, which runs npm ci, then install "
              "again, or point $COUNTERSWARM_EXPORT_PNG at viewer/scripts/export-png.mjs of a "
              "built source tree)",
              playwright.string());
  return {node, chromium, script};
}

void ExportPng(const fs::path& report, const ReportOptions& o, const PngTools& tools) {
  const fs::path& node = tools.node;
  const fs::path& script = tools.script;
  std::vector<std::string> args{node.string(), script.string(), report.string(), o.png};
  if (o.png_frame >= 0) {
    args.push_back("--frame");
    args.push_back(std::to_string(o.png_frame));
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The child's environment: ours, with CS_CHROMIUM naming the browser found above.
  std::vector<std::string> env_strings{"CS_CHROMIUM=" + tools.chromium.string()};
  for (char** e = environ; *e; ++e) {
    if (std::strncmp(*e, "CS_CHROMIUM=", 12) != 0) env_strings.push_back(*e);
  }
  std::vector<char*> envp;
  for (auto& e : env_strings) envp.push_back(e.data());
  envp.push_back(nullptr);
  std::fflush(stdout);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, node.c_str(), nullptr, nullptr, argv.data(), envp.data());
  ThrowUnless(rc == 0, "--png: cannot run {}: {}", node.string(), std::strerror(rc));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  ThrowUnless(WIFEXITED(status) && WEXITSTATUS(status) == 0,
              "--png: the PNG export ({} {}) failed (exit status {}); its messages are above",
              node.string(), script.string(), WIFEXITED(status) ? WEXITSTATUS(status) : -1);
}

/// config.toml as [key, value] rows, dotted keys in file order.
void FlattenToml(const toml::table& table, const std::string& prefix, json* rows) {
  for (const auto& [key, node] : table) {
    const std::string name = prefix.empty() ? std::string(key.str())
                                            : prefix + "." + std::string(key.str());
    if (const toml::table* sub = node.as_table()) {
      FlattenToml(*sub, name, rows);
    } else {
      std::ostringstream value;
      if (const auto* s = node.as_string()) {
        value << s->get();
      } else {
        node.visit([&value](const auto& n) { value << n; });
      }
      rows->push_back(json::array({name, value.str()}));
    }
  }
}

struct RunReport {
  json data = json::object();
  std::vector<std::string> warnings;
  void Warn(std::string message) {
    data["warnings"].push_back(message);
    warnings.push_back(std::move(message));
  }
};

/// A replay packed for the page (header above).
json PackReplay(const fs::path& path, const std::string& shown) {
  // Parsed once, validated by the project's reader (the same checks and messages as
  // io::LoadReplay), which does not keep the version.
  const auto text = ReadText(path);
  ThrowUnless(text.has_value(), "{}: cannot read the file", path.string());
  json j;
  try {
    j = json::parse(*text);
  } catch (const json::parse_error& e) {
    throw Error(fmt::format("{}: not valid JSON: {}", path.string(), e.what()));
  }
  io::Replay r;
  try {
    r = io::ReplayFromJson(j);
  } catch (const json::exception& e) {
    throw Error(fmt::format("{}: malformed replay: {}", path.string(), e.what()));
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", path.string(), e.what()));
  }
  json out = json::object();
  out["file"] = shown;
  out["format"] = io::kReplayFormat;
  out["version"] = j.contains("version") ? j["version"] : json("1.0");
  out["env"] = r.env;
  out["dt"] = r.dt;
  out["seed"] = r.seed;
  out["scene"] = r.scene;
  out["outcome"] = r.outcome;
  out["run"] = r.run;
  json agents = json::array();
  for (const auto& a : r.agents) {
    agents.push_back({{"id", a.id}, {"team", a.team}, {"kind", a.kind}, {"radius", a.radius}});
  }
  out["agents"] = agents;
  out["channels"] = r.channels;
  out["count"] = r.num_frames();
  out["t"] = r.t;
  out["encoding"] = kEncoding;
  json frames = json::object();
  for (const auto& [name, per_frame] : r.frames) {
    std::vector<float> flat;
    size_t total = 0;
    for (const auto& f : per_frame) total += f.size();
    flat.reserve(total);
    for (const auto& f : per_frame) {
      for (double v : f) flat.push_back(static_cast<float>(v));
    }
    // One frame's values (agents x dim; io::ReplayFromJson checked every frame has them).
    const size_t stride = per_frame.empty() ? 0 : per_frame.front().size();
    frames[name] = Base64(DeflateFrames(flat, stride));
  }
  out["frames"] = frames;
  if (!r.links.empty()) {
    std::vector<float> counts, senders;
    for (const auto& frame : r.links) {
      for (const auto& heard : frame) {
        counts.push_back(static_cast<float>(heard.size()));
        for (int32_t s : heard) senders.push_back(static_cast<float>(s));
      }
    }
    out["links"] = {{"counts", Base64(DeflateFrames(counts, r.agents.size()))},
                    {"senders", Base64(DeflateFrames(senders, 0))}};
  }
  out["events"] = r.events;
  return out;
}

std::vector<fs::path> ListJson(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return files;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::optional<json> ReadJsonFile(const fs::path& path, RunReport* report) {
  const auto text = ReadText(path);
  if (!text) return std::nullopt;
  json j = json::parse(*text, nullptr, false);
  if (j.is_discarded()) {
    report->Warn(fmt::format("{}: not valid JSON (truncated or corrupt); expected a JSON object",
                             path.string()));
    return std::nullopt;
  }
  return j;
}

void AddMetrics(const fs::path& file, const std::string& name, RunReport* report) {
  const auto csv = ReadText(file);
  if (!csv) return;
  size_t rows = 0;
  for (char c : *csv) rows += c == '\n';
  if (!csv->empty() && csv->back() != '\n') ++rows;
  if (rows < 2) {
    report->Warn(fmt::format("{}: no data rows (expected a header row of column names and at "
                             "least one row of numbers)",
                             file.string()));
  }
  report->data["metrics"].push_back({{"name", name}, {"file", file.string()}, {"csv", *csv}});
}

/// `formation bench`'s formation.csv (docs/formation.md), inlined as text for the page's
/// comparison plots once its header has the columns they draw and every row its cells; a
/// file that does not is a warning, and the page shows the same message.
void AddFormation(const fs::path& file, RunReport* report) {
  json& d = report->data;
  d["formation"] = nullptr;
  const auto csv = ReadText(file);
  if (!csv) return;
  auto fail = [&](const std::string& what) {
    const std::string message = file.string() + ": " + what;
    report->Warn(message);
    d["formation"] = {{"file", file.string()}, {"error", message}};
  };
  std::vector<std::string> lines;
  std::stringstream in(*csv);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") != std::string::npos) lines.push_back(line);
  }
  // The columns the page's plots read (viewer/src/data.ts FORMATION_COLUMNS).
  const std::vector<std::string> columns{"model",         "agents",      "trials",
                                         "not_converged", "rounds_mean", "rounds_std",
                                         "ols_residual_mean", "ols_residual_std"};
  if (lines.empty()) return fail("empty; expected formation bench's header row (model,agents,...)");
  auto cells = [](const std::string& line) {
    std::vector<std::string> out;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) out.push_back(c);
    if (!line.empty() && line.back() == ',') out.emplace_back();
    return out;
  };
  const auto header = cells(lines[0]);
  for (const auto& c : columns) {
    if (std::find(header.begin(), header.end(), c) == header.end()) {
      std::string all;
      for (const auto& k : columns) all += (all.empty() ? "" : ",") + k;
      return fail(fmt::format("no column '{}' (expected formation bench's columns {}, ...)", c,
                              all));
    }
  }
  if (lines.size() < 2) return fail("no data rows (expected one row per model and agent count)");
  for (size_t i = 1; i < lines.size(); ++i) {
    const size_t n = cells(lines[i]).size();
    if (n != header.size()) {
      return fail(fmt::format("line {}: {} values, expected {} (one per column)", i + 1, n,
                              header.size()));
    }
  }
  d["formation"] = {{"file", file.string()}, {"csv", *csv}};
}

bool LooksLikeRun(const fs::path& dir) {
  for (const char* f : {"meta.json", "metrics.csv", "league.json", "config.toml", "replays",
                        "formation.csv"}) {
    if (fs::exists(dir / f)) return true;
  }
  return false;
}

RunReport ReadRun(const fs::path& dir) {
  RunReport report;
  json& d = report.data;
  d["name"] = dir.filename().empty() ? dir.parent_path().filename().string()
                                     : dir.filename().string();
  d["path"] = dir.string();
  d["warnings"] = json::array();
  d["metrics"] = json::array();
  d["replays"] = json::array();
  d["kind"] = fs::exists(dir / "league.json") ? "league" : "run";

  const auto meta = ReadJsonFile(dir / "meta.json", &report);
  d["meta"] = meta ? *meta : json(nullptr);
  d["config"] = nullptr;
  if (fs::exists(dir / "config.toml")) {
    try {
      json rows = json::array();
      FlattenToml(config::ParseTomlFile(dir / "config.toml"), "", &rows);
      d["config"] = rows;
    } catch (const std::exception& e) {
      report.Warn(fmt::format("{}: {}", (dir / "config.toml").string(), e.what()));
    }
  }

  AddMetrics(dir / "metrics.csv", d["name"].get<std::string>(), &report);
  AddFormation(dir / "formation.csv", &report);
  d["eval"] = nullptr;
  if (const auto ev = ReadJsonFile(dir / "eval.json", &report)) {
    if (ev->is_object() && (*ev)["rows"].is_array()) {
      d["eval"] = {{"file", (dir / "eval.json").string()}, {"rows", (*ev)["rows"]}};
    } else {
      report.Warn(fmt::format("{}: expected an object with a \"rows\" array",
                              (dir / "eval.json").string()));
    }
  }

  std::vector<std::pair<fs::path, std::string>> replays;  // file, shown name
  for (const auto& f : ListJson(dir / "replays")) replays.push_back({f, f.filename().string()});

  d["league"] = nullptr;
  d["tournament"] = nullptr;
  if (d["kind"] == "league") {
    if (const auto league = ReadJsonFile(dir / "league.json", &report)) d["league"] = *league;
    if (const auto t = ReadJsonFile(dir / "eval" / "tournament.json", &report)) {
      d["tournament"] = *t;
    }
    // Generations: generations/<name>/ (the league's layout); <name>/ as in bench/results.
    std::vector<fs::path> gens;
    std::error_code ec;
    for (const fs::path& base : {dir / "generations", dir}) {
      if (!fs::is_directory(base, ec)) continue;
      for (const auto& e : fs::directory_iterator(base, ec)) {
        if (e.is_directory() && fs::exists(e.path() / "metrics.csv")) gens.push_back(e.path());
      }
    }
    std::sort(gens.begin(), gens.end());
    for (const auto& g : gens) {
      const std::string name = g.filename().string();
      AddMetrics(g / "metrics.csv", name, &report);
      for (const auto& f : ListJson(g / "replays")) {
        replays.push_back({f, name + "/" + f.filename().string()});
      }
    }
  }

  for (const auto& [file, shown] : replays) {
    try {
      d["replays"].push_back(PackReplay(file, shown));
    } catch (const std::exception& e) {
      std::string what = e.what();
      // Name the file once, whatever the reader's message says.
      if (what.find(file.string()) == std::string::npos) what = file.string() + ": " + what;
      report.Warn(what);
      d["replays"].push_back({{"file", shown}, {"error", what}});
    }
  }
  if (replays.empty()) {
    d["replay_note"] = fmt::format("no replays in {} (expected replays/*.json)", dir.string());
  }
  return report;
}

/// `s` with every '<' written as \u003c: JSON that cannot close the <script> it sits in.
std::string ScriptSafeJson(const json& j) {
  const std::string s = j.dump(-1, ' ', false, json::error_handler_t::replace);
  std::string out;
  out.reserve(s.size() + 64);
  for (char c : s) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

std::string ScriptSafeJs(const std::string& js) {
  std::string out;
  out.reserve(js.size() + 64);
  for (size_t i = 0; i < js.size(); ++i) {
    if (js[i] == '<' && i + 1 < js.size() && js[i + 1] == '/' &&
        js.compare(i + 2, 6, "script") == 0) {
      out += "<\\/";
      ++i;
    } else {
      out += js[i];
    }
  }
  return out;
}

void RunReportCommand(const ReportOptions& o) {
  // Run dirs: each must exist; a folder of runs (no run files, run subfolders) expands.
  std::vector<fs::path> dirs;
  for (const auto& arg : o.run_dirs) {
    const fs::path dir(arg);
    std::error_code ec;
    ThrowUnless(fs::exists(dir, ec), "run directory {} does not exist", arg);
    ThrowUnless(fs::is_directory(dir, ec), "{} is not a directory (expected a run directory)",
                arg);
    if (LooksLikeRun(dir)) {
      dirs.push_back(dir);
      continue;
    }
    std::vector<fs::path> subs;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      if (e.is_directory() && LooksLikeRun(e.path())) subs.push_back(e.path());
    }
    ThrowUnless(!subs.empty(),
                "{} is not a counterswarm run directory (expected meta.json, metrics.csv, "
                "league.json, config.toml, formation.csv or replays/ in it, or run "
                "directories below it)",
                arg);
    std::sort(subs.begin(), subs.end());
    dirs.insert(dirs.end(), subs.begin(), subs.end());
  }
  const bool compare = o.compare || dirs.size() > 1;
  fs::path out;
  if (!o.out.empty()) {
    out = o.out;
  } else if (o.run_dirs.size() == 1) {
    out = fs::path(o.run_dirs[0]) / "report.html";
  } else {
    throw Error("several run directories make one report: name it with --out FILE.html");
  }

  const fs::path bundle_path = FindBundle(o.viewer);
  std::optional<PngTools> png_tools;  // found before anything is written
  if (!o.png.empty()) png_tools = FindPngTools();
  const auto bundle = ReadText(bundle_path);
  ThrowUnless(bundle.has_value() && !bundle->empty(), "cannot read the viewer bundle {}",
              bundle_path.string());

  json data = {{"format", "counterswarm-report"},
               {"version", 1},
               {"compare", compare},
               {"generated", io::UtcNow()},
               {"command_line", CommandLine()},
               {"runs", json::array()}};
  std::vector<std::string> warnings;
  for (const auto& dir : dirs) {
    RunReport r = ReadRun(dir);
    warnings.insert(warnings.end(), r.warnings.begin(), r.warnings.end());
    data["runs"].push_back(std::move(r.data));
  }
  for (const auto& w : warnings) std::fprintf(stderr, "counterswarm: warning: %s\n", w.c_str());
  ThrowUnless(!o.strict || warnings.empty(), "--strict: {} warning(s) above", warnings.size());

  const std::string title =
      compare ? fmt::format("counterswarm report: {} runs", dirs.size())
              : "counterswarm report: " + data["runs"][0]["name"].get<std::string>();
  std::string html;
  html.reserve(bundle->size() + 4096);
  html += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>";
  html += io::XmlEscape(title);
  html += "</title>\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
          "</head><body>\n<div id=\"cs-root\"><p id=\"cs-loading\">Loading the report... (this "
          "page needs JavaScript)</p></div>\n<script id=\"cs-report-data\" "
          "type=\"application/json\">";
  html += ScriptSafeJson(data);
  html += "</script>\n<script>\n";
  html += ScriptSafeJs(*bundle);
  html += "\n</script>\n</body></html>\n";
  io::AtomicWriteFile(out, html);
  std::printf("wrote %s (%.1f MB)\n", out.string().c_str(),
              static_cast<double>(html.size()) / 1e6);
  if (!o.png.empty()) ExportPng(out, o, *png_tools);
}

void SetupReport(CLI::App& cmd) {
  auto o = std::make_shared<ReportOptions>();
  cmd.add_option("run_dirs", o->run_dirs,
                 "run directories (a folder of runs expands to the runs in it)")
      ->required();
  cmd.add_option("--out", o->out, "the HTML file to write")
      ->default_str("RUN_DIR/report.html (one run; required for several)");
  cmd.add_flag("--compare", o->compare,
               "overlay the runs' curves, one series per run (implied by several run dirs)");
  cmd.add_flag("--strict", o->strict, "treat warnings (a bad replay, empty metrics) as errors");
  cmd.add_option("--viewer", o->viewer, "the viewer bundle to inline")
      ->default_str("the build's viewer/counterswarm-viewer.js");
  cmd.add_option("--png", o->png,
                 "also write PNGs of the main plots (curve-*.png), the first replay "
                 "(replay.png), a league's heatmap.png and the whole page (report.png) into "
                 "DIR, through headless chromium (node and viewer/scripts/export-png.mjs)");
  cmd.add_option("--png-frame", o->png_frame, "the replay frame of replay.png")
      ->default_str("its last")
      ->check(CLI::NonNegativeNumber);
  cmd.callback([o] { RunReportCommand(*o); });
}

RegisterCommand report_command("", "report",
                               "Write a self-contained HTML report (curves, tables, replays) "
                               "of one or more run directories",
                               SetupReport);

}  // namespace
}  // namespace counterswarm::app
