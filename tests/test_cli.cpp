// The `bspline` executable end to end: outputs, exit codes (1 bad input, 2 bad usage),
// one-line messages, and no output file left by a failed run.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bspline/vulkan/context.hpp"
#include "cli_runner.hpp"

using namespace cli_runner;

namespace {

class Cli : public CliTest {};

}  // namespace

TEST_F(Cli, Demo) {
  const Result r = run("demo");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("knots, n = 3: -6 -4 -2 0 2 4 6 8 10 12 14 16 18"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("knots, n = 1: -2 0 2 4 6 8 10 12 14"), std::string::npos);
  EXPECT_NE(r.out.find("d: 0 1 2 2.5 1.5 0.5 0.25 0 0"), std::string::npos);
  EXPECT_NE(r.out.find("f(7) = 0.911778846153846"), std::string::npos);  // ERRATA's digits
  EXPECT_NE(r.out.find("0.2500  -0.5000   0.2500"), std::string::npos);
}

TEST_F(Cli, SampleCsvOnStdout) {
  const Result r = run("sample seed.csv --count 7");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 8u);
  EXPECT_EQ(lines[0], "# t,v1");
  EXPECT_EQ(lines[1].substr(0, 2), "0,");
  EXPECT_EQ(lines[2], "2,2");
  EXPECT_EQ(lines[7].substr(0, 3), "12,");
  const Result at = run("sample seed.csv --at at.txt");
  EXPECT_EQ(at.code, 1);  // no such file
  write("at.txt", "7\n13\n-1\n");
  const Result sampled = run("sample seed.csv --at at.txt");
  ASSERT_EQ(sampled.code, 0) << sampled.err;
  const std::string seven = lines_of(sampled.out)[1];
  ASSERT_EQ(seven.substr(0, 2), "7,");
  EXPECT_NEAR(std::stod(seven.substr(2)), 0.91177884615384615, 5e-16);
}

TEST_F(Cli, FitThenSampleTheSplineFile) {
  ASSERT_EQ(run("fit seed.csv -o s.json").code, 0);
  const std::string json = read("s.json");
  EXPECT_EQ(
      json.rfind("{\"degree\":3,\"dimension\":1,\"domain\":[0,12],\"boundary\":\"natural\",\"periodic\":false,", 0), 0u)
      << json;
  const Result direct = run("sample seed.csv --count 101 --derivative 1");
  const Result via_file = run("sample --spline s.json --count 101 --derivative 1");
  ASSERT_EQ(via_file.code, 0) << via_file.err;
  EXPECT_EQ(direct.out, via_file.out);
  EXPECT_EQ(run("fit seed.csv").out, json);  // stdout without -o
}

TEST_F(Cli, BinaryOutputs) {
  write("curve.txt", "0 0 0\n1 1 0\n2 1 1\n3 0 1\n");
  ASSERT_EQ(run("sample curve.txt --count 1000 -o out.f32").code, 0);
  ASSERT_EQ(run("sample curve.txt --count 1000 -o out.f64").code, 0);
  ASSERT_EQ(run("sample curve.txt --count 1000 -o out.npy").code, 0);
  ASSERT_EQ(run("sample curve.txt --count 1000 -o out.csv").code, 0);
  EXPECT_EQ(fs::file_size(path("out.f32")), 1000u * 2 * 4);
  EXPECT_EQ(fs::file_size(path("out.f64")), 1000u * 2 * 8);
  const std::string npy = read("out.npy");
  EXPECT_EQ(npy.substr(1, 5), "NUMPY");
  EXPECT_NE(npy.find("'shape': (1000, 3)"), std::string::npos);
  const std::string f64 = read("out.f64");
  const std::string f32 = read("out.f32");
  const std::vector<std::string> csv = lines_of(read("out.csv"));
  ASSERT_EQ(csv.size(), 1001u);
  EXPECT_EQ(csv[0], "# t,v1,v2");
  for (std::size_t i : {0u, 1u, 500u, 999u}) {
    double x, y;
    float xf;
    std::memcpy(&x, f64.data() + i * 16, 8);
    std::memcpy(&y, f64.data() + i * 16 + 8, 8);
    std::memcpy(&xf, f32.data() + i * 8, 4);
    EXPECT_EQ(xf, static_cast<float>(x));
    double t_csv, x_csv, y_csv;
    ASSERT_EQ(std::sscanf(csv[i + 1].c_str(), "%lf,%lf,%lf", &t_csv, &x_csv, &y_csv), 3);
    EXPECT_EQ(x_csv, x);  // 17 digits read back exactly
    EXPECT_EQ(y_csv, y);
    double t_npy;
    std::memcpy(&t_npy, npy.data() + 128 + i * 24, 8);
    EXPECT_EQ(t_npy, t_csv);
  }
}

