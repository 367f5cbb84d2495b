// A real type that counts the floating-point operations done with it: the
// generated C, compiled as C++ with <prefix>real replaced by CountedReal,
// reports what one call executes (tests/contract/budget.py checks irkgen
// --report's estimate against it). + - * / and math functions count one each;
// negation, comparisons, fabs and copies count nothing.
#pragma once

#include <cmath>
#include <cstdio>

struct CountedReal {
  double v;
  static long& count() {
    static long n = 0;
    return n;
  }
  CountedReal() = default;
  CountedReal(double x) : v(x) {}  // NOLINT: literals and the driver's inputs convert implicitly
  explicit operator double() const { return v; }
  CountedReal& operator+=(CountedReal o) { return ++count(), v += o.v, *this; }
  CountedReal& operator-=(CountedReal o) { return ++count(), v -= o.v, *this; }
  CountedReal& operator*=(CountedReal o) { return ++count(), v *= o.v, *this; }
  CountedReal& operator/=(CountedReal o) { return ++count(), v /= o.v, *this; }
};

inline CountedReal operator+(CountedReal a, CountedReal b) { return a += b; }
inline CountedReal operator-(CountedReal a, CountedReal b) { return a -= b; }
inline CountedReal operator*(CountedReal a, CountedReal b) { return a *= b; }
inline CountedReal operator/(CountedReal a, CountedReal b) { return a /= b; }
inline CountedReal operator-(CountedReal a) { return -a.v; }
inline CountedReal operator+(CountedReal a) { return a; }
inline bool operator<(CountedReal a, CountedReal b) { return a.v < b.v; }
inline bool operator>(CountedReal a, CountedReal b) { return a.v > b.v; }
inline bool operator<=(CountedReal a, CountedReal b) { return a.v <= b.v; }
inline bool operator>=(CountedReal a, CountedReal b) { return a.v >= b.v; }
inline bool operator==(CountedReal a, CountedReal b) { return a.v == b.v; }
inline bool operator!=(CountedReal a, CountedReal b) { return a.v != b.v; }
inline CountedReal fabs(CountedReal a) { return std::fabs(a.v); }

#define IRKGEN_COUNTED_UNARY(f) \
  inline CountedReal f(CountedReal a) { return ++CountedReal::count(), std::f(a.v); }
#define IRKGEN_COUNTED_BINARY(f) \
  inline CountedReal f(CountedReal a, CountedReal b) { return ++CountedReal::count(), std::f(a.v, b.v); }
IRKGEN_COUNTED_UNARY(sin) IRKGEN_COUNTED_UNARY(cos) IRKGEN_COUNTED_UNARY(tan) IRKGEN_COUNTED_UNARY(asin)
IRKGEN_COUNTED_UNARY(acos) IRKGEN_COUNTED_UNARY(atan) IRKGEN_COUNTED_UNARY(sinh) IRKGEN_COUNTED_UNARY(cosh)
IRKGEN_COUNTED_UNARY(tanh) IRKGEN_COUNTED_UNARY(exp) IRKGEN_COUNTED_UNARY(log) IRKGEN_COUNTED_UNARY(sqrt)
IRKGEN_COUNTED_BINARY(pow) IRKGEN_COUNTED_BINARY(atan2)
#undef IRKGEN_COUNTED_UNARY
#undef IRKGEN_COUNTED_BINARY

// Prints the count when the program ends, to stderr.
struct CountedRealReport {
  ~CountedRealReport() { std::fprintf(stderr, "flops %ld\n", CountedReal::count()); }
};
inline CountedRealReport counted_real_report;
