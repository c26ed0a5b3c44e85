#include "bspline/vulkan/batch.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "bspline/error.hpp"
#include "curve_job.hpp"
#include "dispatcher.hpp"

namespace bspline::vulkan {

// A many-curve use of the dispatcher; plans point here, so the Batch itself may move.
struct Batch::Impl {
  Impl(const Context& context, std::span<const Spline> splines, Precision precision, EvaluatorOptions options)
      : dispatcher(context, splines, precision, options, true) {}
  ~Impl();

  detail::Dispatcher dispatcher;
  Buffer output;  // evaluate()'s, reused
  std::vector<BatchPlan::State*> plans;  // alive, told when the batch goes
};

struct BatchPlan::State {
  Batch::Impl* batch = nullptr;
  std::vector<detail::CurveJob> jobs;
  Buffer curves, group_curves;  // the curve table and each workgroup's first curve
  detail::Specialization constants;
  BatchPlacement placement;
  std::size_t samples = 0;
  std::size_t dispatch_samples = 0;  // with each long curve's first sample aligned to a run

  ~State() {
    if (batch == nullptr) return;
    batch->dispatcher.forget(curves.handle());
    std::erase(batch->plans, this);
  }
};

Batch::Impl::~Impl() {
  for (BatchPlan::State* plan : plans) plan->batch = nullptr;  // plans outliving the batch
}

namespace {

// The curve table in the shader's precision, uploaded.
template <typename Real>
Buffer upload_records(const Context& context, std::span<const detail::CurveJob> jobs) {
  Buffer buffer(context, std::max<VkDeviceSize>(jobs.size() * sizeof(detail::CurveRecord<Real>), 16),
                VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
  auto* out = static_cast<detail::CurveRecord<Real>*>(buffer.mapped());
  for (std::size_t i = 0; i < jobs.size(); ++i) out[i] = detail::record_of<Real>(jobs[i], 0);
  return buffer;
}

// Each workgroup's first curve, and one past the last group: the shader bisects between its
// group's first curve and the next group's, not over the whole table.
Buffer upload_group_curves(const Context& context, std::span<const detail::CurveJob> jobs, std::size_t per_group,
                           std::size_t dispatched) {
  const std::size_t groups = (dispatched + per_group - 1) / per_group;
  std::vector<std::uint32_t> first_curve;
  std::size_t curve = 0;
  for (std::size_t group = 0; group <= groups; ++group) {
    const std::size_t first = std::min(group * per_group, dispatched);
    while (curve + 1 < jobs.size() && jobs[curve + 1].placement.sample_start <= first) ++curve;
    first_curve.push_back(static_cast<std::uint32_t>(curve));
  }
  Buffer buffer(context, std::max<VkDeviceSize>(first_curve.size() * 4, 16), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
  std::copy(first_curve.begin(), first_curve.end(), static_cast<std::uint32_t*>(buffer.mapped()));
  return buffer;
}

}  // namespace

BatchPlan::BatchPlan(std::unique_ptr<State> state) : state_(std::move(state)) {}
BatchPlan::BatchPlan(BatchPlan&&) noexcept = default;
BatchPlan& BatchPlan::operator=(BatchPlan&&) noexcept = default;
BatchPlan::~BatchPlan() = default;
const BatchPlacement& BatchPlan::placement() const noexcept { return state_->placement; }
std::size_t BatchPlan::samples() const noexcept { return state_->samples; }

Batch::Batch(const Context& context, std::span<const Spline> splines, Precision precision, EvaluatorOptions options)
    : impl_(std::make_unique<Impl>(context, splines, precision, options)) {}
Batch::Batch(Batch&&) noexcept = default;
Batch& Batch::operator=(Batch&&) noexcept = default;
Batch::~Batch() = default;

std::size_t Batch::size() const noexcept { return impl_->dispatcher.curves().size(); }
double Batch::pipeline_seconds() const noexcept { return impl_->dispatcher.pipeline_seconds(); }
std::uint32_t Batch::samples_per_invocation() const noexcept {
  return impl_->dispatcher.options().samples_per_invocation;
}

BatchPlan Batch::plan(std::span<const CurveRequest> requests, Layout layout, bool tangents, int order,
                      std::optional<Extrapolation> mode) {
  detail::Dispatcher& dispatcher = impl_->dispatcher;
  const std::span<const detail::DeviceCurve> curves = dispatcher.curves();
  if (requests.size() != curves.size()) {
    throw Error(ErrorKind::parameter, std::to_string(requests.size()) + " requests for a batch of " +
                                          std::to_string(curves.size()) + " splines");
  }
  auto state = std::make_unique<BatchPlan::State>();
  std::size_t intervals = 0;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const CurveRequest& request = requests[i];
    const detail::SampleRequest grid{.count = request.count,
                                     .a = request.a.value_or(curves[i].domain.begin),
                                     .b = request.b.value_or(curves[i].domain.end)};
    try {
      state->jobs.push_back(make_curve_job(curves[i], grid, order, mode, tangents, dispatcher.precision()));
    } catch (const Error& error) {
      throw Error(error.kind(), "curve " + std::to_string(i) + ": " + error.what());
    }
    state->samples += request.count;
    intervals += curves[i].intervals;
  }
  const std::int32_t lanes = dispatcher.lanes(state->samples, intervals, true);
  // A curve of at least 8 runs starts a run of the shader's (a team's runs where lanes
  // interleave), so that no run spans into it: on lavapipe the lane that would change curves
  // mid-run makes its whole SIMD vector wait for that curve's setup. The gaps (under 1/8 of
  // such a curve's samples) are dispatched and skipped; shorter curves are packed as they come.
  const std::size_t real = dispatcher.real_size();
  const std::int32_t run = detail::job_run(state->jobs, dispatcher.shape(tangents, lanes, 0, 0));
  const std::size_t align = static_cast<std::size_t>(run) * lanes;
  std::size_t dispatched = 0;  // samples with the gaps
  std::size_t elements = 0;    // the next free element of the output
  for (detail::CurveJob& job : state->jobs) {
    const std::size_t stride = stride_elements(layout, job.curve->dimension);
    elements = (elements + stride - 1) / stride * stride;  // each block aligned to its stride
    if (job.samples >= 8 * align) dispatched = (dispatched + align - 1) / align * align;
    job.placement = {.output_base = elements, .stride = stride, .sample_start = dispatched};
    state->placement.stride.push_back(stride * real);
    state->placement.positions.push_back(elements * real);
    elements += job.samples * stride;
    if (tangents) {
      state->placement.tangents.push_back(elements * real);
      job.placement.tangent_base = elements;
      elements += job.samples * stride;
    }
    dispatched += job.samples;
  }
  const std::size_t max_elements = std::numeric_limits<std::uint32_t>::max();
  const std::string what = "the batch's " + std::to_string(state->samples) + " samples (" +
                           std::to_string(dispatched) + " with the curves aligned to the shader's runs)";
  const std::size_t most = std::min<std::size_t>(
      dispatcher.max_dispatch_samples(),
      static_cast<std::size_t>(dispatcher.context().info().max_workgroup_count_x) * dispatcher.options().workgroup_size *
          static_cast<std::size_t>(run));  // with the run this plan takes
  detail::Dispatcher::check_samples(dispatched, most, what);
  detail::Dispatcher::check_samples(elements, max_elements, "the batch's " + std::to_string(elements) + " values");
  state->placement.end = elements * real;
  const DeviceInfo& info = dispatcher.context().info();
  if (state->placement.end > info.max_storage_buffer_range) {
    throw Error(ErrorKind::parameter, "the batch's output of " + std::to_string(state->placement.end) +
                                          " bytes exceeds the device's maxStorageBufferRange of " +
                                          std::to_string(info.max_storage_buffer_range));
  }
  state->dispatch_samples = dispatched;
  state->constants = specialization(state->jobs, dispatcher.shape(tangents, lanes, dispatched, 0));
  const Context& context = dispatcher.context();
  state->curves = dispatcher.precision() == Precision::f64 ? upload_records<double>(context, state->jobs)
                                                           : upload_records<float>(context, state->jobs);
  const std::size_t per_group = static_cast<std::size_t>(dispatcher.options().workgroup_size) * run;
  state->group_curves = upload_group_curves(context, state->jobs, per_group, dispatched);
  state->batch = impl_.get();
  impl_->plans.push_back(state.get());
  return BatchPlan(std::move(state));
}

void Batch::record(VkCommandBuffer command, BatchPlan& plan, VkBuffer buffer, VkDeviceSize offset,
                   const RecordBarriers& barriers) {
  const BatchPlan::State& state = *plan.state_;
  detail::Dispatcher& dispatcher = impl_->dispatcher;
  if (state.batch != impl_.get()) throw Error(ErrorKind::parameter, "the plan belongs to another batch");
  dispatcher.check_offset(offset);
  if (state.samples == 0) return;
  const detail::Target target =
      dispatcher.target(buffer, offset, offset + state.placement.end, state.jobs.front().shader.window,
                        state.curves.handle(), state.group_curves.handle());
  const detail::Dispatch dispatch{.constants = detail::at_target(state.constants, target.target_base),
                                  .count = state.dispatch_samples,
                                  .target_base = target.target_base,
                                  .curves = state.jobs.size()};
  dispatcher.record(command, target.set, dispatch, barriers);
}

void Batch::forget(VkBuffer buffer) { impl_->dispatcher.forget(buffer); }

void Batch::evaluate_into(BatchPlan& plan, VkBuffer buffer, VkDeviceSize offset) {
  impl_->dispatcher.run_once([&](VkCommandBuffer command, const RecordBarriers& barriers) {
    record(command, plan, buffer, offset, barriers);
  });
}

std::vector<double> Batch::evaluate(std::span<const CurveRequest> requests, int order,
                                    std::optional<Extrapolation> mode, BatchPlacement* placement) {
  BatchPlan plan = this->plan(requests, Layout::packed, false, order, mode);
  const BatchPlacement& where = plan.placement();
  const VkDeviceSize bytes = std::max<VkDeviceSize>(where.end, 16);
  Buffer& output = impl_->output;
  if (output.size() < bytes) {
    impl_->dispatcher.forget(output.handle());
    output = Buffer(impl_->dispatcher.context(), bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
  }
  evaluate_into(plan, output.handle(), 0);
  const std::size_t real = impl_->dispatcher.real_size();
  const std::size_t values = where.end / real;
  std::vector<double> out(values);
  if (real == sizeof(double)) {
    const auto* data = static_cast<const double*>(output.mapped());
    std::copy(data, data + values, out.begin());
  } else {
    const auto* data = static_cast<const float*>(output.mapped());
    std::copy(data, data + values, out.begin());
  }
  if (placement != nullptr) {
    *placement = where;
    for (VkDeviceSize& p : placement->positions) p /= real;
    for (VkDeviceSize& s : placement->stride) s /= real;
    placement->end /= real;
  }
  return out;
}

}  // namespace bspline::vulkan
