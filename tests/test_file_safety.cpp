// Files: nothing lost. `gustmc analyze` never modifies its input unless asked and replaces it only
// by rename (killed, out of space or failing mid-write, the file holds the old analysis or the new
// one); it refuses inconsistent or non-finite data. `gustmc run` replaces regular files only,
// removes the temporary files of ended runs, accepts the longest valid names, and an interrupt
// before the rename leaves the name untouched and exits 128 + signal.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "ensemble_h5.hpp"
#include "gustmc/interrupt.hpp"
#include "output_target.hpp"

namespace gustmc {
namespace {

using test::CommandResult;
using test::H5File;
using test::TempDir;

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CommandResult gustmc(const TempDir& dir, const std::string& args) {
  return test::run_command(test::gustmc_binary() + " " + args, dir / "log.txt");
}

/// A small stored ensemble (u, w, the default loads model's histories and /analysis).
std::string small_ensemble(const TempDir& dir, const std::string& name, const std::string& extra = "") {
  const std::string path = dir / name;
  const CommandResult r = gustmc(dir, "run --quiet --set run.realizations=40 --set run.length_ft=8000 "
                                      "--set run.components=u,w --set output.fsync=false " + extra +
                                      " -o " + path);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return path;
}

/// Entries of `dir` except the log of the last command.
std::vector<std::string> entries(const TempDir& dir) {
  std::vector<std::string> e;
  for (const std::string& n : dir.entries())
    if (n != "log.txt") e.push_back(n);
  std::sort(e.begin(), e.end());
  return e;
}

// Root attribute rewriting with the HDF5 C API (the damaged or hostile files of the tests).
void set_root_string(const std::string& path, const char* name, const std::string& value) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  H5Adelete(f, name);
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  const hid_t s = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(f, name, t, s, H5P_DEFAULT, H5P_DEFAULT);
  const char* p = value.c_str();
  EXPECT_GE(H5Awrite(a, t, &p), 0);
  H5Aclose(a), H5Sclose(s), H5Tclose(t), H5Fclose(f);
}
template <class T>
void set_root_number(const std::string& path, const char* name, T value, hid_t type) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  H5Adelete(f, name);
  const hid_t s = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(f, name, type, s, H5P_DEFAULT, H5P_DEFAULT);
  EXPECT_GE(H5Awrite(a, type, &value), 0);
  H5Aclose(a), H5Sclose(s), H5Fclose(f);
}
void set_sample(const std::string& path, const char* dataset, hsize_t row, hsize_t col, float v) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t d = H5Dopen2(f, dataset, H5P_DEFAULT);
  const hid_t fs = H5Dget_space(d);
  const hsize_t start[2] = {row, col}, count[2] = {1, 1};
  H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, nullptr, count, nullptr);
  const hid_t ms = H5Screate_simple(2, count, nullptr);
  EXPECT_GE(H5Dwrite(d, H5T_NATIVE_FLOAT, ms, fs, H5P_DEFAULT, &v), 0);
  H5Sclose(ms), H5Sclose(fs), H5Dclose(d), H5Fclose(f);
}

// ---------------------------------------------------------------------------------------------
// gustmc analyze

TEST(FileSafety, AnalyzeNeverModifiesItsInputUnlessAsked) {
  TempDir dir;
  const std::string a = small_ensemble(dir, "a.h5");
  const std::string before = bytes_of(a);
  CommandResult r = gustmc(dir, "analyze " + a);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("does not modify its input unless asked: give -o OUT"), std::string::npos)
      << r.output;
  r = gustmc(dir, "analyze --quiet " + a + " -o " + dir / "b.h5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(bytes_of(a), before);  // not one byte of the input changed
  EXPECT_EQ(H5File(dir / "b.h5").attr_string("/analysis", "source"), "gustmc analyze");
  EXPECT_EQ(H5File(a).attr_string("/analysis", "source"), "in-situ (gustmc run)");
  // The output is the input, an existing file without --force, a device: refused, nothing changed.
  for (const std::string& bad : std::vector<std::string>{"-o " + a, "-o " + dir / "b.h5", "-o ''",
                                                         "-o /dev/null --force",
                                                         "-o " + dir / "c.h5" + " --in-place"}) {
    r = gustmc(dir, "analyze " + a + " " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << "\n" << r.output;
    EXPECT_NE(r.output.find("gustmc: error: "), std::string::npos) << r.output;
  }
  EXPECT_EQ(bytes_of(a), before);
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"a.h5", "b.h5"}));
  r = gustmc(dir, "analyze --quiet " + a + " --force -o " + dir / "b.h5");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  // --in-place: the input replaced by the analysed copy, nothing else left in the directory.
  r = gustmc(dir, "analyze --quiet --in-place " + a);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(H5File(a).attr_string("/analysis", "source"), "gustmc analyze");
  EXPECT_EQ(H5File(a).read_floats("u"), H5File(dir / "b.h5").read_floats("u"));
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"a.h5", "b.h5"}));
}

