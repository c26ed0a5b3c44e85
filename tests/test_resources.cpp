// Resource limits: a device that runs out of memory for the chunk buffers gets smaller chunks
// (and identical results) before anything is reported; failures carry the Vulkan error.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <fstream>
#include <string>
#include <vector>

#include "bspline/interpolate.hpp"
#include "bspline/vulkan/context.hpp"
#include "bspline/vulkan/evaluator.hpp"
#include "oracles.hpp"

using namespace bspline;
using namespace bspline::vulkan;

namespace {

// This process's address space in bytes (VmSize).
std::size_t address_space() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmSize:") {
      std::size_t kib = 0;
      status >> kib;
      return kib * 1024;
    }
  }
  return 0;
}

// Lowers RLIMIT_AS for its lifetime: lavapipe's device memory is the process's, so its
// vkAllocateMemory then fails with VK_ERROR_OUT_OF_DEVICE_MEMORY as a GPU's would.
class AddressSpaceLimit {
 public:
  explicit AddressSpaceLimit(std::size_t bytes) {
    getrlimit(RLIMIT_AS, &saved_);
    rlimit lowered = saved_;
    lowered.rlim_cur = bytes;
    setrlimit(RLIMIT_AS, &lowered);
  }
  ~AddressSpaceLimit() { setrlimit(RLIMIT_AS, &saved_); }

 private:
  rlimit saved_{};
};

// AddressSanitizer's allocator aborts instead of failing under RLIMIT_AS (and reserves
// terabytes of shadow memory): the two memory tests run in the plain build only.
#if defined(__SANITIZE_ADDRESS__)
#define SKIP_UNDER_ASAN() GTEST_SKIP() << "RLIMIT_AS does not combine with AddressSanitizer"
#else
#define SKIP_UNDER_ASAN() (void)0
#endif

}  // namespace

TEST(Resources, OutOfDeviceMemoryShrinksTheChunksAndTheResultsStayTheSame) {
  SKIP_UNDER_ASAN();
  const std::vector<double> t = oracle::irregular_t(200, 1);
  const std::vector<double> p = oracle::random_values(200, 2);
  const Spline spline = interpolate({t, p, 1}, 3, Boundary::natural());
  Context context;
  EvaluatorOptions big;
  big.chunk_bytes = std::size_t{1} << 30;  // as large as the device's limits allow
  std::vector<double> reference;
  {
    Evaluator unlimited(context, spline, Precision::f32, big);
    reference = unlimited.evaluate_at(t);
    ASSERT_EQ(unlimited.stats().memory_retries, 0u);
  }
  const std::size_t chunk_bytes = Evaluator(context, spline, Precision::f32, big).chunk_samples() * sizeof(float);
  std::optional<Evaluator> limited;
  {
    // Room for two chunks of a quarter of the size, not for two full ones.
    const AddressSpaceLimit limit(address_space() + chunk_bytes);
    limited.emplace(context, spline, Precision::f32, big);
  }
  EXPECT_GE(limited->stats().memory_retries, 1u);
  EXPECT_LT(limited->chunk_samples() * sizeof(float), chunk_bytes);
  EXPECT_EQ(limited->evaluate_at(t), reference);
}

TEST(Resources, OutOfMemoryEvenForTheSmallestChunkIsReported) {
  SKIP_UNDER_ASAN();
  // Four components in float64: the smallest chunk (4096 samples) is 128 KiB, which malloc
  // maps afresh, and no new mapping is allowed.
  const std::vector<double> t = oracle::irregular_t(20, 3);
  const Spline spline = interpolate({t, oracle::random_values(20 * 4, 4), 4}, 3, Boundary::natural());
  Context context;
  if (!context.info().float64) GTEST_SKIP() << "no shaderFloat64";
  try {
    const AddressSpaceLimit limit(address_space());
    Evaluator evaluator(context, spline, Precision::f64);
    FAIL() << "expected an out-of-memory error";
  } catch (const VulkanError& error) {
    EXPECT_EQ(error.failure(), Failure::out_of_memory);
    EXPECT_NE(std::string(error.what()).find("OUT_OF"), std::string::npos) << error.what();
  }
}

TEST(Resources, DeviceLossIsAnErrorWithTheVulkanResult) {
  // Lavapipe cannot lose its device; the mapping every Vulkan call goes through is checked.
  try {
    check(VK_ERROR_DEVICE_LOST, "vkQueueSubmit");
    FAIL() << "expected an error";
  } catch (const VulkanError& error) {
    EXPECT_EQ(error.failure(), Failure::device_lost);
    EXPECT_EQ(error.result(), VK_ERROR_DEVICE_LOST);
    EXPECT_STREQ(error.what(), "vkQueueSubmit failed: VK_ERROR_DEVICE_LOST (-4)");
  }
}
