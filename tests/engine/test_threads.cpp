// Sharing the cores (engine/threads.h): the barrier that sleeps after a short spin, and the
// governor that picks the thread count from measured speeds.  The governor is tested on
// constructed speeds (no clock); the world test checks that its switches never change a bit;
// the loaded-core test is tests/serial/test_loaded_core.cpp (it needs the machine to itself).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <functional>
#include <thread>
#include <vector>

#include "engine/threads.h"
#include "engine/world.h"
#include "physics_util.h"

using namespace scarp;

namespace {

// Runs `steps` steps through the governor, each stretch timed by rate(threads) (steps/s).
void drive(ThreadGovernor& g, long steps, const std::function<double(int)>& rate,
           std::vector<int>* trace = nullptr) {
  long done = 0;
  while (done < steps) {
    const long n = std::min(g.steps_left(), steps - done);
    const int t = g.threads();
    g.report(n, static_cast<double>(n) / rate(t));
    if (trace) trace->push_back(t);
    done += n;
  }
}

}  // namespace

TEST(ThreadGovernor, StaysOnAllThreadsOfAQuietMachineAndProbesRarely) {
  ThreadGovernor g(2);
  drive(g, 200000, [](int t) { return t == 2 ? 2000.0 : 1000.0; });
  EXPECT_EQ(g.threads(), 2);
  EXPECT_EQ(g.switches(), 0);
  // probes back off: 1000, 2000, ... 32000 steps apart, then every 32000
  EXPECT_LE(g.probes(), 11);
  EXPECT_GE(g.probes(), 5);
}

TEST(ThreadGovernor, MovesToFewerThreadsWhenTheyAreFasterWithinAFewHundredSteps) {
  ThreadGovernor g(2);
  // a busy core: two threads wait for the descheduled one at every step
  drive(g, 450, [](int t) { return t == 2 ? 600.0 : 1000.0; });  // 300 on two, 150 on one
  EXPECT_EQ(g.threads(), 1);
  EXPECT_EQ(g.switches(), 1);
}

TEST(ThreadGovernor, AProbeThatLosesByFarBacksOffFourfold) {
  // a busy core: after the switch to one thread, each probe of two costs about twice its steps
  // (2: 400 steps/s against 1000); the stretches grow 1000, 4000, 16000, so a 20 000-step run
  // probes three times (the first probe and two), against five with doubling
  ThreadGovernor far(2);
  drive(far, 20000, [](int t) { return t == 2 ? 400.0 : 1000.0; });
  EXPECT_EQ(far.threads(), 1);
  EXPECT_EQ(far.probes(), 3);
  // a probe that loses narrowly (900 against 1000) still doubles: 1000, 2000, 4000, 8000
  ThreadGovernor near(2);
  drive(near, 20000, [](int t) { return t == 2 ? 900.0 : 1000.0; });
  EXPECT_EQ(near.threads(), 1);
  EXPECT_EQ(near.probes(), 5);
}

TEST(ThreadGovernor, AProbeLosingByFarEndsAtItsCheckAndANearOneRunsItsLength) {
  // the busy core again: the first probe (one thread, winning) runs its 150 steps, and each
  // later probe of two threads, at 0.4 of the run's speed, ends after its first 40
  ThreadGovernor far(2);
  drive(far, 20000, [](int t) { return t == 2 ? 400.0 : 1000.0; });
  ASSERT_EQ(far.probes(), 3);
  EXPECT_EQ(far.probe_steps(), 150 + 2 * 40);
  EXPECT_NEAR(far.probe_seconds(), 150 / 1000.0 + 2 * 40 / 400.0, 1e-12);
  // at 0.9 of the run's speed a probe is no far loss: each runs its whole length
  ThreadGovernor near(2);
  drive(near, 20000, [](int t) { return t == 2 ? 900.0 : 1000.0; });
  EXPECT_EQ(near.probe_steps(), 5 * 150);
  // on a quiet machine the probe of one thread, at 0.5 of two threads' speed, ends at 40
  ThreadGovernor quiet(2);
  drive(quiet, 1300, [](int t) { return t == 2 ? 2000.0 : 1000.0; });
  EXPECT_EQ(quiet.probe_steps(), 40);
  // a probe that wins is never cut short: the loads leave, and two threads win all 150 steps
  const long before = far.probe_steps(), switched = far.switches();
  for (int k = 0; k < 10000 && far.switches() == switched; ++k)
    drive(far, 10, [](int t) { return t == 2 ? 2000.0 : 1000.0; });
  EXPECT_EQ(far.threads(), 2);
  EXPECT_EQ(far.probe_steps() - before, 150);
}

