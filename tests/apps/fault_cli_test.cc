// End-to-end tests of the faults a run survives (issue 19): a file size limit
// (a full disk), a read-only run directory, the run directory deleted while
// it runs, SIGKILL at random moments (evolve and experiment), and a
// checkpoint altered after it was written. Each fault ends with one line on
// stderr and a non-zero exit, leaves no half-written or temporary file and
// the last checkpoint intact, and the run resumes, once the fault is gone, to
// the files of a run that never met it.
#include <grp.h>
#include <sys/resource.h>

#include <map>
#include <random>

#include "cli_fixture.h"

namespace {

using namespace tetrabot_cli_test;  // NOLINT(google-build-using-namespace)

constexpr int kExitWriteFailed = 4;  // apps/tetrabot/commands.h
constexpr int kExitBadInput = 2;

// A text without its lines that name a wall time (result.json's elapsed_s).
std::string WithoutElapsed(const std::string& text) {
  std::string out;
  for (const std::string& line : Split(text, '\n')) {
    if (line.find("\"elapsed_s\"") == std::string::npos) out += line + "\n";
  }
  return out;
}

// Every file under `dir` by path relative to it, each as far as it is meant
// to be the same in every run of one config: wall times (timing.csv,
// timing.json, elapsed_s) and the record of sessions (provenance.json) are
// left out; a checkpoint counts without its wall times and checksum. A
// temporary file left behind shows as one more entry.
std::map<std::string, std::string> DeterministicFiles(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().filename().string();
    const std::string rel = fs::relative(e.path(), dir).string();
    if (name == "timing.csv" || name == "timing.json" || name == "provenance.json") {
      out[rel] = "";
    } else if (name == "checkpoint.json") {
      auto j = nlohmann::json::parse(ReadFile(e.path()));
      for (const char* k : {"elapsed_s", "timing", "checksum"}) j.erase(k);
      out[rel] = j.dump(1);
    } else {
      out[rel] = WithoutElapsed(ReadFile(e.path()));
    }
  }
  return out;
}

// Every file under `dir`, byte for byte.
std::map<std::string, std::string> Snapshot(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    out[fs::relative(e.path(), dir).string()] = e.is_regular_file() ? ReadFile(e.path()) : "/";
  }
  return out;
}

void ExpectNoTemporaryFiles(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  }
}

// Generations recorded in a run's history.csv (0 before the first).
int Generations(const fs::path& run) {
  return std::max(0, CountLines(ReadFile(run / "history.csv")) - 1);
}

// In the child: the user the read-only test runs as. As root, chmod stops
// no write, so the child becomes nobody (65534), who owns the run directory;
// as anyone else it stays who it is.
void AsOwnerOfTheRun() {
  if (geteuid() != 0) return;
  if (setgroups(0, nullptr) != 0 || setresgid(65534, 65534, 65534) != 0 ||
      setresuid(65534, 65534, 65534) != 0) {
    _exit(125);
  }
}

// Moments to kill a run at: once generation `generation` is recorded (-1:
// from the start of the process), `delay_us` later.
struct Moment {
  int generation;
  int delay_us;
};

// `n` moments from `seed`, in the order of their generations.
std::vector<Moment> DrawMoments(unsigned seed, int n, int first_generation, int last_generation,
                                int max_delay_us) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> generation(first_generation, last_generation);
  std::uniform_int_distribution<int> delay(0, max_delay_us);
  std::vector<Moment> out;
  for (int i = 0; i < n; ++i) {
    const int g = generation(rng);
    out.push_back({g, delay(rng)});
  }
  std::stable_sort(out.begin(), out.end(),
            [](const Moment& a, const Moment& b) { return a.generation < b.generation; });
  return out;
}

class FaultCliTest : public CliTest {
 protected:
  // A run of `generations` of the small config in `out`, to its end.
  void Whole(const std::string& out, int generations) {
    Write(out + ".yaml", SmallEvolveConfig(generations));
    const RunResult r =
        Run({"evolve", "--config", out + ".yaml", "--out", out, "--quiet", "--threads", "2"});
    ASSERT_EQ(r.exit_code, 0) << Describe(r);
  }

  // The fault's one line: exit code `code`, nothing on stdout, one line on
  // stderr naming each of `must_name`.
  static void ExpectFault(const RunResult& r, int code, const std::vector<std::string>& must_name) {
    EXPECT_EQ(r.exit_code, code) << Describe(r);
    EXPECT_EQ(r.out, "") << Describe(r);
    ExpectOneLine(r.err);
    for (const std::string& s : must_name) {
      EXPECT_NE(r.err.find(s), std::string::npos) << "'" << s << "' not in: " << r.err;
    }
  }