TEST_F(Cli, UniformSamplesFollowLinspace) {
  const Result r = run("sample seed.csv --count 4 --range -1:1 --derivative 4");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[1], "-1,0");
  EXPECT_EQ(lines[2], "-0.33333333333333337,0");  // 1 * (2/3) + -1, as numpy.linspace
  EXPECT_EQ(lines[4], "1,0");
}

TEST_F(Cli, BadUsageExitsTwo) {
  expect_failure("", 2, "subcommand");
  expect_failure("sample seed.csv", 2, "exactly one of --count K or --at FILE");
  expect_failure("sample seed.csv --count 10 --at a.txt", 2, "exactly one of");
  expect_failure("sample seed.csv --count 0", 2, "--count 0");
  expect_failure("sample seed.csv --count 2.5", 2, "--count 2.5");
  expect_failure("sample seed.csv --count 5 --range 1", 2, "--range 1: expected A:B");
  expect_failure("sample seed.csv --count 5 --degree 16", 2, "degree 16 is out of range 1..15");
  expect_failure("sample seed.csv --count 5 --degree abc", 2, "--degree");
  expect_failure("sample seed.csv --count 5 --degree 2", 2, "even degrees must name");
  expect_failure("sample seed.csv --count 5 --bc 'L1=0'", 2, "exactly 2 end conditions");
  expect_failure("sample seed.csv --count 5 --bc 'Q1=0 R1=0'", 2, "'Q1=0'");
  expect_failure("sample seed.csv --count 5 --extrapolate wrap", 2, "unknown extrapolation mode 'wrap'");
  expect_failure("sample seed.csv --count 5 --extrapolate periodic", 2, "periodic spline");
  expect_failure("sample seed.csv --count 5 --derivative -1", 2, "--derivative -1");
  expect_failure("sample seed.csv --count 5 --device tpu", 2, "--device tpu: expected auto, cpu, gpu or gpu:N");
  expect_failure("sample seed.csv --count 5 --precision f16", 2, "--precision f16: expected f32 or f64");
  expect_failure("sample seed.csv --count 5 --device cpu --precision f32", 2, "--precision f32 needs a Vulkan device");
  expect_failure("sample seed.csv --count 5 -o out.xyz", 2, "unknown output format '.xyz'");
  expect_failure("sample --count 5", 2, "no input");
  expect_failure("fit seed.csv --bogus", 2, "--bogus");
  expect_no_files_but({"seed.csv"});
}

TEST_F(Cli, BadInputExitsOneAndWritesNothing) {
  write("dup.csv", "0,1\n1,2\n1,3\n");
  expect_failure("sample dup.csv --count 5 -o out.f32", 1, "dup.csv:3: t[2] = 1 is not greater than t[1] = 1");
  write("nan.csv", "0,1\n1,nan\n2,3\n");
  expect_failure("fit nan.csv -o s.json", 1, "nan.csv:2: p[1] = nan is not finite");
  write("word.csv", "0,1\n1,x\n");
  expect_failure("fit word.csv -o s.json", 1, "word.csv:2: field 2 'x' is not a number");
  write("one.csv", "0,1\n");
  expect_failure("fit one.csv -o s.json", 1, "at least 2 points");
  expect_failure("sample seed.csv --count 5 --bc periodic -o out.csv", 1, "periodic interpolation needs p[6] = p[0]");
  expect_failure("sample seed.csv --count 5 --range 0:13 --extrapolate error -o out.csv", 1,
                 "t = 13 is outside the domain [0, 12]");
  write("at.txt", "1\nfoo\n");
  expect_failure("sample seed.csv --at at.txt -o out.csv", 1, "at.txt:2: 'foo' is not a number");
  write("bad.json", "{\"degree\": 3");
  expect_failure("sample --spline bad.json --count 5 -o out.csv", 1, "bad.json: parse error");
  expect_failure("fit missing.csv -o s.json", 1, "missing.csv: cannot open");
  expect_failure("fit . -o s.json", 1, ".: is a folder, not a file");
  write("wide.csv", "0,1\n1,2,3\n");
  expect_failure("fit wide.csv -o s.json", 1, "wide.csv:2: expected 2 fields");
  expect_failure("sample seed.csv --count 5 -o nodir/out.csv", 1, "nodir/out.csv: cannot create");
  expect_no_files_but({"seed.csv", "dup.csv", "nan.csv", "word.csv", "one.csv", "at.txt", "bad.json", "wide.csv"});
}

