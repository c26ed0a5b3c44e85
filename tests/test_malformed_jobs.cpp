// 500 malformed jobs through the `bspline` executable, generated from a fixed seed: valid
// inputs mutated (bytes flipped, lines dropped or repeated, numbers replaced by strange ones,
// files cut short), wrong and missing options, strange numbers in options. Whatever the job,
// the tool must exit normally with 0, 1 or 2 within its time; a failure must say why, on
// stderr, as `bspline: error: ...`, and leave no output and no temporary file; a success must
// leave its whole output. SHOW_JOBS=1 prints each failed job with its message.
#include <cstdint>
#include <cstdio>
#include <random>
#include <set>
#include <utility>

#include "cli_runner.hpp"

using namespace cli_runner;

namespace {

class MalformedJobs : public CliTest {};

// The valid inputs the mutations start from.
const std::string curve_csv =
    "# t, x, y\nt,x,y\n0,0,1\n0.5,0.4,0.9\n1.5,1,0.2\n2,1.2,-0.3\n3.25,0.8,-1\n4,0,-1.1\n5,-0.7,0\n";
const std::string at_txt = "0\n1.5\n# a comment\n\n12\n-3\n";
const std::vector<double> npy_rows = {0, 1, 1, 3, 2, -1, 4, 0.5, 7, 2, 8, 0, 9, 1};  // (7, 2)

// clang-format off
const std::vector<std::string> strange_numbers = {
    "nan", "-nan", "inf", "-inf", "1e309", "-1e309", "1e-320", "4.9e-324", "-0", "0", "1e300", "-1e-300",
    "1.7976931348623157e308", "0x10", "1,2", "--", "", " ", "+", "1e", "99999999999999999999999999999",
    "0.1.2", "\xef\xbc\x91", "1e-12", "2", "12"};
// clang-format on

class JobGenerator {
 public:
  explicit JobGenerator(std::uint64_t seed) : random_(seed) {}

  std::size_t below(std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(random_); }
  bool chance(double p) { return std::bernoulli_distribution(p)(random_); }
  const std::string& pick(const std::vector<std::string>& options) { return options[below(options.size())]; }

  // One to three mutations of a text file: its numbers, its lines, its bytes.
  std::string mutate_text(std::string text) {
    for (std::size_t k = 0, count = 1 + below(3); k < count; ++k) {
      std::vector<std::string> lines = split_lines(text);
      switch (below(7)) {
        case 0: {  // one number replaced
          std::string& line = lines[below(lines.size())];
          const std::size_t at = line.empty() ? 0 : below(line.size());
          std::size_t end = at;
          while (end < line.size() && line[end] != ',' && line[end] != ' ') ++end;
          line.replace(at, end - at, pick(strange_numbers));
          break;
        }
        case 1:
          lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(below(lines.size())));
          break;
        case 2: {
          const std::size_t i = below(lines.size());
          lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(i), lines[i]);
          break;
        }
        case 3:
          std::swap(lines[below(lines.size())], lines[below(lines.size())]);
          break;
        case 4: {  // a field too many or too few
          std::string& line = lines[below(lines.size())];
          if (chance(0.5)) {
            line += "," + pick(strange_numbers);
          } else if (const auto comma = line.rfind(','); comma != std::string::npos) {
            line.erase(comma);
          }
          break;
        }
        default:
          text = mutate_bytes(join_lines(lines));
          continue;
      }
      text = join_lines(lines);
    }
    return text;
  }

  // One to three byte-level mutations: flips, random bytes inserted, the end cut off.
  std::string mutate_bytes(std::string bytes) {
    for (std::size_t k = 0, count = 1 + below(3); k < count && !bytes.empty(); ++k) {
      const std::size_t at = below(bytes.size());
      switch (below(4)) {
        case 0:
          bytes[at] = static_cast<char>(bytes[at] ^ (1 << below(8)));
          break;
        case 1:
          bytes[at] = static_cast<char>(below(256));
          break;
        case 2:
          bytes.insert(at, std::string(1 + below(8), static_cast<char>(below(256))));
          break;
        default:
          bytes.resize(at);
      }
    }
    return bytes;
  }

 private:
  static std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> lines = lines_of(text);
    if (lines.empty()) lines.emplace_back();
    return lines;
  }
  static std::string join_lines(const std::vector<std::string>& lines) {
    std::string text;
    for (const std::string& line : lines) text += line + "\n";
    return text;
  }

  std::mt19937_64 random_;
};

