#include "engine/core/worker_thread.h"

#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

namespace heed {
namespace {

TEST(WorkerThread, RunsEveryJobOnItsOneOwnThread) {
  WorkerThread worker;
  std::thread::id first, ran;
  int sum = 0;
  for (int i = 1; i <= 50; ++i) {
    worker.Post([&, i] {
      ran = std::this_thread::get_id();
      sum += i;
    });
    worker.Wait();
    if (i == 1) first = ran;
    EXPECT_EQ(ran, first);  // the same long-lived thread every time
    EXPECT_EQ(sum, i * (i + 1) / 2);
  }
  EXPECT_NE(first, std::this_thread::get_id());
}

TEST(WorkerThread, RethrowsAJobsExceptionAndKeepsWorking) {
  WorkerThread worker;
  worker.Post([] { throw std::runtime_error("camera 1 broke"); });
  try {
    worker.Wait();
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "camera 1 broke");
  }
  bool ran = false;
  worker.Post([&] { ran = true; });
  EXPECT_NO_THROW(worker.Wait());
  EXPECT_TRUE(ran);
  worker.Post([] {});
  EXPECT_THROW(worker.Post([] {}), std::logic_error);  // the first not waited for
  worker.Wait();
}

}  // namespace
}  // namespace heed
