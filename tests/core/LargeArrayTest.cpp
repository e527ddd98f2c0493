// Big uninitialised buffers: mapped, aligned for huge pages, writable end to end, moved without copies.
#include <gtest/gtest.h>

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include "taws/core/LargeArray.h"

namespace taws {
namespace {

TEST(LargeArray, SmallAndHugePageSizedArraysHoldWhatIsWritten) {
  for (const std::size_t count : {std::size_t(1), std::size_t(1000), std::size_t(3) << 20}) {
    LargeArray<std::uint32_t> a(count);
    ASSERT_EQ(a.size(), count);
    ASSERT_NE(a.data(), nullptr);
    std::iota(a.data(), a.data() + count, 7u);
    EXPECT_EQ(a[0], 7u);
    EXPECT_EQ(a[count - 1], std::uint32_t(count - 1 + 7));
  }
  // At least 2 MiB: the start is aligned to a huge page.
  LargeArray<float> big(std::size_t(1) << 20);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(big.data()) % (std::uintptr_t(2) << 20), 0u);
}

// Pages of the array the kernel has backed with memory.
std::size_t resident_pages(const void* data, std::size_t bytes) {
  const auto page = std::size_t(::sysconf(_SC_PAGESIZE));
  std::vector<unsigned char> in((bytes + page - 1) / page);
  if (::mincore(const_cast<void*>(data), bytes, in.data()) != 0) return 0;
  std::size_t count = 0;
  for (unsigned char c : in) count += c & 1u;
  return count;
}

TEST(LargeArray, PopulateFaultsInEveryPageAndKeepsTheArrayWritable) {
  const auto page = std::size_t(::sysconf(_SC_PAGESIZE));
  // One page, less than a huge page, and more than one 16 MiB stretch, on all threads and on this one.
  for (const FaultIn how : {FaultIn::parallel, FaultIn::on_this_thread}) {
    for (const std::size_t count : {std::size_t(10), std::size_t(300000), (std::size_t(5) << 20) + 12345}) {
      LargeArray<float> a(count);
      const std::size_t bytes = count * sizeof(float), pages = (bytes + page - 1) / page;
      if (!a.populate(how)) GTEST_SKIP() << "this kernel cannot fault pages in without writing them (Linux < 5.14)";
      EXPECT_EQ(resident_pages(a.data(), bytes), pages) << count << " floats";
      std::fill(a.data(), a.data() + count, 2.5f);
      EXPECT_EQ(a[count - 1], 2.5f);
    }
  }
  LargeArray<float> none;
  EXPECT_TRUE(none.populate());  // nothing mapped: nothing to do
  EXPECT_TRUE(none.empty());
}

TEST(LargeArray, PopulateKeepsWhatIsAlreadyWritten) {
  // The all-pairs sources publish rows while one thread still faults the rest in.
  const std::size_t count = (std::size_t(5) << 20) + 12345;
  LargeArray<float> a(count);
  for (std::size_t i = 0; i < count; i += 1024) a[i] = float(i);
  if (!a.populate(FaultIn::on_this_thread)) GTEST_SKIP() << "this kernel cannot fault pages in without writing them";
  ASSERT_TRUE(a.populate());
  std::size_t kept = 0;
  for (std::size_t i = 0; i < count; i += 1024) kept += a[i] == float(i);
  EXPECT_EQ(kept, (count + 1023) / 1024);
}

TEST(LargeArray, EmptyByDefaultAndForZeroElements) {
  LargeArray<float> none;
  EXPECT_TRUE(none.empty());
  LargeArray<float> zero(0);
  EXPECT_TRUE(zero.empty());
  EXPECT_EQ(zero.data(), nullptr);
}

TEST(LargeArray, MovingHandsOverTheMemory) {
  LargeArray<int> a(5000);
  a[4999] = 42;
  int* data = a.data();
  LargeArray<int> b(std::move(a));
  EXPECT_TRUE(a.empty());
  EXPECT_EQ(b.data(), data);
  EXPECT_EQ(b[4999], 42);
  LargeArray<int> c(10);
  c = std::move(b);
  EXPECT_EQ(c.data(), data);
  EXPECT_EQ(c.size(), 5000u);
}

}  // namespace
}  // namespace taws