TEST(ThreadGovernor, ItsOverheadIsItsTimeAgainstItsOwnSpeedOnTheCountItSettledOn) {
  // busy core: 300 steps on two threads at 400/s, the winning probe of one (150 at 1000/s),
  // then two far-losing probes of two threads (40 steps each) in 20 000 steps on one thread
  ThreadGovernor g(2);
  drive(g, 20000, [](int t) { return t == 2 ? 400.0 : 1000.0; });
  ASSERT_EQ(g.threads(), 1);
  EXPECT_EQ(g.steps_on(2), 300 + 2 * 40);
  EXPECT_EQ(g.steps_on(1), 20000 - 380);
  EXPECT_NEAR(g.seconds_on(2), 380 / 400.0, 1e-12);
  EXPECT_NEAR(g.overhead(), (380 / 400.0 + 19620 / 1000.0) / 20.0 - 1.0, 1e-12);
  // a quiet machine: only the one-thread probes (40 steps at half speed) cost
  ThreadGovernor q(2);
  drive(q, 20000, [](int t) { return t == 2 ? 2000.0 : 1000.0; });
  const double probe_steps = static_cast<double>(q.probe_steps());
  EXPECT_EQ(q.steps_on(1), q.probe_steps());
  EXPECT_NEAR(q.overhead(), (probe_steps / 1000.0 + (20000 - probe_steps) / 2000.0) / 10.0 - 1.0, 1e-12);
  // a run that ends inside a probe is still set against the count it settled on: the busy
  // core, 10 steps into the probe of two threads after the switch (300 + 150 + 1000 + 10)
  ThreadGovernor mid(2);
  drive(mid, 1460, [](int t) { return t == 2 ? 400.0 : 1000.0; });
  ASSERT_EQ(mid.threads(), 2);
  ASSERT_EQ(mid.settled(), 1);
  EXPECT_NEAR(mid.overhead(), (310 / 400.0 + 1150 / 1000.0) / 1.46 - 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(ThreadGovernor(1).overhead()));
  EXPECT_TRUE(std::isnan(ThreadGovernor(2).overhead()));  // nothing reported yet
}

TEST(ThreadGovernor, AFirstProbeOfFewerThreadsThatLosesNarrowlyIsRetriedAfterOneChunk) {
  // beside a busy loop: two threads at 1200 steps/s; the first probe of one thread meets the
  // scheduler's start (1100: a narrow loss), every later one runs at 1680
  ThreadGovernor g(2);
  int one_thread_reports = 0;
  drive(g, 1600, [&](int t) { return t == 2 ? 1200.0 : (++one_thread_reports <= 2 ? 1100.0 : 1680.0); });
  EXPECT_EQ(g.threads(), 1);  // 300 + 150 + 1000 + 150: retried after one chunk, not two
  EXPECT_EQ(g.switches(), 1);
  // a narrow loss that persists is retried once, then the stretch doubles: probes at 300,
  // 1450, 3600 and 7750 in 10 000 steps
  ThreadGovernor near(2);
  drive(near, 10000, [](int t) { return t == 2 ? 1200.0 : 1100.0; });
  EXPECT_EQ(near.threads(), 2);
  EXPECT_EQ(near.probes(), 4);
}

TEST(ThreadGovernor, TheRetryGoesDownAgainAfterOneChunkBetweenCountsAndAfterALongStretch) {
  // up to three threads: three are slowed by a load (600 steps/s), two run at 1000, one at
  // 1100 except at its first probe (950: a narrow loss).  300 on three, the probe of two wins;
  // on two, probes alternate: three first (0.6 of two: a far loss, the stretch 1000 -> 4000),
  // then one, which loses narrowly.  Its retry must go down again (not to three, the
  // alternation's turn) and come one chunk later, not a 4000-step stretch later: the switch
  // to one thread after 300 + 150 + 1000 + 40 + 4000 + 150 + 1000 + 150 steps.
  ThreadGovernor g(3);
  int one_thread_reports = 0;
  auto rate = [&](int t) {
    if (t == 3) return 600.0;
    if (t == 2) return 1000.0;
    return ++one_thread_reports <= 2 ? 950.0 : 1100.0;
  };
  drive(g, 6790, rate);
  EXPECT_EQ(g.threads(), 1);
  EXPECT_EQ(g.switches(), 2);
  EXPECT_EQ(g.probes(), 4);
}