  // `evolve --resume run` refused as an altered checkpoint, the run untouched.
  void ExpectAlteredRefused(const std::string& checkpoint, const std::string& what) {
    SCOPED_TRACE(what);
    Write("run/checkpoint.json", checkpoint);
    const auto before = Snapshot(dir_ / "run");
    const RunResult r = Run({"evolve", "--resume", "run", "--quiet"});
    ExpectFault(r, kExitBadInput,
                {"run/checkpoint.json", "field 'checksum'", "altered or corrupted"});
    EXPECT_EQ(Snapshot(dir_ / "run"), before) << "a refused resume changed the run";
  }

  // Kills the run in `run` with SIGKILL at each of `moments`, the first
  // session started by `start` and the others by `resume`; then resumes it
  // to its end. Expects every kill to find the process still running.
  void KillAndResume(const std::vector<std::string>& start, const std::vector<std::string>& resume,
                     const std::vector<Moment>& moments, const std::function<int()>& progress) {
    for (size_t i = 0; i < moments.size(); ++i) {
      SCOPED_TRACE("kill " + std::to_string(i + 1) + " at generation " +
                   std::to_string(moments[i].generation) + " + " +
                   std::to_string(moments[i].delay_us) + " us");
      const pid_t pid = Start(i == 0 ? start : resume);
      ASSERT_GE(pid, 0);
      const auto t0 = std::chrono::steady_clock::now();
      while (progress() < moments[i].generation) {
        ASSERT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(60));
        usleep(200);
      }
      usleep(static_cast<useconds_t>(moments[i].delay_us));
      kill(pid, SIGKILL);
      int status = 0;
      waitpid(pid, &status, 0);
      ASSERT_TRUE(WIFSIGNALED(status)) << "the session ended before its kill";
    }
    const RunResult r = Run(resume);
    ASSERT_EQ(r.exit_code, 0) << Describe(r);
  }
};

// ---------------------------------------------------------------- write faults

// A file size limit (as a full disk: every write past it fails) stops the
// run at the first write that crosses it: exit 4 and one line, not SIGXFSZ;
// the checkpoint before it intact; the resume without the limit ends as a
// run that never met it.
TEST_F(FaultCliTest, AFileSizeLimitStopsTheRunInOneLineAndTheResumeIsIdentical) {
  Whole("one", 1);
  Whole("whole", 8);
  const auto first = fs::file_size(dir_ / "one/checkpoint.json");
  const auto last = fs::file_size(dir_ / "whole/checkpoint.json");
  ASSERT_LT(first + 1000, last) << "the checkpoint should grow with the generations";
  const rlim_t limit = (first + last) / 2;
  const RunResult r = Run(
      {"evolve", "--config", "whole.yaml", "--out", "run", "--quiet", "--threads", "2"}, [limit] {
        const rlimit l{limit, limit};
        setrlimit(RLIMIT_FSIZE, &l);
      });
  ExpectFault(r, kExitWriteFailed, {"run/checkpoint.json: cannot write: File too large"});
  ExpectNoTemporaryFiles(dir_ / "run");
  EXPECT_FALSE(fs::exists(dir_ / "run/result.json"));
  // the last checkpoint written is whole (and below the limit)
  EXPECT_LE(fs::file_size(dir_ / "run/checkpoint.json"), limit);
  const auto checkpoint = nlohmann::json::parse(ReadFile(dir_ / "run/checkpoint.json"));
  const auto rows = checkpoint.at("history").size();
  EXPECT_GT(rows, 1u);
  EXPECT_LT(rows, 9u);

  const RunResult resumed = Run({"evolve", "--resume", "run", "--quiet", "--threads", "2"});
  ASSERT_EQ(resumed.exit_code, 0) << Describe(resumed);
  EXPECT_EQ(DeterministicFiles(dir_ / "run"), DeterministicFiles(dir_ / "whole"));
}

