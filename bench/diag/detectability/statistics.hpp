// SPDX-License-Identifier: Apache-2.0
#pragma once
// torsion-detectability's statistics: binomial confidence bounds and the median.

#include <cstddef>
#include <vector>

namespace torsion::detectability {

// One-sided 95 % Clopper-Pearson bounds on p from k successes in n trials.
// upper: P(X <= k | p) = 0.05; lower: P(X >= k | p) = 0.05.
double upper95(std::size_t k, std::size_t n);
double lower95(std::size_t k, std::size_t n);

double median(std::vector<double> v);  // 0 for none

// k / n, 0 when n is 0.
inline double fraction(std::size_t k, std::size_t n) {
  return n ? static_cast<double>(k) / static_cast<double>(n) : 0.0;
}

}  // namespace torsion::detectability
