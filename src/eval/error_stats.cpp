#include "pgdvio/eval/error_stats.hpp"

#include <algorithm>
#include <cmath>

namespace pgdvio {

ErrorStats compute_error_stats(std::vector<double> e) {
  ErrorStats st;
  st.count = e.size();
  if (e.empty()) return st;
  const double n = static_cast<double>(e.size());
  double sum = 0;
  for (double x : e) {
    sum += x;
    st.sse += x * x;
  }
  st.mean = sum / n;
  st.rmse = std::sqrt(st.sse / n);
  double var = 0;
  for (double x : e) var += (x - st.mean) * (x - st.mean);
  st.std = std::sqrt(var / n);
  std::sort(e.begin(), e.end());
  st.min = e.front();
  st.max = e.back();
  const std::size_t m = e.size() / 2;
  st.median = e.size() % 2 == 1 ? e[m] : 0.5 * (e[m - 1] + e[m]);
  return st;
}

}  // namespace pgdvio
