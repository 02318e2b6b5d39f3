// Progress bar: redraws in place with '\r' on a TTY (at most 10 times a second), prints a plain
// line every 5 s otherwise, so CI logs stay short.
#include "harness/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

#include "common/seconds_since.h"

namespace harness {

namespace {
constexpr double kTtyPeriodS = 0.1;
constexpr double kPlainPeriodS = 5.0;
constexpr int kBarWidth = 28;
}  // namespace

Progress::Progress(std::string label, double total, std::string unit, std::FILE* out)
    : label_(std::move(label)),
      total_(total),
      unit_(std::move(unit)),
      out_(out),
      tty_(isatty(fileno(out)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

double Progress::ElapsedS() const { return glio::SecondsSince(start_); }

void Progress::Update(double done, const std::string& extra) {
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (printed_any_ && since < (tty_ ? kTtyPeriodS : kPlainPeriodS)) return;
  last_print_ = now;
  printed_any_ = true;
  Print(done, extra, false);
}

void Progress::Finish(const std::string& extra) { Print(total_, extra, true); }

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "--";
  if (seconds < 60.0) return fmt::format("{:.1f}s", seconds);
  const int total = static_cast<int>(std::lround(seconds));
  if (total < 3600) return fmt::format("{}m{:02d}s", total / 60, total % 60);
  return fmt::format("{}h{:02d}m", total / 3600, (total % 3600) / 60);
}

void Progress::Print(double done, const std::string& extra, bool final_line) {
  const double fraction = total_ > 0.0 ? std::clamp(done / total_, 0.0, 1.0) : 1.0;
  const double elapsed = ElapsedS();
  const double eta = fraction > 1e-6 ? elapsed * (1.0 - fraction) / fraction : -1.0;
  std::string text;
  if (tty_) {
    const int filled = static_cast<int>(std::lround(fraction * kBarWidth));
    text = fmt::format("\r{} [{}{}] {:5.1f}% {:.1f}/{:.1f} {} | {} elapsed, ETA {}", label_,
                       std::string(static_cast<std::size_t>(filled), '#'),
                       std::string(static_cast<std::size_t>(kBarWidth - filled), '.'),
                       100.0 * fraction, done, total_, unit_, FormatDuration(elapsed),
                       final_line ? "0s" : FormatDuration(eta));
    if (!extra.empty()) text += " | " + extra;
    text += "\033[K";
    if (final_line) text += "\n";
  } else {
    text = fmt::format("{}: {:5.1f}% ({:.1f}/{:.1f} {}), {} elapsed, ETA {}", label_,
                       100.0 * fraction, done, total_, unit_, FormatDuration(elapsed),
                       final_line ? "0s" : FormatDuration(eta));
    if (!extra.empty()) text += ", " + extra;
    text += "\n";
  }
  std::fputs(text.c_str(), out_);
  std::fflush(out_);
}

}  // namespace harness
