// poly_roots: the real roots of a polynomial of degree up to 6 in an interval, for the surfaces
// whose ray equation is a quartic (torus) or, in a spline's parameter, a sextic (lathe). Root isolation by the derivative (Yuksel,
// "High-Performance Polynomial Root Finding for Graphics", HPG 2022;
// docs/analytic-oracles.md § D.13): the roots of p' split [lo, hi] into pieces on which p is
// monotone, so each piece holds at most one root, found where p changes sign by Newton's method
// kept inside the bracket (bisection when a step leaves it). A double root (a ray tangent to the
// surface) is a root of p' where |p| is within p's error bound (its rounding, and the error of the
// coefficients when the caller knows it): it is reported once. All in double; no tolerance
// depends on the scale of the coefficients.
#pragma once

namespace ris {

inline constexpr int kMaxPolyDegree = 6;

// p(x) = c[0] + c[1] x + ... + c[degree] x^degree, degree <= kMaxPolyDegree. Writes the roots in
// [lo, hi] to roots in increasing order and returns how many (at most degree). A leading
// coefficient of 0 lowers the degree; the zero polynomial has no roots reported. c_error, when
// given, bounds the absolute error of each coefficient (computed coefficients: a double root then
// survives the rounding that lifts it off zero).
int poly_roots(const double* c, int degree, double lo, double hi, double* roots,
               const double* c_error = nullptr);

// p(x) by Horner's rule, and a bound on its rounding error (Higham 2002, eq. 5.3 in running form).
double poly_eval(const double* c, int degree, double x, double* error_bound = nullptr);

}  // namespace ris
