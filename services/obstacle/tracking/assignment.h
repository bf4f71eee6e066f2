#ifndef XHMAP_TRACKING_ASSIGNMENT_H_
#define XHMAP_TRACKING_ASSIGNMENT_H_

#include <vector>

namespace xhmap::tracking {

// Optimal assignment (Hungarian method with potentials, shortest augmenting
// paths, O(n^2 m) for n = min(rows, cols)). Every row is matched to a
// distinct column when rows <= cols, every column otherwise, so that the sum
// of costs is minimal. To forbid a pair, give it a cost larger than the sum
// of any feasible assignment and drop such pairs afterwards: the result then
// has the most feasible pairs and, among those, the least total cost.
//
// The work arrays are kept between calls; after the largest problem has been
// seen once, Solve() does not allocate.
class AssignmentSolver {
 public:
  // Sizes the work arrays for problems up to rows x cols.
  void Reserve(int rows, int cols);

  // 'cost' is row-major, rows x cols, finite. Writes row_to_col[r] = the
  // column of row r, or -1 when the row is left out (rows > cols).
  void Solve(const std::vector<double>& cost, int rows, int cols, std::vector<int>* row_to_col);

 private:
  std::vector<double> u_;
  std::vector<double> v_;
  std::vector<double> min_slack_;
  std::vector<int> match_;
  std::vector<int> way_;
  std::vector<char> used_;
};

}  // namespace xhmap::tracking

#endif  // XHMAP_TRACKING_ASSIGNMENT_H_