TEST_F(Cli, FailureKeepsAnExistingOutputUntouched) {
  write("out.csv", "precious");
  write("dup.csv", "0,1\n0,2\n");
  EXPECT_EQ(run("sample dup.csv --count 5 -o out.csv").code, 1);
  EXPECT_EQ(read("out.csv"), "precious");
}

TEST_F(Cli, RefusesAnOutputLargerThanTheDisk) {
  // The job: 1e12 float32 samples (4 TB), refused before any work, with both sizes.
  const Result r = run("sample seed.csv --count 1e12 -o big.f32");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("big.f32: the output needs 4e+12 bytes, the file system has "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" free"), std::string::npos) << r.err;
  expect_failure("sample seed.csv --count 1e15 -o big.csv", 1, "big.csv: the output needs 4e+15 bytes or more");
  expect_no_files_but({"seed.csv"});
}

TEST_F(Cli, NpyInputAndPeriodicDefaultWrap) {
  // A closed 2-D curve as .npy: rows (t, x, y).
  write("circle.npy", npy_file(5, 3, {0, 1, 0, 1, 0, 1, 2, -1, 0, 3, 0, -1, 4, 1, 0}));
  const Result r = run("sample circle.npy --bc periodic --count 3 --range 1:9");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[1], "1,0,1");
  EXPECT_EQ(lines[3], "9,0,1");  // t = 9 wraps to t = 1
}

// ctest runs these with VK_DRIVER_FILES naming lavapipe; "no driver" is a file that is not there.
constexpr const char* no_driver = "VK_DRIVER_FILES=/nonexistent/icd.json";

TEST_F(Cli, GpuFloat64EqualsTheCpuDigitForDigit) {
  const Result cpu = run("sample seed.csv --count 1001 --range -1:13 --derivative 1 --device cpu");
  const Result gpu = run("sample seed.csv --count 1001 --range -1:13 --derivative 1 --device gpu --precision f64");
  ASSERT_EQ(gpu.code, 0) << gpu.err;
  EXPECT_EQ(gpu.out, cpu.out);
  EXPECT_EQ(gpu.err, "");
  for (const char* count : {"1", "2", "3"}) {  // K = 1 is A alone; the last of several is B exactly
    const std::string job = std::string("sample seed.csv --count ") + count + " --range 2.5:7";
    EXPECT_EQ(run(job + " --device gpu --precision f64").out, run(job + " --device cpu").out) << count;
  }
  const Result f32 = run("sample seed.csv --count 11 --device gpu:0 --precision f32");
  ASSERT_EQ(f32.code, 0) << f32.err;
  EXPECT_EQ(lines_of(f32.out).size(), 12u);
  // .f32 takes the device's floats as they are (a float sink): the .f64 file's values, which are
  // the same floats widened, written as floats.
  ASSERT_EQ(run("sample seed.csv --count 3001 --range -1:13 --device gpu --precision f32 -o g.f32").code, 0);
  ASSERT_EQ(run("sample seed.csv --count 3001 --range -1:13 --device gpu --precision f32 -o g.f64").code, 0);
  const std::string floats = read("g.f32");
  const std::string doubles = read("g.f64");
  ASSERT_EQ(floats.size(), 3001u * 4);
  ASSERT_EQ(doubles.size(), 3001u * 8);
  for (std::size_t i = 0; i < 3001; ++i) {
    float f;
    double v;
    std::memcpy(&f, floats.data() + i * 4, 4);
    std::memcpy(&v, doubles.data() + i * 8, 8);
    ASSERT_EQ(f, static_cast<float>(v)) << i;
    ASSERT_EQ(static_cast<double>(f), v) << i;  // float32 work: the double is a float
  }
}