TEST(ThreadGovernor, ReturnsToAllThreadsWhenTheLoadLeaves) {
  ThreadGovernor g(2);
  drive(g, 5000, [](int t) { return t == 2 ? 600.0 : 1000.0; });
  ASSERT_EQ(g.threads(), 1);
  // the load is gone: two threads are faster again; one thread's speed did not change, so
  // only the backed-off probes find it (at most max_run_steps + a probe later)
  drive(g, 40000, [](int t) { return t == 2 ? 2000.0 : 1000.0; });
  EXPECT_EQ(g.threads(), 2);
}

TEST(ThreadGovernor, AFallOnOneThreadDoesNotRestartTheProbes) {
  ThreadGovernor g(2);
  drive(g, 5000, [](int t) { return t == 2 ? 600.0 : 1000.0; });
  ASSERT_EQ(g.threads(), 1);
  const long before = g.probes();
  // a second load arrives: one thread halves, two threads are slower still; probing two
  // threads cannot gain, so only the backed-off probes run (5000 to 45000: at most 4)
  drive(g, 40000, [](int t) { return t == 2 ? 300.0 : 500.0; });
  EXPECT_EQ(g.threads(), 1);
  EXPECT_LE(g.probes() - before, 4);
}

TEST(ThreadGovernor, ARiseOnOneThreadProbesAtOnce) {
  ThreadGovernor g(2);
  drive(g, 5000, [](int t) { return t == 2 ? 300.0 : 500.0; });
  ASSERT_EQ(g.threads(), 1);
  // the loads leave: one thread doubles, and two are faster still; the rise restarts the
  // probing, so two threads are back within a chunk and a probe
  drive(g, 1200, [](int t) { return t == 2 ? 2000.0 : 1000.0; });
  EXPECT_EQ(g.threads(), 2);
}

TEST(ThreadGovernor, ClimbsToTheFastestCountOfMany) {
  ThreadGovernor g(4);
  // four threads on a machine with three free cores: three is fastest
  const double rate[5] = {0, 1000, 1900, 2700, 1500};
  drive(g, 200000, [&](int t) { return rate[t]; });
  EXPECT_EQ(g.threads(), 3);
}

TEST(ThreadGovernor, OneThreadNeverProbes) {
  ThreadGovernor g(1);
  drive(g, 100000, [](int) { return 1000.0; });
  EXPECT_EQ(g.threads(), 1);
  EXPECT_EQ(g.probes(), 0);
}

TEST(SpinSleepBarrier, EveryThreadSeesEveryWriteOfTheRoundBefore) {
  constexpr int kThreads = 3, kRounds = 3000;
  SpinSleepBarrier b(kThreads);
  std::vector<long> slot(kThreads, 0);
  std::atomic<int> bad{0};
  std::vector<std::thread> ts;
  for (int t = 0; t < kThreads; ++t)
    ts.emplace_back([&, t] {
      for (int r = 1; r <= kRounds; ++r) {
        slot[static_cast<std::size_t>(t)] = r;  // plain writes, ordered by the barrier
        b.arrive_and_wait();
        for (int u = 0; u < kThreads; ++u)
          if (slot[static_cast<std::size_t>(u)] != r) ++bad;
        b.arrive_and_wait();  // nobody writes round r+1 before everyone has read round r
      }
    });
  for (std::thread& t : ts) t.join();
  EXPECT_EQ(bad.load(), 0);
}

TEST(ThreadGovernor, SwitchingThreadCountsMidRunChangesNoBit) {
  World a = scarp::testing::pile(1, 60, 40);
  a.step(3000);
  World b = scarp::testing::pile(2, 60, 40);
  ThreadGovernor::Options o;
  o.run_steps = 40;  // probe every few dozen steps: many switches of the lane count
  o.probe_steps = 15;
  o.max_run_steps = 80;
  o.margin = -1.0;  // every probe wins: the count alternates between 2 and 1
  b.set_thread_governor(ThreadGovernor(2, o));
  b.step(3000);
  EXPECT_GT(b.thread_governor().switches(), 10);
  EXPECT_EQ(a.state_hash(), b.state_hash());
}
