#include "io/output_lock.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "io/atomic_file.hpp"
#include "model/common/errors.hpp"

namespace railflex::io {

OutputLock::OutputLock(const std::filesystem::path& dir, const std::string& name,
                       const std::string& command) {
  const auto lock = dir / name;
  check_output_file(lock, "lock file");
  fd_ = open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0)
    throw OutputError(
        fmt::format("cannot create the lock file '{}': {}", lock.string(), std::strerror(errno)));
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char buf[32] = {};
    const auto n = pread(fd_, buf, sizeof buf - 1, 0);
    std::string holder = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "";
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    close(fd_);
    fd_ = -1;
    throw InputError(fmt::format(
        "the output directory '{}' is in use by another railflex {} ({}holds '{}'): wait for it "
        "to finish or give another --out",
        dir.string(), command, holder.empty() ? "" : "pid " + holder + " ", lock.string()));
  }
  const std::string pid = fmt::format("{}\n", getpid());
  if (ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const auto w = pwrite(fd_, pid.data(), pid.size(), 0);
  }
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) close(fd_);
}

}  // namespace railflex::io
