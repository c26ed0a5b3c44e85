// CPU work on several threads (bspline/parallel.hpp): parallel_for's pieces, and evaluation on
// any number of threads giving the single thread's bits (Spline::evaluate, evaluate_grid,
// interpolate_all).

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include "bspline/batch.hpp"
#include "bspline/error.hpp"
#include "bspline/grid.hpp"
#include "bspline/interpolate.hpp"
#include "bspline/parallel.hpp"
#include "helpers.hpp"

namespace {

using bspline::Extrapolation;
using bspline::Spline;

// m + 1 points with uneven spacing and d smooth components.
Spline fitted(std::size_t m, int degree, std::size_t d, bool periodic) {
  std::vector<double> t(m + 1), p((m + 1) * d);
  for (std::size_t i = 0; i <= m; ++i) {
    const double x = static_cast<double>(i);
    t[i] = x + 0.4 * std::sin(x);
    for (std::size_t k = 0; k < d; ++k)
      p[i * d + k] = std::sin(t[i] / 5 + static_cast<double>(k)) * (1.0 + static_cast<double>(k));
  }
  if (periodic) p = helpers::closed(p, d);
  return bspline::interpolate({t, p, d}, degree,
                              periodic ? bspline::Boundary::periodic() : bspline::Boundary::natural());
}

}  // namespace

TEST(ParallelFor, PiecesCoverTheRangeOnceAndRespectTheGrain) {
  for (const std::size_t count : {0ul, 1ul, 999ul, 1000ul, 2001ul, 100000ul, 123457ul}) {
    for (const unsigned threads : {0u, 1u, 2u, 3u, 8u}) {
      std::vector<int> seen(count, 0);
      std::mutex lock;
      std::vector<std::pair<std::size_t, std::size_t>> pieces;
      bspline::parallel_for(count, 1000, threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) ++seen[i];
        const std::scoped_lock hold(lock);
        pieces.emplace_back(begin, end);
      });
      EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int s) { return s == 1; })) << count << " " << threads;
      std::sort(pieces.begin(), pieces.end());
      for (std::size_t k = 0; k + 1 < pieces.size(); ++k) {  // all but the last at least the grain
        EXPECT_GE(pieces[k].second - pieces[k].first, 1000u) << count << " " << threads;
      }
      if (count == 0) {
        EXPECT_TRUE(pieces.empty());
      }
      if (threads == 1 || count < 2000) {
        EXPECT_LE(pieces.size(), 1u) << count << " " << threads;
      }
    }
  }
}

TEST(ParallelFor, UsesSeveralThreadsAndOneWhenAskedFor) {
  const auto threads_used = [](unsigned threads) {
    std::mutex lock;
    std::vector<std::thread::id> ids;
    bspline::parallel_for(64, 1, threads, [&](std::size_t, std::size_t) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));  // long enough that no thread takes every piece
      const std::scoped_lock hold(lock);
      if (std::find(ids.begin(), ids.end(), std::this_thread::get_id()) == ids.end())
        ids.push_back(std::this_thread::get_id());
    });
    return ids;
  };
  const std::vector<std::thread::id> one = threads_used(1);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0], std::this_thread::get_id());  // the caller's own
  EXPECT_GE(threads_used(4).size(), 2u);
  EXPECT_LE(threads_used(4).size(), 4u);
  EXPECT_EQ(bspline::resolve_threads(3), 3u);
  EXPECT_GE(bspline::resolve_threads(0), 1u);
}