// float32 far from 0 (t in [-1e9, -1e9 + 1], 51 positions with --at): the float64 values to
// float32's accuracy, with no note; and what float32 cannot carry (values past its range) is
// refused before anything is written, naming the case and --precision f64.
TEST_F(Cli, Float32FarFromZeroAndWhatItCannotCarry) {
  std::string points, at;
  for (int i = 0; i <= 50; ++i) {
    char line[96];
    std::snprintf(line, sizeof line, "%.17g,%.17g\n", -1e9 + i / 50.0, std::sin(i / 8.0));
    points += line;
    std::snprintf(line, sizeof line, "%.17g\n", -1e9 + i / 50.0 + 0.007);
    at += line;
  }
  write("far.csv", points);
  write("far.txt", at);
  const Result f32 = run("sample far.csv --at far.txt --derivative 1 --device gpu --precision f32");
  ASSERT_EQ(f32.code, 0) << f32.err;
  EXPECT_EQ(f32.err, "");
  const Result f64 = run("sample far.csv --at far.txt --derivative 1 --device cpu");
  const std::vector<std::string> got = lines_of(f32.out), want = lines_of(f64.out);
  ASSERT_EQ(got.size(), 52u);
  ASSERT_EQ(want.size(), 52u);
  double scale = 0, worst = 0;
  for (std::size_t i = 1; i < want.size(); ++i)
    scale = std::max(scale, std::abs(std::stod(want[i].substr(want[i].find(',') + 1))));
  for (std::size_t i = 1; i < got.size(); ++i) {
    const double g = std::stod(got[i].substr(got[i].find(',') + 1));
    const double w = std::stod(want[i].substr(want[i].find(',') + 1));
    ASSERT_TRUE(std::isfinite(g)) << got[i];
    worst = std::max(worst, std::abs(g - w) / scale);
  }
  EXPECT_LE(worst, 2e-6);
  write("huge.csv", "0,1e38\n1,-2e38\n2,1e38\n3,0\n");
  expect_failure("sample huge.csv --count 5 --device gpu --precision f32 -o out.f32", 1,
                 "float32 cannot carry derivative order 0 of this spline over [0, 3]: its values reach about");
  EXPECT_NE(run("sample huge.csv --count 5 --device gpu --precision f32").err.find("(use --precision f64)"),
            std::string::npos);
  EXPECT_EQ(run("sample huge.csv --count 5 --device gpu --precision f64 -o out.f64").code, 0);
  expect_no_files_but({"seed.csv", "far.csv", "far.txt", "huge.csv", "out.f64"});
}

TEST_F(Cli, AutoFallsBackToTheCpuWithANote) {
  const Result cpu = run("sample seed.csv --count 21 --device cpu");
  const Result fallback = run("sample seed.csv --count 21", no_driver);
  ASSERT_EQ(fallback.code, 0) << fallback.err;
  EXPECT_EQ(fallback.out, cpu.out);
  EXPECT_NE(fallback.err.find("bspline: note: no Vulkan device"), std::string::npos) << fallback.err;
  EXPECT_NE(fallback.err.find("evaluating on the CPU"), std::string::npos) << fallback.err;
  EXPECT_EQ(std::count(fallback.err.begin(), fallback.err.end(), '\n'), 1);
}

// "auto" runs a job on the CPU path where the only device is a CPU device (lavapipe), unless
// the job asks for float32 arithmetic: float64 output then equals --device cpu's, float32
// equals the device's.
TEST_F(Cli, AutoPrefersTheCpuPathToACpuDevice) {
  bspline::vulkan::DeviceInfo info;
  info.type = VK_PHYSICAL_DEVICE_TYPE_CPU;
  EXPECT_TRUE(bspline::vulkan::auto_prefers_cpu(info, false));
  EXPECT_FALSE(bspline::vulkan::auto_prefers_cpu(info, true));
  for (const VkPhysicalDeviceType gpu : {VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU, VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU,
                                         VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU}) {
    info.type = gpu;
    EXPECT_FALSE(bspline::vulkan::auto_prefers_cpu(info, false));
  }
  const std::vector<bspline::vulkan::DeviceInfo> devices = bspline::vulkan::Context::list_devices();
  if (devices.empty() || std::any_of(devices.begin(), devices.end(),
                                     [](const auto& d) { return d.type != VK_PHYSICAL_DEVICE_TYPE_CPU; })) {
    GTEST_SKIP() << "this machine has a Vulkan device that is not a CPU device";
  }
  const std::string job = "sample seed.csv --count 2001 --range -1:13 --derivative 1";
  const Result picked = run(job);
  ASSERT_EQ(picked.code, 0) << picked.err;
  EXPECT_EQ(picked.err, "");
  EXPECT_EQ(picked.out, run(job + " --device cpu").out);
  const Result single = run(job + " --precision f32");
  ASSERT_EQ(single.code, 0) << single.err;
  EXPECT_EQ(single.out, run(job + " --device gpu --precision f32").out);
  EXPECT_NE(single.out, picked.out);  // float32 arithmetic, not the CPU's float64
}

