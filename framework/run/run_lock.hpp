// One writer per run (or sweep) directory: an exclusive flock(2) on <dir>/pois.lock,
// which also records the holder's pid and command. The kernel drops a flock when its
// holder exits however it exits, so a lock left by a killed process is free at once; the
// pid still in the file tells the next holder that its predecessor did not finish (a
// clean release empties the file).
#pragma once

#include <filesystem>
#include <string>

namespace pois {

class RunLock {
 public:
  // Creates `directory` if needed and takes its lock without waiting. Throws InputError
  // naming the directory and the holder's pid when another process holds it, InputError
  // naming the lock file when it is a symbolic link or not a regular file, and
  // std::runtime_error (with the OS error) when the lock file cannot be made.
  static RunLock acquire(const std::filesystem::path& directory, const std::string& command);

  RunLock(RunLock&& other) noexcept;
  RunLock& operator=(RunLock&& other) noexcept;
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;
  ~RunLock();  // releases

  const std::filesystem::path& directory() const { return directory_; }
  // What the file said when the lock was taken: the pid and command of a holder that
  // ended without releasing it (killed), or 0 and "".
  long stale_pid() const { return stale_pid_; }
  const std::string& stale_command() const { return stale_command_; }

  static constexpr const char* file_name = "pois.lock";
  // Reads the file's text, "<pid> <command>\n" (pid 0 and "" when empty or foreign).
  static void parse_holder(const std::string& text, long& pid, std::string& command);

 private:
  RunLock() = default;
  void release() noexcept;

  int fd_ = -1;
  std::filesystem::path directory_;
  long stale_pid_ = 0;
  std::string stale_command_;
};

}  // namespace pois