// One job: its command line, the input files it reads (name, content) and its output.
struct Job {
  std::string arguments;
  std::vector<std::pair<std::string, std::string>> inputs;
  std::string output;  // "" when it writes to stdout (or nothing)
};

// A generated job: a subcommand, an input (mutated most of the time), options from pools of
// good and bad values, sometimes an unknown, repeated or truncated option.
Job make_job(JobGenerator& g, const std::string& spline_json) {
  Job job;
  auto write = [&](const std::string& name, std::string content) { job.inputs.emplace_back(name, std::move(content)); };
  const std::size_t what = g.below(20);
  const std::string command = what < 12   ? "sample"
                              : what < 16 ? "fit"
                              : what < 18 ? "plot"
                                          : g.pick({"", "bogus", "devices --x", "demo extra"});
  job.arguments = command;
  // The input.
  const std::size_t input = g.below(4);
  const bool mutated = g.chance(0.75);
  if (input == 0) {
    write("in.csv", mutated ? g.mutate_text(curve_csv) : curve_csv);
    job.arguments += " in.csv";
  } else if (input == 1) {
    const std::string npy = npy_file(7, 2, npy_rows);
    write("in.npy", mutated ? g.mutate_bytes(npy) : npy);
    job.arguments += " in.npy";
  } else if (input == 2 && command == "sample") {
    write("in.json", mutated ? g.mutate_text(spline_json) : spline_json);
    job.arguments += " --spline in.json";
  } else if (g.chance(0.5)) {
    job.arguments += " " + g.pick({"missing.csv", "-", "''", "in.csv in.csv", "."});
  } else {
    write("in.txt", mutated ? g.mutate_bytes(curve_csv) : curve_csv);
    job.arguments += " in.txt";
  }
  // Options, each present or not, from good and bad values.
  auto option = [&](double p, const std::string& name, const std::vector<std::string>& values) {
    if (g.chance(p)) job.arguments += " " + name + " '" + g.pick(values) + "'";
  };
  option(0.3, "--degree", {"1", "3", "5", "2", "15", "0", "16", "-1", "abc", "1e3", "3.0", ""});
  option(0.3, "--bc",
         {"natural", "periodic", "L1=0 R1=0", "L1=1,0 R1=0,1", "L1=", "L1=0 L1=0", "X1=0", "L9=0 R1=0", "L1=nan R1=0",
          "L1=1e309 R1=0", "L1=0,0,0 R1=0", "", "natural periodic"});
  const bool counted = command != "sample" || g.chance(0.8);
  if (counted) {
    option(command == "sample" ? 1.0 : 0.3, "--count",
           {"1", "2", "7", "100", "1000", "0", "-3", "2.5", "1e400", "nan", "inf", "abc", "", "1e15", "5e7x"});
  }
  if (command == "sample") {
    if (!counted || g.chance(0.1)) {
      if (g.chance(0.7)) write("at.txt", g.chance(0.6) ? g.mutate_text(at_txt) : at_txt);
      job.arguments += " --at at.txt";
    }
    option(0.25, "--range", {"0:1", "1:0", "-1:13", "nan:1", "a:b", "0:inf", "1e308:-1e308", "5", ":", "3:3"});
    option(0.25, "--derivative", {"0", "1", "3", "20", "-1", "x", "1.5"});
    option(0.25, "--extrapolate", {"extend", "clamp", "nan", "error", "periodic", "bogus", ""});
    option(0.1, "--precision", {"f32", "f64", "f16", ""});
  }
  // Most jobs stay on the CPU (lavapipe's start-up costs 0.1 s a job); some try devices.
  if (command == "sample")
    job.arguments += g.chance(0.8) ? " --device cpu"
                                   : " --device '" + g.pick({"auto", "gpu", "gpu:0", "gpu:99", "tpu", "gpu:-1"}) + "'";
  if (g.chance(0.05)) job.arguments += " " + g.pick({"--frobnicate", "--degree", "-o", "--count 5 --count 6", "--bc"});
  if (g.chance(0.8)) {
    const std::vector<std::string> outputs =
        command == "plot" ? std::vector<std::string>{"out.png", "out.svg", "out.jpg", "out"}
                          : std::vector<std::string>{"out.csv",  "out.f32", "out.f64",       "out.npy",
                                                     "out.json", "out.xyz", "nodir/out.csv", "out"};
    job.output = g.pick(outputs);
    job.arguments += " -o " + job.output;
  }
  // 1e15 samples to stdout would be a legitimate job of days: counts that large go to files
  // (where they are refused for want of space).
  if (job.output.empty() || job.output.find('.') == std::string::npos) {
    const std::size_t at = job.arguments.find("'1e15'");
    if (at != std::string::npos) job.arguments.replace(at, 6, "'1e2'");
  }
  return job;
}

}  // namespace

