// Floating-point arithmetic whose result no compiler, flag or CPU can change (docs/format.md,
// "Determinism"). Every decision that shapes a token sequence is made from IEEE-754 binary64 basic
// operations (+ - * / sqrt), each correctly rounded, applied in the order the source writes them. Two
// things could still change a result: contraction of a * b + c into one fused multiply-add (clang's
// default once FMA is available, any compiler's under -ffp-contract=fast), and value-changing
// optimizations (-ffast-math's reassociation, reciprocals). The first is made impossible by rounding
// every product that an addition consumes through rounded(); the second is refused here.
#pragma once

#include <cfloat>
#include <limits>

#if defined(__FAST_MATH__) || defined(__ASSOCIATIVE_MATH__) || defined(__RECIPROCAL_MATH__)
#error \
    "pmtok must not be compiled with -ffast-math (or -fassociative-math, -freciprocal-math): token sequences would depend on the compiler"
#endif
static_assert(std::numeric_limits<double>::is_iec559, "pmtok needs IEEE-754 doubles");
static_assert(FLT_EVAL_METHOD == 0, "pmtok needs double arithmetic rounded to double (SSE2, not x87)");

namespace pmtok::fp {

// x, rounded to a double and hidden from the optimizer: the compiler cannot tell that it is a
// product, so cannot fuse it with the addition that consumes it. The empty asm costs no instruction.
inline double rounded(double x) {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
    __asm__("" : "+x"(x));
#elif defined(__GNUC__) && (defined(__aarch64__) || defined(__arm__))
    __asm__("" : "+w"(x));
#else
    volatile double v = x;
    x = v;
#endif
    return x;
}

// a * b, rounded once, whatever consumes it.
inline double mul(double a, double b) { return rounded(a * b); }

}  // namespace pmtok::fp
