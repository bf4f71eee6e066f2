#include "services/obstacle/tracking/assignment.h"

#include <algorithm>
#include <numeric>
#include <random>

#include <gtest/gtest.h>

namespace xhmap::tracking {
namespace {

std::vector<int> Solve(const std::vector<double>& cost, int rows, int cols) {
  AssignmentSolver solver;
  std::vector<int> out;
  solver.Solve(cost, rows, cols, &out);
  return out;
}

double Total(const std::vector<double>& cost, int cols, const std::vector<int>& a) {
  double total = 0.0;
  for (std::size_t r = 0; r < a.size(); ++r) {
    if (a[r] >= 0) total += cost[r * cols + a[r]];
  }
  return total;
}

// Smallest total over all assignments, by enumeration (rows <= cols).
double BruteForce(const std::vector<double>& cost, int rows, int cols) {
  std::vector<int> perm(cols);
  std::iota(perm.begin(), perm.end(), 0);
  double best = 1e300;
  do {
    double total = 0.0;
    for (int r = 0; r < rows; ++r) total += cost[r * cols + perm[r]];
    best = std::min(best, total);
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

TEST(AssignmentTest, SquareByHand) {
  // Greedy would take (0, 0) = 1 and then pay 10; optimal is 2 + 3.
  const std::vector<double> cost = {1, 2, 3, 10};
  EXPECT_EQ(Solve(cost, 2, 2), (std::vector<int>{1, 0}));
  const std::vector<double> c3 = {4, 1, 3,  //
                                  2, 0, 5,  //
                                  3, 2, 2};
  EXPECT_EQ(Solve(c3, 3, 3), (std::vector<int>{1, 0, 2}));
}

TEST(AssignmentTest, Rectangular) {
  // 2 rows, 3 columns: the rows take columns 2 and 0.
  EXPECT_EQ(Solve({5, 9, 1, 2, 8, 7}, 2, 3), (std::vector<int>{2, 0}));
  // 3 rows, 2 columns: one row stays out.
  EXPECT_EQ(Solve({5, 2, 1, 9, 4, 3}, 3, 2), (std::vector<int>{1, 0, -1}));
  EXPECT_EQ(Solve({}, 0, 4), (std::vector<int>{}));
  EXPECT_EQ(Solve({}, 3, 0), (std::vector<int>{-1, -1, -1}));
}

TEST(AssignmentTest, ForbiddenPairsAreAvoidedWhenPossible) {
  constexpr double kForbidden = 1e6;
  // Row 0 may only take column 0, so row 1 must take column 1.
  EXPECT_EQ(Solve({3, kForbidden, 1, 8}, 2, 2), (std::vector<int>{0, 1}));
}

TEST(AssignmentTest, MatchesBruteForceOnRandomProblems) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uniform(0.0, 10.0);
  AssignmentSolver solver;
  for (int trial = 0; trial < 200; ++trial) {
    const int rows = 1 + trial % 5;
    const int cols = rows + trial % 3;
    std::vector<double> cost(rows * cols);
    for (double& c : cost) c = uniform(rng);
    std::vector<int> a;
    solver.Solve(cost, rows, cols, &a);
    std::vector<int> sorted = a;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end()) << "column reused";
    EXPECT_NEAR(Total(cost, cols, a), BruteForce(cost, rows, cols), 1e-9) << "trial " << trial;
  }
}

}  // namespace
}  // namespace xhmap::tracking
