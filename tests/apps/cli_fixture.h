// The fixture of the CLI end-to-end tests: runs the tetrabot binary in a
// fresh temporary directory and captures its output. Shared by every
// tests/apps/*_test.cc file.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tetrabot/io/hash.h"

#ifndef TETRABOT_CLI
#error "TETRABOT_CLI must be defined as the path of the tetrabot binary"
#endif
#ifndef TETRABOT_SOURCE_DIR
#error "TETRABOT_SOURCE_DIR must be defined as the project source directory"
#endif

namespace tetrabot_cli_test {

namespace fs = std::filesystem;

struct RunResult {
  int exit_code = -1;  // the exit status, or 128 + signal number
  std::string out;
  std::string err;
};

// Runs the CLI with `args` in directory `cwd`, capturing stdout and stderr
// through pipes (so that nothing is written into `cwd` but what the CLI
// writes). Kills the process after 60 s. `in_child`, if given, runs in the
// child just before the exec (a resource limit, another user).
inline RunResult RunCli(const std::vector<std::string>& args, const fs::path& cwd,
                        const std::function<void()>& in_child = {}) {
  RunResult r;
  int out_pipe[2];
  int err_pipe[2];
  if (pipe(out_pipe) != 0 || pipe(err_pipe) != 0) {
    ADD_FAILURE() << "pipe: " << std::strerror(errno);
    return r;
  }
  std::vector<std::string> argv_s;
  argv_s.push_back(TETRABOT_CLI);
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);

  const pid_t pid = fork();
  if (pid < 0) {
    ADD_FAILURE() << "fork: " << std::strerror(errno);
    return r;
  }
  if (pid == 0) {
    if (chdir(cwd.c_str()) != 0) _exit(126);
    dup2(out_pipe[1], STDOUT_FILENO);
    dup2(err_pipe[1], STDERR_FILENO);
    close(out_pipe[0]);
    close(out_pipe[1]);
    close(err_pipe[0]);
    close(err_pipe[1]);
    // the binary opened before the hook: another user runs it by its inode,
    // whatever the directories above it allow
    const int exe = open(argv[0], O_RDONLY | O_CLOEXEC);
    if (in_child) in_child();
    if (exe >= 0) fexecve(exe, argv.data(), environ);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(out_pipe[1]);
  close(err_pipe[1]);

  const auto start = std::chrono::steady_clock::now();
  bool out_open = true;
  bool err_open = true;
  bool killed = false;
  char buf[65536];
  while (out_open || err_open) {
    pollfd fds[2];
    nfds_t n = 0;
    int out_idx = -1;
    int err_idx = -1;
    if (out_open) {
      out_idx = static_cast<int>(n);
      fds[n++] = {out_pipe[0], POLLIN, 0};
    }
    if (err_open) {
      err_idx = static_cast<int>(n);
      fds[n++] = {err_pipe[0], POLLIN, 0};
    }
    const int ready = poll(fds, n, 1000);
    if (ready < 0 && errno != EINTR) break;
    if (!killed && std::chrono::steady_clock::now() - start > std::chrono::seconds(60)) {
      kill(pid, SIGKILL);
      killed = true;
      ADD_FAILURE() << "tetrabot ran for more than 60 s; killed";
    }
    if (ready <= 0) continue;
    auto drain = [&](int idx, int fd, std::string& into, bool& open) {
      if (idx < 0 || !(fds[idx].revents & (POLLIN | POLLHUP | POLLERR))) return;
      const ssize_t got = read(fd, buf, sizeof buf);
      if (got > 0) {
        into.append(buf, static_cast<size_t>(got));
      } else if (got == 0 || errno != EINTR) {
        open = false;
      }
    };
    drain(out_idx, out_pipe[0], r.out, out_open);
    drain(err_idx, err_pipe[0], r.err, err_open);
  }
  close(out_pipe[0]);
  close(err_pipe[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) {
    r.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    r.exit_code = 128 + WTERMSIG(status);
  }
  return r;
}

// A small, quick evolution config (real physics, short episodes).
inline std::string SmallEvolveConfig(int generations) {
  return "format: tetrabot-evolve\nversion: 1\nextends: default\nsines_per_motor: 1\n"
         "duration: 2.0\ncache_capacity: 16\nga:\n  population: 8\n  survivors: 4\n"
         "stop:\n  max_generations: " +
         std::to_string(generations) + "\n";
}

inline int CountLines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

// An edited checkpoint with its checksum made right again (as the program
// seals it: FNV-1a of the compact JSON without the checksum), for tests of
// what a resume checks after the checksum.
inline std::string Resealed(nlohmann::json checkpoint) {
  checkpoint.erase("checksum");
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx",
                static_cast<unsigned long long>(tetrabot::io::Fnv1a64Of(checkpoint.dump())));
  checkpoint["checksum"] = std::string("fnv1a64:") + hex;
  return checkpoint.dump();
}

inline std::string Describe(const RunResult& r) {
  return "exit code " + std::to_string(r.exit_code) + "\n--- stderr ---\n" + r.err +
         "--- stdout (first 2000 chars) ---\n" + r.out.substr(0, 2000);
}

inline std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string SourceFile(const std::string& rel) {
  const fs::path p = fs::path(TETRABOT_SOURCE_DIR) / rel;
  EXPECT_TRUE(fs::exists(p)) << p;
  return ReadFile(p);
}

// The first number after "key": in a JSON text (enough for the CLI's output,
// whose keys of interest are unique or come first).
inline double JsonNumber(const std::string& json, const std::string& key) {
  const std::string k = "\"" + key + "\": ";
  const auto at = json.find(k);
  if (at == std::string::npos) {
    ADD_FAILURE() << "no key '" << key << "' in JSON:\n" << json;
    return std::nan("");
  }
  return std::strtod(json.c_str() + at + k.size(), nullptr);
}

inline std::string JsonRaw(const std::string& json, const std::string& key) {
  const std::string k = "\"" + key + "\": ";
  const auto at = json.find(k);
  if (at == std::string::npos) return "";
  const auto begin = at + k.size();
  const auto end = json.find_first_of(",\n", begin);
  return json.substr(begin, end - begin);
}

// Difference of two angles in degrees, folded into [0, 180].
inline double AngleGap(double a, double b) {
  double d = std::fmod(std::fabs(a - b), 360.0);
  return d > 180.0 ? 360.0 - d : d;
}

inline std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, sep)) out.push_back(item);
  return out;
}

