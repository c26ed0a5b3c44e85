#include "bspline/detail/memory.hpp"

#include <cstdint>
#include <cstdlib>
#include <new>
#include <utility>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace bspline::detail {
namespace {
constexpr std::size_t mapping_threshold = std::size_t{1} << 20;  // bytes
constexpr std::size_t huge_page = std::size_t{2} << 20;

// x rounded up to a whole number of huge pages.
std::uintptr_t round_up(std::uintptr_t x) { return (x + huge_page - 1) / huge_page * huge_page; }
}  // namespace

void* allocate_zeroed(std::size_t bytes) {
#if defined(__linux__)
  if (bytes >= mapping_threshold) {
    // Huge pages need a 2 MiB aligned address, which mmap does not promise: map one huge page
    // more and give back the unaligned ends.
    const std::size_t rounded = round_up(bytes);
    void* mapped = ::mmap(nullptr, rounded + huge_page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (mapped == MAP_FAILED) throw std::bad_alloc();
    const auto start = reinterpret_cast<std::uintptr_t>(mapped);
    const std::uintptr_t aligned = round_up(start);
    if (aligned > start) ::munmap(mapped, aligned - start);
    if (const std::size_t tail = huge_page - (aligned - start); tail > 0) {
      ::munmap(reinterpret_cast<void*>(aligned + rounded), tail);
    }
    void* p = reinterpret_cast<void*>(aligned);
    ::madvise(p, rounded, MADV_HUGEPAGE);  // a hint: without THP the pages are just smaller
    return p;
  }
#endif
  void* p = std::calloc(bytes == 0 ? 1 : bytes, 1);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

void deallocate(void* p, std::size_t bytes) noexcept {
  if (p == nullptr) return;
#if defined(__linux__)
  if (bytes >= mapping_threshold) {
    ::munmap(p, round_up(bytes));
    return;
  }
#endif
  std::free(p);
}

void advise_huge_pages(void* p, std::size_t bytes) noexcept {
#if defined(__linux__)
  const auto start = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t first = round_up(start);
  const std::uintptr_t last = (start + bytes) / huge_page * huge_page;
  if (p != nullptr && last > first) ::madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

ZeroedArray::ZeroedArray(std::size_t count)
    : data_(static_cast<double*>(allocate_zeroed(count * sizeof(double)))), size_(count) {}

ZeroedArray::ZeroedArray(ZeroedArray&& other) noexcept
    : data_(std::exchange(other.data_, nullptr)), size_(std::exchange(other.size_, 0)) {}

ZeroedArray& ZeroedArray::operator=(ZeroedArray&& other) noexcept {
  if (this != &other) {
    deallocate(data_, size_ * sizeof(double));
    data_ = std::exchange(other.data_, nullptr);
    size_ = std::exchange(other.size_, 0);
  }
  return *this;
}

ZeroedArray::~ZeroedArray() { deallocate(data_, size_ * sizeof(double)); }

}  // namespace bspline::detail
