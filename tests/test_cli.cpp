// The command line as an engineer uses it: exit codes, messages, outputs.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {
std::string src(const std::string& rel) { return std::string(ICARUS_SOURCE_DIR) + "/" + rel; }
struct CmdResult {
  int status;
  std::string out;
};
CmdResult run(const std::string& args) {
  const std::string cmd = std::string(ICARUS_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
fs::path temp(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("icarus-cli-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(d);
  return d;
}
}  // namespace

TEST(Cli, HelpHasAnExampleForEverySubcommand) {
  for (const char* sub : {"check", "params", "sim"}) {
    const CmdResult r = run(std::string(sub) + " --help");
    EXPECT_EQ(r.status, 0) << sub;
    EXPECT_NE(r.out.find("Example"), std::string::npos) << sub << r.out;
  }
}

TEST(Cli, CheckReportsErrorsWithExitTwo) {
  const fs::path d = temp("check");
  fs::create_directories(d);
  std::string sys = slurp(src("configs/systems/seu3a.yaml"));
  sys.replace(sys.find("mu_f: 0.10"), 10, "mu_f: lots");
  std::ofstream(d / "sys.yaml") << sys;
  const CmdResult r = run((d / "sys.yaml").string());
  EXPECT_EQ(r.status, 2);  // no subcommand given: usage error
  const CmdResult c = run("check " + (d / "sys.yaml").string());
  EXPECT_EQ(c.status, 2);
  EXPECT_NE(c.out.find("sys.yaml:"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("slider_blocks.mu_f"), std::string::npos) << c.out;
  EXPECT_EQ(run("check " + src("configs/cases/zero-zero.yaml")).status, 0);
  fs::remove_all(d);
}

TEST(Cli, SimWritesAllOutputsDeterministically) {
  const fs::path a = temp("sim-a"), b = temp("sim-b");
  const std::string c = src("configs/cases/zero-zero.yaml");
  const CmdResult ra = run("sim " + c + " -o " + a.string());
  ASSERT_EQ(ra.status, 0) << ra.out;
  EXPECT_NE(ra.out.find("catapult_separation"), std::string::npos);
  ASSERT_EQ(run("sim -q " + c + " -o " + b.string()).status, 0);
  for (const char* f : {"trajectory.csv", "events.csv", "summary.json"}) {
    ASSERT_TRUE(fs::exists(a / f)) << f;
    EXPECT_EQ(slurp(a / f), slurp(b / f)) << f;
  }
  const std::string header = slurp(a / "trajectory.csv").substr(0, 40);
  EXPECT_EQ(header.rfind("t[s],seat.x[ft]", 0), 0u) << header;
  EXPECT_EQ(slurp(a / "events.csv").rfind("event,t[s]\ncatapult_ignition,", 0), 0u);
  // no temporary files left behind
  for (const auto& e : fs::directory_iterator(a)) EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Cli, SetOverridesAndRejectsBadValues) {
  const std::string c = src("configs/cases/zero-zero.yaml");
  const CmdResult p = run("params " + c + " --set k_x=123456");
  EXPECT_EQ(p.status, 0);
  EXPECT_NE(p.out.find("123456"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("F_ADART"), std::string::npos);
  const CmdResult bad = run("sim " + c + " --set k_q=1 -o " + temp("bad").string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.out.find("unknown parameter 'k_q'"), std::string::npos) << bad.out;
  const CmdResult neg = run("sim " + c + " --set k_x=-5 -o " + temp("bad").string());
  EXPECT_EQ(neg.status, 2);
  EXPECT_FALSE(fs::exists(temp("bad") / "trajectory.csv"));
}
