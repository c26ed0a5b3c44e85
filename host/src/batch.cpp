#include "bspline/vulkan/batch.hpp"

#include <algorithm>
#include <limits>
#include <string>
#include <utility>

#include "bspline/error.hpp"
#include "kernel.hpp"

namespace bspline::vulkan {
namespace {

Error parameter(const std::string& message) { return Error(ErrorKind::parameter, message); }

}  // namespace

BatchPlan::BatchPlan(BatchPlan&& other) noexcept
    : batch_(std::exchange(other.batch_, nullptr)),
      ints_(std::move(other.ints_)),
      reals_(std::move(other.reals_)),
      placement_(std::move(other.placement_)),
      samples_(other.samples_),
      order_(other.order_),
      tangents_(other.tangents_),
      extrapolation_(other.extrapolation_),
      intervals_(other.intervals_),
      lanes_(other.lanes_),
      dispatch_samples_(other.dispatch_samples_),
      sets_(std::exchange(other.sets_, {})) {
  if (batch_ != nullptr) std::replace(batch_->plans_.begin(), batch_->plans_.end(), &other, this);
}

BatchPlan::~BatchPlan() {
  if (batch_ == nullptr) return;
  for (const auto& [key, set] : sets_) batch_->spare_sets_.push_back(set);
  std::erase(batch_->plans_, this);
}

Batch::Batch(const Context& context, std::span<const Spline> splines, Precision precision, EvaluatorOptions options)
    : context_(&context),
      precision_(precision),
      options_(options),
      real_size_(precision == Precision::f64 ? sizeof(double) : sizeof(float)) {
  if (splines.empty()) throw parameter("a batch needs at least one spline");
  const DeviceInfo& info = context.info();
  if (precision == Precision::f64 && !info.float64) {
    throw VulkanError(Failure::unsupported,
                      "Vulkan device '" + info.name + "' has no shaderFloat64: use --precision f32");
  }
  options_.workgroup_size = std::clamp<std::uint32_t>(options_.workgroup_size, 1, info.max_workgroup_size_x);
  options_.samples_per_invocation = detail::samples_per_invocation(options_.samples_per_invocation, info.type, true);
  std::vector<double> knots, coefficients;
  for (const Spline& spline : splines) {
    curves_.push_back({spline.degree(), spline.dimension(), spline.intervals(), knots.size(), coefficients.size(),
                       spline.domain_begin(), spline.domain_end(), spline.periodic()});
    knots.insert(knots.end(), spline.knots().begin(), spline.knots().end());
    coefficients.insert(coefficients.end(), spline.coefficients().begin(), spline.coefficients().end());
    one_degree_ = one_degree_ && spline.degree() == splines.front().degree();
    one_dimension_ = one_dimension_ && spline.dimension() == splines.front().dimension();
    max_degree_ = std::max(max_degree_, spline.degree());
    max_dimension_ = std::max(max_dimension_, spline.dimension());
    any_periodic_ = any_periodic_ || spline.periodic();
  }
  if (std::max(knots.size(), coefficients.size()) > std::numeric_limits<std::uint32_t>::max()) {
    throw parameter("the batch's knots and coefficients exceed 2^32 values");
  }
  const VolkDeviceTable& vk = context.table();
  try {
    knots_ = detail::upload(context, precision, knots);
    coefficients_ = detail::upload(context, precision, coefficients);
    kernel_ = std::make_unique<detail::Kernel>(context, precision, Kernel::evaluate);
    VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pool_info.queueFamilyIndex = context.queue_family();
    check(vk.vkCreateCommandPool(context.device(), &pool_info, nullptr, &command_pool_), "vkCreateCommandPool");
    VkCommandBufferAllocateInfo allocate{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    allocate.commandPool = command_pool_;
    allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    allocate.commandBufferCount = 1;
    check(vk.vkAllocateCommandBuffers(context.device(), &allocate, &command_), "vkAllocateCommandBuffers");
    VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    check(vk.vkCreateFence(context.device(), &fence_info, nullptr, &fence_), "vkCreateFence");
  } catch (...) {
    release();
    throw;
  }
}

Batch::~Batch() { release(); }

void Batch::release() noexcept {
  for (BatchPlan* plan : plans_) {  // plans outliving the batch no longer return their sets
    plan->batch_ = nullptr;
    plan->sets_.clear();
  }
  plans_.clear();
  const VolkDeviceTable& vk = context_->table();
  if (fence_ != VK_NULL_HANDLE) vk.vkDestroyFence(context_->device(), fence_, nullptr);
  if (command_pool_ != VK_NULL_HANDLE) vk.vkDestroyCommandPool(context_->device(), command_pool_, nullptr);
  fence_ = VK_NULL_HANDLE;
  command_pool_ = VK_NULL_HANDLE;
  kernel_.reset();
}

double Batch::pipeline_seconds() const noexcept { return kernel_->pipeline_seconds(); }

BatchPlan Batch::plan(std::span<const CurveRequest> requests, Layout layout, bool tangents, int order,
                      std::optional<Extrapolation> mode) {
  if (requests.size() != curves_.size()) {
    throw parameter(std::to_string(requests.size()) + " requests for a batch of " + std::to_string(curves_.size()) +
                    " splines");
  }
  if (order < 0) throw parameter("derivative order " + std::to_string(order) + " is negative");
  if (tangents && order != 0) {
    throw parameter("tangents come with the positions (derivative order 0), not order " + std::to_string(order));
  }
  BatchPlan plan;
  plan.batch_ = this;
  plan.order_ = order;
  plan.tangents_ = tangents;
  std::vector<std::uint32_t> ints;
  std::vector<double> reals;
  ints.reserve(curves_.size() * detail::curve_ints);
  reals.reserve(curves_.size() * detail::curve_reals);
  // A curve of at least 8 runs starts a run of the shader's (a team's runs where lanes
  // interleave), so that no run spans into it: on lavapipe the lane that would change curves
  // mid-run makes its whole SIMD vector wait for that curve's setup. The gaps (under 1/8 of
  // such a curve's samples) are dispatched and skipped; shorter curves are packed as they come.
  std::size_t all_samples = 0;
  for (const CurveRequest& request : requests) all_samples += request.count;
  for (const Curve& curve : curves_) plan.intervals_ += curve.intervals;
  plan.lanes_ =
      detail::interleaved_lanes(context_->info().subgroup_size, options_.workgroup_size, all_samples, plan.intervals_);
  const std::size_t align = static_cast<std::size_t>(options_.samples_per_invocation) * plan.lanes_;
  std::size_t samples = 0;
  std::size_t dispatched = 0;  // samples with the gaps
  std::size_t elements = 0;    // the next free element of the output
  const std::size_t max_samples =
      std::min<std::size_t>(static_cast<std::size_t>(context_->info().max_workgroup_count_x) * options_.workgroup_size *
                                options_.samples_per_invocation,
                            std::numeric_limits<std::uint32_t>::max());
  for (std::size_t i = 0; i < curves_.size(); ++i) {
    const Curve& curve = curves_[i];
    const CurveRequest& request = requests[i];
    const std::string which = "curve " + std::to_string(i) + ": ";
    const Extrapolation how = mode.value_or(curve.periodic ? Extrapolation::periodic : Extrapolation::extend);
    if (how == Extrapolation::periodic && !curve.periodic) {
      throw parameter(which + "periodic extrapolation needs a periodic spline");
    }
    const double a = request.a.value_or(curve.domain_a);
    const double b = request.b.value_or(curve.domain_b);
    if (how == Extrapolation::error && request.count > 0) {
      const double ends[2] = {a, b};
      try {
        require_inside(ends, curve.domain_a, curve.domain_b);
      } catch (const Error& error) {
        throw Error(error.kind(), which + error.what());
      }
    }
    const std::size_t stride = stride_elements(layout, curve.dimension);
    elements = (elements + stride - 1) / stride * stride;  // each block aligned to its stride
    detail::JobConstants job;
    job.range_a = a;
    job.range_b = b;
    job.step = request.count > 1 ? (b - a) / static_cast<double>(request.count - 1) : 0.0;
    job.domain_a = curve.domain_a;
    job.domain_b = curve.domain_b;
    job.degree = static_cast<std::uint32_t>(curve.degree);
    job.dimension = static_cast<std::uint32_t>(curve.dimension);
    job.intervals = static_cast<std::uint32_t>(curve.intervals);
    job.knot_base = static_cast<std::uint32_t>(curve.knot_base);
    job.coefficient_base = static_cast<std::uint32_t>(curve.coefficient_base);
    job.periodic = curve.periodic ? 1u : 0u;
    job.extrapolation = how == Extrapolation::error ? 0u : static_cast<std::uint32_t>(how);
    // One mode for all becomes the pipeline's (lavapipe would run every mode's code otherwise).
    const auto shared = static_cast<std::int32_t>(job.extrapolation);
    if (i == 0) plan.extrapolation_ = shared;
    if (plan.extrapolation_ != shared) plan.extrapolation_ = -1;
    job.stride = static_cast<std::uint32_t>(stride);
    if (request.count >= 8 * align) dispatched = (dispatched + align - 1) / align * align;
    job.sample_start = static_cast<std::uint32_t>(dispatched);
    job.total_lo = static_cast<std::uint32_t>(request.count);
    plan.placement_.stride.push_back(stride * real_size_);
    plan.placement_.positions.push_back(elements * real_size_);
    job.output_base = static_cast<std::uint32_t>(elements);
    const std::size_t block = request.count * stride;
    elements += block;
    if (tangents) {
      plan.placement_.tangents.push_back(elements * real_size_);
      job.tangent_base = static_cast<std::uint32_t>(elements);
      elements += block;
    }
    samples += request.count;
    dispatched += request.count;
    if (dispatched > max_samples || elements > std::numeric_limits<std::uint32_t>::max()) {
      throw parameter("the batch's " + std::to_string(samples) + "+ samples (" + std::to_string(dispatched) +
                      " with the curves aligned to the shader's runs) exceed one dispatch's " +
                      std::to_string(max_samples));
    }
    const auto row = detail::ints_row(job);
    ints.insert(ints.end(), row.begin(), row.end());
    const auto real_row = detail::reals_row(job);
    reals.insert(reals.end(), real_row.begin(), real_row.end());
  }
  plan.samples_ = samples;
  plan.dispatch_samples_ = dispatched;
  plan.placement_.end = elements * real_size_;
  if (plan.placement_.end > context_->info().max_storage_buffer_range) {
    throw parameter("the batch's output of " + std::to_string(plan.placement_.end) +
                    " bytes exceeds the device's maxStorageBufferRange of " +
                    std::to_string(context_->info().max_storage_buffer_range));
  }
  // After the rows, each workgroup's first curve (and one past the last group): the shader
  // bisects between its group's first curve and the next group's, not over the whole table.
  const std::size_t per_group = static_cast<std::size_t>(options_.workgroup_size) * options_.samples_per_invocation;
  const std::size_t groups = (dispatched + per_group - 1) / per_group;
  std::size_t curve = 0;
  for (std::size_t group = 0; group <= groups; ++group) {
    const std::size_t first = std::min(group * per_group, dispatched);
    while (curve + 1 < curves_.size() && ints[(curve + 1) * detail::curve_ints + detail::sample_start_field] <= first) {
      ++curve;
    }
    ints.push_back(static_cast<std::uint32_t>(curve));
  }
  plan.ints_ = Buffer(*context_, std::max<VkDeviceSize>(ints.size() * 4, 16), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
  std::copy(ints.begin(), ints.end(), static_cast<std::uint32_t*>(plan.ints_.mapped()));
  plan.reals_ = detail::upload(*context_, precision_, reals);
  plans_.push_back(&plan);  // (the returned plan is moved: its constructor updates this)
  return plan;
}

void Batch::record(VkCommandBuffer command, BatchPlan& plan, VkBuffer buffer, VkDeviceSize offset,
                   const RecordBarriers& barriers) {
  if (plan.batch_ != this) throw parameter("the plan belongs to another batch");
  if (offset % real_size_ != 0) {
    throw parameter("buffer offset " + std::to_string(offset) + " is not a multiple of " + std::to_string(real_size_) +
                    " bytes");
  }
  if (plan.samples_ == 0) return;
  const VkDeviceSize alignment = std::max<VkDeviceSize>(context_->info().min_storage_buffer_offset_alignment, 1);
  const VkDeviceSize base = offset / alignment * alignment;
  const VkDeviceSize range = offset - base + plan.placement_.end;
  const auto key = std::make_tuple(buffer, base, range);
  auto found = plan.sets_.find(key);
  if (found == plan.sets_.end()) {
    VkDescriptorSet set = VK_NULL_HANDLE;
    if (!spare_sets_.empty()) {
      set = spare_sets_.back();
      spare_sets_.pop_back();
    } else {
      set = kernel_->allocate_set();
    }
    kernel_->write_set(set, {VkDescriptorBufferInfo{knots_.handle(), 0, VK_WHOLE_SIZE},
                             {coefficients_.handle(), 0, VK_WHOLE_SIZE},
                             {knots_.handle(), 0, VK_WHOLE_SIZE},
                             {buffer, base, range},
                             {plan.ints_.handle(), 0, VK_WHOLE_SIZE},
                             {plan.reals_.handle(), 0, VK_WHOLE_SIZE}});
    found = plan.sets_.emplace(key, set).first;
  }
  detail::JobConstants job;
  job.count = static_cast<std::uint32_t>(plan.dispatch_samples_);
  job.curves = static_cast<std::uint32_t>(curves_.size());
  job.output_base = static_cast<std::uint32_t>((offset - base) / real_size_);
  const detail::Specialization specialization{one_degree_ ? max_degree_ : 0,
                                              one_dimension_ ? static_cast<std::int32_t>(max_dimension_) : 0,
                                              plan.order_,
                                              static_cast<std::int32_t>(options_.workgroup_size),
                                              static_cast<std::int32_t>(options_.samples_per_invocation),
                                              max_degree_,
                                              static_cast<std::int32_t>(max_dimension_),
                                              1,
                                              plan.tangents_ ? 1 : 0,
                                              plan.lanes_,
                                              0,
                                              plan.extrapolation_,
                                              detail::walk_knots(false, plan.samples_, plan.intervals_),
                                              detail::wide_index(plan.dispatch_samples_),
                                              any_periodic_ ? 1 : 0};
  detail::record_barrier(context_->table(), command, barriers.before, true);
  kernel_->record_dispatch(command, specialization, found->second, job);
  detail::record_barrier(context_->table(), command, barriers.after, false);
}

void Batch::forget(VkBuffer buffer) {
  for (BatchPlan* plan : plans_) {
    for (auto it = plan->sets_.begin(); it != plan->sets_.end();) {
      if (std::get<0>(it->first) == buffer) {
        spare_sets_.push_back(it->second);
        it = plan->sets_.erase(it);
      } else {
        ++it;
      }
    }
  }
}

void Batch::evaluate_into(BatchPlan& plan, VkBuffer buffer, VkDeviceSize offset) {
  detail::run_once(*context_, command_, fence_, [&](VkCommandBuffer command, const RecordBarriers& barriers) {
    record(command, plan, buffer, offset, barriers);
  });
}

std::vector<double> Batch::evaluate(std::span<const CurveRequest> requests, int order,
                                    std::optional<Extrapolation> mode, BatchPlacement* placement) {
  BatchPlan plan = this->plan(requests, Layout::packed, false, order, mode);
  const VkDeviceSize bytes = std::max<VkDeviceSize>(plan.placement_.end, 16);
  if (output_.size() < bytes) output_ = Buffer(*context_, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
  evaluate_into(plan, output_.handle(), 0);
  const std::size_t values = plan.placement_.end / real_size_;
  std::vector<double> out(values);
  if (precision_ == Precision::f64) {
    const auto* data = static_cast<const double*>(output_.mapped());
    std::copy(data, data + values, out.begin());
  } else {
    const auto* data = static_cast<const float*>(output_.mapped());
    std::copy(data, data + values, out.begin());
  }
  if (placement != nullptr) {
    *placement = plan.placement_;
    for (VkDeviceSize& p : placement->positions) p /= real_size_;
    for (VkDeviceSize& s : placement->stride) s /= real_size_;
    placement->end /= real_size_;
  }
  return out;
}

}  // namespace bspline::vulkan
