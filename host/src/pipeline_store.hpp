// The compute programs of one Vulkan context, shared by all its evaluators and batches: for each
// precision and shader the modules, the descriptor set and pipeline layouts, and the pipelines,
// each created once per set of specialization constants (on lavapipe one costs tens of
// milliseconds, so a program that makes many splines, or a test suite, compiles each once).
// The Context owns its store (Context::pipelines()) and destroys it before its device.
// Thread-safe: evaluators on several threads may ask for pipelines at once.
#pragma once

#include <volk.h>

#include <map>
#include <memory>
#include <mutex>
#include <utility>

#include "bspline/vulkan/evaluator.hpp"
#include "bspline/vulkan/owned.hpp"
#include "curve_record.hpp"

namespace bspline::vulkan::detail {

// The shader a Kernel runs: the evaluation, or (for the benchmark) one that only writes as
// many values, the device's write bound.
enum class Shader { evaluate, write_only };

// One precision's and shader's modules, layouts and pipelines.
class Program {
 public:
  // scalar_layout: the device has scalarBlockLayout enabled, which the module built with
  // BSPLINE_SCALAR_STORES (packed vec3 arrays) needs.
  Program(VkDevice device, const VolkDeviceTable& vk, Precision precision, Shader shader, bool scalar_layout);

  // The pipeline for these constants, created on first use; `seconds` grows by the time its
  // creation took (0 when it existed).
  VkPipeline pipeline(const Specialization& constants, double& seconds);
  VkDescriptorSetLayout set_layout() const noexcept { return set_layout_.get(); }
  VkPipelineLayout pipeline_layout() const noexcept { return pipeline_layout_.get(); }

 private:
  VkDevice device_;
  const VolkDeviceTable* vk_;
  Owned<VkShaderModule> module_;
  Owned<VkShaderModule> blocks_module_;  // evaluate.comp with BSPLINE_VEC4_BLOCKS
  Owned<VkShaderModule> scalar_module_;  // evaluate.comp with BSPLINE_SCALAR_STORES (scalar_layout only)
  Owned<VkShaderModule> grid_module_;    // float32's evaluate.comp with BSPLINE_DOUBLE_GRID
  Owned<VkDescriptorSetLayout> set_layout_;
  Owned<VkPipelineLayout> pipeline_layout_;
  std::mutex mutex_;  // guards pipelines_
  std::map<Specialization, Owned<VkPipeline>> pipelines_;
};

class PipelineStore {
 public:
  PipelineStore(VkDevice device, const VolkDeviceTable& vk, bool scalar_layout)
      : device_(device), vk_(&vk), scalar_layout_(scalar_layout) {}

  // The program of `precision` and `shader`, made on first use; it lives as long as the store.
  Program& program(Precision precision, Shader shader);

 private:
  VkDevice device_;
  const VolkDeviceTable* vk_;
  bool scalar_layout_;
  std::mutex mutex_;  // guards programs_
  std::map<std::pair<Precision, Shader>, std::unique_ptr<Program>> programs_;
};

}  // namespace bspline::vulkan::detail
