// `railflex sweep` end to end on a tiny rigid-rail case (Model I, 0.02 s): the points, their
// directories and the merged table; the same bytes with --jobs 1 and 2, after a kill -9 and
// --resume, and under mpirun; a failing point is recorded while the others finish.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "support/cli_runner.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
namespace fs = std::filesystem;
using railflex::testing::read_csv;
using railflex::testing::run_cli;

namespace {

const std::string kCase =
    std::string(RAILFLEX_SOURCE_DIR) + "/cases/examples/rigid-irr1-300-model4.toml";

// Model I on rigid rails, 0.02 s (151 samples analysed after 5 ms): ~0.1 s a point. Speeds
// 250 and 300 km/h unless `speeds` (m/s) and `labels` are given.
std::string tiny_sweep(const std::string& extra_axis = "",
                       const std::string& speeds = "69.44444444444444, 83.33333333333333",
                       const std::string& labels = R"("250", "300")") {
  return R"([sweep]
name = "tiny"
case = ")" +
         kCase + R"("

[set]
wheelset.model = 1
run.t_end = 0.02
run.transient = 0.005

[[axis]]
name = "speed"
key = "run.speed"
values = [)" +
         speeds + R"(]
labels = [)" +
         labels + R"(]

[[axis]]
name = "rails"
[[axis.variant]]
name = "left"
set.irregularity.irr1.rails = "left"
[[axis.variant]]
name = "both"
set.irregularity.irr1.rails = "both"
)" + extra_axis +
         R"(
[analysis]
channels = ["w1l_vertical_force", "w1l_lateral_force"]
[analysis.spectrum]
fmax = 2000.0
)";
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / "sweep_cli" / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / "sweep_cli" / name;
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The merged, reproducible outputs of a sweep: sweep.csv and every spectra/*.csv.
std::map<std::string, std::string> merged(const fs::path& out) {
  std::map<std::string, std::string> m{{"sweep.csv", slurp(out / "sweep.csv")}};
  for (const auto& e : fs::directory_iterator(out / "spectra"))
    m["spectra/" + e.path().filename().string()] = slurp(e.path());
  return m;
}

const char* kDirs[] = {"speed=250_rails=left", "speed=250_rails=both", "speed=300_rails=left",
                       "speed=300_rails=both"};

}  // namespace

TEST_CASE("railflex sweep: the points of a 2x2 sweep with their directories and merged table",
          "[cli][sweep]") {
  const fs::path file = write_file("tiny.toml", tiny_sweep());
  const fs::path out = scratch("out_2x2");
  auto r = run_cli("sweep " + file.string() + " --out " + out.string() + " --dry-run");
  REQUIRE(r.code == 0);
  for (const char* d : kDirs) CHECK_THAT(r.out, Contains(std::string("points/") + d));
  CHECK_FALSE(fs::exists(out));  // a dry run writes nothing

  r = run_cli("sweep " + file.string() + " --out " + out.string() + " --jobs 1");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto rows = read_csv(out / "sweep.csv");
  REQUIRE(rows.size() == 1 + 4 * 2);
  CHECK(rows[0] == std::vector<std::string>{"point", "dir", "speed", "rails", "status", "channel",
                                            "samples", "max", "min", "mean", "rms", "half_range",
                                            "dynamic_rms"});
  for (std::size_t i = 0; i < 4; ++i) {
    const fs::path dir = out / "points" / kDirs[i];
    REQUIRE(fs::exists(dir / "case.resolved.toml"));
    const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));
    for (std::size_t c = 0; c < 2; ++c) {
      const auto& row = rows[1 + 2 * i + c];
      CHECK(row[0] == std::to_string(i));
      CHECK(row[1] == kDirs[i]);
      CHECK(row[3] == (i % 2 == 0 ? "left" : "both"));
      CHECK(row[4] == "ok");
      // The run's own statistics over the same window (full precision; the sweep reads the
      // 12-digit time histories: 1e-11 relative).
      const auto& s = summary["channels"][row[5]];
      CHECK(row[6] == std::to_string(s["samples"].get<long>()));
      const double max = std::stod(row[7]), min = std::stod(row[8]);
      CHECK_THAT(max, WithinRel(s["max"].get<double>(), 1e-11));
      CHECK_THAT(min, WithinRel(s["min"].get<double>(), 1e-11));
      CHECK_THAT(std::stod(row[9]), WithinRel(s["mean"].get<double>(), 1e-11));
      CHECK_THAT(std::stod(row[10]), WithinRel(s["rms"].get<double>(), 1e-11));
      CHECK_THAT(std::stod(row[11]), WithinRel(0.5 * (max - min), 1e-12));
      // dynamic RMS^2 = rms^2 - mean^2 (cancellation: 1e-6 relative for forces ~ their mean).
      const double rms = std::stod(row[10]), mean = std::stod(row[9]);
      CHECK_THAT(std::stod(row[12]), WithinRel(std::sqrt(rms * rms - mean * mean), 1e-6));
    }
  }
  CHECK(rows[1][2] == "69.44444444444444");

  // A point run alone gives the same bytes as in the sweep.
  const fs::path alone = scratch("alone");
  r = run_cli("run " + kCase + " --out " + alone.string() +
              " --quiet --set wheelset.model=1 --set run.t_end=0.02 --set run.transient=0.005 "
              "--set run.speed=83.33333333333333 --set 'irregularity.irr1.rails=\"left\"'");
  REQUIRE(r.code == 0);
  CHECK(slurp(alone / "timeseries.csv") ==
        slurp(out / "points/speed=300_rails=left/timeseries.csv"));

  // Spectra: one row per point on the common grid (151 samples -> 256-point FFT at 10 kHz:
  // 39.0625 Hz), up to fmax.
  const auto spec = read_csv(out / "spectra/w1l_vertical_force.csv");
  REQUIRE(spec.size() == 5);
  CHECK(spec[0][5] == "0");
  CHECK(spec[0][6] == "39.0625");
  CHECK(spec[0].size() == 5 + 52);  // 0 .. 51 x 39.0625 = 1992 Hz
  CHECK(spec[1].size() == spec[0].size());

  // sweep.json describes the points; an existing --out is refused without --resume.
  const auto j = nlohmann::json::parse(slurp(out / "sweep.json"));
  CHECK(j["points"].size() == 4);
  CHECK(j["points"][2]["axes"]["speed"] == "83.33333333333333");
  CHECK(j["points"][2]["markers"]["wavelengths"][0] == 0.25);
  r = run_cli("sweep " + file.string() + " --out " + out.string());
  CHECK(r.code == 101);
  CHECK_THAT(r.err, Contains("not empty") && Contains("--resume"));
  // --resume with everything complete reruns nothing and writes the same table.
  const auto before = merged(out);
  r = run_cli("sweep " + file.string() + " --out " + out.string() + " --resume");
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Contains("4 ok (4 reused)"));
  CHECK(merged(out) == before);
}

TEST_CASE("railflex sweep: --jobs 2 gives the same sweep.csv and spectra as --jobs 1",
          "[cli][sweep]") {
  const fs::path file = write_file("tiny.toml", tiny_sweep());
  const fs::path one = scratch("jobs1"), two = scratch("jobs2");
  REQUIRE(run_cli("sweep " + file.string() + " --out " + one.string() + " --jobs 1").code == 0);
  REQUIRE(run_cli("sweep " + file.string() + " --out " + two.string() + " --jobs 2").code == 0);
  const auto a = merged(one), b = merged(two);
  CHECK(a.size() == 3);  // sweep.csv and two spectra
  CHECK(a == b);
}

TEST_CASE(
    "railflex sweep: --resume after kill -9 of a worker and of the sweep equals an uninterrupted "
    "sweep",
    "[cli][sweep]") {
  // Three speeds: six points, run one at a time.
  const fs::path file = write_file(
      "three.toml", tiny_sweep("", "69.44444444444444, 76.38888888888889, 83.33333333333333",
                               R"("250", "275", "300")"));
  const fs::path killed = scratch("killed"), full = scratch("full");

  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    execl(RAILFLEX_CLI, RAILFLEX_CLI, "sweep", file.c_str(), "--out", killed.c_str(), "--jobs", "1",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  auto complete = [&] {
    int n = 0;
    if (fs::exists(killed / "points"))
      for (const auto& e : fs::directory_iterator(killed / "points"))
        n += fs::exists(e.path() / "summary.json");
    return n;
  };
  auto wait_for = [](auto condition) {  // condition() is evaluated until true, 30 s at most
    for (const auto t0 = std::chrono::steady_clock::now();
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30);
         std::this_thread::sleep_for(std::chrono::milliseconds(2)))
      if (condition()) return true;
    return false;
  };
  // First a worker: kill -9 the `railflex run` running now (again if it ended before the
  // signal); the sweep records it (status error) and goes on.
  const fs::path children =
      fs::path("/proc") / std::to_string(pid) / "task" / std::to_string(pid) / "children";
  REQUIRE(wait_for([&] {
    pid_t worker = 0;
    if ((std::ifstream(children) >> worker) && worker > 0) kill(worker, SIGKILL);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    return slurp(killed / "sweep_costs.csv").find(",error,") != std::string::npos;
  }));
  // Then the sweep itself, once one more point is complete.
  const int before = complete();
  REQUIRE(wait_for([&] { return complete() > before; }));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  REQUIRE(WIFSIGNALED(status));
  const int done_at_kill = complete();
  INFO("points complete when killed: " << done_at_kill);
  REQUIRE(done_at_kill >= 1);
  REQUIRE(done_at_kill < 5);  // the kill interrupted the sweep (and one point was killed)

  auto r = run_cli("sweep " + file.string() + " --out " + killed.string() + " --resume");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Contains("6 ok (" + std::to_string(done_at_kill)));
  REQUIRE(run_cli("sweep " + file.string() + " --out " + full.string()).code == 0);
  CHECK(merged(killed) == merged(full));
}

TEST_CASE("railflex sweep: a failing point is recorded and the others finish", "[cli][sweep]") {
  // Point 1: an invalid case (refused before it runs); point 2: a solver failure (RK4 with a
  // 1 ms step diverges at ~15 ms, exit 3 with failure.json).
  const std::string axis = R"(
[[axis]]
name = "solver"
[[axis.variant]]
name = "ida"
set.solver.name = "ida"
[[axis.variant]]
name = "negative-speed"
set.run.speed = -1.0
[[axis.variant]]
name = "rk4-1ms"
set.solver = { name = "rk4", step = 1e-3 }
set.run.sample_rate = 1000.0
)";
  const fs::path file =
      write_file("failing.toml", tiny_sweep(axis, "69.44444444444444", R"("250")"));
  const fs::path out = scratch("failing");
  const auto r = run_cli("sweep " + file.string() + " --out " + out.string() + " --jobs 2");
  INFO(r.err);
  // 2 rails x 3 solver variants: 4 points without a result; the exit code counts them.
  CHECK(r.code == 4);
  const auto rows = read_csv(out / "sweep.csv");
  REQUIRE(rows.size() == 1 + 6 * 2);
  const char* expected[] = {"ok", "invalid", "failed", "ok", "invalid", "failed"};
  for (std::size_t i = 0; i < 6; ++i) {
    const auto& row = rows[1 + 2 * i];  // columns: point, dir, speed, rails, solver, status, ...
    CHECK(row[5] == expected[i]);
    CHECK(row[6] == "w1l_vertical_force");  // the channels of the points with results
    if (std::string(expected[i]) != "ok")
      CHECK(row[8].empty());
    else
      CHECK_FALSE(row[8].empty());
  }
  const auto j = nlohmann::json::parse(slurp(out / "sweep.json"));
  CHECK_THAT(j["points"][1]["message"].get<std::string>(),
             Contains("run.speed must be in [0.1, 200] m/s"));
  CHECK(j["points"][2]["exit_code"] == 3);
  CHECK_FALSE(j["points"][2]["failure"]["flag"].get<std::string>().empty());
  CHECK_THAT(j["points"][2]["message"].get<std::string>(), Contains("rk4"));
  CHECK(fs::exists(out / j["points"][2]["dir"].get<std::string>() / "failure.json"));
  CHECK_THAT(r.out, Contains("2 ok (0 reused), 4 without result"));
}

#ifdef RAILFLEX_SWEEP_MPI
TEST_CASE("railflex sweep: mpirun -n 2 gives the same merged table as a local sweep",
          "[cli][sweep][mpi]") {
  const fs::path file = write_file("tiny.toml", tiny_sweep());
  const fs::path local = scratch("local"), mpi = scratch("mpi");
  REQUIRE(run_cli("sweep " + file.string() + " --out " + local.string() + " --jobs 1").code == 0);
  // As root Open MPI needs --allow-run-as-root; --oversubscribe: 2 ranks on any machine.
  const std::string cmd = std::string(RAILFLEX_MPIEXEC) +
                          " --allow-run-as-root --oversubscribe -n 2 \"" + RAILFLEX_CLI +
                          "\" sweep " + file.string() + " --out " + mpi.string() + " > " +
                          (fs::temp_directory_path() / "mpi.txt").string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  INFO(slurp(fs::temp_directory_path() / "mpi.txt"));
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  CHECK(merged(mpi) == merged(local));
  const auto j = nlohmann::json::parse(slurp(mpi / "sweep.json"));
  CHECK(j["executor"]["kind"] == "mpi, 2 ranks");
}
#endif
