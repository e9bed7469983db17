#include "engine/threads.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace scarp {

namespace {
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}
// Spins before sleeping: tens of microseconds, longer than a balanced step's imbalance and
// shorter than a scheduler's time slice.
constexpr int kSpins = 2000;
}  // namespace

void SpinSleepBarrier::arrive_and_wait() {
  const std::uint32_t gen = generation_.load(std::memory_order_acquire);
  if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == n_) {
    arrived_.store(0, std::memory_order_relaxed);  // before the release below: the next round
    generation_.fetch_add(1, std::memory_order_release);
    generation_.notify_all();
    return;
  }
  for (int k = 0; k < kSpins; ++k) {
    if (generation_.load(std::memory_order_acquire) != gen) return;
    cpu_relax();
  }
  while (generation_.load(std::memory_order_acquire) == gen) generation_.wait(gen, std::memory_order_acquire);
}

ThreadGovernor::ThreadGovernor(int max, Options o)
    : max_(std::max(1, max)), o_(o), current_(max_), stretch_(o.run_steps),
      on_(static_cast<std::size_t>(max_) + 1) {}

long ThreadGovernor::steps_left() const {
  if (max_ == 1) return std::numeric_limits<long>::max();
  // a probe stops at its check first (a far loss ends it there)
  const long probe = chunk_steps_ < probe_check() ? probe_check() : o_.probe_steps;
  const long chunk = probing_ ? probe : (first_ ? o_.first_steps : o_.run_steps);
  return std::max(1L, chunk - chunk_steps_);
}

void ThreadGovernor::start_probe() {
  const bool up = current_ < max_, down = current_ > 1;
  int dir = up && down ? -last_direction_ : (up ? 1 : -1);
  probe_ = current_ + dir;
  last_direction_ = dir;
  probing_ = true;
  chunk_steps_ = 0;
  chunk_seconds_ = 0;
}

void ThreadGovernor::report(long steps, double seconds) {
  if (max_ == 1 || steps <= 0) return;
  Spent& on = on_[static_cast<std::size_t>(threads())];  // 1 <= threads() <= max_
  on.steps += steps;
  on.seconds += seconds;
  chunk_steps_ += steps;
  chunk_seconds_ += seconds;
  if (probing_) {
    if (chunk_steps_ < probe_check()) return;
    const double rate = static_cast<double>(chunk_steps_) / std::max(chunk_seconds_, 1e-12);
    // past its check, a probe runs on unless it is losing by far
    if (chunk_steps_ < o_.probe_steps && !(rate < run_rate_ * o_.far_slower)) return;
    ++probes_;
    probe_steps_total_ += chunk_steps_;
    probe_seconds_total_ += chunk_seconds_;
    probing_ = false;
    bool retry = false;
    if (rate > run_rate_ * (1.0 + o_.margin)) {
      current_ = probe_;
      ++switches_;
      stretch_ = o_.run_steps;
      settled_rate_ = 0;
      retried_ = false;
    } else {
      // A probe that lost by far (a busy core: the probe's steps cost most) backs off faster.
      // A probe of fewer threads that lost narrowly is tried again after one chunk before the
      // stretch grows: beside a busy loop the first probe of one thread, a quarter second into
      // the run, ran at 0.7 of the speed one thread reached a second later (the scheduler had
      // not yet moved it off the loaded core), and lost to the two threads it would have beaten
      // by 1.4x; the stretch then kept the run on the loaded core 2000 steps more (6 % of a
      // 20 000-step bench).  A near loss costs at most a third of the probe's steps.
      const bool far = rate < run_rate_ * o_.far_slower;
      retry = !far && probe_ < current_ && !retried_;
      if (retry) {
        retried_ = true;      // once, until a win, a far loss or a change of speed
        last_direction_ = 1;  // so that start_probe() goes down again (below max: it alternates)
      } else {
        stretch_ = std::min((far ? 4 : 2) * stretch_, o_.max_run_steps);
        if (far) retried_ = false;
      }
      settled_rate_ = run_rate_;
    }
    // a retry comes after one chunk, whatever the stretch has grown to
    since_probe_ = retry ? std::max(0L, stretch_ - o_.run_steps) : 0;
    chunk_steps_ = 0;
    chunk_seconds_ = 0;
    return;
  }
  if (chunk_steps_ < (first_ ? o_.first_steps : o_.run_steps)) return;
  run_rate_ = static_cast<double>(chunk_steps_) / std::max(chunk_seconds_, 1e-12);
  if (first_) {  // probe at once: on a busy machine every chunk on too many threads costs
    first_ = false;
    chunk_steps_ = 0;
    chunk_seconds_ = 0;
    start_probe();
    return;
  }
  since_probe_ += chunk_steps_;
  chunk_steps_ = 0;
  chunk_seconds_ = 0;
  // Only a change that could make another count faster restarts the probing: a rise on fewer
  // threads than max (the load went away), a fall on more than one (a load came).  A fall on
  // one thread means every core is busy, and probing more threads then only costs.
  const double r = settled_rate_ > 0 ? run_rate_ / settled_rate_ : 1.0;
  const bool changed = (current_ < max_ && r > 1.0 + o_.change) || (current_ > 1 && r < 1.0 - o_.change);
  if (changed) stretch_ = o_.run_steps, retried_ = false;
  if (changed || since_probe_ >= stretch_) start_probe();
}

double ThreadGovernor::overhead() const {
  long steps = 0;
  double seconds = 0;
  for (const Spent& s : on_) steps += s.steps, seconds += s.seconds;
  const Spent& now = spent(current_);  // not a probe's count; on one thread nothing is reported
  if (now.steps <= 0 || !(now.seconds > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return seconds / (static_cast<double>(steps) * now.seconds / static_cast<double>(now.steps)) - 1.0;
}

const ThreadGovernor::Spent& ThreadGovernor::spent(int threads) const {
  static const Spent none{};
  return threads >= 1 && threads <= max_ ? on_[static_cast<std::size_t>(threads)] : none;
}

}  // namespace scarp
