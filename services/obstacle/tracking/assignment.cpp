#include "services/obstacle/tracking/assignment.h"

#include <algorithm>
#include <limits>

namespace xhmap::tracking {

void AssignmentSolver::Reserve(int rows, int cols) {
  const std::size_t n = static_cast<std::size_t>(std::max(rows, cols)) + 1;
  u_.reserve(n);
  v_.reserve(n);
  min_slack_.reserve(n);
  match_.reserve(n);
  way_.reserve(n);
  used_.reserve(n);
}

void AssignmentSolver::Solve(const std::vector<double>& cost, int rows, int cols,
                             std::vector<int>* row_to_col) {
  row_to_col->assign(static_cast<std::size_t>(std::max(rows, 0)), -1);
  if (rows <= 0 || cols <= 0) return;
  // The method matches every one of n "agents" to one of m >= n "tasks";
  // with more rows than columns the columns are the agents.
  const bool transposed = rows > cols;
  const int n = transposed ? cols : rows;
  const int m = transposed ? rows : cols;
  const auto a = [&](int agent, int task) {
    return transposed ? cost[static_cast<std::size_t>(task) * cols + agent]
                      : cost[static_cast<std::size_t>(agent) * cols + task];
  };
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // 1-based; task 0 is a virtual start and match_[j] is the agent on task j.
  u_.assign(n + 1, 0.0);
  v_.assign(m + 1, 0.0);
  match_.assign(m + 1, 0);
  way_.assign(m + 1, 0);
  for (int i = 1; i <= n; ++i) {
    match_[0] = i;
    int j0 = 0;
    min_slack_.assign(m + 1, kInf);
    used_.assign(m + 1, 0);
    do {
      used_[j0] = 1;
      const int i0 = match_[j0];
      double delta = kInf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used_[j]) continue;
        const double slack = a(i0 - 1, j - 1) - u_[i0] - v_[j];
        if (slack < min_slack_[j]) {
          min_slack_[j] = slack;
          way_[j] = j0;
        }
        if (min_slack_[j] < delta) {
          delta = min_slack_[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used_[j]) {
          u_[match_[j]] += delta;
          v_[j] -= delta;
        } else {
          min_slack_[j] -= delta;
        }
      }
      j0 = j1;
    } while (match_[j0] != 0);
    do {
      const int j1 = way_[j0];
      match_[j0] = match_[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  for (int j = 1; j <= m; ++j) {
    if (match_[j] == 0) continue;
    const int agent = match_[j] - 1;
    const int task = j - 1;
    if (transposed) {
      (*row_to_col)[task] = agent;
    } else {
      (*row_to_col)[agent] = task;
    }
  }
}

}  // namespace xhmap::tracking