TEST(FileSafety, AnalyzeRecordsItsOverridesAtTheRoot) {
  TempDir dir;
  const std::string a = small_ensemble(dir, "a.h5");
  const CommandResult r = gustmc(dir, "analyze --quiet " + a + " --set analysis.levels_sigma=[0,1.5] -o " +
                                          dir / "b.h5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  H5File b(dir / "b.h5"), in(a);
  // The root describes the analysis the file holds; the input still describes its own.
  EXPECT_EQ(b.read_doubles("/analysis/u/level").size(), 2u);  // 0 and 1.5 sigma_u, in ft/s
  std::vector<double> levels(2);
  const hid_t at = H5Aopen(b.id(), "analysis.levels_sigma", H5P_DEFAULT);
  ASSERT_GE(at, 0);
  EXPECT_GE(H5Aread(at, H5T_NATIVE_DOUBLE, levels.data()), 0);
  H5Aclose(at);
  EXPECT_EQ(levels, (std::vector<double>{0, 1.5}));
  EXPECT_NE(in.read_doubles("/analysis/u/level").size(), 2u);
}

// A full disk (a file-size limit below the copy's size): one message, the input intact and still
// analysable, no temporary file left.
TEST(FileSafety, AnalyzeOutOfSpaceLeavesTheInputIntact) {
  TempDir dir;
  const std::string a = small_ensemble(dir, "a.h5");
  const std::string before = bytes_of(a);
  ASSERT_GT(before.size(), 1u << 20);
  for (const char* limit : {"64", "1024", "1400"}) {  // KiB: in the datasets, near the end
    const CommandResult r = test::run_command(std::string("ulimit -f ") + limit + " && " +
                                                  test::gustmc_binary() + " analyze -q --in-place " + a,
                                              dir / "log.txt");
    EXPECT_EQ(r.exit_code, 2) << limit << "\n" << r.output;
    EXPECT_NE(r.output.find("File too large"), std::string::npos) << r.output;
    EXPECT_EQ(bytes_of(a), before) << limit;
    EXPECT_EQ(entries(dir), std::vector<std::string>{"a.h5"}) << limit;
  }
  EXPECT_EQ(gustmc(dir, "analyze -q --in-place " + a).exit_code, 0);
}

// SIGKILL at any moment of an in-place analyze: the file is the old one or the analysed copy,
// readable either way; the temporary file a kill leaves is removed by the next write to that name.
TEST(FileSafety, AnalyzeKilledAtAnyTimeLeavesTheOldOrTheNewAnalysis) {
  TempDir dir;
  const std::string a = small_ensemble(dir, "a.h5", "--set run.realizations=400");
  const std::string before = bytes_of(a);
  int killed_before = 0, completed = 0;
  for (int delay_ms : {5, 20, 40, 80, 120, 200, 300, 500}) {
    const CommandResult r = test::run_command(
        "{ (exec " + test::gustmc_binary() + " analyze -q --in-place " + a + ") & pid=$!; sleep " +
            std::to_string(delay_ms / 1000.0) + "; kill -KILL $pid; wait $pid; echo rc=$?; }",
        dir / "log.txt");
    const bool same = bytes_of(a) == before;
    killed_before += same;
    const H5File f(a);  // opens: never a broken file
    const std::string source = f.attr_string("/analysis", "source");
    EXPECT_TRUE(source == (same ? "in-situ (gustmc run)" : "gustmc analyze")) << source;
    EXPECT_EQ(f.shape("u"), (std::vector<hsize_t>{400, 2000}));
    completed += !same;
    (void)r;
  }
  EXPECT_GT(killed_before, 0);
  const bool temporary_left = entries(dir).size() > 1;
  const CommandResult r = gustmc(dir, "analyze -q --in-place " + a);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(entries(dir), std::vector<std::string>{"a.h5"});
  // The temporary files the kills left (processes that ended): each removed and named.
  if (temporary_left) {
    EXPECT_NE(r.output.find("left by an ended run"), std::string::npos) << r.output;
  }
  (void)completed;
}

TEST(FileSafety, AnalyzeRefusesInconsistentOrNonFiniteData) {
  TempDir dir;
  const std::string a = small_ensemble(dir, "a.h5");
  struct Case {
    std::string name;
    std::function<void(const std::string&)> damage;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"dup.h5", [](const std::string& p) { set_root_string(p, "components", "u,u"); }, "names 'u' twice"},
      {"short.h5", [](const std::string& p) { set_root_number<std::int64_t>(p, "realizations", 30, H5T_NATIVE_INT64); },
       "dataset /u is 40 x 2000, but the attributes realizations x samples say 30 x 2000"},
      {"nan.h5", [](const std::string& p) { set_sample(p, "w", 17, 123, std::nanf("")); },
       "/w realization 17 (row), sample 123 is NaN"},
      {"inf.h5", [](const std::string& p) { set_sample(p, "u", 39, 1999, std::numeric_limits<float>::infinity()); },
       "/u realization 39 (row), sample 1999 is infinite"},
      {"v0.h5", [](const std::string& p) { set_root_number<std::int64_t>(p, "format_version", 0, H5T_NATIVE_INT64); },
       "format_version 0 is not a valid version"},
      {"v15.h5", [](const std::string& p) { set_root_number<double>(p, "format_version", 1.5, H5T_NATIVE_DOUBLE); },
       "attribute 'format_version' is not an integer"},
      {"store.h5", [](const std::string& p) { set_root_number<std::int64_t>(p, "output.store", 1, H5T_NATIVE_INT64); },
       "output.store"},
  };
  for (const Case& c : cases) {
    const std::string p = dir / c.name;
    std::filesystem::copy_file(a, p);
    c.damage(p);
    const std::string before = bytes_of(p);
    const CommandResult r = gustmc(dir, "analyze -q --in-place " + p);
    EXPECT_EQ(r.exit_code, 2) << c.name << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.name << "\n" << r.output;
    EXPECT_EQ(r.output.find("std::"), std::string::npos) << r.output;
    EXPECT_EQ(bytes_of(p), before) << c.name;
    std::filesystem::remove(p);
  }
  // The undamaged file passes the same checks (each case above fails for its damage only).
  EXPECT_EQ(gustmc(dir, "analyze -q " + a + " -o " + dir / "ok.h5").exit_code, 0);
  // A missing file is named as missing, not as "not an HDF5 file".
  const CommandResult r = gustmc(dir, "analyze -q " + dir / "none.h5" + " -o " + dir / "x.h5");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("none.h5: no such file"), std::string::npos) << r.output;
}

