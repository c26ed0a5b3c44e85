#include "pipeline_store.hpp"

#include <chrono>

#include "bspline/vulkan/context.hpp"
#include "evaluate_blocks_f32.h"
#include "evaluate_blocks_f64.h"
#include "evaluate_f32.h"
#include "evaluate_f64.h"
#include "evaluate_grid_f32.h"
#include "evaluate_scalar_f32.h"
#include "evaluate_scalar_f64.h"
#include "write_only_f32.h"
#include "write_only_f64.h"

namespace bspline::vulkan::detail {

Program::Program(VkDevice device, const VolkDeviceTable& vk, Precision precision, Shader shader, bool scalar_layout)
    : device_(device), vk_(&vk) {
  const bool f64 = precision == Precision::f64;
  auto make_module = [&](const std::uint32_t* code, std::size_t size) {
    VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    info.codeSize = size;
    info.pCode = code;
    VkShaderModule module = VK_NULL_HANDLE;
    check(vk.vkCreateShaderModule(device, &info, nullptr, &module), "vkCreateShaderModule");
    return Owned<VkShaderModule>(device, module, vk.vkDestroyShaderModule);
  };
  if (shader == Shader::write_only) {
    module_ =
        f64 ? make_module(write_only_f64, sizeof write_only_f64) : make_module(write_only_f32, sizeof write_only_f32);
  } else {
    module_ = f64 ? make_module(evaluate_f64, sizeof evaluate_f64) : make_module(evaluate_f32, sizeof evaluate_f32);
    blocks_module_ = f64 ? make_module(evaluate_blocks_f64, sizeof evaluate_blocks_f64)
                         : make_module(evaluate_blocks_f32, sizeof evaluate_blocks_f32);
    if (scalar_layout) {
      scalar_module_ = f64 ? make_module(evaluate_scalar_f64, sizeof evaluate_scalar_f64)
                           : make_module(evaluate_scalar_f32, sizeof evaluate_scalar_f32);
    }
    if (!f64) grid_module_ = make_module(evaluate_grid_f32, sizeof evaluate_grid_f32);
  }

  VkDescriptorSetLayoutBinding bindings[BSPLINE_BINDING_COUNT];
  for (std::uint32_t b = 0; b < BSPLINE_BINDING_COUNT; ++b) {
    bindings[b] = {b, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
  }
  VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  set_info.bindingCount = BSPLINE_BINDING_COUNT;
  set_info.pBindings = bindings;
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  check(vk.vkCreateDescriptorSetLayout(device, &set_info, nullptr, &set_layout), "vkCreateDescriptorSetLayout");
  set_layout_ = Owned<VkDescriptorSetLayout>(device, set_layout, vk.vkDestroyDescriptorSetLayout);
  VkPushConstantRange range{
      VK_SHADER_STAGE_COMPUTE_BIT, 0,
      static_cast<std::uint32_t>(f64 ? sizeof(PushConstants<double>) : sizeof(PushConstants<float>))};
  VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  layout_info.setLayoutCount = 1;
  layout_info.pSetLayouts = &set_layout;
  layout_info.pushConstantRangeCount = 1;
  layout_info.pPushConstantRanges = &range;
  VkPipelineLayout pipeline_layout = VK_NULL_HANDLE;
  check(vk.vkCreatePipelineLayout(device, &layout_info, nullptr, &pipeline_layout), "vkCreatePipelineLayout");
  pipeline_layout_ = Owned<VkPipelineLayout>(device, pipeline_layout, vk.vkDestroyPipelineLayout);
}

VkPipeline Program::pipeline(const Specialization& constants, double& seconds) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto found = pipelines_.find(constants);
  if (found != pipelines_.end()) return found->second.get();
  const auto start = std::chrono::steady_clock::now();
  // Constant id i is the i-th int of Specialization (curve_record.hpp asserts it).
  VkSpecializationMapEntry entries[BSPLINE_SPEC_COUNT];
  for (std::uint32_t i = 0; i < BSPLINE_SPEC_COUNT; ++i) entries[i] = {i, i * 4, 4};
  VkSpecializationInfo specialization{BSPLINE_SPEC_COUNT, entries, BSPLINE_SPEC_COUNT * 4, &constants};
  VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  // (Without the scalar module, evaluate.comp stores a d = 3 sample's values one by one.)
  info.stage.module = constants.double_grid != 0 && grid_module_      ? grid_module_.get()
                      : constants.vec4_blocks != 0 && blocks_module_  ? blocks_module_.get()
                      : constants.vector_store == 3 && scalar_module_ ? scalar_module_.get()
                                                                      : module_.get();
  info.stage.pName = "main";
  info.stage.pSpecializationInfo = &specialization;
  info.layout = pipeline_layout_.get();
  VkPipeline pipeline = VK_NULL_HANDLE;
  check(vk_->vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline),
        "vkCreateComputePipelines");
  pipelines_.emplace(constants, Owned<VkPipeline>(device_, pipeline, vk_->vkDestroyPipeline));
  seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return pipeline;
}

Program& PipelineStore::program(Precision precision, Shader shader) {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::unique_ptr<Program>& program = programs_[{precision, shader}];
  if (!program) program = std::make_unique<Program>(device_, *vk_, precision, shader, scalar_layout_);
  return *program;
}

}  // namespace bspline::vulkan::detail
