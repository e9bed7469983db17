// A run beside a busy process (issue 14): the busy process is pinned to the second core and
// the run's two OpenMP threads one per core, so the thread on the shared core gets about half
// of it.  The run must notice: either it drops to one thread, or its lanes give the slowed
// thread clearly less work.  What it chose is asserted, never how fast it ran.  Registered
// with RUN_SERIAL: another test on the first core would load both.
#include <gtest/gtest.h>

#include <omp.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <vector>

#include "engine/world.h"
#include "engine/physics_util.h"

using namespace scarp;

namespace {

// Pins OpenMP thread t of a 2-thread team to CPU t (cpus = nullptr: back to `all`).
void pin_team(const cpu_set_t* all) {
#pragma omp parallel num_threads(2)
  {
    cpu_set_t m;
    CPU_ZERO(&m);
    if (all) {
      m = *all;
    } else {
      CPU_SET(omp_get_thread_num(), &m);
    }
    pthread_setaffinity_np(pthread_self(), sizeof m, &m);
  }
}

// One try: a fresh pile stepped beside the busy child.  True when the run noticed.
bool one_try(const cpu_set_t& mask, int attempt) {
  const pid_t busy = fork();
  if (busy < 0) return false;
  if (busy == 0) {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(1, &one);
    sched_setaffinity(0, sizeof one, &one);
    alarm(120);  // never outlive the test
    volatile unsigned long k = 0;
    for (;;) k = static_cast<unsigned long>(k) + 1;  // (a volatile read, then a write)
  }
  pin_team(nullptr);
  World w = scarp::testing::pile(2, 100, 60);
  w.step(12000);
  pin_team(&mask);
  const std::vector<std::size_t> lanes = w.lane_sizes();
  const int chosen = w.threads_in_use();
  kill(busy, SIGKILL);
  waitpid(busy, nullptr, 0);
  std::printf("  try %d: threads in use %d, lanes", attempt, chosen);
  for (const std::size_t n : lanes) std::printf(" %zu", n);
  std::printf(", %ld probes, %ld switches\n", w.thread_governor().probes(),
              w.thread_governor().switches());
  if (chosen == 1) return lanes.size() == 1u;
  return lanes.size() == 2u &&
         static_cast<double>(lanes[1]) < 0.8 * static_cast<double>(lanes[0]);
}

}  // namespace

// The host's own scheduler decides how much of the shared core the run's thread gets (a
// virtual machine's neighbours take their share too), so one try can meet a moment where the
// load did not bite; three tries that all miss cannot.  Left out of the sanitized run, whose
// 2-10x slower steps leave the governor too few chunks to settle in (test.sh).
TEST(ThreadGovernor, ALoadedCoreGetsLessWorkOrIsDropped) {
  cpu_set_t mask;
  CPU_ZERO(&mask);
  if (sched_getaffinity(0, sizeof mask, &mask) != 0 || CPU_COUNT(&mask) < 2 ||
      !CPU_ISSET(0, &mask) || !CPU_ISSET(1, &mask))
    GTEST_SKIP() << "needs CPUs 0 and 1";
  bool noticed = false;
  for (int attempt = 1; attempt <= 3 && !noticed; ++attempt) noticed = one_try(mask, attempt);
  EXPECT_TRUE(noticed) << "in three tries the thread on the loaded core kept as much work as "
                          "the free one and the run kept both threads";
}
