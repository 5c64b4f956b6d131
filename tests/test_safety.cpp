// Never lose a user's data (issue 8): the output policy of fit/files.hpp as the
// command line applies it, fault injection at every publish step, two runs into one
// folder, and paths taken from input.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "fit/files.hpp"
#include "tests/test_util.hpp"

// Each test file in its own namespace: the unity build compiles several as one unit.
namespace safety_tests {

namespace fs = std::filesystem;

namespace {
using icarus::test::src;

struct CmdResult {
  int status = -1;  // exit status, or -1 when killed
  int signal = 0;   // the signal that ended it
  std::string out;  // stdout + stderr
};

// In a forked child: icarus with args (no shell), extra environment, in cwd, its
// stdout and stderr into out_fd.
[[noreturn]] void exec_icarus(const std::vector<std::string>& args, const std::map<std::string, std::string>& env,
                              const fs::path& cwd, int pipefd[2]) {
  ::dup2(pipefd[1], 1);
  ::dup2(pipefd[1], 2);
  ::close(pipefd[0]);
  ::close(pipefd[1]);
  if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) ::_exit(127);
  for (const auto& [k, v] : env) ::setenv(k.c_str(), v.c_str(), 1);
  std::vector<char*> argv;
  std::string bin = ICARUS_BINARY;
  argv.push_back(bin.data());
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(bin.c_str(), argv.data());
  ::_exit(127);
}

// Reads a child's output to its end, waits for it, and says how it ended.
CmdResult finish_child(pid_t pid, int out_fd) {
  CmdResult r;
  std::array<char, 4096> buf;
  ssize_t n;
  while ((n = ::read(out_fd, buf.data(), buf.size())) > 0) r.out.append(buf.data(), static_cast<std::size_t>(n));
  ::close(out_fd);
  int st = 0;
  ::waitpid(pid, &st, 0);
  if (WIFEXITED(st)) r.status = WEXITSTATUS(st);
  if (WIFSIGNALED(st)) r.signal = WTERMSIG(st);
  return r;
}

// Runs icarus with args (no shell), extra environment, in cwd, and waits for it.
CmdResult run_env(const std::vector<std::string>& args, const std::map<std::string, std::string>& env = {},
                  const fs::path& cwd = {}) {
  int pipefd[2];
  if (::pipe(pipefd) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0) exec_icarus(args, env, cwd, pipefd);
  ::close(pipefd[1]);
  return finish_child(pid, pipefd[0]);
}

// A run stopped (SIGSTOP, the test hook of fit/files.hpp) at a step of its publish,
// holding its output folder; resume() lets it go on and ends it.
struct StoppedRun {
  pid_t pid = -1;
  int out_fd = -1;
  CmdResult resume() const {
    ::kill(pid, SIGCONT);
    return finish_child(pid, out_fd);
  }
};
StoppedRun start_stopped_at(const std::string& step, const std::vector<std::string>& args) {
  int pipefd[2];
  if (::pipe(pipefd) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0)
    exec_icarus(args, {{"ICARUS_FAULT_AT", step}, {"ICARUS_FAULT_SIGNAL", std::to_string(SIGSTOP)}}, {}, pipefd);
  ::close(pipefd[1]);
  int st = 0;
  if (::waitpid(pid, &st, WUNTRACED) != pid || !WIFSTOPPED(st)) {
    ::close(pipefd[0]);
    return {};
  }
  return {pid, pipefd[0]};
}

using icarus::test::slurp;

// The scratch folders of this test process, removed when it exits (only by the process
// that made them: a forked child that exits must not take them from its parent).
struct ScratchFolders {
  pid_t owner = ::getpid();
  std::vector<fs::path> made;
  ~ScratchFolders() {
    if (::getpid() != owner) return;
    std::error_code ec;
    for (const fs::path& d : made) fs::remove_all(d, ec);
  }
};
ScratchFolders scratch_folders;

fs::path temp(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("icarus-safety-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  scratch_folders.made.push_back(d);
  return d;
}

// Every file below dir (relative path -> bytes), hidden ones included.
std::map<std::string, std::string> tree(const fs::path& dir) {
  std::map<std::string, std::string> t;
  if (!fs::exists(dir)) return t;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) t[fs::relative(e.path(), dir).generic_string()] = slurp(e.path());
  return t;
}

// Names in dir's parent that a run into dir leaves behind (temporary folders, locks).
std::vector<std::string> litter(const fs::path& dir) {
  std::vector<std::string> l;
  const std::string prefix = "." + dir.filename().string() + ".";
  for (const auto& e : fs::directory_iterator(dir.parent_path()))
    if (e.path().filename().string().rfind(prefix, 0) == 0) l.push_back(e.path().filename().string());
  return l;
}

const std::string zz = src("configs/cases/zero-zero.yaml");
}  // namespace

