// vmtest-rt: what the daemon's rt.enforce start-up needs works in the guest:
// mlockall, SCHED_FIFO for the process and for a thread created with explicit
// scheduling attributes, each read back rather than trusted.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

namespace {
long vm_locked_kb() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmLck:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}
}  // namespace

TEST(Realtime, MlockallLocksMemory) {
  ASSERT_EQ(::mlockall(MCL_CURRENT | MCL_FUTURE), 0) << std::strerror(errno);
  EXPECT_GT(vm_locked_kb(), 1000) << "VmLck in /proc/self/status";
  ::munlockall();
}

TEST(Realtime, ProcessGetsSchedFifo) {
  sched_param p{};
  p.sched_priority = 80;
  ASSERT_EQ(::sched_setscheduler(0, SCHED_FIFO, &p), 0) << std::strerror(errno);
  EXPECT_EQ(::sched_getscheduler(0), SCHED_FIFO);
  sched_param back{};
  ASSERT_EQ(::sched_getparam(0, &back), 0);
  EXPECT_EQ(back.sched_priority, 80);
  p.sched_priority = 0;
  ::sched_setscheduler(0, SCHED_OTHER, &p);
}

TEST(Realtime, ThreadWithExplicitFifoAttributes) {
  pthread_attr_t a;
  pthread_attr_init(&a);
  ASSERT_EQ(pthread_attr_setinheritsched(&a, PTHREAD_EXPLICIT_SCHED), 0);
  ASSERT_EQ(pthread_attr_setschedpolicy(&a, SCHED_FIFO), 0);
  sched_param p{};
  p.sched_priority = 85;
  ASSERT_EQ(pthread_attr_setschedparam(&a, &p), 0);
  struct Seen {
    int policy = -1;
    int priority = -1;
  } seen;
  pthread_t t;
  const int rc = pthread_create(
      &t, &a,
      [](void* arg) -> void* {
        auto* s = static_cast<Seen*>(arg);
        sched_param q{};
        pthread_getschedparam(pthread_self(), &s->policy, &q);
        s->priority = q.sched_priority;
        return nullptr;
      },
      &seen);
  pthread_attr_destroy(&a);
  ASSERT_EQ(rc, 0) << std::strerror(rc);
  pthread_join(t, nullptr);
  EXPECT_EQ(seen.policy, SCHED_FIFO);
  EXPECT_EQ(seen.priority, 85);
}