// --threads N: any N gives the bits of one thread, for grids and --at positions, in every
// format (the binary ones are written chunk by chunk by the threads, at their places in the
// file; one thread writes them in order); N must be a whole number from 1.
TEST_F(Cli, ThreadsGiveTheSameBits) {
  std::string at;
  for (int i = 0; i < 100000; ++i) at += std::to_string(13.0 * ((i * 7919) % 100000) / 100000.0 - 0.5) + "\n";
  write("at.txt", at);
  // More samples than three of the CPU path's chunks, the last one partial.
  for (const std::string job : {"--count 800001 --range -1:13 --derivative 2", "--at at.txt"}) {
    for (const std::string format : {"f64", "f32", "npy"}) {
      ASSERT_EQ(run("sample seed.csv " + job + " --device cpu --threads 1 -o one." + format).code, 0);
      for (const std::string threads : {"", " --threads 2", " --threads 3", " --threads 1e1"}) {
        const Result r = run("sample seed.csv " + job + " --device cpu" + threads + " -o many." + format);
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_EQ(read("many." + format), read("one." + format)) << job << threads;
      }
    }
  }
  // The formats agree with each other: the same doubles, as floats, with their positions.
  const std::string f64 = read("one.f64"), f32 = read("one.f32"), npy = read("one.npy");
  ASSERT_EQ(f64.size(), 100000 * sizeof(double));
  ASSERT_EQ(f32.size(), 100000 * sizeof(float));
  ASSERT_GT(npy.size(), 2 * f64.size());
  const std::size_t header = npy.size() - 2 * f64.size();
  for (std::size_t i = 0; i < 100000; i += 997) {
    double value = 0, from_npy = 0, t = 0;
    float single = 0;
    std::memcpy(&value, f64.data() + i * sizeof(double), sizeof(double));
    std::memcpy(&single, f32.data() + i * sizeof(float), sizeof(float));
    std::memcpy(&t, npy.data() + header + 2 * i * sizeof(double), sizeof(double));
    std::memcpy(&from_npy, npy.data() + header + (2 * i + 1) * sizeof(double), sizeof(double));
    EXPECT_EQ(single, static_cast<float>(value)) << i;
    EXPECT_EQ(from_npy, value) << i;
    EXPECT_EQ(t, std::stod(std::to_string(13.0 * ((static_cast<int>(i) * 7919) % 100000) / 100000.0 - 0.5))) << i;
  }
  for (const char* bad : {"0", "-2", "1.5", "two", "5000"}) {
    expect_failure(std::string("sample seed.csv --count 5 --device cpu --threads ") + bad + " -o bad.csv", 2,
                   std::string("--threads ") + bad + ": expected a whole number of threads from 1 to 4096");
  }
  expect_no_files_but({"seed.csv", "at.txt", "one.f64", "many.f64", "one.f32", "many.f32", "one.npy", "many.npy"});
}

TEST_F(Cli, GpuWithoutADeviceIsAnError) {
  const Result r = run("sample seed.csv --count 21 --device gpu -o out.csv", no_driver);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("bspline: error: no Vulkan device: the loader found no driver"), std::string::npos) << r.err;
  expect_failure("sample seed.csv --count 21 --device gpu:9 -o out.csv", 1, "no Vulkan device 9");
  expect_no_files_but({"seed.csv"});
}

