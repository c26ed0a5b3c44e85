// Internal: memory for the big arrays of a fit (band, knots, coefficients). Large blocks come
// straight from the kernel as anonymous mappings that ask for transparent huge pages, which
// fault 512 times less often than 4 KiB pages: on virtual machines page faults can cost more
// than the whole LU. Small blocks come from calloc. Either way the memory is zeroed.
#pragma once

#include <cstddef>
#include <vector>

namespace bspline::detail {

void* allocate_zeroed(std::size_t bytes);
void deallocate(void* p, std::size_t bytes) noexcept;

// Asks for transparent huge pages over the whole 2 MiB pages inside [p, p + bytes), memory that
// someone else mapped (a Vulkan driver's host-visible allocation) and that nothing has touched
// yet. A hint only: where the kernel refuses (a device mapping, no THP), nothing changes.
void advise_huge_pages(void* p, std::size_t bytes) noexcept;

// A std::allocator replacement over allocate_zeroed.
template <typename T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() noexcept = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(allocate_zeroed(n * sizeof(T))); }
  void deallocate(T* p, std::size_t n) noexcept { detail::deallocate(p, n * sizeof(T)); }
  template <typename U>
  bool operator==(const HugePageAllocator<U>&) const noexcept {
    return true;
  }
};

// The vector type of the core's big arrays.
template <typename T>
using Vector = std::vector<T, HugePageAllocator<T>>;

// A fixed-size array of zeroed doubles (no value-initialization pass: the memory is zero).

class ZeroedArray {
 public:
  ZeroedArray() = default;
  explicit ZeroedArray(std::size_t count);
  ZeroedArray(ZeroedArray&& other) noexcept;
  ZeroedArray& operator=(ZeroedArray&& other) noexcept;
  ZeroedArray(const ZeroedArray&) = delete;
  ZeroedArray& operator=(const ZeroedArray&) = delete;
  ~ZeroedArray();

  double* data() noexcept { return data_; }
  const double* data() const noexcept { return data_; }
  std::size_t size() const noexcept { return size_; }
  double& operator[](std::size_t i) noexcept { return data_[i]; }
  double operator[](std::size_t i) const noexcept { return data_[i]; }

 private:
  double* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace bspline::detail
