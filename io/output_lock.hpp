#pragma once
// An exclusive lock on an output directory for the life of the object (flock on DIR/<name>,
// released by the kernel however the process ends, kill -9 included). The lock file holds the
// pid of its holder, for the message of a second process that finds it locked. The file stays
// (removing it would let two processes lock two different files of the same name).

#include <filesystem>
#include <string>

namespace railflex::io {

class OutputLock {
 public:
  // Throws InputError naming the directory and the holder's pid when another process holds
  // the lock; `command` names the kind of process in the message ("run", "compare").
  OutputLock(const std::filesystem::path& dir, const std::string& name, const std::string& command);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace railflex::io
