#include <pmorph/internal/parallel.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

TEST(Parallel, EveryIndexOnceAndSameResultWithBothTags) {
  const std::size_t n = 100003;
  std::vector<double> seq(n), par(n);
  std::vector<std::atomic<int>> visits(n);
  auto f = [](std::size_t i) { return double(i) * 0.5 + 1.0 / double(i + 1); };
  ASSERT_TRUE(pmorph::internal::parallel_for_each_index<CGAL::Sequential_tag>(n, [&](std::size_t i) { seq[i] = f(i); }));
  ASSERT_TRUE(pmorph::internal::parallel_for_each_index<CGAL::Parallel_tag>(n, [&](std::size_t i) {
    par[i] = f(i);
    ++visits[i];
  }));
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(visits[i].load(), 1) << i;
    ASSERT_EQ(seq[i], par[i]) << i;
  }
}

TEST(Parallel, CallbackStopsTheLoop) {
  const std::size_t n = 1000000;
  std::atomic<std::size_t> processed{0};
  int calls = 0;
  bool finished = pmorph::internal::parallel_for_each_index<CGAL::Parallel_tag>(
      n,
      [&](std::size_t) {
        std::this_thread::sleep_for(std::chrono::microseconds(1));
        ++processed;
      },
      [&](double) { return ++calls < 2; });
  EXPECT_FALSE(finished);
  EXPECT_LT(processed.load(), n);
}

TEST(Parallel, ProgressReachesOne) {
  double last = 0;
  pmorph::internal::parallel_for_each_index<CGAL::Sequential_tag>(
      5000, [](std::size_t) {}, [&](double f) { last = f; return true; });
  EXPECT_DOUBLE_EQ(last, 1.0);
}