// ---------------------------------------------------------------------------------------------
// gustmc run

const std::string kPattern =
    "run --quiet --set generator.method=test-pattern --set run.components=u --set "
    "run.realizations=40 --set run.length_ft=400 --set output.fsync=false --set loads.model=none ";

TEST(FileSafety, RunReplacesRegularFilesOnly) {
  TempDir dir;
  {
    std::ofstream(dir / "target.h5") << "precious";
  }
  std::filesystem::create_symlink(dir / "target.h5", dir / "link.h5");
  ASSERT_EQ(::mkfifo((dir / "fifo.h5").c_str(), 0644), 0);
  struct Bad {
    std::string out;
    const char* message;
  };
  const Bad cases[] = {{"/dev/null", "is not a regular file (a character device)"},
                       {"/dev/full", "is not a regular file (a character device)"},
                       {dir / "link.h5", "is not a regular file (a symbolic link)"},
                       {dir / "fifo.h5", "is not a regular file (a FIFO)"},
                       {"''", "output.path: is empty"},
                       {dir.path().string(), "is a directory"}};
  for (const Bad& b : cases) {
    const CommandResult r = gustmc(dir, kPattern + "--force -o " + b.out);
    EXPECT_EQ(r.exit_code, 2) << b.out << "\n" << r.output;
    EXPECT_NE(r.output.find(b.message), std::string::npos) << b.out << "\n" << r.output;
  }
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  ASSERT_EQ(::lstat((dir / "link.h5").c_str(), &st), 0);
  EXPECT_TRUE(S_ISLNK(st.st_mode));
  EXPECT_EQ(bytes_of(dir / "target.h5"), "precious");
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"fifo.h5", "link.h5", "target.h5"}));
  // The regular file itself is replaced with --force.
  EXPECT_EQ(gustmc(dir, kPattern + "--force -o " + dir / "target.h5").exit_code, 0);
  EXPECT_EQ(H5File(dir / "target.h5").attr_string("/", "format"), "gustmc-ensemble");
}

