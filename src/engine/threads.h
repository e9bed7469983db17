// Sharing the cores: how a run waits for its threads, and how many it uses.
//
// A step ends at a barrier: every thread waits for the slowest.  On a machine where another
// process is busy (a browser, a build, a second sweep member), a thread that shares a core is
// descheduled for whole time slices, and a thread that spins while it waits takes the core from
// the one it waits for.  So the barrier spins only briefly and then sleeps, and the governor
// measures the run's speed on each thread count and moves to the faster one.  Neither changes
// a result: the lanes make every thread count bit-identical, and timing only decides who
// computes what.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <vector>

namespace scarp {

// A barrier for the threads of one OpenMP team: a short spin (a step's imbalance is a few
// microseconds), then a sleep on the generation counter (futex), so a waiting thread gives its
// core to whoever needs it.  Acquire/release on the counters order the lanes' writes.
class SpinSleepBarrier {
 public:
  explicit SpinSleepBarrier(int threads) : n_(static_cast<std::uint32_t>(threads)) {}
  void arrive_and_wait();

 private:
  const std::uint32_t n_;
  alignas(64) std::atomic<std::uint32_t> arrived_{0};
  alignas(64) std::atomic<std::uint32_t> generation_{0};
};

// Chooses the thread count of the next stretch of steps from the measured speeds.  It runs on
// `max` threads, measuring its speed over chunks of `run_steps`; after a stretch it probes a
// neighbouring count (one fewer, or, below max, one more first) for `probe_steps`, and keeps
// the probe's count when that was faster by more than `margin`.  A probe that loses doubles
// the stretch before the next one (a probe of fewer threads that loses narrowly is first
// tried again after one chunk), or quadruples it when the probe ran below `far_slower` of the
// run's speed (up to `max_run_steps`), so a quiet machine pays under 1 % for the probes.  A
// probe below `far_slower` at any report from its first `probe_check_steps` on ends there: on
// a busy machine a probe of one thread more runs at about 0.4 of the run's speed (measured
// beside a busy loop), so its full length cost 2.5 times its steps and most of the run's loss
// to the probing; a probe never that far behind runs its full length.  A change of the
// measured speed by more than `change` that another count could gain from (a rise below
// `max`, a fall above one thread) restarts the probing at once.
class ThreadGovernor {
 public:
  struct Options {
    long first_steps = 300;  // the first chunk: a run on a busy machine learns it early
    long run_steps = 1000;
    long probe_steps = 150;
    long probe_check_steps = 40;  // a probe this far in and below far_slower ends, lost by far
    long max_run_steps = 32000;
    double margin = 0.03;
    double far_slower = 0.75;  // a probe below this share of the run's speed: stretch x4, not x2
    double change = 0.4;
  };
  explicit ThreadGovernor(int max = 1) : ThreadGovernor(max, Options{}) {}
  ThreadGovernor(int max, Options o);

  int threads() const { return probing_ ? probe_ : current_; }
  int settled() const { return current_; }  // the count it runs on between probes
  int max_threads() const { return max_; }
  // The next stretch may run up to this many steps before report() should be called.
  long steps_left() const;
  // `steps` steps took `seconds` on threads() threads.
  void report(long steps, double seconds);
  long switches() const { return switches_; }
  long probes() const { return probes_; }
  // what the probes took, summed (their steps and seconds), for the overhead they cost
  long probe_steps() const { return probe_steps_total_; }
  double probe_seconds() const { return probe_seconds_total_; }
  // The governed steps' time against the same steps at the run's own speed on settled(), less
  // one: what the first chunk on all threads, the probes and the switches cost, measured
  // within the run (a host that drifts between runs does not enter it; one that drifts within
  // it does).  NaN on one thread, or before a step on settled().
  double overhead() const;
  // every reported step and second by the thread count that ran it (probes included)
  long steps_on(int threads) const { return spent(threads).steps; }
  double seconds_on(int threads) const { return spent(threads).seconds; }

 private:
  struct Spent {
    long steps = 0;
    double seconds = 0;
  };
  void start_probe();
  long probe_check() const { return std::min(o_.probe_check_steps, o_.probe_steps); }
  const Spent& spent(int threads) const;  // zero outside 1..max_
  int max_;
  Options o_;
  int current_;
  bool probing_ = false;
  int probe_ = 0;
  int last_direction_ = -1;
  long stretch_ = 0;          // steps between probes
  long since_probe_ = 0;      // steps on current_ since the last probe
  bool first_ = true;         // the first chunk (first_steps) is not over
  bool retried_ = false;      // the last probe, of fewer threads, lost narrowly: retried once
  long chunk_steps_ = 0;      // measured in this chunk (run_steps, or the probe)
  double chunk_seconds_ = 0;
  double run_rate_ = 0;       // steps per second on current_, last stretch
  double settled_rate_ = 0;   // the run rate when the last probe lost (for `change`)
  long switches_ = 0, probes_ = 0;
  long probe_steps_total_ = 0;
  double probe_seconds_total_ = 0;
  std::vector<Spent> on_;  // by thread count, [0] unused
};

}  // namespace scarp
