#include "swc/core/parallel.h"

#include <gtest/gtest.h>

#include <numeric>
#include <stdexcept>
#include <vector>

namespace swc {
namespace {

TEST(ParallelFor, EveryTaskRunsExactlyOnceForAnyThreadCount) {
  for (int threads : {1, 2, 3, 8}) {
    std::vector<int> hits(1000, 0);
    parallel_for(hits.size(), threads, [&](std::size_t i, int) { hits[i] += 1; });
    EXPECT_EQ(std::accumulate(hits.begin(), hits.end(), 0), 1000) << threads;
    for (int h : hits) ASSERT_EQ(h, 1);
  }
}

TEST(ParallelFor, RethrowsTheTasksException) {
  EXPECT_THROW(parallel_for(100, 2,
                            [](std::size_t i, int) {
                              if (i == 37) throw std::runtime_error("task 37");
                            }),
               std::runtime_error);
}

TEST(ParallelFor, ZeroTasksIsANoOp) {
  bool ran = false;
  parallel_for(0, 4, [&](std::size_t, int) { ran = true; });
  EXPECT_FALSE(ran);
}

}  // namespace
}  // namespace swc
