// SPDX-License-Identifier: Apache-2.0
// torsion-detectability's statistics.

#include "statistics.hpp"

#include <algorithm>
#include <cmath>

namespace torsion::detectability {
namespace {

double binomial_cdf(std::size_t k, std::size_t n, double p) {  // P(X <= k)
  if (p <= 0) return 1.0;
  if (p >= 1) return k >= n ? 1.0 : 0.0;
  double s = 0;
  for (std::size_t i = 0; i <= k && i <= n; ++i) {
    const double di = static_cast<double>(i), dn = static_cast<double>(n);
    s += std::exp(std::lgamma(dn + 1) - std::lgamma(di + 1) - std::lgamma(dn - di + 1) + di * std::log(p) +
                  (dn - di) * std::log1p(-p));
  }
  return std::min(s, 1.0);
}

}  // namespace

// Bisection to the 2^-60 resolution of p.
double upper95(std::size_t k, std::size_t n) {
  if (n == 0 || k >= n) return 1.0;
  double lo = 0, hi = 1;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (binomial_cdf(k, n, mid) > 0.05 ? lo : hi) = mid;
  }
  return hi;
}

double lower95(std::size_t k, std::size_t n) {
  if (n == 0 || k == 0) return 0.0;
  double lo = 0, hi = 1;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (1.0 - binomial_cdf(k - 1, n, mid) < 0.05 ? lo : hi) = mid;
  }
  return lo;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

}  // namespace torsion::detectability