// Line `path` ("section.key") of a YAML spec as printed by `robot default`:
// returns the index of the line or -1.
inline int FindFieldLine(const std::vector<std::string>& lines, const std::string& path) {
  const auto dot = path.find('.');
  const std::string section = path.substr(0, dot) + ":";
  const std::string key = "  " + path.substr(dot + 1) + ":";
  bool in_section = false;
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    if (!l.empty() && l[0] != ' ' && l[0] != '#') in_section = (l == section);
    if (in_section && l.rfind(key, 0) == 0) return static_cast<int>(i);
  }
  return -1;
}

inline std::string Join(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

// The spec with field `path` set to `value` (the comment is kept).
inline std::string WithField(const std::string& yaml, const std::string& path,
                             const std::string& value) {
  auto lines = Split(yaml, '\n');
  const int i = FindFieldLine(lines, path);
  EXPECT_GE(i, 0) << "no field " << path << " in the default spec";
  if (i < 0) return yaml;
  const std::string key = "  " + path.substr(path.find('.') + 1) + ": ";
  const auto hash = lines[i].find("  #");
  const std::string comment = hash == std::string::npos ? "" : lines[i].substr(hash);
  lines[i] = key + value + comment;
  return Join(lines);
}

// The spec with the line of field `path` renamed to `new_key`.
inline std::string WithKeyRenamed(const std::string& yaml, const std::string& path,
                                  const std::string& new_key) {
  auto lines = Split(yaml, '\n');
  const int i = FindFieldLine(lines, path);
  EXPECT_GE(i, 0) << "no field " << path << " in the default spec";
  if (i < 0) return yaml;
  const std::string old_key = "  " + path.substr(path.find('.') + 1) + ":";
  lines[i] = "  " + new_key + ":" + lines[i].substr(old_key.size());
  return Join(lines);
}

// The spec with the line of field `path` removed.
inline std::string WithoutField(const std::string& yaml, const std::string& path) {
  auto lines = Split(yaml, '\n');
  const int i = FindFieldLine(lines, path);
  EXPECT_GE(i, 0) << "no field " << path << " in the default spec";
  if (i < 0) return yaml;
  lines.erase(lines.begin() + i);
  return Join(lines);
}

inline std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not found";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::string base = std::string("tetrabot-cli-") + std::to_string(getpid()) + "-" +
                             info->test_suite_name() + "-" + info->name();
    for (int i = 0;; ++i) {
      dir_ = fs::temp_directory_path() / (base + "-" + std::to_string(i));
      std::error_code ec;
      if (fs::create_directory(dir_, ec)) break;
      ASSERT_LT(i, 100) << "cannot create a temporary directory under "
                        << fs::temp_directory_path();
    }
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  RunResult Run(const std::vector<std::string>& args, const std::function<void()>& in_child = {}) {
    return RunCli(args, dir_, in_child);
  }

  // Starts `tetrabot args...` in the test directory without waiting, its
  // output discarded (stderr into the file `err`, if given): for tests that
  // interrupt or kill it. Returns the pid (negative if fork failed).
  pid_t Start(const std::vector<std::string>& args, const fs::path& err = {}) {
    std::vector<std::string> argv_s{TETRABOT_CLI};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t pid = fork();
    if (pid == 0) {
      if (chdir(dir_.c_str()) != 0) _exit(126);
      const int null = open("/dev/null", O_WRONLY);
      dup2(null, STDOUT_FILENO);
      dup2(err.empty() ? null : open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644),
           STDERR_FILENO);
      execv(argv[0], argv.data());
      _exit(127);
    }
    return pid;
  }

  void Write(const std::string& name, const std::string& text) {
    std::ofstream out(dir_ / name, std::ios::binary);
    out << text;
    ASSERT_TRUE(out.good()) << name;
  }

  std::set<std::string> Listing() const {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.insert(e.path().filename().string());
    return names;
  }

  // The complete default spec, as `tetrabot robot default` prints it.
  static const std::string& DefaultSpec() {
    static const std::string spec = [] {
      const RunResult r = RunCli({"robot", "default"}, fs::temp_directory_path());
      EXPECT_EQ(r.exit_code, 0) << Describe(r);
      EXPECT_EQ(r.err, "");
      return r.out;
    }();
    return spec;
  }

  // `args` must fail as bad input: exit code 2, nothing on stdout, one line
  // on stderr naming every string in `must_name`, and the directory left as
  // it was (nothing written, nothing left behind).
  void ExpectRefused(const std::vector<std::string>& args,
                     const std::vector<std::string>& must_name) {
    const std::set<std::string> before = Listing();
    const RunResult r = Run(args);
    EXPECT_EQ(r.exit_code, 2) << Describe(r);
    EXPECT_EQ(r.out, "") << Describe(r);
    ExpectOneLine(r.err);
    for (const auto& s : must_name) {
      EXPECT_NE(r.err.find(s), std::string::npos)
          << "stderr should contain '" << s << "'; it is: " << r.err;
    }
    EXPECT_EQ(Listing(), before) << "stray files left in the directory";
  }

  // ExpectRefused of `args` + `--trajectory out.csv` (no out.csv written).
  void ExpectBadInput(std::vector<std::string> args, const std::vector<std::string>& must_name) {
    args.push_back("--trajectory");
    args.push_back("out.csv");
    ExpectRefused(args, must_name);
    EXPECT_FALSE(fs::exists(dir_ / "out.csv")) << "partial output left behind";
  }

  static void ExpectOneLine(const std::string& err) {
    EXPECT_FALSE(err.empty()) << "no message on stderr";
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1)
        << "stderr should be exactly one line; it is:\n"
        << err;
    EXPECT_TRUE(!err.empty() && err.back() == '\n') << "stderr should end with a newline: " << err;
  }

  // Writes the (edited) robot spec `yaml` as `name` and checks that simulate rejects it.
  void BadRobot(const std::string& name, const std::string& yaml,
                const std::vector<std::string>& must_name) {
    ASSERT_NE(yaml, DefaultSpec()) << "the edit changed nothing";
    Write(name, yaml);
    std::vector<std::string> expect = must_name;
    expect.insert(expect.begin(), name);
    ExpectBadInput({"simulate", "--robot", name, "--controller", "demo"}, expect);
  }

  void BadController(const std::string& name, const std::string& json,
                     const std::vector<std::string>& must_name) {
    Write(name, json);
    std::vector<std::string> expect = must_name;
    expect.insert(expect.begin(), name);
    ExpectBadInput({"simulate", "--controller", name}, expect);
  }

  static std::string DemoController() { return SourceFile("scenarios/demo.controller.json"); }

  // The JSON of `simulate --controller demo --json` plus `extra`; expects success.
  std::string SimulateJson(const std::vector<std::string>& extra) {
    std::vector<std::string> args{"simulate", "--controller", "demo", "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = Run(args);
    EXPECT_EQ(r.exit_code, 0) << Describe(r);
    EXPECT_EQ(r.err, "");
    return r.out;
  }

  fs::path dir_;
};

}  // namespace tetrabot_cli_test
