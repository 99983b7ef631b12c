// The one comparison of a result with its reference (a GPU kernel with its
// CPU reference, a transform with PyWavelets...): max and mean error, the
// element of the largest, how many elements are over the tolerance and the
// first of them with both values, under one NaN policy: NaN anywhere (in
// either input, or as the difference of two infinities) is a failure of that
// element and makes max_error and mean_error +inf, so every threshold on them
// fails too.
//
//   const test::Comparison c = test::compare(cpu, gpu, 1e-5);
//   EXPECT_TRUE(c.ok()) << c.describe();
//   EXPECT_LT(c.mean_error, 2e-7) << c.describe();
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <span>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace meshwave::test {

// The error of one element: |a - b| for numbers (and complex numbers), the
// largest component difference for glm vectors. NaN when either is NaN.
struct MaxAbsDifference {
  template <class A, class B>
  double operator()(const A& a, const B& b) const {
    if constexpr (std::is_arithmetic_v<A>) {
      return std::abs(double(a) - double(b));
    } else if constexpr (requires {
                           std::real(a);
                           std::imag(a);
                         }) {
      return std::abs(std::complex<double>(a) - std::complex<double>(b));
    } else {
      double e = 0;
      for (int k = 0; k < a.length(); ++k) {
        const double d = std::abs(double(a[k]) - double(b[k]));
        if (std::isnan(d)) return d;  // std::max would drop it
        e = std::max(e, d);
      }
      return e;
    }
  }
};

// The Euclidean distance of two glm vectors.
struct EuclideanDistance {
  template <class A, class B>
  double operator()(const A& a, const B& b) const {
    double sum = 0;
    for (int k = 0; k < a.length(); ++k) {
      const double d = double(a[k]) - double(b[k]);
      sum += d * d;
    }
    return std::sqrt(sum);
  }
};

namespace detail {
template <class T>
std::string show(const T& v) {
  std::ostringstream s;
  s.precision(9);
  if constexpr (std::is_arithmetic_v<T>) {
    s << +v;  // +: uint8 values as numbers
  } else if constexpr (requires { std::real(v); }) {
    s << v;
  } else {
    s << "(";
    for (int k = 0; k < v.length(); ++k) s << (k ? ", " : "") << double(v[k]);
    s << ")";
  }
  return s.str();
}
}  // namespace detail

struct Comparison {
  std::size_t expected_size = 0, actual_size = 0;  // compared: the first min of the two
  double tolerance = 0;
  double max_error = 0;                      // +inf when any element is NaN
  double mean_error = 0;                     // +inf when any element is NaN
  std::size_t argmax = 0;                    // the element of the largest error (the first NaN, if any)
  std::size_t failures = 0;                  // elements over the tolerance or NaN
  std::size_t nan_count = 0;                 // elements that are NaN
  std::ptrdiff_t first_failure = -1;         // the first element over the tolerance or NaN, -1 when none
  std::string first_expected, first_actual;  // its two values

  bool ok() const { return expected_size == actual_size && failures == 0; }
  std::string describe() const {
    std::ostringstream s;
    s.precision(6);
    if (expected_size != actual_size)
      s << "sizes differ (" << expected_size << " vs " << actual_size << "); ";
    s << "max error " << max_error << " at " << argmax << ", mean error " << mean_error << ", " << failures
      << " of " << std::min(expected_size, actual_size) << " over " << tolerance;
    if (nan_count) s << " (" << nan_count << " NaN)";
    if (first_failure >= 0)
      s << ", first at " << first_failure << " (expected " << first_expected << ", got " << first_actual
        << ")";
    return s.str();
  }
};

// Compares `actual` with `expected` element by element; `error` is the error
// of one element (MaxAbsDifference, EuclideanDistance or any callable).
template <class A, class B, class Error = MaxAbsDifference>
Comparison compare(std::span<const A> expected, std::span<const B> actual, double tolerance,
                   Error error = {}) {
  EXPECT_EQ(expected.size(), actual.size()) << "compared sequences of different sizes";
  Comparison c;
  c.expected_size = expected.size();
  c.actual_size = actual.size();
  c.tolerance = tolerance;
  const std::size_t n = std::min(expected.size(), actual.size());
  double sum = 0;
  std::size_t first_nan = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = error(expected[i], actual[i]);
    const bool nan = std::isnan(e);
    if (nan && c.nan_count++ == 0) first_nan = i;
    if (nan || e > tolerance) {
      if (c.first_failure < 0) {
        c.first_failure = static_cast<std::ptrdiff_t>(i);
        c.first_expected = detail::show(expected[i]);
        c.first_actual = detail::show(actual[i]);
      }
      ++c.failures;
    }
    if (nan) continue;
    if (e > c.max_error) {
      c.max_error = e;
      c.argmax = i;
    }
    sum += e;
  }
  c.mean_error = n ? sum / double(n) : 0.0;
  if (c.nan_count) {
    c.max_error = c.mean_error = std::numeric_limits<double>::infinity();
    c.argmax = first_nan;
  }
  return c;
}

// The same for any two contiguous containers (std::vector, std::array...).
template <class CA, class CB, class Error = MaxAbsDifference>
requires requires(const CA& a, const CB& b) {
  std::span(a);
  std::span(b);
}
Comparison compare(const CA& expected, const CB& actual, double tolerance, Error error = {}) {
  using A = std::remove_const_t<typename decltype(std::span(expected))::element_type>;
  using B = std::remove_const_t<typename decltype(std::span(actual))::element_type>;
  return compare<A, B, Error>(std::span<const A>(expected), std::span<const B>(actual), tolerance, error);
}

}  // namespace meshwave::test
