#include "dispatcher.hpp"

#include <algorithm>
#include <limits>
#include <utility>
#include <string>

#include "bspline/error.hpp"

namespace bspline::vulkan::detail {
namespace {

// The shader's RUN (samples per invocation) for EvaluatorOptions::samples_per_invocation, 0
// being automatic. Where the device is a CPU (lavapipe), all of an invocation's code runs for
// every lane: a single curve's long run spends its one span search over 512 sorted samples. A
// batch keeps 32 there (longer runs spread a SIMD vector's lanes over several curves), and a
// GPU wants many invocations in flight and keeps 32.
std::uint32_t samples_per_invocation(std::uint32_t requested, VkPhysicalDeviceType type, bool batch) {
  if (requested > 0) return requested;
  return type == VK_PHYSICAL_DEVICE_TYPE_CPU && !batch ? 512 : 32;
}

const DeviceInfo& checked_device(const Context& context, Precision precision) {
  const DeviceInfo& info = context.info();
  if (precision == Precision::f64 && !info.float64) {
    throw VulkanError(Failure::unsupported,
                      "Vulkan device '" + info.name + "' has no shaderFloat64: it evaluates in float32 only");
  }
  return info;
}

EvaluatorOptions resolved(EvaluatorOptions options, const DeviceInfo& info, bool batch) {
  options.workgroup_size = std::clamp<std::uint32_t>(options.workgroup_size, 1, info.max_workgroup_size_x);
  options.samples_per_invocation = samples_per_invocation(options.samples_per_invocation, info.type, batch);
  return options;
}

}  // namespace

Dispatcher::Dispatcher(const Context& context, std::span<const Spline> splines, Precision precision,
                       EvaluatorOptions options, bool batch, Shader shader)
    : context_(&context),
      batch_(batch),
      options_(resolved(options, checked_device(context, precision), batch)),
      kernel_(context, precision, shader) {
  if (splines.empty()) throw Error(ErrorKind::parameter, "a batch needs at least one spline");
  DeviceSplines uploaded = upload_splines(context, splines, precision);
  curves_ = std::move(uploaded.curves);
  knots_ = std::move(uploaded.knots);
  coefficients_ = std::move(uploaded.coefficients);

  const VolkDeviceTable& vk = context.table();
  const VkDevice device = context.device();
  VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pool_info.queueFamilyIndex = context.queue_family();
  VkCommandPool pool = VK_NULL_HANDLE;
  check(vk.vkCreateCommandPool(device, &pool_info, nullptr, &pool), "vkCreateCommandPool");
  command_pool_ = Owned<VkCommandPool>(device, pool, vk.vkDestroyCommandPool);
  command_ = allocate_command();
  fence_ = create_fence();
}

std::size_t Dispatcher::max_dispatch_samples() const noexcept {
  const std::size_t groups = context_->info().max_workgroup_count_x;
  return std::min<std::size_t>(groups * options_.workgroup_size * options_.samples_per_invocation,
                               std::numeric_limits<std::uint32_t>::max());
}

void Dispatcher::check_samples(std::size_t samples, std::size_t limit, const std::string& what) {
  if (samples > limit) {
    throw Error(ErrorKind::parameter, what + " exceed one dispatch's " + std::to_string(limit) + " samples");
  }
}

std::int32_t Dispatcher::lanes(std::size_t samples, std::size_t intervals, bool uniform_grid) const {
  return interleaved_lanes(context_->info().subgroup_size, options_.workgroup_size, samples, intervals,
                           context_->info().type == VK_PHYSICAL_DEVICE_TYPE_CPU, uniform_grid);
}

DispatchShape Dispatcher::shape(bool tangents, std::int32_t lanes, std::size_t dispatch_samples,
                                std::size_t target_base) const {
  return {.tangents = tangents,
          .batch = batch_,
          .cpu_device = context_->info().type == VK_PHYSICAL_DEVICE_TYPE_CPU,
          .scalar_layout = context_->info().scalar_block_layout,
          .workgroup = static_cast<std::int32_t>(options_.workgroup_size),
          .run = static_cast<std::int32_t>(options_.samples_per_invocation),
          .lanes = lanes,
          .dispatch_samples = dispatch_samples,
          .target_base = target_base};
}

Bindings Dispatcher::bindings(VkDescriptorBufferInfo values, Window window, VkBuffer positions, VkBuffer curves,
                              VkBuffer group_curves) const {
  const VkBuffer knots = knots_.handle();
  auto whole = [&](VkBuffer buffer) {
    return VkDescriptorBufferInfo{buffer != VK_NULL_HANDLE ? buffer : knots, 0, VK_WHOLE_SIZE};
  };
  Bindings b{};
  b[BSPLINE_BINDING_KNOTS] = whole(knots);
  const VkDeviceSize real = real_size();
  b[BSPLINE_BINDING_COEFFICIENTS] = {coefficients_.handle(), window.begin * real,
                                     std::max<VkDeviceSize>((window.end - window.begin) * real, real)};
  b[BSPLINE_BINDING_POSITIONS] = whole(positions);
  b[BSPLINE_BINDING_VALUES] = values;
  b[BSPLINE_BINDING_CURVES] = whole(curves);
  b[BSPLINE_BINDING_GROUP_CURVES] = whole(group_curves);
  return b;
}

void Dispatcher::check_offset(VkDeviceSize offset) const {
  if (offset % real_size() != 0) {
    throw Error(ErrorKind::parameter, "buffer offset " + std::to_string(offset) + " is not a multiple of " +
                                          std::to_string(real_size()) + " bytes");
  }
}

Target Dispatcher::target(VkBuffer buffer, VkDeviceSize offset, VkDeviceSize end, Window window, VkBuffer curves,
                          VkBuffer group_curves) {
  const std::size_t real = real_size();
  const VkDeviceSize alignment = std::max<VkDeviceSize>(context_->info().min_storage_buffer_offset_alignment, 1);
  const VkDeviceSize base = offset / alignment * alignment;
  const VkDeviceSize range = std::max<VkDeviceSize>(end - base, real);
  const auto key = std::make_tuple(buffer, base, range, curves, window.begin);
  auto found = sets_.find(key);
  if (found == sets_.end()) {
    VkDescriptorSet set = VK_NULL_HANDLE;
    if (!spare_.empty()) {
      set = spare_.back();
      spare_.pop_back();
    } else {
      set = kernel_.allocate_set();
    }
    kernel_.write_set(set, bindings({buffer, base, range}, window, VK_NULL_HANDLE, curves, group_curves));
    found = sets_.emplace(key, set).first;
  }
  return {found->second, static_cast<std::size_t>((offset - base) / real)};
}

void Dispatcher::forget(VkBuffer buffer) {
  for (auto it = sets_.begin(); it != sets_.end();) {
    if (std::get<0>(it->first) == buffer || std::get<3>(it->first) == buffer) {
      spare_.push_back(it->second);
      it = sets_.erase(it);
    } else {
      ++it;
    }
  }
}

void Dispatcher::record(VkCommandBuffer command, VkDescriptorSet set, const Dispatch& dispatch,
                        const RecordBarriers& barriers) {
  record_barrier(context_->table(), command, barriers.before, true);
  kernel_.record_dispatch(command, set, dispatch);
  record_barrier(context_->table(), command, barriers.after, false);
}

void Dispatcher::run_once(const std::function<void(VkCommandBuffer, const RecordBarriers&)>& body) {
  detail::run_once(*context_, command_, fence_.get(), body);
}

VkCommandBuffer Dispatcher::allocate_command() {
  VkCommandBufferAllocateInfo allocate{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  allocate.commandPool = command_pool_.get();
  allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  allocate.commandBufferCount = 1;
  VkCommandBuffer command = VK_NULL_HANDLE;
  check(context_->table().vkAllocateCommandBuffers(context_->device(), &allocate, &command),
        "vkAllocateCommandBuffers");
  return command;
}

Owned<VkFence> Dispatcher::create_fence() const {
  VkFenceCreateInfo info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence fence = VK_NULL_HANDLE;
  check(context_->table().vkCreateFence(context_->device(), &info, nullptr, &fence), "vkCreateFence");
  return Owned<VkFence>(context_->device(), fence, context_->table().vkDestroyFence);
}

}  // namespace bspline::vulkan::detail
