#include "node_lp.h"

#include <algorithm>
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

namespace {

// A node whose box is empty: infeasible, with no Farkas ray.
LpStatus empty_box(LpResult* out) {
  out->status = LpStatus::kInfeasible;
  out->row_dual.resize(0);
  return LpStatus::kInfeasible;
}

}  // namespace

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
  if (data.empty) {
    *rows = static_cast<int>(data.rows.size());
    return empty_box(out);
  }
  return solve_node_problem(to_problem(data), data.offset, parent, parent_rows, lps, out, rows,
                            iterations, factor, final_factor);
}

LpStatus solve_node_problem(const LpProblem& p, double offset, const Basis* parent, int parent_rows,
                            const LpSettings& lps, LpResult* out, int* rows, long* iterations,
                            const BasisFactor* factor, BasisFactor* final_factor) {
  *rows = p.num_rows();
  Basis warm;
  if (parent) warm = extend_basis(*parent, p.num_cols(), parent_rows, *rows);
  *out = solve_lp(p, parent ? &warm : nullptr, lps, parent ? factor : nullptr, final_factor);
  if (out->status == LpStatus::kNumericalTrouble || out->status == LpStatus::kIterationLimit) {
    *iterations += out->iterations;
    *out = solve_lp(p, nullptr, lps, nullptr, final_factor);  // cold retry
  }
  *iterations += out->iterations;
  if (out->status == LpStatus::kOptimal) out->objective += offset;
  return out->status;
}

LpStatus solve_child_lp(const ChildProblems& problems, const std::vector<Decision>& decisions,
                        const Basis* parent, int parent_rows, const LpSettings& lps, LpResult* out,
                        int* rows, long* iterations, const BasisFactor* factor,
                        BasisFactor* final_factor) {
  LpProblem p;
  double offset = 0;
  if (!problems.child(decisions, &p, &offset)) {
    *rows = p.num_rows();
    return empty_box(out);
  }
  return solve_node_problem(p, offset, parent, parent_rows, lps, out, rows, iterations, factor,
                            final_factor);
}

ChildProblems::ChildProblems(const Model& m, const LpData<double>& base, size_t base_decisions)
    : m_(m),
      base_(to_problem(base)),
      base_empty_(base.empty),
      base_offset_(base.offset),
      base_decisions_(base_decisions) {}

bool ChildProblems::child(const std::vector<Decision>& decisions, LpProblem* out,
                          double* offset) const {
  // The child's own rows alone; the columns again when an added decision bounds them (region,
  // outer-piece and column-bound decisions: add_columns reads no others), else the node's.
  LpData<double> lp;
  lp.cols = 4 * m_.n;
  const std::vector<Decision> added(decisions.begin() + static_cast<long>(base_decisions_),
                                    decisions.end());
  const bool own_columns = std::any_of(added.begin(), added.end(), [](const Decision& d) {
    return d.kind == Decision::kRegion || d.kind == Decision::kOuter ||
           d.kind == Decision::kColumnBound;
  });
  if (own_columns) add_columns(m_, decisions, 0.0, &lp);
  add_decision_rows(m_, added, 0.0, &lp);
  if (!own_columns) lp.empty = base_empty_;
  const SparseColumns& a = base_.sparse;
  const int extra = static_cast<int>(lp.rows.size());
  SparseColumns& o = out->sparse;
  o.used = true;
  o.rows = a.rows + extra;
  o.cols = a.cols;
  if (lp.empty) return false;
  // Each column: the node's entries, then the added rows' (rows in increasing order within a
  // column, as to_problem orders them).
  o.start.assign(a.cols + 1, 0);
  for (int r = 0; r < extra; ++r)
    for (const auto& entry : lp.rows[r]) ++o.start[entry.first + 1];
  for (int c = 0; c < a.cols; ++c) o.start[c + 1] += o.start[c] + (a.start[c + 1] - a.start[c]);
  o.index.resize(o.start[a.cols]);
  o.value.resize(o.start[a.cols]);
  std::vector<int> fill(a.cols);
  for (int c = 0; c < a.cols; ++c) {
    const int n = a.start[c + 1] - a.start[c];
    std::copy_n(a.index.begin() + a.start[c], n, o.index.begin() + o.start[c]);
    std::copy_n(a.value.begin() + a.start[c], n, o.value.begin() + o.start[c]);
    fill[c] = o.start[c] + n;
  }
  for (int r = 0; r < extra; ++r)
    for (const auto& [c, v] : lp.rows[r]) {
      o.index[fill[c]] = a.rows + r;
      o.value[fill[c]++] = v;
    }
  if (own_columns) {
    out->cost = Eigen::Map<const Eigen::VectorXd>(lp.col_cost.data(), lp.cols);
    out->col_lower = Eigen::Map<const Eigen::VectorXd>(lp.col_lo.data(), lp.cols);
    out->col_upper = Eigen::Map<const Eigen::VectorXd>(lp.col_hi.data(), lp.cols);
  } else {
    out->cost = base_.cost;
    out->col_lower = base_.col_lower;
    out->col_upper = base_.col_upper;
  }
  out->row_lower.resize(o.rows);
  out->row_upper.resize(o.rows);
  out->row_lower.head(a.rows) = base_.row_lower;
  out->row_upper.head(a.rows) = base_.row_upper;
  for (int r = 0; r < extra; ++r) {
    out->row_lower[a.rows + r] = lp.row_lo_inf[r] ? -HUGE_VAL : lp.row_lo[r];
    out->row_upper[a.rows + r] = lp.row_hi_inf[r] ? HUGE_VAL : lp.row_hi[r];
  }
  *offset = own_columns ? lp.offset : base_offset_;
  return true;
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

bool factor_node(const ChildProblems& problems, const Basis& basis, const LpSettings& lps,
                 BasisFactor* out) {
  if (problems.base_empty()) return false;
  return factor_basis(problems.base(), basis, lps, out);
}

}  // namespace formbench::milp::detail
