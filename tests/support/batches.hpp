// batches: statistics of an estimator from independent batches (renders with different seeds),
// for estimators whose pixels are correlated (a light path splats into many pixels, ch12, ch13),
// and Student's t for their means (a batch standard error has batches - 1 degrees of freedom).
#pragma once

#include <vector>

#include "common/image/image.hpp"

namespace ris::test {

// The mean of channel c over the pixel rectangle [x0, x1) x [y0, y1).
double region_mean(const Image& image, int x0, int y0, int x1, int y1, int c);

// The mean of a statistic over batches and the standard error of that mean.
struct BatchStats {
  double mean = 0, se = 0;
  int batches = 0;
};
BatchStats batch_stats(const std::vector<double>& values);

// The regularised incomplete beta function I_x(a, b) (continued fraction, Numerical Recipes 6.4).
double regularized_beta(double a, double b, double x);
// P(|T| >= |t|) for T ~ Student's t with dof degrees of freedom.
double student_t_two_sided(double t, double dof);

// Welch's test of two independent batch means: t = (mean_a - mean_b) / sqrt(se_a^2 + se_b^2)
// with the Welch-Satterthwaite degrees of freedom.
struct WelchTest {
  double t = 0, dof = 0, p = 1;
};
WelchTest welch_test(const BatchStats& a, const BatchStats& b);
// One batch mean against an exact value: t = (mean - expected) / se with batches - 1 dof.
WelchTest t_test(const BatchStats& a, double expected);

}  // namespace ris::test
