#include "bspline/vulkan/evaluator.hpp"

#include <algorithm>
#include <string>

#include "bspline/vulkan/testing.hpp"
#include "chunk_stream.hpp"
#include "curve_job.hpp"
#include "dispatcher.hpp"

namespace bspline::vulkan {

std::size_t stride_elements(Layout layout, std::size_t dimension) {
  if (layout == Layout::packed || dimension > 4) return dimension;
  return dimension == 3 ? 4 : dimension;
}

// A one-curve use of the dispatcher, with the chunk stream for host-memory results.
struct Evaluator::Impl {
  Impl(const Context& context, const Spline& spline, Precision precision, EvaluatorOptions options,
       detail::Shader shader, bool staged)
      : dispatcher(context, std::span<const Spline>(&spline, 1), precision, options, false, shader),
        stream(dispatcher, staged, stats) {}

  const detail::DeviceCurve& curve() const { return dispatcher.curves().front(); }
  template <typename AnySink>
  void uniform(std::size_t count, double a, double b, int order, std::optional<Extrapolation> mode,
               const AnySink& sink) {
    const detail::CurveJob job = make_curve_job(curve(), {.count = count, .a = a, .b = b}, order, mode, false, dispatcher.precision());
    stream.run(job, {}, detail::Sink{sink});
  }
  template <typename AnySink>
  void at(std::span<const double> t, int order, std::optional<Extrapolation> mode, const AnySink& sink) {
    const detail::CurveJob job = make_curve_job(curve(), {.positions = t}, order, mode, false, dispatcher.precision());
    stream.run(job, t, detail::Sink{sink});
  }

