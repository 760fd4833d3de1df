// cli_check: runs one command line and checks what it did. Every CLI test of CTest goes
// through it, so each one checks the exit status, the output AND the files it wrote.
//
//   cli_check [CHECK ...] -- PROGRAM [ARG ...]
//
// Checks (all are applied; every failed check is reported, then cli_check exits 1):
//   --expect-exit N          PROGRAM must exit with status N (default 0). A signal fails.
//   --expect-output REGEX    some line of stdout or stderr matches (ECMAScript, searched).
//   --expect-stderr REGEX    some line of stderr matches.
//   --forbid-output REGEX    no line of stdout or stderr matches (e.g. "refused" rows of
//                            `perimeter eval`; use a lookahead to allow expected ones).
//   --out-dir DIR            DIR is removed before PROGRAM runs, so the test starts fresh,
//                            and file checks look under it.
//   --copy-from SRC          after clearing --out-dir, copy SRC into it (a test that
//                            works on another test's run without changing that run).
//   --files-in DIR           file checks look under DIR (which is left as it is).
//   --expect-file GLOB:KIND  at least one path under the out dir matches GLOB (fnmatch on
//                            the relative path, '*' does not cross '/') and every match
//                            passes KIND (below). Repeatable.
//   --expect-no-file GLOB    no path under the out dir matches GLOB ('*': the folder is
//                            absent or empty, e.g. bad input wrote nothing).
// Kinds, read with the project's own readers where it has them:
//   file                a non-empty regular file
//   json                parses as JSON
//   meta                a run's meta.json: JSON with "end_time" (io::RunDir::Finish ran)
//   replay[=ENV]        io::LoadReplay accepts it, >= 1 frame [and its env is ENV]
//   metrics             io::ReadMetricsCsv reads it, >= 1 row
//   csv=COL,COL,...     header begins with these columns, >= 1 data row, and every row
//                       has as many fields as the header (quotes respected)
//   svg                 an SVG document (<svg ... </svg>)
//   png                 starts with the PNG signature
//   checkpoint[=KIND]   rl::ppo::ReadCheckpointInfo and LoadPolicyCheckpoint load it
//                       [and its actor embedding is KIND] (only when built with libtorch)
//
// Example (tests/apps/CMakeLists.txt):
//   cli_check --expect-exit 0 --expect-output "^mission completed: all drones$"
//             --out-dir runs/fly --expect-file meta.json:meta
//             --expect-file replays/*.json:replay=fly -- counterswarm fly --out runs/fly
#include <fnmatch.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "counterswarm/io/metrics_csv.h"
#include "counterswarm/io/replay.h"
#if defined(CS_CLI_CHECK_TORCH)
#include "counterswarm/rl/ppo/perimeter_ppo.h"
#endif

namespace fs = std::filesystem;

namespace {

struct FileCheck {
  std::string glob, kind;
  bool absent = false;
};

struct Options {
  int expect_exit = 0;
  std::vector<std::string> expect_output, expect_stderr, forbid_output;
  std::string out_dir, copy_from, files_in;
  std::vector<FileCheck> files;
  std::vector<std::string> command;
};

std::vector<std::string> failures;
void Fail(const std::string& what) { failures.push_back(what); }

[[noreturn]] void Usage(const std::string& why) {
  std::fprintf(stderr, "cli_check: %s\nusage: cli_check [CHECK ...] -- PROGRAM [ARG ...] "
               "(checks: see the top of tests/apps/cli_check.cc)\n", why.c_str());
  std::exit(64);
}

Options Parse(int argc, char** argv) {
  Options o;
  int i = 1;
  auto value = [&](const char* flag) -> std::string {
    if (i + 1 >= argc) Usage(std::string(flag) + " needs a value");
    return argv[++i];
  };
  for (; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--") {
      for (++i; i < argc; ++i) o.command.push_back(argv[i]);
      break;
    } else if (a == "--expect-exit") {
      o.expect_exit = std::stoi(value("--expect-exit"));
    } else if (a == "--expect-output") {
      o.expect_output.push_back(value("--expect-output"));
    } else if (a == "--expect-stderr") {
      o.expect_stderr.push_back(value("--expect-stderr"));
    } else if (a == "--forbid-output") {
      o.forbid_output.push_back(value("--forbid-output"));
    } else if (a == "--out-dir") {
      o.out_dir = value("--out-dir");
    } else if (a == "--copy-from") {
      o.copy_from = value("--copy-from");
    } else if (a == "--files-in") {
      o.files_in = value("--files-in");
    } else if (a == "--expect-file") {
      const std::string spec = value("--expect-file");
      const auto colon = spec.find(':');
      if (colon == std::string::npos) Usage("--expect-file wants GLOB:KIND, got " + spec);
      o.files.push_back({spec.substr(0, colon), spec.substr(colon + 1), false});
    } else if (a == "--expect-no-file") {
      o.files.push_back({value("--expect-no-file"), "", true});
    } else {
      Usage("unknown option " + a);
    }
  }
  if (o.command.empty()) Usage("no command after --");
  if (!o.copy_from.empty() && o.out_dir.empty()) Usage("--copy-from needs --out-dir");
  if (!o.out_dir.empty() && !o.files_in.empty()) Usage("give --out-dir or --files-in, not both");
  if (!o.files.empty() && o.out_dir.empty() && o.files_in.empty()) {
    Usage("file checks need --out-dir or --files-in");
  }
  return o;
}

