// The progress line of a run: stage, step, the stage's measure (unbalanced ratio while
// settling, throw while faulting), rate and estimated time left.
//   * stderr a terminal: one line rewritten in place (carriage return), at most 5 times a second;
//   * otherwise (a log, CI): a plain line every 30 s, and at each stage's start and end;
//   * quiet: nothing.
#pragma once

#include <functional>
#include <string>
#include <string_view>

namespace scarp {

class Progress {
 public:
  enum class Mode { automatic, terminal, plain, quiet };  // automatic: terminal if stderr is a tty
  struct Options {
    Mode mode = Mode::automatic;
    double terminal_interval_s = 0.2;
    double plain_interval_s = 30.0;
    std::function<void(std::string_view)> write;  // default: stderr
    std::function<double()> clock;                // seconds, monotonic; default: steady clock
  };

  Progress();
  explicit Progress(Options options);
  ~Progress();  // ends the terminal line if one is showing
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // A stage starts at `step` (not 0 when resumed) with `fraction` of it done (< 0: unknown;
  // then the estimate starts from the first update).
  void begin(const std::string& stage, long step = 0, double fraction = -1);
  // Settling: the unbalanced-force ratio falls toward `target` (progress on a log scale).
  void ratio(long step, double ratio, double target);
  // Faulting: the throw grows toward `target_m` (shown in mm, with r = throw / H if height_m > 0).
  void throw_m(long step, double throw_m, double target_m, double height_m = 0.0);
  // Any measure: `fraction` done in [0, 1] (< 0: unknown, no estimate), `detail` to show.
  void update(long step, double fraction, const std::string& detail);
  // A message that must not be overwritten (a warning): clears the line, writes, redraws.
  void note(const std::string& line);
  // The stage is over; `summary` is shown once.
  void end(const std::string& summary = "");

  Mode mode() const { return mode_; }
  static std::string format_duration(double seconds);  // "45s", "12m05s", "3h20m"

 private:
  void draw(bool force);
  std::string line() const;

  Mode mode_;
  Options opt_;
  std::string stage_;
  std::string detail_;
  double t_begin_ = 0, t_last_draw_ = -1e300, t_rate_ = 0;
  long step_begin_ = 0, step_ = 0, step_rate_ = 0;
  double frac_begin_ = -1, frac_ = -1;
  double ratio0_ = -1;  // the stage's first unbalanced ratio
  double rate_ = 0;  // steps per second
  bool showing_ = false;  // a terminal line is on screen
  std::size_t shown_len_ = 0;
};

}  // namespace scarp
