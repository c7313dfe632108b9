// The local executor of a sweep: each point a child process `railflex run ...` (this
// executable), at most `jobs` at a time, its output in the point's run.log.
#include <fcntl.h>
#include <fmt/format.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "study/sweep_runner.hpp"

namespace railflex::study {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Starts `railflex <task.args>` (this executable) with stdout and stderr in task.dir/run.log.
// The child is killed when this process dies (PR_SET_PDEATHSIG), so a killed sweep leaves no
// run behind that could write into a point directory a resumed sweep is using.
pid_t spawn(const PointTask& task) {
  std::vector<std::string> args{fs::read_symlink("/proc/self/exe").string()};
  args.insert(args.end(), task.args.begin(), task.args.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log = (task.dir / "run.log").string();
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(fmt::format("fork failed: {}", std::strerror(errno)));
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // the parent died before prctl
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    const int null = open("/dev/null", O_RDONLY);
    if (null >= 0) dup2(null, 0);
    close_range(3, ~0U, 0);  // the sweep's files and sockets (MPI) stay with the sweep
    execv(argv[0], argv.data());
    const char msg[] = "railflex sweep: could not execute railflex\n";
    [[maybe_unused]] const auto n = write(2, msg, sizeof msg - 1);
    _exit(127);
  }
  return pid;
}

PointDone decode(std::size_t index, int status, double wall) {
  PointDone d;
  d.index = index;
  d.wall_s = wall;
  if (WIFEXITED(status)) d.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) d.signal = WTERMSIG(status);
  return d;
}

class LocalExecutor final : public Executor {
 public:
  explicit LocalExecutor(std::size_t jobs) : jobs_(jobs) {}
  std::size_t slots() const override { return jobs_; }
  std::size_t free_slots() const override { return jobs_ - running_.size(); }
  void start(const PointTask& task) override {
    running_.push_back({spawn(task), task.index, Clock::now()});
  }
  std::vector<PointDone> wait(double timeout_s) override {
    const auto t0 = Clock::now();
    std::vector<PointDone> done;
    for (;;) {
      for (auto it = running_.begin(); it != running_.end();) {
        int status = 0;
        if (waitpid(it->pid, &status, WNOHANG) == it->pid) {
          done.push_back(decode(it->index, status, seconds_since(it->start)));
          it = running_.erase(it);
        } else {
          ++it;
        }
      }
      if (!done.empty() || running_.empty() || seconds_since(t0) >= timeout_s) return done;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

 private:
  struct Child {
    pid_t pid;
    std::size_t index;
    Clock::time_point start;
  };
  std::size_t jobs_;
  std::vector<Child> running_;
};

}  // namespace

std::unique_ptr<Executor> make_local_executor(std::size_t jobs) {
  return std::make_unique<LocalExecutor>(jobs);
}

PointDone run_point_task(const PointTask& task) {
  const auto t0 = Clock::now();
  const pid_t pid = spawn(task);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return decode(task.index, status, seconds_since(t0));
}

std::size_t available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

std::size_t launcher_ranks() {
  auto number = [](const char* name) -> long {
    const char* v = std::getenv(name);
    return v ? std::strtol(v, nullptr, 10) : 0;
  };
  // Open MPI's mpirun; PMI (MPICH's mpiexec, srun --mpi=pmi2); PMIx (srun --mpi=pmix).
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const long n = number(name); n > 0) return static_cast<std::size_t>(n);
  if (std::getenv("PMIX_RANK"))
    return static_cast<std::size_t>(std::max(1L, number("SLURM_NTASKS")));
  return 0;
}

}  // namespace railflex::study