// A run directory made read-only: the resume stops at its first write with
// exit 4 and one line, and changes nothing; a new run under a read-only
// directory is not begun. Writable again, the run resumes to the files of a
// run that never stopped. (As root the child runs as nobody, who owns the
// run, since chmod does not stop root.)
TEST_F(FaultCliTest, AReadOnlyRunDirectoryIsReportedInOneLineAndTheResumeIsIdentical) {
  Whole("whole", 4);
  Write("run.yaml", SmallEvolveConfig(4));
  RunResult r = Run({"evolve", "--config", "run.yaml", "--out", "run", "--quiet",
                     "--max-generations", "2", "--threads", "2"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  fs::create_directory(dir_ / "locked");
  if (geteuid() == 0) {
    for (const fs::path& p : {dir_ / "run", dir_ / "locked"}) {
      ASSERT_EQ(chown(p.c_str(), 65534, 65534), 0) << p;
      for (const auto& e : fs::recursive_directory_iterator(p)) {
        ASSERT_EQ(chown(e.path().c_str(), 65534, 65534), 0) << e.path();
      }
    }
  }
  const auto before = Snapshot(dir_ / "run");
  fs::permissions(dir_ / "run", fs::perms::owner_write | fs::perms::group_write,
                  fs::perm_options::remove);
  fs::permissions(dir_ / "locked", fs::perms::owner_write | fs::perms::group_write,
                  fs::perm_options::remove);
  r = Run({"evolve", "--resume", "run", "--max-generations", "4", "--quiet", "--threads", "2"},
          AsOwnerOfTheRun);
  ExpectFault(r, kExitWriteFailed, {"run/", ": cannot write: Permission denied"});
  EXPECT_EQ(Snapshot(dir_ / "run"), before) << "the failed resume changed the run";
  r = Run({"evolve", "--config", "run.yaml", "--out", "locked/run", "--quiet"}, AsOwnerOfTheRun);
  ExpectFault(r, kExitWriteFailed, {"locked/run: --out: cannot create: Permission denied"});
  EXPECT_FALSE(fs::exists(dir_ / "locked/run"));

  fs::permissions(dir_ / "run", fs::perms::owner_write, fs::perm_options::add);
  r = Run({"evolve", "--resume", "run", "--max-generations", "4", "--quiet", "--threads", "2"},
          AsOwnerOfTheRun);
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  EXPECT_EQ(DeterministicFiles(dir_ / "run"), DeterministicFiles(dir_ / "whole"));
  fs::permissions(dir_ / "locked", fs::perms::owner_write, fs::perm_options::add);
}

// The run directory deleted while the run writes it: the run stops at its
// next write with exit 4 and one line, and does not make the directory again
// (a run of only its later generations would pass for the whole).
TEST_F(FaultCliTest, ARunDirectoryDeletedMidRunStopsTheRunAndIsNotRecreated) {
  Write("long.yaml", SmallEvolveConfig(200));
  const pid_t pid =
      Start({"evolve", "--config", "long.yaml", "--out", "run", "--quiet", "--threads", "2"},
            dir_ / "err.txt");
  ASSERT_GE(pid, 0);
  const auto t0 = std::chrono::steady_clock::now();
  while (Generations(dir_ / "run") < 2) {
    ASSERT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(60));
    usleep(1000);
  }
  // a temporary file made meanwhile can fail one removal: until it is gone
  for (int i = 0; i < 100 && fs::exists(dir_ / "run"); ++i) {
    std::error_code ec;
    fs::remove_all(dir_ / "run", ec);
  }
  ASSERT_FALSE(fs::exists(dir_ / "run"));
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), kExitWriteFailed);
  const std::string err = ReadFile(dir_ / "err.txt");
  ExpectOneLine(err);
  EXPECT_NE(err.find("run/"), std::string::npos) << err;
  EXPECT_NE(err.find(": cannot write: "), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir_ / "run")) << "the deleted run directory was made again";
}

// ---------------------------------------------------------------- kill -9

// An evolve run killed with SIGKILL at 5 moments drawn from a fixed seed
// (once a generation is recorded, then up to 20 ms later: in a generation's
// evaluations or its writes, or at a resume's start), resumed after each:
// its files are those of the run that never stopped.
TEST_F(FaultCliTest, EvolveKilledAtFiveRandomMomentsResumesToTheIdenticalFiles) {
  Whole("whole", 12);
  const auto moments = DrawMoments(19, 5, 0, 8, 20000);
  KillAndResume({"evolve", "--config", "whole.yaml", "--out", "run", "--quiet", "--threads", "2"},
                {"evolve", "--resume", "run", "--quiet", "--threads", "2"}, moments,
                [this] { return Generations(dir_ / "run") - 1; });
  EXPECT_EQ(DeterministicFiles(dir_ / "run"), DeterministicFiles(dir_ / "whole"));
}

