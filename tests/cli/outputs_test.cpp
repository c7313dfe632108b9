// Output safety of every command that writes files (docs/exit-codes.md, "Outputs"): a target
// that is not a regular file is refused and left as it was; `--out -` is standard output; an
// output directory is locked against a second run; SIGINT/SIGTERM stop a run cleanly with
// failure.json; kill -9 leaves a partial time series whose complete rows are valid; compare
// writes its rows as they finish and resumes from them. Nodes, FIFOs and links are made in the
// test's own temporary directory.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "support/cli_runner.hpp"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;
using railflex::testing::run_cli;

namespace {

const std::string kSrc = RAILFLEX_SOURCE_DIR;
const std::string kExample = kSrc + "/cases/examples/rigid-irr1-300-model4.toml";
const std::string kSleeper = kSrc + "/cases/paper/sleeper-300-model1.toml";

fs::path fresh_dir(const std::string& name) {
  const auto d = fs::temp_directory_path() / "railflex_outputs_test" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The special targets of one test directory: a FIFO, a symbolic link to a file, a character
// device (the kernel's null device, made here: root only, else skipped) and a directory.
struct Targets {
  fs::path fifo, link, link_target, device, dir;
  bool have_device = false;
};

Targets make_targets(const fs::path& d) {
  Targets t;
  t.fifo = d / "fifo";
  REQUIRE(mkfifo(t.fifo.c_str(), 0644) == 0);
  t.link_target = d / "target.txt";
  std::ofstream(t.link_target) << "keep\n";
  t.link = d / "link";
  fs::create_symlink(t.link_target, t.link);
  t.device = d / "null";
  t.have_device = mknod(t.device.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0;
  t.dir = d / "dir";
  fs::create_directories(t.dir);
  return t;
}

// Every special target is refused with exit 2 and left as it was.
void check_refused(const std::string& command, const std::string& option, const fs::path& d) {
  fs::create_directories(d);
  const Targets t = make_targets(d);
  std::vector<std::pair<fs::path, const char*>> cases = {
      {t.fifo, "is a FIFO"}, {t.link, "is a symbolic link"}, {t.dir, "is a directory"}};
  if (t.have_device) cases.push_back({t.device, "is a character device"});
  for (const auto& [target, what] : cases) {
    INFO(command << " " << option << " " << target);
    const auto r = run_cli(command + " " + option + " " + target.string());
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Contains(what) && Contains("refusing to replace"));
  }
  CHECK(fs::is_fifo(fs::symlink_status(t.fifo)));
  CHECK(fs::is_symlink(fs::symlink_status(t.link)));
  CHECK(slurp(t.link_target) == "keep\n");
  if (t.have_device) CHECK(fs::is_character_file(fs::symlink_status(t.device)));
  CHECK(fs::is_empty(t.dir));
  // No temporary file is left beside the targets.
  for (const auto& e : fs::directory_iterator(d))
    CHECK(e.path().filename().string().find(".tmp") == std::string::npos);
}

// Starts `railflex <args>` as a child with stdout and stderr to files; returns its pid.
pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<char*> argv;
    std::string exe = RAILFLEX_CLI;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Waits (at most 60 s) until `file` holds at least `bytes`.
bool wait_for_bytes(const fs::path& file, std::uintmax_t bytes) {
  for (int i = 0; i < 600; ++i) {
    std::error_code ec;
    if (fs::exists(file, ec) && fs::file_size(file, ec) >= bytes) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

// Every line but (when `torn_tail_allowed`) the last has the header's number of fields.
void check_rows(const fs::path& csv, bool torn_tail_allowed) {
  std::istringstream in(slurp(csv));
  std::string header, line, last;
  REQUIRE(std::getline(in, header));
  const auto fields = std::count(header.begin(), header.end(), ',');
  long rows = 0, bad = 0;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const bool ok = std::count(lines[i].begin(), lines[i].end(), ',') == fields;
    if (!ok && !(torn_tail_allowed && i + 1 == lines.size())) ++bad;
    ++rows;
  }
  CHECK(rows > 10);
  CHECK(bad == 0);
}

}  // namespace

TEST_CASE("outputs: a FIFO, a link, a device or a directory is never replaced by a file",
          "[cli][outputs]") {
  const auto d = fresh_dir("special");
  check_refused("patch --load 70000", "--out", d / "patch");
  check_refused("contact --y-from 0 --y-to 0.001", "--out", d / "contact");
  check_refused("creep --a 0.006 --b 0.004 --load 70000 --xi 0.001", "--out", d / "creep");
  check_refused("creep --a 0.006 --b 0.004 --load 70000", "--coefficients-out", d / "coef");
  check_refused("receptance --track " + kSrc + "/cases/tracks/zhai-ballasted-0.6.toml --f-to 20",
                "--out", d / "receptance");
  check_refused("modes --wheelset " + kSrc + "/cases/wheelsets/crh380a.toml", "--out", d / "modes");
  check_refused(
      "modes --wheelset " + kSrc + "/cases/wheelsets/crh380a.toml --out " + (d / "m.json").string(),
      "--shapes", d / "shapes");
}

TEST_CASE("outputs: railflex run refuses a non-directory --out and special files inside it",
          "[cli][outputs]") {
  const auto d = fresh_dir("run_special");
  std::ofstream(d / "file") << "x";
  auto r = run_cli("run " + kExample + " --quiet --t-end 0.002 --set run.transient=0 --out " +
                   (d / "file").string());
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("is a regular file, not a directory"));
  // A link where the run would write its time series.
  fs::create_directories(d / "out");
  std::ofstream(d / "victim") << "keep\n";
  fs::create_symlink(d / "victim", d / "out" / "timeseries.csv");
  r = run_cli("run " + kExample + " --quiet --t-end 0.002 --set run.transient=0 --out " +
              (d / "out").string());
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("is a symbolic link"));
  CHECK(slurp(d / "victim") == "keep\n");
}