TEST(OutputPolicy, AFileInThePlaceOfTheOutputFolderIsNeverReplaced) {
  const fs::path d = temp("file");
  std::ofstream(d / "f.txt") << "my thesis\n";
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"sim", zz, "-o", (d / "f.txt").string()},
           {"synth", zz, "--like", src("testdata/specs/stand.yaml"), "-o", (d / "f.txt").string()},
           {"fit", src("configs/fits/sled-300kt-catapult.yaml"), "--progress", "-o", (d / "f.txt").string()}}) {
    const CmdResult r = run_env(args);
    EXPECT_EQ(r.status, 2) << args[0] << ": " << r.out;
    EXPECT_NE(r.out.find("f.txt: exists and is not a folder"), std::string::npos) << r.out;
    // refused before any work: no iteration line of the fit was printed
    EXPECT_EQ(r.out.find("cost"), std::string::npos) << r.out;
    EXPECT_EQ(slurp(d / "f.txt"), "my thesis\n");
    EXPECT_TRUE(litter(d / "f.txt").empty());
  }
}

TEST(OutputPolicy, AFolderOfSomeoneElsesIsNeverEmptied) {
  const fs::path d = temp("foreign");
  fs::create_directories(d / "results" / "sub");
  std::ofstream(d / "results" / "thesis.tex") << "chapter 1\n";
  std::ofstream(d / "results" / "sub" / "data.csv") << "1,2\n";
  const auto before = tree(d / "results");
  const CmdResult r = run_env({"sim", zz, "-o", (d / "results").string()});
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("no .icarus-output.json marker"), std::string::npos) << r.out;
  EXPECT_EQ(tree(d / "results"), before);
  EXPECT_TRUE(litter(d / "results").empty());
}

