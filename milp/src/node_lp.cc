#include "node_lp.h"

#include <cmath>

namespace formbench::milp::detail {

LpProblem to_problem(const LpData<double>& d) {
  LpProblem p;
  const int rows = static_cast<int>(d.rows.size());
  SparseColumns& a = p.sparse;
  a.used = true;
  a.rows = rows;
  a.cols = d.cols;
  // Rows to columns: count, offsets, fill (rows in increasing order within each column).
  a.start.assign(d.cols + 1, 0);
  for (int r = 0; r < rows; ++r)
    for (const auto& entry : d.rows[r]) ++a.start[entry.first + 1];
  for (int c = 0; c < d.cols; ++c) a.start[c + 1] += a.start[c];
  a.index.resize(a.start[d.cols]);
  a.value.resize(a.start[d.cols]);
  std::vector<int> fill(a.start.begin(), a.start.end() - 1);
  for (int r = 0; r < rows; ++r)
    for (const auto& [c, v] : d.rows[r]) {
      a.index[fill[c]] = r;
      a.value[fill[c]++] = v;
    }
  p.cost = Eigen::Map<const Eigen::VectorXd>(d.col_cost.data(), d.cols);
  p.col_lower = Eigen::Map<const Eigen::VectorXd>(d.col_lo.data(), d.cols);
  p.col_upper = Eigen::Map<const Eigen::VectorXd>(d.col_hi.data(), d.cols);
  p.row_lower.resize(rows);
  p.row_upper.resize(rows);
  for (int r = 0; r < rows; ++r) {
    p.row_lower[r] = d.row_lo_inf[r] ? -HUGE_VAL : d.row_lo[r];
    p.row_upper[r] = d.row_hi_inf[r] ? HUGE_VAL : d.row_hi[r];
  }
  return p;
}

std::vector<Vec2> targets_of(const Model& m, const Eigen::VectorXd& x) {
  std::vector<Vec2> t(m.n);
  for (int i = 0; i < m.n; ++i)
    t[i] = {m.anchor[i].x + x[col_a(i, 0)] - x[col_b(i, 0)],
            m.anchor[i].y + x[col_a(i, 1)] - x[col_b(i, 1)]};
  return t;
}

LpStatus solve_node_lp(const Model& m, const std::vector<Decision>& dec, const Basis* parent,
                       int parent_rows, const LpSettings& lps, LpResult* out, int* rows,
                       long* iterations, const BasisFactor* factor) {
  return solve_node_lp(build_lp<double>(m, dec), parent, parent_rows, lps, out, rows, iterations,
                       factor);
}

LpStatus solve_node_lp(const LpData<double>& data, const Basis* parent, int parent_rows,
                       const LpSettings& lps, LpResult* out, int* rows, long* iterations,
                       const BasisFactor* factor, BasisFactor* final_factor) {
  *rows = static_cast<int>(data.rows.size());
  if (data.empty) {
    out->status = LpStatus::kInfeasible;
    out->row_dual.resize(0);
    return LpStatus::kInfeasible;
  }
  const LpProblem p = to_problem(data);
  Basis warm;
  if (parent) warm = extend_basis(*parent, data.cols, parent_rows, *rows);
  *out = solve_lp(p, parent ? &warm : nullptr, lps, parent ? factor : nullptr, final_factor);
  if (out->status == LpStatus::kNumericalTrouble || out->status == LpStatus::kIterationLimit) {
    *iterations += out->iterations;
    *out = solve_lp(p, nullptr, lps, nullptr, final_factor);  // cold retry
  }
  *iterations += out->iterations;
  if (out->status == LpStatus::kOptimal) out->objective += data.offset;
  return out->status;
}

bool factor_node(const Model& m, const std::vector<Decision>& dec, const Basis& basis,
                 const LpSettings& lps, BasisFactor* out) {
  return factor_node(build_lp<double>(m, dec), basis, lps, out);
}

bool factor_node(const LpData<double>& data, const Basis& basis, const LpSettings& lps,
                 BasisFactor* out) {
  if (data.empty) return false;
  return factor_basis(to_problem(data), basis, lps, out);
}

}  // namespace formbench::milp::detail