TEST_CASE("outputs: --out - writes the single output file to standard output", "[cli][outputs]") {
  auto r = run_cli("patch --load 70000 --out -");
  REQUIRE(r.code == 0);
  CHECK(r.out.rfind("side,y_wheel,", 0) == 0);  // the CSV alone on stdout
  CHECK_THAT(r.err, Contains("railflex patch: wheel"));
  r = run_cli("creep --a 0.006 --b 0.004 --load 70000 --sweep xi 0:0.001:0.003 --out -");
  REQUIRE(r.code == 0);
  CHECK(r.out.rfind("xi,eta,phi,fx,fy,mz\n", 0) == 0);
  CHECK(std::count(r.out.begin(), r.out.end(), '\n') == 5);
  r = run_cli("creep --a 0.006 --b 0.004 --load 70000 --out - --coefficients-out -");
  CHECK(r.code == 2);
}

TEST_CASE("outputs: a second run on a locked output directory fails at once",
          "[cli][outputs][lock]") {
  const auto d = fresh_dir("lock");
  const fs::path out = d / "out";
  const pid_t first = spawn({"run", kSleeper, "--quiet", "--out", out.string()}, d / "first.log");
  REQUIRE(wait_for_bytes(out / "incomplete" / "timeseries.csv.partial", 20000));
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run_cli("run " + kExample + " --quiet --out " + out.string());
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Contains("is in use by another railflex run") && Contains("pid"));
  CHECK(waited < 10.0);  // at once: the second run does not wait for the first
  kill(first, SIGTERM);
  CHECK(wait_exit(first) == 143);
  // The directory holds the first run's files only.
  const auto f = nlohmann::json::parse(slurp(out / "failure.json"));
  CHECK_THAT(f["inputs"][0]["path"].get<std::string>(), Contains("sleeper-300-model1.toml"));
  CHECK_THAT(slurp(out / "case.resolved.toml"), Contains("sleeper-300-model1.toml"));
  CHECK_FALSE(fs::exists(out / "summary.json"));
}

TEST_CASE("outputs: SIGINT and SIGTERM stop a run with failure.json and every complete sample",
          "[cli][outputs][signal]") {
  for (const auto& [sig, code, name] : {std::tuple{SIGINT, 130, "INT"}, {SIGTERM, 143, "TERM"}}) {
    const auto d = fresh_dir(std::string("signal_") + name);
    const fs::path out = d / "out";
    const pid_t pid = spawn({"run", kSleeper, "--quiet", "--out", out.string()}, d / "log");
    // About 40 rows flushed (a row is ~1.5 kB): the run is well into its integration.
    REQUIRE(wait_for_bytes(out / "incomplete" / "timeseries.csv.partial", 60000));
    kill(pid, sig);
    CHECK(wait_exit(pid) == code);
    REQUIRE(fs::exists(out / "failure.json"));
    const auto f = nlohmann::json::parse(slurp(out / "failure.json"));
    CHECK(f["status"] == "interrupted");
    CHECK(f["signal"] == name);
    CHECK(f["failure"]["t_s"].get<double>() > 0.0);
    CHECK(f["samples"].get<long>() > 10);
    CHECK(f["solver"]["statistics"]["steps"].get<long>() > 0);
    CHECK(f["channels_so_far"].contains("w1l_normal_force"));
    check_rows(out / "timeseries.csv.partial", false);  // stopped between rows
    CHECK_FALSE(fs::exists(out / "incomplete"));
    CHECK_THAT(slurp(d / "log"), Contains("interrupted by"));
  }
}