  detail::Dispatcher dispatcher;
  detail::Stats stats;
  detail::ChunkStream stream;  // destroyed first: it waits for its chunks
};

namespace detail {

// What host/testing reaches behind the public API.
struct TestingAccess {
  static Evaluator make(const Context& context, const Spline& spline, Precision precision, EvaluatorOptions options,
                        const testing::EvaluatorKnobs& knobs) {
    return Evaluator(std::make_unique<Evaluator::Impl>(
        context, spline, precision, options, knobs.write_only ? Shader::write_only : Shader::evaluate, knobs.staged));
  }
  static bool vec4_blocks(const Evaluator& evaluator) { return evaluator.impl_->stats.vec4_blocks; }
  static int vector_store(const Evaluator& evaluator) { return evaluator.impl_->stats.vector_store; }
};

}  // namespace detail

namespace testing {
Evaluator make_evaluator(const Context& context, const Spline& spline, Precision precision, EvaluatorOptions options,
                         const EvaluatorKnobs& knobs) {
  return detail::TestingAccess::make(context, spline, precision, options, knobs);
}
bool last_job_took_vec4_blocks(const Evaluator& evaluator) { return detail::TestingAccess::vec4_blocks(evaluator); }
int last_job_vector_store(const Evaluator& evaluator) { return detail::TestingAccess::vector_store(evaluator); }
}  // namespace testing

Evaluator::Evaluator(const Context& context, const Spline& spline, Precision precision, EvaluatorOptions options)
    : impl_(std::make_unique<Impl>(context, spline, precision, options, detail::Shader::evaluate, false)) {}
Evaluator::Evaluator(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Evaluator::Evaluator(Evaluator&&) noexcept = default;
Evaluator& Evaluator::operator=(Evaluator&&) noexcept = default;
Evaluator::~Evaluator() = default;

void Evaluator::evaluate_uniform(std::size_t count, double a, double b, int order, std::optional<Extrapolation> mode,
                                 const SampleSink& sink) {
  impl_->uniform(count, a, b, order, mode, sink);
}

void Evaluator::evaluate_uniform(std::size_t count, double a, double b, int order, std::optional<Extrapolation> mode,
                                 const FloatSampleSink& sink) {
  impl_->uniform(count, a, b, order, mode, sink);
}

void Evaluator::evaluate_at(std::span<const double> t, int order, std::optional<Extrapolation> mode,
                            const SampleSink& sink) {
  impl_->at(t, order, mode, sink);
}

void Evaluator::evaluate_at(std::span<const double> t, int order, std::optional<Extrapolation> mode,
                            const FloatSampleSink& sink) {
  impl_->at(t, order, mode, sink);
}

void Evaluator::check_uniform(std::size_t count, double a, double b, int order,
                              std::optional<Extrapolation> mode) const {
  make_curve_job(impl_->curve(), {.count = count, .a = a, .b = b}, order, mode, false, precision());
}
void Evaluator::check_at(std::span<const double> t, int order, std::optional<Extrapolation> mode) const {
  make_curve_job(impl_->curve(), {.positions = t}, order, mode, false, precision());
}

std::vector<double> Evaluator::evaluate_at(std::span<const double> t, int order, std::optional<Extrapolation> mode) {
  const std::size_t d = dimension();
  std::vector<double> out(t.size() * d);
  evaluate_at(t, order, mode, [&](std::size_t first, std::span<const double> values) {
    std::copy(values.begin(), values.end(), out.begin() + static_cast<std::ptrdiff_t>(first * d));
  });
  return out;
}

Placement Evaluator::placement(const RecordTarget& target, std::size_t count) const {
  const std::size_t real = impl_->dispatcher.real_size();
  const std::size_t d = dimension();
  Placement where;
  where.stride = stride_elements(target.layout, d) * real;
  where.positions = target.offset;
  const VkDeviceSize block = count == 0 ? 0 : (count - 1) * where.stride + d * real;
  where.tangents = target.tangents ? target.offset + count * where.stride : 0;
  where.end = target.tangents ? where.tangents + block : target.offset + block;
  return where;
}

Placement Evaluator::record(VkCommandBuffer command, const RecordTarget& target, std::size_t count, double a, double b,
                            int order, std::optional<Extrapolation> mode, const RecordBarriers& barriers) {
  detail::Dispatcher& dispatcher = impl_->dispatcher;
  detail::Dispatcher::check_samples(count, chunk_samples(), std::to_string(count) + " samples");
  detail::CurveJob job =
      make_curve_job(impl_->curve(), {.count = count, .a = a, .b = b}, order, mode, target.tangents,
                     dispatcher.precision());
  dispatcher.check_offset(target.offset);
  const Placement where = placement(target, count);
  if (count == 0) return where;
  const std::size_t real = dispatcher.real_size();
  job.placement.stride = where.stride / real;
  job.placement.tangent_base = target.tangents ? (where.tangents - target.offset) / real : 0;
  const detail::Target bound = dispatcher.target(target.buffer, target.offset, where.end, job.shader.window);
  const detail::DispatchShape shape =
      dispatcher.shape(target.tangents, dispatcher.lanes(count, impl_->curve().intervals, true), count, bound.target_base);
  const detail::Dispatch dispatch{.constants = specialization({&job, 1}, shape),
                                  .single = &job,
                                  .count = count,
                                  .target_base = bound.target_base};
  dispatcher.record(command, bound.set, dispatch, barriers);
  impl_->stats.note_stores(dispatch.constants);
  impl_->stats.pipeline_seconds = dispatcher.pipeline_seconds();
  return where;
}

void Evaluator::forget(VkBuffer buffer) { impl_->dispatcher.forget(buffer); }

void Evaluator::evaluate_uniform_into(VkBuffer buffer, VkDeviceSize offset, std::size_t count, double a, double b,
                                      int order, std::optional<Extrapolation> mode, Layout layout) {
  impl_->dispatcher.run_once([&](VkCommandBuffer command, const RecordBarriers& barriers) {
    record(command, {buffer, offset, layout, false}, count, a, b, order, mode, barriers);
  });
}

std::size_t Evaluator::chunk_samples() const noexcept { return impl_->stream.chunk_samples(); }
std::uint32_t Evaluator::samples_per_invocation() const noexcept {
  return impl_->dispatcher.options().samples_per_invocation;
}
Precision Evaluator::precision() const noexcept { return impl_->dispatcher.precision(); }
std::size_t Evaluator::dimension() const noexcept { return impl_->curve().dimension; }
const EvaluatorStats& Evaluator::stats() const noexcept { return impl_->stats; }

}  // namespace bspline::vulkan
