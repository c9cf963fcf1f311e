#include "app/progress.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>

namespace hush {
namespace {

template <typename... Args>
void LogLine(spdlog::format_string_t<Args...> format, Args&&... args) {
  const std::shared_ptr<spdlog::logger> progress = spdlog::get(kProgressLogger);
  (progress ? progress : spdlog::default_logger())->info(format, std::forward<Args>(args)...);
}

}  // namespace

Progress::Progress(std::string what, long long total, bool quiet)
    : what_(std::move(what)),
      total_(total),
      quiet_(quiet),
      terminal_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() { Finish(); }

void Progress::Update(long long done) {
  if (quiet_) return;
  if (done >= total_) {
    Finish();
    return;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (seconds < 1.0) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_ || done <= shown_) return;
  if (terminal_ && seconds - last_draw_ < 0.1) return;
  Draw(done, seconds);
}

void Progress::Draw(long long done, double seconds) {
  shown_ = done;
  last_draw_ = seconds;
  const double fraction = total_ > 0 ? static_cast<double>(done) / total_ : 1.0;
  if (!terminal_) {
    const int quarter = static_cast<int>(fraction * 4.0);
    if (quarter <= quarter_ || quarter >= 4) return;
    quarter_ = quarter;
    const double left = fraction > 0.0 ? seconds * (1.0 - fraction) / fraction : 0.0;
    LogLine("{}: {}/{} ({:.0f}%), {:.1f} s, about {:.0f} s left", what_, done, total_,
            100.0 * fraction, seconds, left);
    return;
  }
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction * kWidth);
  const double left = fraction > 0.0 ? seconds * (1.0 - fraction) / fraction : 0.0;
  std::fprintf(stderr, "\r%s [%s%s] %lld/%lld %.1f s, %.0f s left  ", what_.c_str(),
               std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(), done,
               total_, seconds, left);
  std::fflush(stderr);
}

void Progress::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (quiet_) return;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (terminal_ && shown_ > 0) std::fputs("\r\033[K", stderr);
  LogLine("{}: {} in {:.1f} s", what_, total_, seconds);
}

void StagedProgress::Update(const std::string& stage, long long done, long long total) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!bar_ || stage != stage_) {
    bar_.reset();  // finishes the last stage's line
    bar_.emplace(stage, total, quiet_);
    stage_ = stage;
  }
  bar_->Update(done);
}

void StagedProgress::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (bar_) bar_->Finish();
}

}  // namespace hush
