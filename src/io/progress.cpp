#include "io/progress.h"

#include "engine/profile.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fmt/format.h>

namespace scarp {

namespace {

std::string rate_text(double r) {
  if (r >= 1e6) return fmt::format("{:.2f}M steps/s", r / 1e6);
  if (r >= 1e4) return fmt::format("{:.1f}k steps/s", r / 1e3);
  return fmt::format("{:.0f} steps/s", r);
}

}  // namespace

Progress::Progress() : Progress(Options{}) {}

Progress::Progress(Options options) : opt_(std::move(options)) {
  mode_ = opt_.mode;
  if (mode_ == Mode::automatic) mode_ = ::isatty(STDERR_FILENO) ? Mode::terminal : Mode::plain;
  if (!opt_.write)
    opt_.write = [](std::string_view s) {
      std::fwrite(s.data(), 1, s.size(), stderr);
      std::fflush(stderr);
    };
  if (!opt_.clock)
    opt_.clock = wall_seconds;
}

Progress::~Progress() {
  if (showing_) opt_.write("\n");
}

std::string Progress::format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  if (s >= 100 * 3600.0) return ">99h";
  const long t = std::lround(s);
  if (t < 60) return fmt::format("{}s", t);
  if (t < 3600) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}h{:02}m", t / 3600, (t % 3600) / 60);
}

void Progress::begin(const std::string& stage, long step, double fraction) {
  if (showing_) {
    opt_.write("\n");
    showing_ = false;
  }
  stage_ = stage;
  detail_.clear();
  t_begin_ = t_rate_ = opt_.clock();
  step_begin_ = step_ = step_rate_ = step;
  frac_begin_ = frac_ = fraction >= 0 ? std::fmin(1.0, fraction) : -1;
  ratio0_ = -1;
  rate_ = 0;
  t_last_draw_ = -1e300;
  if (mode_ == Mode::plain) opt_.write(stage_ + ": started at step " + std::to_string(step) + "\n");
}

void Progress::ratio(long step, double r, double target) {
  double f = -1;
  if (r > 0 && target > 0 && std::isfinite(r)) {
    // progress on a log scale from the stage's first ratio to the target
    if (ratio0_ < 0) ratio0_ = r;
    f = r <= target ? 1.0
                    : (ratio0_ > target ? std::log(ratio0_ / r) / std::log(ratio0_ / target) : 0.0);
    f = std::fmin(1.0, std::fmax(0.0, f));
  }
  update(step, f, "ratio " + fmt::format("{:.4g}", r) + " (target " + fmt::format("{:.4g}", target) + ")");
}

void Progress::throw_m(long step, double t, double target, double height) {
  const double f = target > 0 ? std::fmin(1.0, std::fmax(0.0, t / target)) : -1;
  std::string d = "throw " + fmt::format("{:.2f}", t * 1e3) + "/" + fmt::format("{:.2f}", target * 1e3) + " mm";
  if (height > 0) d += " (r " + fmt::format("{:.1f}", 100 * t / height) + "%)";
  update(step, f, d);
}

void Progress::update(long step, double fraction, const std::string& detail) {
  step_ = step;
  detail_ = detail;
  if (fraction >= 0) {
    if (frac_begin_ < 0) frac_begin_ = fraction;
    frac_ = fraction;
  }
  draw(false);
}

void Progress::draw(bool force) {
  if (mode_ == Mode::quiet) return;
  const double now = opt_.clock();
  const double interval = mode_ == Mode::terminal ? opt_.terminal_interval_s : opt_.plain_interval_s;
  if (!force && now - t_last_draw_ < interval) return;
  if (now > t_rate_ && step_ > step_rate_) {
    const double r = static_cast<double>(step_ - step_rate_) / (now - t_rate_);
    rate_ = rate_ > 0 ? 0.7 * rate_ + 0.3 * r : r;  // smoothed
    t_rate_ = now;
    step_rate_ = step_;
  }
  t_last_draw_ = now;
  std::string l = line();
  if (mode_ == Mode::terminal) {
    const std::size_t len = l.size();
    if (len < shown_len_) l.append(shown_len_ - len, ' ');  // wipe the longer previous line
    shown_len_ = len;
    opt_.write("\r" + l);
    showing_ = true;
  } else {
    opt_.write(l + "\n");
  }
}

std::string Progress::line() const {
  std::string l = stage_ + "  step " + std::to_string(step_);
  if (!detail_.empty()) l += "  " + detail_;
  if (frac_ >= 0) l += "  " + fmt::format("{:.0f}", 100 * frac_) + "%";
  if (rate_ > 0) l += "  " + rate_text(rate_);
  const double elapsed = opt_.clock() - t_begin_;
  if (frac_ >= 1.0) {
    l += "  done";
  } else if (frac_ > frac_begin_ && frac_begin_ >= 0 && elapsed > 0) {
    const double left = elapsed * (1.0 - frac_) / (frac_ - frac_begin_);
    l += "  ETA " + format_duration(left);
  }
  return l;
}

void Progress::note(const std::string& msg) {
  if (mode_ == Mode::quiet) return;
  if (showing_) {
    std::string wipe(shown_len_ + 2, ' ');
    wipe.front() = '\r';
    wipe.back() = '\r';
    opt_.write(wipe);
    showing_ = false;
    shown_len_ = 0;
  }
  opt_.write(msg + "\n");
  if (mode_ == Mode::terminal && !stage_.empty()) draw(true);
}

void Progress::end(const std::string& summary) {
  if (mode_ == Mode::quiet) return;
  const double elapsed = opt_.clock() - t_begin_;
  const std::string done = stage_ + ": finished at step " + std::to_string(step_) + " after " +
                           format_duration(elapsed) + (summary.empty() ? "" : ", " + summary);
  if (mode_ == Mode::terminal) {
    std::string l = done;
    if (l.size() < shown_len_) l.append(shown_len_ - l.size(), ' ');
    opt_.write((showing_ ? "\r" : "") + l + "\n");
  } else {
    opt_.write(done + "\n");
  }
  showing_ = false;
  shown_len_ = 0;
  stage_.clear();
}

}  // namespace scarp
