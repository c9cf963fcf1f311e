// Progress of long work on stderr: a bar redrawn in place when stderr is a
// terminal, otherwise a log line at every quarter; nothing when quiet. A
// stage shorter than a second shows nothing but its final line. The lines go
// through the logger kProgressLogger when registered (main() registers it on
// the default logger's sinks), so that a study that quiets the library's log
// (a sweep, whose jobs would drown it) keeps its progress in a log file.
#pragma once

#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <string>

namespace hush {

inline constexpr char kProgressLogger[] = "hush.progress";

class Progress {
 public:
  // `what` names the stage ("physics episodes"); `total` its units of work.
  Progress(std::string what, long long total, bool quiet = false);
  ~Progress();  // ends the line (Finish) if not done yet
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Thread-safe: `done` units are finished (monotone; earlier counts are
  // ignored); done == total finishes the stage.
  void Update(long long done);
  // The stage is over: "what: total in S s".
  void Finish();

 private:
  void Draw(long long done, double seconds);

  std::string what_;
  long long total_;
  bool quiet_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
  long long shown_ = 0;  // units at the last drawing
  int quarter_ = 0;      // quarters logged (not a terminal)
  double last_draw_ = 0.0;
  bool finished_ = false;
};

// Work in stages (a slip calibration, then physics episodes), each shown as
// a Progress of its own in turn: an update of a new stage finishes the last.
// Update has the form of the libraries' progress callbacks.
class StagedProgress {
 public:
  explicit StagedProgress(bool quiet = false) : quiet_(quiet) {}

  // Thread-safe: `done` of `total` units of `stage` are finished.
  void Update(const std::string& stage, long long done, long long total);
  // The last stage is over.
  void Finish();

 private:
  bool quiet_;
  std::mutex mutex_;
  std::string stage_;  // of bar_
  std::optional<Progress> bar_;
};

}  // namespace hush
