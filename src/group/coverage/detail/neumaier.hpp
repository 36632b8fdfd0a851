// Compensated summation (Neumaier's variant of Kahan's), shared by the coverage kernel and its
// reference: the cost is a sum of up to 1e8 positive terms that an outside program recomputes to 1e-9 relative.
#pragma once

#include <cmath>

namespace ef::coverage::detail {

struct Neumaier {
  double sum = 0.0, comp = 0.0;
  void add(double v) {
    const double t = sum + v;
    if (std::fabs(sum) >= std::fabs(v))
      comp += (sum - t) + v;
    else
      comp += (v - t) + sum;
    sum = t;
  }
  double value() const { return sum + comp; }
};

}  // namespace ef::coverage::detail