// A temporary file named for a process that no longer runs, or for the writing process itself (a
// PID repeated in a new container: `exec` keeps the shell's PID), is removed and named; one of a
// live process is kept.
TEST(FileSafety, StaleTemporaryFilesAreRemoved) {
  TempDir dir;
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  const std::string stale_dead = dir / (".x.h5.tmp-" + std::to_string(dead));
  const std::string live = dir / (".x.h5.tmp-" + std::to_string(::getpid()));
  std::ofstream(stale_dead) << "left by a SIGKILL";
  std::ofstream(live) << "being written";
  const CommandResult r = test::run_command(
      "sh -c 'echo stale > " + dir.path().string() + "/.x.h5.tmp-$$; exec " + test::gustmc_binary() +
          " " + kPattern + "--force -o " + (dir / "x.h5") + "'",
      dir / "log.txt");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("removed '" + stale_dead + "', left by an ended run"), std::string::npos)
      << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 2) << r.output;  // two notes
  EXPECT_EQ(entries(dir), (std::vector<std::string>{".x.h5.tmp-" + std::to_string(::getpid()), "x.h5"}));
  EXPECT_EQ(bytes_of(live), "being written");
}

TEST(FileSafety, LongestValidFileNameIsAccepted) {
  TempDir dir;
  const std::string name = std::string(247, 'n') + ".h5";  // 250 characters
  const CommandResult r = gustmc(dir, kPattern + "-o " + dir / name);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(entries(dir), std::vector<std::string>{name});
  EXPECT_EQ(H5File(dir / name).shape("u"), (std::vector<hsize_t>{40, 100}));
}

/// Starts `argv` (fork / exec, stdout and stderr to `log`), sends `sig` after `delay_s`, waits;
/// returns the exit status (128 + signal when the signal ended it) and the seconds waited after
/// the signal.
std::pair<int, double> interrupt_after(const std::vector<std::string>& args, double delay_s, int sig,
                                       const std::string& log) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1), ::dup2(fd, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
  ::kill(pid, sig);
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0;
  ::waitpid(pid, &status, 0);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), s};
}

// Limits checked before anything is created: a file larger than the free space, buffers larger
// than the memory; each refusal names the key, both sizes and the limit, at once.
TEST(FileSafety, RunRefusesWhatDoesNotFitBeforeStarting) {
  TempDir dir;
  struct Case {
    std::string args;
    std::vector<const char*> words;
  };
  const Case cases[] = {
      {"--set run.realizations=1000000000000",
       {"run.realizations: 1000000000000 realizations need a file of about", "TB (estimate)",
        "free on the file system of"}},
      {"--set run.length_ft=4e9 --set run.realizations=2",
       {"run.length_ft: the run's buffers need about", "of memory (estimate", "available"}},
  };
  for (const Case& c : cases) {
    const auto t0 = std::chrono::steady_clock::now();
    const CommandResult r = gustmc(dir, "run " + c.args + " -o " + dir / "x.h5");
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.exit_code, 2) << r.output;
    for (const char* w : c.words) EXPECT_NE(r.output.find(w), std::string::npos) << w << "\n" << r.output;
    EXPECT_LT(s, 10.0) << c.args;
    EXPECT_TRUE(entries(dir).empty()) << c.args;
  }
}

/// The "(X MB," of the run's header line.
double header_megabytes(const std::string& out) {
  const auto arrow = out.find(" -> ");
  const auto open = out.find(" (", arrow);
  return arrow == std::string::npos || open == std::string::npos ? -1 : std::atof(out.c_str() + open + 2);
}

