/// The plan stage's worker pool: every index once per run, any thread count.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include "core/worker_pool.hpp"

namespace graspcell {
namespace {

TEST(WorkerPool, EveryIndexExactlyOncePerRun) {
  // Many short runs back to back: a worker late from one run must neither
  // run nor swallow an index of the next.
  for (size_t threads : {1u, 2u, 3u, 5u}) {
    WorkerPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    std::vector<std::atomic<int>> calls(64);
    for (int run = 0; run < 3000; ++run) {
      const size_t count = static_cast<size_t>(run % 17);
      for (auto& c : calls) c = 0;
      pool.run(count, [&](size_t i) { ++calls[i]; });
      for (size_t i = 0; i < calls.size(); ++i) ASSERT_EQ(calls[i].load(), i < count ? 1 : 0) << run << " " << i;
    }
  }
}

TEST(WorkerPool, RethrowsAfterEveryCallReturned) {
  WorkerPool pool(3);
  std::atomic<int> calls{0};
  EXPECT_THROW(pool.run(20,
                        [&](size_t i) {
                          ++calls;
                          if (i == 3) throw std::runtime_error("job 3");
                        }),
               std::runtime_error);
  EXPECT_EQ(calls.load(), 20);
  pool.run(5, [&](size_t) { ++calls; });  // still usable
  EXPECT_EQ(calls.load(), 25);
}

}  // namespace
}  // namespace graspcell