// What `bspline devices` prints is what each device reports through the library.
TEST_F(Cli, DevicesListsWhatEachDeviceReports) {
  const Result r = run("devices");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<bspline::vulkan::DeviceInfo> devices = bspline::vulkan::Context::list_devices();
  ASSERT_FALSE(devices.empty());
  for (const bspline::vulkan::DeviceInfo& d : devices) {
    const std::string name = "gpu:" + std::to_string(d.index) + "  " + d.name + "\n";
    const std::size_t at = r.out.find(name);
    ASSERT_NE(at, std::string::npos) << r.out;
    const std::string block = r.out.substr(at, r.out.find("gpu:", at + 1) - at);
    for (const std::string& line : {"type " + std::string(bspline::vulkan::type_name(d.type)) + ",",
                                    "float64 " + std::string(d.float64 ? "yes" : "no"),
                                    "maxStorageBufferRange " + std::to_string(d.max_storage_buffer_range) + ",",
                                    "maxComputeWorkGroupCount.x " + std::to_string(d.max_workgroup_count_x) + ",",
                                    "maxComputeWorkGroupSize.x " + std::to_string(d.max_workgroup_size_x) + ",",
                                    "subgroupSize " + std::to_string(d.subgroup_size) + "\n"}) {
      EXPECT_NE(block.find(line), std::string::npos) << line << " in\n" << block;
    }
  }
  const Result none = run("devices", no_driver);
  EXPECT_EQ(none.code, 1);
  EXPECT_NE(none.err.find("no Vulkan device"), std::string::npos) << none.err;
}

TEST_F(Cli, InterruptedRunLeavesNoFile) {
  // CSV is written in order; .f32 by the threads, each at its place in the file.
  for (const std::string output : {"big.csv", "big.f32"}) {
    for (const char* signal : {"INT", "TERM"}) {
      // A job of minutes, stopped half a second in: mid-write.
      const std::string command = "cd '" + dir_.string() + "' && timeout --preserve-status -s " + signal +
                                  " 0.5 '" BSPLINE_EXE "' sample seed.csv --count 1e9 --device cpu -o " + output +
                                  "; echo $? > rc.txt";
      ASSERT_EQ(std::system(command.c_str()), 0);
      EXPECT_EQ(read("rc.txt"), std::string(signal) == "INT" ? "130\n" : "143\n") << signal << " " << output;
      expect_no_files_but({"seed.csv", "rc.txt"});
    }
  }
}

// A write that fails (here past a file size limit, ulimit -f, with SIGXFSZ ignored) is an
// error naming the output, from either writer (in order, and the threads' writes at their
// places), and leaves no file; a limit whose signal stops the run removes the temporary file
// too. The same job without the limit is written whole.
TEST_F(Cli, FailedWritesLeaveNoFile) {
  const std::string limited = "trap '' XFSZ; ulimit -f 64;";  // 32 or 64 KiB, by the shell's unit
  for (const std::string output : {"big.f32", "big.npy", "big.csv"}) {
    for (const std::string threads : {"", " --threads 1", " --threads 3"}) {
      const Result r = run("sample seed.csv --count 100000 --device cpu" + threads + " -o " + output, limited);
      EXPECT_EQ(r.code, 1) << output << threads << "\n" << r.err;
      EXPECT_NE(r.err.find("bspline: error: " + output + ": write failed: File too large"), std::string::npos) << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
      expect_no_files_but({"seed.csv"});
    }
  }
  const Result stopped = run("sample seed.csv --count 100000 --device cpu -o big.f32", "ulimit -f 64;");
  EXPECT_NE(stopped.code, 0);
  EXPECT_NE(stopped.code, 1);  // the signal, not an error message
  expect_no_files_but({"seed.csv"});
  ASSERT_EQ(run("sample seed.csv --count 100000 --device cpu -o big.f32").code, 0);
  EXPECT_EQ(read("big.f32").size(), 100000 * sizeof(float));
}

TEST_F(Cli, PlotWritesPngAndSvg) {
  const Result png = run("plot seed.csv -o seed.png");
  ASSERT_EQ(png.code, 0) << png.err;
  EXPECT_EQ(read("seed.png").substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const Result svg = run("plot seed.csv --count 50 -o seed.svg");
  ASSERT_EQ(svg.code, 0) << svg.err;
  EXPECT_EQ(read("seed.svg").rfind("<svg", 0), 0u);
  EXPECT_NE(read("seed.svg").find("<polyline"), std::string::npos);
}

TEST_F(Cli, PlotRefusesWhatItCannotDraw) {
  expect_failure("plot seed.csv -o seed.jpg", 2, "-o seed.jpg: a plot is written to a .png or .svg file");
  expect_failure("plot seed.csv --count 1 -o seed.svg", 2, "--count 1: a plot takes 2 to 10000000 samples");
  const Result r = run("plot seed.csv -o seed.png", no_driver);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("a PNG plot is drawn on a Vulkan device"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("write an .svg instead"), std::string::npos) << r.err;
  expect_no_files_but({"seed.csv"});
}
