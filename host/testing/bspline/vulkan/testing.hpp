// Knobs for the project's own tests and benchmarks, outside the public API (this header is not
// installed): an evaluator running the write-only shader (the device's write bound), one whose
// output goes through a staging copy, and how the last job stored its samples.
#pragma once

#include "bspline/vulkan/evaluator.hpp"

namespace bspline::vulkan::testing {

struct EvaluatorKnobs {
  bool write_only = false;  // shaders/write_only.comp instead of the evaluation
  // Output through a device-local buffer and a staging copy even where device-local memory is
  // host-visible (as on discrete GPUs without it; lets lavapipe test that path).
  bool staged = false;
};

Evaluator make_evaluator(const Context& context, const Spline& spline, Precision precision, EvaluatorOptions options,
                         const EvaluatorKnobs& knobs);

// Whether the evaluator's last job stored vec4 blocks (dense d = 1 on CPU devices).
bool last_job_took_vec4_blocks(const Evaluator& evaluator);
// The width of the vectors the evaluator's last job stored each sample's values as (d = 2..4 where
// aligned; d = 3 with scalarBlockLayout), or 0: value by value.
int last_job_vector_store(const Evaluator& evaluator);

}  // namespace bspline::vulkan::testing