TEST(OutputPolicy, AnEarlierOutputIsReplacedWholeButNotWhenAUserAddedAFile) {
  const fs::path d = temp("replace");
  const fs::path out = d / "run";
  ASSERT_EQ(run_env({"sim", zz, "-o", out.string(), "-q", "--set", "T_C_scale=1.05"}).status, 0);
  const auto first = tree(out);
  ASSERT_EQ(first.count(".icarus-output.json"), 1u);
  ASSERT_EQ(run_env({"sim", zz, "-o", out.string() + "/", "-q"}).status, 0);  // a trailing slash names the same folder
  const auto second = tree(out);
  EXPECT_NE(second.at("summary.json"), first.at("summary.json"));
  EXPECT_TRUE(litter(out).empty());
  // a file the user put into the output folder: the whole folder is refused
  std::ofstream(out / "notes.txt") << "keep me\n";
  const CmdResult r = run_env({"sim", zz, "-o", out.string(), "-q"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("notes.txt"), std::string::npos) << r.out;
  EXPECT_EQ(slurp(out / "notes.txt"), "keep me\n");
  // another command's output (a synthetic record) is not a sim's to replace
  const fs::path rec = d / "rec";
  ASSERT_EQ(run_env({"synth", zz, "--like", src("testdata/specs/stand.yaml"), "-o", rec.string(), "-q"}).status, 0);
  const CmdResult s = run_env({"sim", zz, "-o", rec.string(), "-q"});
  EXPECT_EQ(s.status, 2);
  EXPECT_NE(s.out.find("is the output of 'icarus synth'"), std::string::npos) << s.out;
}

TEST(OutputPolicy, TheCurrentFolderAndItsParentsAreRefused) {
  const fs::path d = temp("cwd");
  fs::create_directories(d / "work");
  std::ofstream(d / "work" / "keep.txt") << "x";
  for (const std::string& o : std::vector<std::string>{".", "./", "..", (d / "work").string()}) {
    const CmdResult r = run_env({"sim", zz, "-o", o}, {}, d / "work");
    EXPECT_EQ(r.status, 2) << o << r.out;
    EXPECT_NE(r.out.find("current folder"), std::string::npos) << o << r.out;
  }
  EXPECT_EQ(slurp(d / "work" / "keep.txt"), "x");
  EXPECT_EQ(run_env({"sim", zz, "-o", "/"}).status, 2);
}

TEST(OutputPolicy, TemporaryFoldersOfKilledRunsAreSweptByTheNextRun) {
  const fs::path d = temp("sweep");
  fs::create_directories(d / ".run.icarus-tmp-999999" / "x");
  std::ofstream(d / ".run.icarus-tmp-999999" / "x" / "trajectory.csv") << "half";
  ASSERT_EQ(run_env({"sim", zz, "-o", (d / "run").string(), "-q"}).status, 0);
  EXPECT_TRUE(litter(d / "run").empty());
}

// A run killed between moving the old output aside and moving the new one in (the
// fallback of a filesystem without RENAME_EXCHANGE, made by hand here: this one has it)
// left DIR absent and the old output in `.DIR.icarus-tmp-old-PID`: the next run puts it
// back before its own work, so even when that run is killed too the user has the old
// output; a run that completes replaces it. An aside left beside a DIR that is there
// (killed after the new one went in) is only litter, and is swept.
TEST(OutputPolicy, AnOldOutputMovedAsideByAKilledRunIsPutBack) {
  const fs::path d = temp("aside");
  const fs::path out = d / "run", aside = d / ".run.icarus-tmp-old-999999";
  ASSERT_EQ(run_env({"sim", zz, "-o", out.string(), "-q", "--set", "T_C_scale=1.05"}).status, 0);
  const auto old_tree = tree(out);
  fs::rename(out, aside);
  fs::create_directories(d / ".run.icarus-tmp-999999");  // the new output that never went in
  std::ofstream(d / ".run.icarus-tmp-999999" / "summary.json") << "{}";
  const CmdResult k = run_env({"sim", zz, "-o", out.string(), "-q"}, {{"ICARUS_FAULT_AT", "tmp-created"}});
  EXPECT_EQ(k.signal, SIGKILL) << k.out;
  EXPECT_EQ(tree(out), old_tree);
  EXPECT_FALSE(fs::exists(aside));
  ASSERT_EQ(run_env({"sim", zz, "-o", out.string(), "-q"}).status, 0);
  const auto new_tree = tree(out);
  EXPECT_NE(new_tree, old_tree);
  EXPECT_TRUE(litter(out).empty());
  // the aside of a run killed after its new output went in: swept, DIR untouched by it
  fs::create_directories(aside);
  std::ofstream(aside / "summary.json") << "{}";
  ASSERT_EQ(run_env({"sim", zz, "-o", out.string(), "-q"}).status, 0);
  EXPECT_EQ(tree(out), new_tree);
  EXPECT_TRUE(litter(out).empty());
}

// Kill a run at each step of its publish (the test hook of fit/files.hpp) over an
// earlier complete output: the folder is always the old output or the new one, whole.
TEST(FaultInjection, AKilledSimLeavesTheOldOutputOrTheNewOneWhole) {
  const fs::path d = temp("kill-sim");
  const fs::path ref_new = d / "ref-new", target = d / "target";
  ASSERT_EQ(run_env({"sim", zz, "-o", ref_new.string(), "-q"}).status, 0);
  const auto new_tree = tree(ref_new);
#ifdef ICARUS_SANITIZED
  // under the sanitizers one step of each kind (every step runs in the optimized build)
  const std::vector<std::string> steps = {"file-1", "after-swap"};
#else
  const std::vector<std::string> steps = {"tmp-created", "file-0", "file-1", "file-2", "marker", "before-swap",
                                          "after-swap",  "done"};
#endif
  for (const std::string& step : steps) {
    fs::remove_all(target);
    ASSERT_EQ(run_env({"sim", zz, "-o", target.string(), "-q", "--set", "T_C_scale=1.05"}).status, 0);
    const auto old_tree = tree(target);
    ASSERT_NE(old_tree, new_tree);
    const CmdResult k = run_env({"sim", zz, "-o", target.string(), "-q"}, {{"ICARUS_FAULT_AT", step}});
    EXPECT_EQ(k.signal, SIGKILL) << step << k.out;
    const auto after = tree(target);
    const bool before_swap = step == "tmp-created" || step.rfind("file-", 0) == 0 || step == "marker" || step == "before-swap";
    EXPECT_EQ(after, before_swap ? old_tree : new_tree) << "killed at " << step;
    // the next run sweeps what the killed one left and publishes normally
    ASSERT_EQ(run_env({"sim", zz, "-o", target.string(), "-q"}).status, 0) << step;
    EXPECT_EQ(tree(target), new_tree) << step;
    EXPECT_TRUE(litter(target).empty()) << step;
  }
}

TEST(FaultInjection, SigtermRemovesTheTemporaryFolderAndTheLock) {
  const fs::path d = temp("term-sim");
  const fs::path target = d / "target";
  ASSERT_EQ(run_env({"sim", zz, "-o", target.string(), "-q", "--set", "T_C_scale=1.05"}).status, 0);
  const auto old_tree = tree(target);
  // before the swap the old output stays; from it, the new one is in place and the old
  // one, at the temporary name, is removed before the signal is let through (issue 33:
  // a SIGTERM after the swap left it behind)
  for (const std::string step : {"tmp-created", "file-1", "marker", "before-swap", "after-swap", "done"}) {
    const bool after = step == "after-swap" || step == "done";
    if (after) {  // the old output again, so that the swap has one to put aside
      ASSERT_EQ(run_env({"sim", zz, "-o", target.string(), "-q", "--set", "T_C_scale=1.05"}).status, 0);
    }
    const CmdResult k = run_env({"sim", zz, "-o", target.string(), "-q"},
                                {{"ICARUS_FAULT_AT", step}, {"ICARUS_FAULT_SIGNAL", std::to_string(SIGTERM)}});
    EXPECT_EQ(k.signal, SIGTERM) << step << k.out;
    // (compared whole, not printed: the trees hold whole trajectories)
    if (after) {
      EXPECT_TRUE(tree(target) != old_tree) << step << ": the new output is in place";
    } else {
      EXPECT_TRUE(tree(target) == old_tree) << step << ": the old output is kept";
    }
    EXPECT_TRUE(litter(target).empty()) << step << ": " << (litter(target).empty() ? "" : litter(target)[0]);
  }
  const auto last_tree = tree(target);
  // into a folder whose parents the run made: they go too, and only they
  const fs::path nested = d / "new1" / "new2" / "run";
  const CmdResult k = run_env({"sim", zz, "-o", nested.string(), "-q"},
                              {{"ICARUS_FAULT_AT", "file-1"}, {"ICARUS_FAULT_SIGNAL", std::to_string(SIGTERM)}});
  EXPECT_EQ(k.signal, SIGTERM) << k.out;
  EXPECT_FALSE(fs::exists(d / "new1"));
  EXPECT_TRUE(tree(target) == last_tree);
}

TEST(FaultInjection, AKilledFitLeavesTheOldFitOrTheNewOneWhole) {
  const fs::path d = temp("kill-fit");
  // two quick fits told apart by their names; all but fit.json and the report that shows
  // it (wall time) is deterministic
  auto spec = [&](const std::string& name) {
    const fs::path p = d / (name + ".yaml");
    std::ofstream(p) << "schema: icarus-fit/1\nname: " << name << "\ntests:\n  - record: "
                     << src("testdata/records/sled-300kt") << R"(
parameters:
  - {id: T_C_scale, lower: 0.6, upper: 1.4, scale: 0.01}
channels:
  default: {window_s: [0.0, 0.3]}
  events: {window_s: [0.0, 0.3]}
optimizer: {max_iterations: 2}
)";
    return p.string();
  };
  const std::string old_spec = spec("old"), new_spec = spec("new");
  const fs::path ref_new = d / "ref-new", target = d / "target";
  ASSERT_EQ(run_env({"fit", new_spec, "-q", "-o", ref_new.string()}).status, 0);
  auto files_but_json = [](std::map<std::string, std::string> t) {
    t.erase("fit.json");
    t.erase("report.html");
    t.erase("report.md");
    return t;
  };
  auto fit_name = [](const fs::path& dir) {
    const std::string s = slurp(dir / "fit.json");
    return s.empty() ? std::string() : nlohmann::json::parse(s).value("spec", "");
  };
  const auto new_files = files_but_json(tree(ref_new));
#ifdef ICARUS_SANITIZED
  const std::vector<std::string> steps = {"after-swap"};
#else
  const std::vector<std::string> steps = {"tmp-created", "file-0", "file-2", "marker", "before-swap", "after-swap"};
#endif
  for (const std::string& step : steps) {
    fs::remove_all(target);
    ASSERT_EQ(run_env({"fit", old_spec, "-q", "-o", target.string()}).status, 0);
    const auto old_files = files_but_json(tree(target));
    const CmdResult k = run_env({"fit", new_spec, "-q", "-o", target.string()}, {{"ICARUS_FAULT_AT", step}});
    EXPECT_EQ(k.signal, SIGKILL) << step << k.out;
    const bool before_swap = step != "after-swap";
    EXPECT_EQ(fit_name(target), before_swap ? "old" : "new") << step;
    EXPECT_EQ(files_but_json(tree(target)), before_swap ? old_files : new_files) << step;
  }
}

