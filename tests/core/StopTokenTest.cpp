// The stop token every long operation takes: deadlines, external requests and
// call budgets, combined by value; the cause it reports; what stopped work throws.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "taws/core/StopToken.h"

namespace taws {
namespace {

TEST(StopToken, ADefaultTokenNeverStops) {
  const StopToken t;
  EXPECT_FALSE(t.stop_requested());
  EXPECT_EQ(t.cause(), StopCause::none);
  EXPECT_FALSE(t.finite());
  EXPECT_GT(t.remaining(), 1e299);
  EXPECT_NO_THROW(t.throw_if_stopped());
}

TEST(StopToken, ASourceStopsEveryTokenMadeFromItAndItsCopies) {
  const StopSource source;
  const StopToken a = source.token();
  const StopToken b = StopToken::after(100).with_source(source);
  const StopSource copy = source;
  EXPECT_FALSE(a.stop_requested());
  copy.request_stop();
  EXPECT_TRUE(a.interrupted());
  EXPECT_TRUE(b.interrupted());
  EXPECT_EQ(b.cause(), StopCause::requested);
  EXPECT_EQ(b.remaining(), 0.0);
  try {
    a.throw_if_stopped();
    FAIL();
  } catch (const Interrupted& e) {
    EXPECT_EQ(e.cause(), StopCause::requested);
    EXPECT_STREQ(e.what(), "interrupted");  // an Error, so that callers printing errors need nothing new
  }
}

TEST(StopToken, TheEarlierDeadlineWinsAndADeadlineIsNotARequest) {
  const StopToken late = StopToken::after(100);
  const StopToken early = late.with_timeout(0.02);
  EXPECT_LT(early.remaining(), 0.05);
  EXPECT_GT(late.with_timeout(500).remaining(), 99);  // a later deadline does not extend an earlier one
  std::this_thread::sleep_for(std::chrono::milliseconds(40));
  EXPECT_TRUE(early.stop_requested());
  EXPECT_FALSE(early.interrupted());
  EXPECT_EQ(early.cause(), StopCause::deadline);
  EXPECT_FALSE(late.stop_requested());
  EXPECT_FALSE(early.without_deadline().stop_requested());
  EXPECT_THROW(early.throw_if_stopped(), Interrupted);
}

TEST(StopToken, ACallBudgetIsSharedByCopiesAndDroppedOnRequest) {
  const StopToken t = StopToken().with_call_limit(2);
  const StopToken copy = t;
  t.count_call();
  EXPECT_FALSE(copy.stop_requested());
  copy.count_call();
  EXPECT_EQ(t.calls(), 2u);
  EXPECT_EQ(t.cause(), StopCause::call_limit);
  EXPECT_FALSE(t.without_call_limit().stop_requested());
  EXPECT_FALSE(StopToken().with_call_limit(0).without_call_limit().stop_requested());
}

TEST(StopToken, CombinedTokensStopOnEitherSideAndKeepEverySource) {
  const StopSource a, b;
  const StopToken joined = a.token().with_timeout(100).combined(b.token().with_timeout(0.01));
  EXPECT_LT(joined.remaining(), 0.02);
  b.request_stop();
  EXPECT_TRUE(joined.interrupted());
  const StopSource c;
  const StopToken other = c.token().combined(a.token()).combined(a.token());  // the same source once
  c.request_stop();
  EXPECT_TRUE(other.interrupted());
}

TEST(StopToken, ARequestFromAnotherThreadIsSeen) {
  const StopSource source;
  const StopToken t = source.token();
  std::thread other([source] {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    source.request_stop();
  });
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!t.stop_requested() && std::chrono::steady_clock::now() < until) std::this_thread::yield();
  other.join();
  EXPECT_TRUE(t.stop_requested());
}

}  // namespace
}  // namespace taws