TEST_F(MalformedJobs, FiveHundredFromAFixedSeedFailCleanlyOrSucceedWhole) {
  ASSERT_EQ(run("fit seed.csv -o seed.json").code, 0);
  const std::string spline_json = read("seed.json");
  JobGenerator generator(20261213);
  std::set<std::string> messages;
  int failures = 0, successes = 0;
  for (int index = 0; index < 500; ++index) {
    const Job job = make_job(generator, spline_json);
    std::set<std::string> expected = {"seed.csv", "seed.json", "out.txt", "err.txt"};
    for (const auto& [name, content] : job.inputs) {
      write(name, content);
      expected.insert(name);
    }
    // `timeout` turns a hang into exit 124; a crash shows as 128 + the signal.
    const Result r = run(job.arguments, "timeout -s KILL 60");
    SCOPED_TRACE("job " + std::to_string(index) + ": bspline " + job.arguments + "\nstderr: " + r.err);
    ASSERT_TRUE(r.code == 0 || r.code == 1 || r.code == 2) << "exit " << r.code;
    const std::vector<std::string> lines = lines_of(r.err);
    for (const std::string& line : lines) EXPECT_EQ(line.rfind("bspline: ", 0), 0u) << line;
    if (r.code == 0) {
      ++successes;
      if (!job.output.empty()) {
        EXPECT_TRUE(fs::exists(path(job.output))) << "no output";
        EXPECT_GT(fs::file_size(path(job.output)), 0u);
        expected.insert(job.output);
      }
    } else {
      ++failures;
      ASSERT_FALSE(lines.empty()) << "a failure without a message";
      EXPECT_EQ(lines.back().rfind("bspline: error: ", 0), 0u) << lines.back();
      EXPECT_GT(lines.back().size(), std::string("bspline: error: ").size() + 5);
      messages.insert(lines.back().substr(0, 40));
      if (std::getenv("SHOW_JOBS")) std::printf("%s\n    %s\n", job.arguments.c_str(), lines.back().c_str());
    }
    for (const auto& entry : fs::directory_iterator(dir_)) {
      EXPECT_TRUE(expected.count(entry.path().filename().string())) << "left behind: " << entry.path().filename();
    }
    for (const auto& [name, content] : job.inputs) fs::remove(path(name));
    if (!job.output.empty()) fs::remove(path(job.output));
    if (HasFatalFailure()) return;
  }
  // The generator's mix: most jobs fail, some succeed, and the failures differ.
  EXPECT_GT(failures, 250);
  EXPECT_GE(successes, 10);
  EXPECT_GT(messages.size(), 40u);
  std::printf("500 jobs: %d succeeded, %d failed with %zu distinct messages\n", successes, failures, messages.size());
}