TEST_CASE("outputs: kill -9 leaves a partial time series whose complete rows are valid",
          "[cli][outputs][signal]") {
  const auto d = fresh_dir("kill9");
  const fs::path out = d / "out";
  const pid_t pid = spawn({"run", kSleeper, "--quiet", "--out", out.string()}, d / "log");
  const fs::path partial = out / "incomplete" / "timeseries.csv.partial";
  REQUIRE(wait_for_bytes(partial, 100000));
  kill(pid, SIGKILL);
  wait_exit(pid);
  check_rows(partial, true);
  // The next run in the directory takes it over (the lock died with the process).
  const auto r = run_cli("run " + kExample + " --quiet --t-end 0.002 --set run.transient=0 --out " +
                         out.string());
  CHECK(r.code == 0);
  CHECK(fs::exists(out / "summary.json"));
  CHECK_FALSE(fs::exists(out / "incomplete"));
}

TEST_CASE("outputs: compare writes its rows as they finish and resumes from them",
          "[cli][outputs][compare]") {
  const auto d = fresh_dir("compare");
  const std::string args =
      "compare --problem oscillator --solvers ida,rk4 --tolerances 1e-4,1e-6 "
      "--steps 1e-2,5e-3 --outputs 50 --out " +
      (d / "c").string();
  auto r = run_cli(args);
  REQUIRE(r.code == 0);
  const std::string full = slurp(d / "c" / "compare.csv");
  CHECK(std::count(full.begin(), full.end(), '\n') == 5);
  // A torn last row (as kill -9 leaves it) and one missing row: both recomputed, the rest kept.
  const auto cut = full.rfind('\n', full.size() - 2);
  std::ofstream(d / "c" / "compare.csv", std::ios::trunc) << full.substr(0, cut + 8);
  r = run_cli(args);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Contains("resuming: 3 settings"));
  CHECK(std::count(r.out.begin(), r.out.end(), '\n') > 4);
  const std::string again = slurp(d / "c" / "compare.csv");
  CHECK(std::count(again.begin(), again.end(), '\n') == 5);
  // --no-resume recomputes every setting.
  r = run_cli(args + " --no-resume");
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, !Contains("resumed"));
}

TEST_CASE("outputs: the same case run twice gives byte-identical outputs", "[cli][outputs]") {
  // Reproducibility through the CLI (the resolved case's rerun: run_test.cpp, "the resolved case
  // alone reruns bit-identically"): the same case and build give the same time series byte for
  // byte, and the same summary apart from the wall-clock figures.
  const auto d = fresh_dir("twice");
  const std::string args = "run " + kExample + " --quiet --t-end 0.01 --set run.transient=0";
  REQUIRE(run_cli(args + " --out " + (d / "a").string()).code == 0);
  REQUIRE(run_cli(args + " --out " + (d / "b").string()).code == 0);
  CHECK(slurp(d / "a" / "timeseries.csv") == slurp(d / "b" / "timeseries.csv"));
  CHECK(slurp(d / "a" / "case.resolved.toml") == slurp(d / "b" / "case.resolved.toml"));
  auto strip = [](nlohmann::json j) {
    j.erase("wall_time_s");
    for (const char* k : {"wall_s", "cpu_s", "residual_s", "jacobian_s", "setup_s", "solve_s"})
      j["solver"]["statistics"].erase(k);
    return j;
  };
  const auto a = nlohmann::json::parse(slurp(d / "a" / "summary.json"));
  const auto b = nlohmann::json::parse(slurp(d / "b" / "summary.json"));
  CHECK(strip(a) == strip(b));
  CHECK(a["status"] == "ok");
}
