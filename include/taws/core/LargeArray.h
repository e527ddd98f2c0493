#pragma once
// An uninitialised array of trivially copyable values for big buffers (the
// all-pairs matrix): mapped straight from the kernel and, where the kernel
// offers transparent huge pages, backed by 2 MiB pages. A 100 MB matrix on 4 KiB
// pages takes 25 000 page faults before the first cost is written; on huge
// pages about 50. The caller writes every element before reading it;
// populate() faults the pages in beforehand.
#include <cstddef>
#include <type_traits>
#include <utility>

namespace taws {

// Who faults the pages in: all threads, or only the calling one (from inside
// a parallel region, where nested parallelism would only get in the way).
enum class FaultIn { parallel, on_this_thread };

namespace detail {
// Returns page-aligned memory of at least `bytes` (nullptr for 0); throws Error when the mapping fails.
void* map_large(std::size_t bytes, std::size_t* mapped);
void unmap_large(void* data, std::size_t mapped) noexcept;
// Faults in every page of a mapping from map_large without changing its
// contents, 16 MiB per task when `parallel`; false where the kernel cannot.
bool populate_large(void* data, std::size_t mapped, bool parallel);
}  // namespace detail

template <class T>
class LargeArray {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);

 public:
  LargeArray() = default;
  explicit LargeArray(std::size_t count) {
    std::size_t mapped = 0;
    data_ = static_cast<T*>(detail::map_large(count * sizeof(T), &mapped));
    size_ = count;
    mapped_ = mapped;
  }
  LargeArray(LargeArray&& o) noexcept
      : data_(std::exchange(o.data_, nullptr)),
        size_(std::exchange(o.size_, 0)),
        mapped_(std::exchange(o.mapped_, 0)) {}
  LargeArray& operator=(LargeArray&& o) noexcept {
    if (this != &o) {
      detail::unmap_large(data_, mapped_);
      data_ = std::exchange(o.data_, nullptr);
      size_ = std::exchange(o.size_, 0);
      mapped_ = std::exchange(o.mapped_, 0);
    }
    return *this;
  }
  LargeArray(const LargeArray&) = delete;
  LargeArray& operator=(const LargeArray&) = delete;
  ~LargeArray() { detail::unmap_large(data_, mapped_); }

  // Faults every page in now, as a write would, without changing the
  // contents, so it may run while other threads write the array. Threads
  // that then write rows scattered over the array (the all-pairs sources) no
  // longer stall on one another's faults in the same huge page. Returns false
  // where the kernel cannot (Linux before 5.14): the pages then fault in on
  // first touch.
  bool populate(FaultIn how = FaultIn::parallel) {
    return detail::populate_large(data_, mapped_, how == FaultIn::parallel);
  }

  T* data() { return data_; }
  const T* data() const { return data_; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }

 private:
  T* data_ = nullptr;
  std::size_t size_ = 0;
  std::size_t mapped_ = 0;
};

}  // namespace taws