// The header's file size within 3 % of the file written, with and without the loads histories
// and /analysis, statistics only; and the work (samples, term-samples) shown up front.
TEST(FileSafety, HeaderEstimatesTheFileWritten) {
  TempDir dir;
  const std::string common = "run --set run.realizations=100 --set run.length_ft=40000 --set output.fsync=false ";
  for (const std::string extra : {"", "--set loads.store_histories=false", "--set analysis.enabled=false",
                                  "--set output.store=statistics --set output.keep_histories=8",
                                  "--set run.components=w --set run.realizations=37"}) {
    const CommandResult r = gustmc(dir, common + extra + " --force -o " + dir / "e.h5");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const double estimate = header_megabytes(r.output) * 1e6;
    const double actual = double(std::filesystem::file_size(dir / "e.h5"));
    EXPECT_NEAR(estimate, actual, std::max(0.03 * actual, 150e3)) << extra << "\n" << r.output;
    EXPECT_NE(r.output.find("work: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("term-samples"), std::string::npos) << r.output;
  }
  // 10^6 terms per component: told before the plan of 10^6 terms is built (the run is then
  // interrupted: nothing written).
  const std::vector<std::string> cmd = {test::gustmc_binary(), "run", "--set", "generator.fraction=1e-6",
                                        "--set", "run.realizations=1", "-o", dir / "never.h5"};
  const auto [rc, waited] = interrupt_after(cmd, 1.0, SIGINT, dir / "log.txt");
  const std::string log = bytes_of(dir / "log.txt");
  EXPECT_EQ(rc, 130) << log;
  EXPECT_NE(log.find("planning 1e+06 terms per component: 1.5e+11 term-samples, a long run"),
            std::string::npos)
      << log;
  EXPECT_FALSE(std::filesystem::exists(dir / "never.h5"));
}

// SIGINT or SIGTERM at any moment before the rename (process start, set-up, generation): exit
// 128 + signal within a moment, the existing file under the name untouched, no temporary file.
TEST(FileSafety, InterruptBeforeTheRenameLeavesTheNameUntouched) {
  TempDir dir;
  { std::ofstream(dir / "keep.h5") << "old"; }
  // sos-exact-libm (std::sin per term-sample) runs for minutes at this size.
  const std::vector<std::string> cmd = {test::gustmc_binary(), "run", "--quiet", "--force",
                                        "--set", "generator.method=sos-exact-libm",
                                        "--set", "run.components=u", "--set", "loads.model=none",
                                        "--set", "run.realizations=4000", "-o", dir / "keep.h5"};
  for (int sig : {SIGINT, SIGTERM})
    for (double delay : {0.0, 0.02, 0.2, 0.5, 1.0}) {
      const auto [rc, waited] = interrupt_after(cmd, delay, sig, dir / "log.txt");
      const std::string log = bytes_of(dir / "log.txt");
      std::filesystem::remove(dir / "log.txt");
      EXPECT_EQ(rc, 128 + sig) << sig << " after " << delay << " s\n" << log;
      // (A signal while the dynamic loader maps the libraries, before main installs the
      // handlers, ends the process by its default action: the same status, nothing written.)
      if (delay >= 0.2) {
        EXPECT_NE(log.find("interrupted"), std::string::npos) << delay << " s\n" << log;
      }
      EXPECT_LT(waited, 2.0) << sig << " after " << delay << " s";
      EXPECT_EQ(bytes_of(dir / "keep.h5"), "old");
      EXPECT_EQ(entries(dir), std::vector<std::string>{"keep.h5"}) << sig << " " << delay;
    }
}

// The commit point, deterministically: in a child with the handlers installed, a signal raised
// while the temporary file is written, or just before commit() (its fsync comes first), exits 130
// with the temporary file removed and the old file in place; raised after commit() (the rename
// done) it only sets the flag, and the child ends normally with the new file.
TEST(FileSafety, TheRenameIsTheCommitPoint) {
  TempDir dir;
  enum class When { writing, before_commit, after_commit };
  for (When when : {When::writing, When::before_commit, When::after_commit}) {
    { std::ofstream(dir / "out.h5") << "old"; }
    const pid_t pid = ::fork();
    if (pid == 0) {
      install_interrupt_handlers();
      io_detail::TemporaryOutput out(dir / "out.h5", true, "output.path");
      { std::ofstream(out.temporary_path()) << "new"; }
      if (when == When::writing) ::raise(SIGINT);
      if (when == When::before_commit) ::raise(SIGTERM);
      out.commit(true);
      if (when == When::after_commit) ::raise(SIGINT);
      ::_exit(interrupt_requested().load() ? 7 : 0);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    const int rc = WEXITSTATUS(status);
    switch (when) {
      case When::writing: EXPECT_EQ(rc, 130); break;
      case When::before_commit: EXPECT_EQ(rc, 143); break;
      case When::after_commit: EXPECT_EQ(rc, 7); break;  // finished, the flag set
    }
    EXPECT_EQ(bytes_of(dir / "out.h5"), when == When::after_commit ? "new" : "old");
    EXPECT_EQ(entries(dir), std::vector<std::string>{"out.h5"});
  }
}

}  // namespace
}  // namespace gustmc
