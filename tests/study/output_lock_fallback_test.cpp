// The output lock's fallbacks (OutputLock, study/output_directory.cpp): where
// flock is not supported (ENOLCK, as on NFS mounts without it) an fcntl lock
// still refuses a second writer in another process, and where neither is the
// writer warns that nothing stops a second one and goes on. This binary
// replaces flock and fcntl's lock commands: a definition in the executable
// comes before libc's, so hush's calls reach these, which fail as the test
// says and otherwise make the system call.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdarg>
#include <sstream>
#include <string>

#include "study/output_directory.h"
#include "tests/fixture.h"

namespace {
std::atomic<bool> flock_unsupported{false};
std::atomic<bool> fcntl_locks_unsupported{false};
}  // namespace

extern "C" int flock(int fd, int operation) {
  if (flock_unsupported) {
    errno = ENOLCK;
    return -1;
  }
  return static_cast<int>(::syscall(SYS_flock, fd, operation));
}

extern "C" int fcntl(int fd, int command, ...) {
  va_list arguments;
  va_start(arguments, command);
  void* argument = va_arg(arguments, void*);
  va_end(arguments);
  const bool lock = command == F_SETLK || command == F_SETLKW || command == F_GETLK;
  if (lock && fcntl_locks_unsupported) {
    errno = ENOLCK;
    return -1;
  }
  return static_cast<int>(::syscall(SYS_fcntl, fd, command, argument));
}

namespace hush {
namespace {

namespace fs = std::filesystem;

// flock and fcntl locks as a test sets them, restored after it.
class LockFallback : public ::testing::Test {
 protected:
  void TearDown() override {
    flock_unsupported = false;
    fcntl_locks_unsupported = false;
  }
};

// Runs `body` in a forked child that holds an output directory on `out`
// until the parent has tried its own; returns the parent's attempt's error
// ("" when it was let in).
std::string SecondWriterError(const fs::path& out) {
  int ready[2], done[2];
  EXPECT_EQ(::pipe(ready), 0);
  EXPECT_EQ(::pipe(done), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    char byte = 0;
    try {
      OutputDirectory first(out, {"test", false});
      if (::write(ready[1], "r", 1) != 1) ::_exit(4);
      if (::read(done[0], &byte, 1) != 1) ::_exit(5);
    } catch (...) {
      ::_exit(3);
    }
    ::_exit(0);
  }
  char byte = 0;
  EXPECT_EQ(::read(ready[0], &byte, 1), 1);
  std::string error;
  try {
    OutputDirectory second(out, {"test", false});
  } catch (const OutputError& e) {
    error = e.what();
  }
  EXPECT_EQ(::write(done[1], "d", 1), 1);
  int status = 0;
  EXPECT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  for (int fd : {ready[0], ready[1], done[0], done[1]}) ::close(fd);
  return error;
}

TEST_F(LockFallback, WithFlockTheSecondWriterIsRefused) {
  testing::TempDir temp;
  const std::string error = SecondWriterError(temp.path() / "out");
  EXPECT_NE(error.find("is being written by hush process"), std::string::npos) << error;
}

// The log of the default logger while `body` runs.
template <typename Body>
std::string LogOf(Body&& body) {
  std::ostringstream log;
  auto previous = spdlog::default_logger();
  spdlog::set_default_logger(std::make_shared<spdlog::logger>(
      "test", std::make_shared<spdlog::sinks::ostream_sink_mt>(log)));
  body();
  spdlog::set_default_logger(previous);
  return log.str();
}

TEST_F(LockFallback, WithoutFlockAnFcntlLockRefusesTheSecondWriterWithoutWarnings) {
  flock_unsupported = true;
  testing::TempDir temp;
  std::string error;
  const std::string log = LogOf([&] { error = SecondWriterError(temp.path() / "out"); });
  EXPECT_NE(error.find("is being written by hush process"), std::string::npos) << error;
  EXPECT_NE(error.find("--wait"), std::string::npos) << error;
  EXPECT_EQ(log.find("cannot lock"), std::string::npos) << log;
}

TEST_F(LockFallback, WithoutAnyLockTheWriterWarnsAndGoesOn) {
  flock_unsupported = true;
  fcntl_locks_unsupported = true;
  testing::TempDir temp;
  const fs::path out = temp.path() / "out";
  const std::string log = LogOf([&] {
    OutputDirectory output(out, {"test", false});
    output.Write("a.txt", "a");
    output.Commit();
  });
  EXPECT_TRUE(fs::exists(out / "a.txt"));
  EXPECT_NE(log.find("cannot lock"), std::string::npos) << log;
  EXPECT_NE(log.find("would not be stopped"), std::string::npos) << log;
}

}  // namespace
}  // namespace hush