TEST(Concurrency, TwoRunsIntoOneFolderOneWinsWholeTheOtherFailsCleanly) {
  const fs::path d = temp("two");
  const fs::path target = d / "target", ref = d / "ref";
  ASSERT_EQ(run_env({"sim", zz, "-o", ref.string(), "-q"}).status, 0);
  // run A stops (SIGSTOP) holding the folder, with its files written but not swapped in
  const StoppedRun a = start_stopped_at("marker", {"sim", zz, "-o", target.string(), "-q"});
  ASSERT_GT(a.pid, 0);
  // run B meanwhile: refused at once, nothing of its own written
  const CmdResult b = run_env({"sim", zz, "-o", target.string(), "-q", "--set", "T_C_scale=1.05"});
  EXPECT_EQ(b.status, 2) << b.out;
  EXPECT_NE(b.out.find("another icarus run (pid " + std::to_string(a.pid) + ") is writing this folder"),
            std::string::npos)
      << b.out;
  EXPECT_FALSE(fs::exists(target));
  const CmdResult ra = a.resume();
  EXPECT_EQ(ra.status, 0) << ra.out;
  EXPECT_EQ(tree(target), tree(ref));  // A's output, whole
  EXPECT_TRUE(litter(target).empty());
}

TEST(DerivedPaths, ARecordIdIsAPlainNameNeverAPath) {
  const fs::path d = temp("ids");
  std::string yaml = slurp(src("testdata/records/sled-300kt/record.yaml"));
  const std::string csv = slurp(src("testdata/records/sled-300kt/telemetry.csv"));
  const auto at = yaml.find("id: sled-300kt-synth");
  ASSERT_NE(at, std::string::npos);
  // the case path is relative to the record: point it at the source tree
  const auto cp = yaml.find("case: ");
  const auto ce = yaml.find('\n', cp);
  yaml.replace(cp, ce - cp, "case: " + src("configs/cases/sled-300kt.yaml"));
  for (const std::string bad : {"''", "../..", "/tmp/evil", ".hidden", "a/b", "\"x y\""}) {
    std::string y = yaml;
    y.replace(y.find("id: sled-300kt-synth"), std::string("id: sled-300kt-synth").size(), "id: " + bad);
    const fs::path rec = d / "rec";
    fs::create_directories(rec);
    std::ofstream(rec / "record.yaml") << y;
    std::ofstream(rec / "telemetry.csv") << csv;
    const CmdResult r = run_env({"check", rec.string()});
    EXPECT_EQ(r.status, 2) << bad << r.out;
    EXPECT_NE(r.out.find("record.yaml:"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(": id: "), std::string::npos) << bad << r.out;
  }
  std::string why;
  EXPECT_TRUE(icarus::fit::is_plain_name("sled-300kt-synth"));
  EXPECT_FALSE(icarus::fit::is_plain_name("..", &why));
  EXPECT_FALSE(icarus::fit::is_plain_name("a/b", &why));
  EXPECT_FALSE(icarus::fit::is_plain_name(std::string(101, 'a'), &why));
  const CmdResult s = run_env({"synth", zz, "--like", src("testdata/specs/stand.yaml"), "--id", "../x", "-o",
                               (d / "out").string()});
  EXPECT_EQ(s.status, 2) << s.out;
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(OutputPolicy, PublishIsAtomicInProcessAndRejectsBadNames) {
  const fs::path d = temp("lib");
  using icarus::fit::OutputTarget;
  {
    OutputTarget t = OutputTarget::claim((d / "x").string(), "test");
    EXPECT_THROW(t.publish({{"../escape", "1"}}), icarus::fit::OutputError);
    EXPECT_THROW(t.publish({{"a", "1"}, {"a", "2"}}), icarus::fit::OutputError);
    t.publish({{"a.txt", "1"}, {"sub/b.txt", "2"}});
  }
  EXPECT_EQ(slurp(d / "x" / "sub" / "b.txt"), "2");
  // a second claim while the first is held fails, in the same process too
  OutputTarget held = OutputTarget::claim((d / "y").string(), "test");
  EXPECT_THROW(OutputTarget::claim((d / "y").string(), "test"), icarus::fit::OutputError);
}

// Outputs written before the marker existed are recognised by their own files (the
// program name in summary.json, fit.json's schema, record.yaml's synth provenance),
// and replaced only when they hold nothing else.
TEST(OutputPolicy, AnOutputFromBeforeTheMarkerIsRecognisedByItsOwnFiles) {
  const fs::path d = temp("legacy");
  const fs::path out = d / "run";
  ASSERT_EQ(run_env({"sim", zz, "-o", out.string(), "-q"}).status, 0);
  fs::remove(out / ".icarus-output.json");
  EXPECT_EQ(run_env({"sim", zz, "-o", out.string(), "-q"}).status, 0);
  fs::remove(out / ".icarus-output.json");
  std::ofstream(out / "mine.txt") << "x";
  EXPECT_EQ(run_env({"sim", zz, "-o", out.string(), "-q"}).status, 2);
  // a summary.json of someone else's program is no proof
  fs::remove(out / "mine.txt");
  std::ofstream(out / "summary.json") << "{\"name\": \"other\"}";
  EXPECT_EQ(run_env({"sim", zz, "-o", out.string(), "-q"}).status, 2);
  EXPECT_EQ(slurp(out / "summary.json"), "{\"name\": \"other\"}");
}

// A file a user drops into an earlier fit's folder while a new fit runs: the new fit
// may not replace the folder at the end, says so, and prints its estimates rather than
// throwing the finished fit away.
TEST(OutputPolicy, AFitThatCannotPublishPrintsItsEstimates) {
  const fs::path d = temp("late");
  const fs::path spec = d / "s.yaml", target = d / "target";
  std::ofstream(spec) << "schema: icarus-fit/1\nname: late\ntests:\n  - record: " << src("testdata/records/sled-300kt")
                      << "\nparameters:\n  - {id: T_C_scale, lower: 0.6, upper: 1.4, scale: 0.01}\nchannels:\n"
                         "  default: {window_s: [0.0, 0.3]}\n  events: {window_s: [0.0, 0.3]}\noptimizer: "
                         "{max_iterations: 2}\n";
  ASSERT_EQ(run_env({"fit", spec.string(), "-q", "-o", target.string()}).status, 0);
  // the second fit stops (SIGSTOP) with its files written, before its last check
  const StoppedRun a = start_stopped_at("marker", {"fit", spec.string(), "-q", "-o", target.string()});
  ASSERT_GT(a.pid, 0);
  std::ofstream(target / "notes.txt") << "my notes\n";
  const CmdResult r = a.resume();
  const std::string& out = r.out;
  EXPECT_EQ(r.status, 2) << out;
  EXPECT_NE(out.find("notes.txt"), std::string::npos) << out;
  EXPECT_NE(out.find("the fit's estimates follow"), std::string::npos) << out;
  EXPECT_NE(out.find("  T_C_scale = "), std::string::npos) << out;
  EXPECT_EQ(slurp(target / "notes.txt"), "my notes\n");
  EXPECT_TRUE(litter(target).empty());
}
}  // namespace safety_tests
