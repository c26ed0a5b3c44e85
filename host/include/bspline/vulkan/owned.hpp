// One owner for a Vulkan handle: it holds the handle and the call that destroys it, and
// destroys it once. Movable, not copyable; a moved-from owner holds nothing. The library's
// objects (buffers, pipelines, fences, ...) are built from these, so their own moves are the
// defaults; what is adopted from a renderer is never put in one.
#pragma once

#include <vulkan/vulkan.h>

#include <utility>

namespace bspline::vulkan {

// A handle destroyed through its parent: vkDestroyFence(device, fence, nullptr), and likewise
// vkDestroyDebugUtilsMessengerEXT(instance, messenger, nullptr).
template <typename Handle, typename Parent = VkDevice>
class Owned {
 public:
  using Destroy = void(VKAPI_PTR*)(Parent, Handle, const VkAllocationCallbacks*);

  Owned() = default;
  Owned(Parent parent, Handle handle, Destroy destroy) noexcept : parent_(parent), handle_(handle), destroy_(destroy) {}
  Owned(Owned&& other) noexcept
      : parent_(other.parent_), handle_(std::exchange(other.handle_, Handle{})), destroy_(other.destroy_) {}
  Owned& operator=(Owned&& other) noexcept {
    Owned(std::move(other)).swap(*this);
    return *this;
  }
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;
  ~Owned() { reset(); }

  Handle get() const noexcept { return handle_; }
  explicit operator bool() const noexcept { return handle_ != Handle{}; }
  void reset() noexcept {
    if (handle_ != Handle{}) destroy_(parent_, std::exchange(handle_, Handle{}), nullptr);
  }
  void swap(Owned& other) noexcept {
    std::swap(parent_, other.parent_);
    std::swap(handle_, other.handle_);
    std::swap(destroy_, other.destroy_);
  }

 private:
  Parent parent_{};
  Handle handle_{};
  Destroy destroy_ = nullptr;
};

// A handle with no parent: vkDestroyInstance(instance, nullptr), vkDestroyDevice(device,
// nullptr). `before` (may be null) runs first, e.g. vkDeviceWaitIdle.
template <typename Handle>
class OwnedRoot {
 public:
  using Destroy = void(VKAPI_PTR*)(Handle, const VkAllocationCallbacks*);
  using Before = VkResult(VKAPI_PTR*)(Handle);

  OwnedRoot() = default;
  OwnedRoot(Handle handle, Destroy destroy, Before before = nullptr) noexcept
      : handle_(handle), destroy_(destroy), before_(before) {}
  OwnedRoot(OwnedRoot&& other) noexcept
      : handle_(std::exchange(other.handle_, Handle{})), destroy_(other.destroy_), before_(other.before_) {}
  OwnedRoot& operator=(OwnedRoot&& other) noexcept {
    OwnedRoot(std::move(other)).swap(*this);
    return *this;
  }
  OwnedRoot(const OwnedRoot&) = delete;
  OwnedRoot& operator=(const OwnedRoot&) = delete;
  ~OwnedRoot() { reset(); }

  Handle get() const noexcept { return handle_; }
  void reset() noexcept {
    if (handle_ == Handle{}) return;
    if (before_ != nullptr) before_(handle_);
    destroy_(std::exchange(handle_, Handle{}), nullptr);
  }
  void swap(OwnedRoot& other) noexcept {
    std::swap(handle_, other.handle_);
    std::swap(destroy_, other.destroy_);
    std::swap(before_, other.before_);
  }

 private:
  Handle handle_{};
  Destroy destroy_ = nullptr;
  Before before_ = nullptr;
};

}  // namespace bspline::vulkan