TEST(ParallelFor, RethrowsTheFirstPiecesExceptionAfterEveryPieceRan) {
  std::atomic<std::size_t> done{0};
  try {
    bspline::parallel_for(100, 10, 4, [&](std::size_t begin, std::size_t end) {
      done += end - begin;
      if (begin >= 30) throw std::runtime_error("piece at " + std::to_string(begin));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "piece at 30");
  }
  EXPECT_EQ(done.load(), 100u);
}

TEST(ParallelFor, VectorVariantIsOneThatExists) {
  const std::string_view v = bspline::vector_variant();
  EXPECT_TRUE(v == "avx512f" || v == "avx2" || v == "baseline") << v;
}

// Sorted, unsorted and outside samples, every extrapolation mode that applies, orders up to
// the degree + 1: any thread count gives the bits of one.
TEST(ParallelEvaluation, AnyThreadCountGivesTheSameBits) {
  struct Case {
    int degree;
    std::size_t d;
    bool periodic;
  };
  for (const Case c : {Case{3, 1, false}, Case{5, 3, false}, Case{3, 2, true}, Case{1, 1, false}}) {
    const Spline s = fitted(2000, c.degree, c.d, c.periodic);
    const double a = s.domain_begin(), b = s.domain_end(), width = b - a;
    std::vector<double> sorted(150001), shuffled(150001);
    bspline::grid_positions(0, sorted.size(), a - 0.05 * width, b + 0.05 * width, sorted);
    std::mt19937_64 random(7);
    std::uniform_real_distribution<double> where(a - 0.1 * width, b + 0.1 * width);
    for (double& x : shuffled) x = where(random);
    std::vector<Extrapolation> modes{Extrapolation::extend, Extrapolation::clamp, Extrapolation::nan};
    if (c.periodic) modes.push_back(Extrapolation::periodic);
    for (const auto* t : {&sorted, &shuffled}) {
      for (const Extrapolation mode : modes) {
        for (int order = 0; order <= c.degree + 1; order += (order == 0 ? 1 : c.degree)) {
          std::vector<double> one(t->size() * c.d), many(t->size() * c.d);
          s.evaluate(*t, one, order, mode, 1);
          for (const unsigned threads : {0u, 2u, 3u, 7u}) {
            std::fill(many.begin(), many.end(), -1.0);
            s.evaluate(*t, many, order, mode, threads);
            // NaN (the nan mode) compared as bits.
            ASSERT_EQ(0, std::memcmp(one.data(), many.data(), one.size() * sizeof(double)))
                << "degree " << c.degree << " order " << order << " threads " << threads;
          }
        }
      }
    }
  }
}

// evaluate_grid is evaluate() at grid_positions, bit for bit, for any first sample and thread
// count; its refusals name the problem, and the good cases beside them are accepted.
TEST(ParallelEvaluation, GridEqualsEvaluateAtItsPositions) {
  const Spline s = fitted(500, 3, 2, false);
  const std::size_t total = 100003;
  const double a = s.domain_begin() - 3, b = s.domain_end() + 2;
  std::vector<double> t(total), want(2 * total);
  bspline::grid_positions(0, total, a, b, t);
  s.evaluate(t, want, 1, {}, 1);
  for (const unsigned threads : {1u, 2u, 5u}) {
    for (const std::size_t first : {0ul, 1ul, 40000ul, total - 1}) {
      std::vector<double> got(2 * (total - first));
      s.evaluate_grid(total, a, b, first, got, 1, {}, threads);
      ASSERT_TRUE(std::equal(got.begin(), got.end(), want.begin() + static_cast<std::ptrdiff_t>(2 * first)))
          << first << " " << threads;
    }
  }
  std::vector<double> one(2);
  s.evaluate_grid(1, 2.5, 2.5, 0, one);  // a grid of one sample is a
  EXPECT_EQ(one, s.evaluate(2.5));
  std::vector<double> three(3);
  EXPECT_THROW(s.evaluate_grid(10, a, b, 0, three), bspline::Error);  // not whole rows
  std::vector<double> two_rows(4);
  EXPECT_NO_THROW(s.evaluate_grid(10, a, b, 8, two_rows));
  EXPECT_THROW(s.evaluate_grid(10, a, b, 9, two_rows), bspline::Error);  // past the grid's end
  EXPECT_THROW(s.evaluate_grid(10, a, INFINITY, 0, two_rows), bspline::Error);
  try {
    s.evaluate_grid(10, a, b, 0, two_rows, 0, Extrapolation::error);
    FAIL() << "no exception";
  } catch (const bspline::Error& e) {
    EXPECT_EQ(e.kind(), bspline::ErrorKind::domain);
    EXPECT_NE(std::string(e.what()).find("outside the domain"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(s.evaluate_grid(10, s.domain_begin(), s.domain_end(), 0, two_rows, 0, Extrapolation::error));
}

TEST(ParallelEvaluation, BatchFitOnAnyThreadCountGivesTheSameSplines) {
  std::vector<std::vector<double>> ts, ps;
  for (std::size_t c = 0; c < 40; ++c) {
    const std::size_t m = 20 + 7 * c;
    ts.emplace_back(m + 1);
    ps.emplace_back(m + 1);
    for (std::size_t i = 0; i <= m; ++i) {
      ts.back()[i] = static_cast<double>(i) + 0.3 * std::sin(static_cast<double>(i + c));
      ps.back()[i] = std::cos(ts.back()[i] / 3 + static_cast<double>(c));
    }
  }
  std::vector<bspline::CurveProblem> problems;
  for (std::size_t c = 0; c < ts.size(); ++c) problems.push_back({{ts[c], ps[c], 1}, 3, bspline::Boundary::natural()});
  const std::vector<Spline> one = bspline::interpolate_all(problems, 1);
  for (const unsigned threads : {0u, 2u, 16u}) {
    const std::vector<Spline> many = bspline::interpolate_all(problems, threads);
    ASSERT_EQ(many.size(), one.size());
    for (std::size_t c = 0; c < one.size(); ++c) {
      EXPECT_TRUE(std::ranges::equal(many[c].coefficients(), one[c].coefficients())) << c;
    }
  }
}
