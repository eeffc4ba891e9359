#include "api/api_context.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <thread>

namespace cleanmap::api {
namespace {

using std::chrono::seconds;

TEST(SiteModelCacheTest, ASlowBuildStallsOnlyRequestsForItsOwnSite) {
  std::promise<void> release;
  const std::shared_future<void> released = release.get_future().share();
  std::atomic<int> builds{0};
  SiteModelCache cache([&](const std::string& site) {
    ++builds;
    if (site == "slow") released.wait();
    planning::SiteModel model;
    model.site.id = site;
    model.data_version = 1;
    return model;
  });
  auto slow = std::async(std::launch::async, [&] { return cache.Get("slow", 1); });
  while (builds.load() == 0) std::this_thread::yield();  // the slow build is under way
  auto again = std::async(std::launch::async, [&] { return cache.Get("slow", 1); });
  auto fast = std::async(std::launch::async, [&] { return cache.Get("fast", 1); });
  ASSERT_EQ(fast.wait_for(seconds(10)), std::future_status::ready)
      << "planning for one site waited for another site's build";
  EXPECT_EQ(fast.get()->site.id, "fast");
  EXPECT_EQ(again.wait_for(std::chrono::milliseconds(50)), std::future_status::timeout);
  release.set_value();
  EXPECT_EQ(slow.get()->site.id, "slow");
  EXPECT_EQ(again.get(), cache.Get("slow", 1));  // one build, shared
  EXPECT_EQ(builds.load(), 2);
  // A newer data version builds again.
  EXPECT_EQ(cache.Get("fast", 2)->data_version, 1);
  EXPECT_EQ(builds.load(), 3);
}

}  // namespace
}  // namespace cleanmap::api