// Runs the command; stdout and stderr are captured separately and echoed as they come.
int Run(const std::vector<std::string>& command, std::string* out, std::string* err) {
  int po[2], pe[2];
  if (pipe(po) != 0 || pipe(pe) != 0) Usage(std::string("pipe: ") + std::strerror(errno));
  const pid_t pid = fork();
  if (pid < 0) Usage(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    dup2(po[1], 1);
    dup2(pe[1], 2);
    close(po[0]);
    close(po[1]);
    close(pe[0]);
    close(pe[1]);
    std::vector<char*> args;
    for (const auto& c : command) args.push_back(const_cast<char*>(c.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    std::fprintf(stderr, "cli_check: cannot run %s: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  close(po[1]);
  close(pe[1]);
  pollfd fds[2] = {{po[0], POLLIN, 0}, {pe[0], POLLIN, 0}};
  std::string* sinks[2] = {out, err};
  FILE* echo[2] = {stdout, stderr};
  int open_fds = 2;
  char buf[4096];
  while (open_fds > 0) {
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      Usage(std::string("poll: ") + std::strerror(errno));
    }
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || !(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = read(fds[k].fd, buf, sizeof(buf));
      if (n > 0) {
        sinks[k]->append(buf, static_cast<size_t>(n));
        std::fwrite(buf, 1, static_cast<size_t>(n), echo[k]);
        std::fflush(echo[k]);
      } else if (n == 0 || errno != EINTR) {
        close(fds[k].fd);
        fds[k].fd = -1;
        --open_fds;
      }
    }
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WEXITSTATUS(status);
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string cur;
  for (char ch : text) {
    if (ch == '\n' || ch == '\r') {
      lines.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  if (!cur.empty()) lines.push_back(cur);
  return lines;
}

bool AnyLineMatches(const std::vector<std::string>& lines, const std::string& pattern,
                    std::string* which = nullptr) {
  std::regex re;
  try {
    re.assign(pattern, std::regex::ECMAScript);
  } catch (const std::regex_error& e) {
    Usage("bad regular expression /" + pattern + "/: " + e.what());
  }
  for (const auto& l : lines) {
    if (std::regex_search(l, re)) {
      if (which) *which = l;
      return true;
    }
  }
  return false;
}

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> SplitCsvRow(const std::string& row) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (char ch : row) {
    if (ch == '"') {
      quoted = !quoted;
    } else if (ch == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += ch;
    }
  }
  return fields;
}

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep)) out.push_back(item);
  return out;
}

// Checks one file against a kind; returns "" or what is wrong.
std::string CheckKind(const fs::path& p, const std::string& kind_spec) {
  const auto eq = kind_spec.find('=');
  const std::string kind = kind_spec.substr(0, eq);
  const std::string arg = eq == std::string::npos ? "" : kind_spec.substr(eq + 1);
  if (!fs::is_regular_file(p)) return "not a regular file";
  const std::string text = ReadAll(p);
  if (text.empty()) return "empty";
  try {
    if (kind == "file") return "";
    if (kind == "json" || kind == "meta") {
      const auto j = nlohmann::json::parse(text);
      if (kind == "meta" && !(j.is_object() && j.contains("end_time"))) {
        return "meta.json has no end_time: the run was not finished";
      }
      return "";
    }
    if (kind == "replay") {
      const auto r = counterswarm::io::LoadReplay(p);
      if (r.num_frames() < 1) return "replay has no frames";
      if (!arg.empty() && r.env != arg) return "replay env is '" + r.env + "', expected '" + arg + "'";
      return "";
    }
    if (kind == "metrics") {
      const auto t = counterswarm::io::ReadMetricsCsv(p);
      if (t.rows.empty()) return "metrics CSV has no rows";
      return "";
    }
    if (kind == "csv") {
      const auto lines = Lines(text);
      if (lines.size() < 2) return "CSV has no data rows";
      const auto header = SplitCsvRow(lines[0]);
      const auto want = Split(arg, ',');
      for (size_t k = 0; k < want.size(); ++k) {
        if (k >= header.size() || header[k] != want[k]) {
          return "CSV column " + std::to_string(k) + " is '" + (k < header.size() ? header[k] : "") +
                 "', expected '" + want[k] + "' (header: " + lines[0] + ")";
        }
      }
      for (size_t r = 1; r < lines.size(); ++r) {
        if (lines[r].empty()) continue;
        if (SplitCsvRow(lines[r]).size() != header.size()) {
          return "CSV row " + std::to_string(r) + " has " +
                 std::to_string(SplitCsvRow(lines[r]).size()) + " fields, the header " +
                 std::to_string(header.size());
        }
      }
      return "";
    }
    if (kind == "svg") {
      if (text.find("<svg") == std::string::npos || text.find("</svg>") == std::string::npos) {
        return "not an SVG document";
      }
      return "";
    }
    if (kind == "png") {
      if (text.rfind("\x89PNG\r\n\x1a\n", 0) != 0) return "no PNG signature";
      return "";
    }
    if (kind == "checkpoint") {
#if defined(CS_CLI_CHECK_TORCH)
      const auto info = counterswarm::rl::ppo::ReadCheckpointInfo(p);
      auto [model, cfg] = counterswarm::rl::ppo::LoadPolicyCheckpoint(p);
      if (info.env_steps <= 0) return "checkpoint records no env steps";
      if (model->embedding_kind() != info.embedding) return "checkpoint embedding mismatch";
      if (!arg.empty() && info.embedding != arg) {
        return "checkpoint embedding is '" + info.embedding + "', expected '" + arg + "'";
      }
      return "";
#else
      return "cli_check was built without libtorch: cannot read checkpoints";
#endif
    }
  } catch (const std::exception& e) {
    return std::string("unreadable: ") + e.what();
  }
  return "unknown kind '" + kind + "'";
}

void CheckFiles(const fs::path& base, const std::vector<FileCheck>& checks) {
  std::vector<std::string> paths;  // relative, generic form
  if (fs::is_directory(base)) {
    for (const auto& e : fs::recursive_directory_iterator(base)) {
      paths.push_back(fs::relative(e.path(), base).generic_string());
    }
  }
  for (const auto& c : checks) {
    std::vector<std::string> hits;
    for (const auto& p : paths) {
      if (fnmatch(c.glob.c_str(), p.c_str(), FNM_PATHNAME) == 0) hits.push_back(p);
    }
    if (c.absent) {
      for (const auto& h : hits) Fail("unexpected file " + (base / h).string());
      continue;
    }
    if (hits.empty()) {
      Fail("no file matches " + (base / c.glob).string());
      continue;
    }
    for (const auto& h : hits) {
      const std::string why = CheckKind(base / h, c.kind);
      if (!why.empty()) Fail((base / h).string() + " (" + c.kind + "): " + why);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = Parse(argc, argv);
  if (!o.out_dir.empty()) {
    std::error_code ec;
    fs::remove_all(o.out_dir, ec);
    if (ec) Usage("cannot clear " + o.out_dir + ": " + ec.message());
    if (!o.copy_from.empty()) {
      fs::create_directories(fs::path(o.out_dir).parent_path(), ec);
      fs::copy(o.copy_from, o.out_dir, fs::copy_options::recursive, ec);
      if (ec) Usage("cannot copy " + o.copy_from + " to " + o.out_dir + ": " + ec.message());
    }
  }
  std::string out, err;
  const int status = Run(o.command, &out, &err);
  std::fflush(stdout);

  if (status != o.expect_exit) {
    Fail("exit status " + std::to_string(status) + ", expected " + std::to_string(o.expect_exit));
  }
  std::vector<std::string> all = Lines(out);
  const std::vector<std::string> err_lines = Lines(err);
  all.insert(all.end(), err_lines.begin(), err_lines.end());
  for (const auto& re : o.expect_output) {
    if (!AnyLineMatches(all, re)) Fail("no output line matches /" + re + "/");
  }
  for (const auto& re : o.expect_stderr) {
    if (!AnyLineMatches(err_lines, re)) Fail("no stderr line matches /" + re + "/");
  }
  for (const auto& re : o.forbid_output) {
    std::string line;
    if (AnyLineMatches(all, re, &line)) Fail("forbidden output /" + re + "/: " + line);
  }
  const std::string base = o.out_dir.empty() ? o.files_in : o.out_dir;
  if (!o.files.empty()) CheckFiles(base, o.files);

  for (const auto& f : failures) std::fprintf(stderr, "cli_check: FAIL: %s\n", f.c_str());
  if (!failures.empty()) return 1;
  std::printf("cli_check: ok (exit %d)\n", status);
  return 0;
}