// The shipped optimisers experiment at its tiny scale, killed at 5 moments
// drawn from a fixed seed (once a number of its runs have finished, then up
// to 30 ms later) and resumed after each: every deterministic file of the
// experiment (its result, each run's files) is that of the one never killed.
TEST_F(FaultCliTest, AnExperimentKilledAtFiveRandomMomentsResumesToTheIdenticalFiles) {
  const std::string file = (fs::path(TETRABOT_SOURCE_DIR) / "experiments/optimisers.yaml").string();
  const RunResult whole =
      Run({"experiment", file, "--out", "whole", "--scale", "tiny", "--quiet", "--threads", "1"});
  ASSERT_EQ(whole.exit_code, 0) << Describe(whole);
  const fs::path runs = dir_ / "killed/optimisers/runs";
  const auto finished = [runs] {
    int n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(runs, ec)) {
      if (fs::exists(e.path() / "result.json")) ++n;
    }
    return n - 1;  // the "generation": -1 before the first run finishes
  };
  // 6 runs (3 GA, 3 hill climbers): the last kill with 2 still to run
  const auto moments = DrawMoments(19, 5, -1, 3, 30000);
  const std::vector<std::string> args{"experiment", file,      "--out",     "killed", "--scale",
                                      "tiny",       "--quiet", "--threads", "1"};
  std::vector<std::string> resume = args;
  resume.push_back("--resume");
  KillAndResume(args, resume, moments, finished);
  EXPECT_EQ(DeterministicFiles(dir_ / "killed"), DeterministicFiles(dir_ / "whole"));
  const auto timing = nlohmann::json::parse(ReadFile(dir_ / "killed/optimisers/timing.json"));
  EXPECT_GE(timing.at("sessions").size(), 2u) << timing.dump(2);
}

// ---------------------------------------------------------------- altered checkpoints

// A checkpoint that still parses but was altered (a fitness, a population cut
// short, the RNG state, its checksum gone) is refused on resume by its
// checksum, in one line with exit 2, and the run is left as it was. The
// checksum is of the content: the same checkpoint laid out otherwise resumes;
// so does one of version 2, which had no checksum.
TEST_F(FaultCliTest, AnAlteredCheckpointIsRefusedByItsChecksumAndTheRunUntouched) {
  Whole("whole", 4);
  Write("run.yaml", SmallEvolveConfig(4));
  const RunResult r = Run({"evolve", "--config", "run.yaml", "--out", "run", "--quiet",
                           "--max-generations", "2", "--threads", "2"});
  ASSERT_EQ(r.exit_code, 0) << Describe(r);
  const std::string text = ReadFile(dir_ / "run/checkpoint.json");
  const auto good = nlohmann::json::parse(text);
  ASSERT_TRUE(good.contains("checksum")) << text;
  EXPECT_EQ(good.at("version"), 3);

  auto fitness = good;
  auto& pop = fitness.at("algorithm_state").at("population");
  pop[0]["fitness"] = pop[0]["fitness"].get<double>() + 0.01;
  ExpectAlteredRefused(fitness.dump(), "a changed fitness");
  auto cut = good;
  cut.at("algorithm_state").at("population").erase(7);
  ExpectAlteredRefused(cut.dump(), "a population cut short");
  auto rng = good;
  std::string state = rng.at("algorithm_state").at("rng").get<std::string>();
  state[state.size() / 2] = state[state.size() / 2] == '1' ? '2' : '1';
  rng.at("algorithm_state")["rng"] = state;
  ExpectAlteredRefused(rng.dump(), "a changed RNG state");
  auto unsealed = good;
  unsealed.erase("checksum");
  ExpectAlteredRefused(unsealed.dump(), "no checksum");

  // the content sealed, not its layout; and version 2 is read without one
  for (const bool v2 : {false, true}) {
    SCOPED_TRACE(v2 ? "version 2" : "pretty-printed");
    fs::remove_all(dir_ / "copy");
    fs::copy(dir_ / "run", dir_ / "copy");
    auto j = good;
    if (v2) {
      j.erase("checksum");
      j["version"] = 2;
    }
    Write("copy/checkpoint.json", j.dump(2));
    const RunResult resumed =
        Run({"evolve", "--resume", "copy", "--max-generations", "4", "--quiet", "--threads", "2"});
    ASSERT_EQ(resumed.exit_code, 0) << Describe(resumed);
    EXPECT_EQ(DeterministicFiles(dir_ / "copy"), DeterministicFiles(dir_ / "whole"));
  }
}

}  // namespace
