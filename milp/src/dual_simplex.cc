#include "formbench/milp/dual_simplex.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <new>
#include <vector>

namespace formbench::milp {

LpSettings default_lp_settings() { return LpSettings{}; }

Basis extend_basis(const Basis& basis, int num_cols, int old_rows, int new_rows) {
  Basis b(basis.begin(), basis.begin() + num_cols + old_rows);
  b.resize(num_cols + new_rows, VarStatus::kBasic);
  return b;
}

namespace {

// The buffers of one solve that keep their capacity from solve to solve: B^-1's storage and
// the per-variable vectors. Node LPs are solved thousands of times a second, and an m x m
// matrix allocated and freed per solve made glibc trim and regrow its heap (scene N = 20 seed
// 15, E5: a quarter of the run in the kernel's page faults once the smaller allocations were
// gone). Taken from a per-thread pool for the solve and given back after (nested solves take
// distinct ones); each keeps the largest LP's size its thread has solved.
struct Workspace {
  std::vector<double> binv, lo, hi, d, alpha;
  Basis status;
  std::vector<int> head, sp, r1, r1_pos;
  std::vector<char> stuck, logical_basic;
};

// Spare buffers for B^-1: a solve that hands its B^-1 to a BasisFactor (export_factor,
// factor_only) takes one in exchange, and a BasisFactor's buffer comes back here when it is
// destroyed, so that no solve allocates and fills an m x m matrix. One store for all threads:
// a factor handed over by a worker thread's solve is usually destroyed by the search's thread
// (parallel.h), and per-thread stores would leave the workers allocating every B^-1 anew.
struct SpareBuffers {
  std::mutex mutex;
  std::vector<std::vector<double>> buffers;
};
SpareBuffers& spare_buffers() {
  static SpareBuffers spare;
  return spare;
}
std::vector<double> take_spare_buffer() {
  SpareBuffers& spare = spare_buffers();
  std::lock_guard<std::mutex> lock(spare.mutex);
  if (spare.buffers.empty()) return {};
  std::vector<double> b = std::move(spare.buffers.back());
  spare.buffers.pop_back();
  return b;
}
void give_spare_buffer(std::vector<double> b) {
  if (b.capacity() == 0) return;
  SpareBuffers& spare = spare_buffers();
  std::lock_guard<std::mutex> lock(spare.mutex);
  if (spare.buffers.size() < 64) spare.buffers.push_back(std::move(b));
}

class PooledWorkspace {
 public:
  PooledWorkspace() {
    std::vector<std::unique_ptr<Workspace>>& p = pool();
    if (p.empty()) {
      w_ = std::make_unique<Workspace>();
    } else {
      w_ = std::move(p.back());
      p.pop_back();
    }
  }
  ~PooledWorkspace() { pool().push_back(std::move(w_)); }
  PooledWorkspace(const PooledWorkspace&) = delete;
  PooledWorkspace& operator=(const PooledWorkspace&) = delete;
  Workspace& get() { return *w_; }

 private:
  static std::vector<std::unique_ptr<Workspace>>& pool() {
    thread_local std::vector<std::unique_ptr<Workspace>> p;
    return p;
  }
  std::unique_ptr<Workspace> w_;
};

// The working state of one solve. Variables j < n are columns; j >= n is row j-n's logical,
// whose column in [A | -I] is -e_{j-n}, so that [A | -I] (x, s) = 0.
class Solver {
 public:
  Solver(const LpProblem& p, const LpSettings& s) : p_(p), s_(s) {
    m_ = p.num_rows();
    n_ = p.num_cols();
    if (p.sparse.used) {
      cols_ = &p.sparse;
    } else {
      own_.used = true;
      own_.rows = m_;
      own_.cols = n_;
      own_.start.assign(1, 0);
      for (int j = 0; j < n_; ++j) {
        for (int r = 0; r < m_; ++r)
          if (p.a(r, j) != 0.0) {
            own_.index.push_back(r);
            own_.value.push_back(p.a(r, j));
          }
        own_.start.push_back(static_cast<int>(own_.index.size()));
      }
      cols_ = &own_;
    }
    lo_.resize(n_ + m_);
    hi_.resize(n_ + m_);
    cost_ = Eigen::VectorXd::Zero(n_ + m_);
    for (int j = 0; j < n_; ++j) {
      lo_[j] = p.col_lower[j];
      hi_[j] = p.col_upper[j];
      cost_[j] = p.cost[j];
    }
    for (int r = 0; r < m_; ++r) {
      lo_[n_ + r] = p.row_lower[r];
      hi_[n_ + r] = p.row_upper[r];
    }
  }

  // final_factor: see solve_lp.
  LpResult run(const Basis* warm, const BasisFactor* parent = nullptr,
               BasisFactor* final_factor = nullptr) {
    LpResult res;
    bool ok = false;
    // Pivots since B^-1 was factored: a parent factor's updates count.
    int since_refactor = 0;
    if (warm && static_cast<int>(warm->size()) == n_ + m_) {
      if (parent && extends(*warm, *parent)) {
        ok = install_extended(*warm, *parent);
        since_refactor = parent->updates;
      } else {
        ok = install(*warm);
      }
    }
    if (!ok) {
      since_refactor = 0;
      Basis cold(n_ + m_, VarStatus::kAtLower);
      for (int r = 0; r < m_; ++r) cold[n_ + r] = VarStatus::kBasic;
      if (!install(cold)) {
        res.status = LpStatus::kNumericalTrouble;
        return res;
      }
    }
    stuck_.assign(n_ + m_, 0);
    for (int iter = 0;; ++iter) {
      res.iterations = iter;
      if (since_refactor >= s_.refactor_interval) {
        if (!factor()) {
          res.status = LpStatus::kNumericalTrouble;
          return res;
        }
        since_refactor = 0;
        compute_duals();
        primal_valid_ = false;
      }
      // y and the reduced costs d_ are install()'s or a refactor's, updated by each pivot since;
      // x_B likewise once computed (compute_primal; a bound flip has it computed again).
      if (!fix_dual_infeasibilities()) {
        res.status = LpStatus::kNumericalTrouble;
        return res;
      }
      if (!primal_valid_) compute_primal();  // after the flips: statuses final for this pass
      double sigma = 0;
      bool cleanup = false;
      const int leave = choose_leaving(&sigma, &cleanup);
      if (leave < 0) {
        finish(&res);
        res.status = LpStatus::kOptimal;
        if (final_factor) export_factor(since_refactor, final_factor);
        return res;
      }
      if (iter >= s_.max_iterations) {
        finish(&res);
        res.status = LpStatus::kIterationLimit;
        return res;
      }
      rho_ = binv_.row(leave).transpose();
      bool unbounded = false;
      const int enter = ratio_test(sigma, &unbounded);
      if (unbounded && cleanup) {
        stuck_[head_[leave]] = 1;
        continue;
      }
      if (unbounded) {
        // Dual unbounded: the row is a Farkas certificate of primal infeasibility.
        finish(&res);
        res.row_dual = rho_ * sigma;
        res.status = LpStatus::kInfeasible;
        return res;
      }
      if (enter < 0 || !pivot(leave, enter, sigma)) {
        res.status = LpStatus::kNumericalTrouble;
        return res;
      }
      ++since_refactor;
    }
  }

  // Factors the basis b (no other checks); B^-1 into out.
  bool factor_only(const Basis& b, BasisFactor* out) {
    status_ = b;
    head_.clear();
    for (int j = 0; j < n_ + m_; ++j)
      if (status_[j] == VarStatus::kBasic) head_.push_back(j);
    if (static_cast<int>(head_.size()) != m_ || !factor()) return false;
    compute_y();  // the children's start; their reduced costs are their own
    out->basis = b;
    out->rows = m_;
    out->head.clear();  // index order
    out->cost_basic = cb_;
    out->y = y_;
    hand_over_binv(out);
    return true;
  }

 private:
  // Leaving row: the largest infeasibility relative to the dual steepest-edge weight
  // ||e_p^T B^-1||^2, computed exactly (the basis is tiny); *sigma is +1 when the basic value is
  // below its lower bound, -1 above its upper one. -1 when x_B is feasible and no clean-up is due.
  int choose_leaving(double* sigma, bool* cleanup) const {
    int leave = -1;
    double best = 0;
    for (int r = 0; r < m_; ++r) {
      const int v = head_[r];
      double infeas = 0, sg = 0;
      if (xb_[r] < lo_[v] - s_.primal_feasibility_tolerance) {
        infeas = lo_[v] - xb_[r];
        sg = 1;
      } else if (xb_[r] > hi_[v] + s_.primal_feasibility_tolerance) {
        infeas = xb_[r] - hi_[v];
        sg = -1;
      }
      if (sg == 0) continue;
      const double score = infeas * infeas / binv_.row(r).squaredNorm();
      if (score > best) {
        best = score;
        leave = r;
        *sigma = sg;
      }
    }
    // Clean-up: a fixed variable (an equality row's logical) left basic at a value within
    // tolerance of its bound is pivoted out, so that the final basis enforces every equality
    // when it is solved exactly. Each such pivot lowers the number of basic fixed variables.
    if (leave < 0) {
      for (int r = 0; r < m_; ++r) {
        const int v = head_[r];
        if (lo_[v] == hi_[v] && !stuck_[v]) {
          *sigma = xb_[r] < lo_[v] ? 1 : -1;
          *cleanup = true;
          return r;
        }
      }
    }
    return leave;
  }

  // Whether nonbasic variable j, with entry a of the pivot row (times sigma), limits the dual
  // step (its reduced cost moves towards the wrong sign); *dj is that reduced cost, signed so
  // that it is >= 0 when dual feasible.
  bool bounds_dual_step(int j, double a, double* dj) const {
    if (status_[j] == VarStatus::kAtLower) {
      if (a >= -s_.pivot_tolerance) return false;
      *dj = d_[j];
    } else {
      if (a <= s_.pivot_tolerance) return false;
      *dj = -d_[j];
    }
    return true;
  }

  // Harris two-pass ratio test on the pivot row rho_ (sign sigma) over the nonbasic, non-fixed
  // variables: the entering variable, -1 when none qualifies (*unbounded when no variable
  // bounds the dual step). alpha_ is kept for the fixed ones too: the pivot's update of the
  // reduced costs needs it.
  int ratio_test(double sigma, bool* unbounded) {
    alpha_.assign(n_ + m_, 0.0);
    double theta_max = HUGE_VAL;
    for (int j = 0; j < n_ + m_; ++j) {
      if (status_[j] == VarStatus::kBasic) continue;
      const double a = sigma * column_dot(rho_, j);
      alpha_[j] = a;
      double dj;
      if (lo_[j] == hi_[j] || !bounds_dual_step(j, a, &dj)) continue;
      theta_max = std::min(theta_max, (dj + s_.dual_feasibility_tolerance) / std::fabs(a));
    }
    *unbounded = theta_max == HUGE_VAL;
    if (*unbounded) return -1;
    int enter = -1;
    double best_alpha = 0;
    for (int j = 0; j < n_ + m_; ++j) {
      if (status_[j] == VarStatus::kBasic || lo_[j] == hi_[j]) continue;
      const double a = alpha_[j];
      double dj;
      if (!bounds_dual_step(j, a, &dj)) continue;
      if (std::max(dj, 0.0) / std::fabs(a) <= theta_max && std::fabs(a) > best_alpha) {
        best_alpha = std::fabs(a);
        enter = j;
      }
    }
    return enter;
  }

  // The pivot of row leave (pivot row rho_, sign sigma) and variable enter: the leaving
  // variable goes to the bound it violated; y, d, x_B and B^-1 follow. False when the pivot
  // element is below the pivot tolerance (nothing changed then).
  bool pivot(int leave, int enter, double sigma) {
    const int leaving_var = head_[leave];
    ftran(enter, &aq_);
    const double piv = aq_[leave];
    if (std::fabs(piv) < s_.pivot_tolerance) return false;
    // Duals: y += sigma (d_q / alpha_q) rho, so d_j -= (d_q / alpha_q) alpha_j, which zeroes
    // the entering one and gives the leaving variable -sigma d_q / alpha_q (row leave of
    // B^-1 [A | -I] is 1 there).
    const double dual_step = d_[enter] / alpha_[enter];
    y_ += (sigma * dual_step) * rho_;
    for (int j = 0; j < n_ + m_; ++j)
      if (status_[j] != VarStatus::kBasic) d_[j] -= dual_step * alpha_[j];
    d_[enter] = 0.0;
    d_[leaving_var] = -sigma * dual_step;
    // x_B: the entering variable moves by t from its bound, x_B by -t aq, until the leaving
    // one reaches the bound it violated.
    const double target = sigma > 0 ? lo_[leaving_var] : hi_[leaving_var];
    const double primal_step = (xb_[leave] - target) / piv;
    const double entering_value = value(enter) + primal_step;
    xb_ -= primal_step * aq_;
    xb_[leave] = entering_value;
    status_[leaving_var] = sigma > 0 ? VarStatus::kAtLower : VarStatus::kAtUpper;
    status_[enter] = VarStatus::kBasic;
    head_[leave] = enter;
    // B^-1 <- B^-1 - (aq - e_leave) prow with prow = row leave / piv: a rank-one update,
    // column by column (B^-1 is column-major), skipping the columns where prow is zero (the
    // row of a basic logical has entries only in the k columns of the tight rows and its own;
    // the skipped entries would change by exactly 0, so the result is the same to the bit).
    prow_ = binv_.row(leave) / piv;
    aq_[leave] -= 1.0;
    for (int c = 0; c < m_; ++c)
      if (prow_[c] != 0.0) binv_.col(c) -= prow_[c] * aq_;
    return true;
  }

  // out = B^-1 a_j (a_j the column of variable j in [A | -I]).
  void ftran(int j, Eigen::VectorXd* out) const {
    if (j >= n_) {
      *out = -binv_.col(j - n_);
      return;
    }
    out->setZero(m_);
    for (int k = cols_->start[j]; k < cols_->start[j + 1]; ++k)
      *out += cols_->value[k] * binv_.col(cols_->index[k]);
  }
  double column_dot(const Eigen::VectorXd& v, int j) const {
    if (j >= n_) return -v[j - n_];
    double sum = 0;
    for (int k = cols_->start[j]; k < cols_->start[j + 1]; ++k)
      sum += v[cols_->index[k]] * cols_->value[k];
    return sum;
  }
  double value(int j) const { return status_[j] == VarStatus::kAtUpper ? hi_[j] : lo_[j]; }

  // Whether warm is factor's basis with rows appended whose logicals are basic.
  bool extends(const Basis& warm, const BasisFactor& f) const {
    if (f.rows > m_ || static_cast<int>(f.basis.size()) != n_ + f.rows ||
        f.binv_storage.size() < static_cast<size_t>(f.rows) * f.rows ||
        (!f.head.empty() && static_cast<int>(f.head.size()) != f.rows))
      return false;
    for (int j = 0; j < n_ + f.rows; ++j)
      if ((warm[j] == VarStatus::kBasic) != (f.basis[j] == VarStatus::kBasic)) return false;
    for (int j = n_ + f.rows; j < n_ + m_; ++j)
      if (warm[j] != VarStatus::kBasic) return false;
    return true;
  }

  // Nonbasic variables at a finite bound (flipped when the stated one is infinite); false if
  // neither is finite. Builds head_ (basic variables in index order).
  bool set_statuses(const Basis& b) {
    status_ = b;
    head_.clear();
    for (int j = 0; j < n_ + m_; ++j) {
      if (status_[j] == VarStatus::kBasic) {
        head_.push_back(j);
      } else if (!std::isfinite(value(j))) {
        status_[j] = status_[j] == VarStatus::kAtLower ? VarStatus::kAtUpper : VarStatus::kAtLower;
        if (!std::isfinite(value(j))) return false;
      }
    }
    return static_cast<int>(head_.size()) == m_;
  }

  // Whether nonbasic variable j's reduced cost has the wrong sign for the bound it is at.
  bool dual_infeasible(int j) const {
    return status_[j] == VarStatus::kAtLower ? d_[j] < -s_.dual_feasibility_tolerance
                                             : d_[j] > s_.dual_feasibility_tolerance;
  }
  // Whether j can move to its other bound (both are finite).
  bool flippable(int j) const { return std::isfinite(lo_[j]) && std::isfinite(hi_[j]); }

  // Logicals with one infinite bound cannot be flipped: the basis must already be dual
  // feasible for them.
  bool logicals_dual_feasible() const {
    for (int j = n_; j < n_ + m_; ++j)
      if (status_[j] != VarStatus::kBasic && dual_infeasible(j) && !flippable(j)) return false;
    return true;
  }

  // Installs factor's basis extended by appended rows with basic logicals: B^-1 by blocks.
  bool install_extended(const Basis& b, const BasisFactor& f) {
    if (!set_statuses(b)) return false;
    const int m0 = f.rows;
    // The factor's rows in its own order (a solve's head_); the appended logicals follow.
    if (!f.head.empty()) std::copy(f.head.begin(), f.head.end(), head_.begin());
    seat_binv();
    const Eigen::Map<const Eigen::MatrixXd> fbinv = f.binv();
    binv_.topLeftCorner(m0, m0) = fbinv;
    binv_.topRightCorner(m0, m_ - m0).setZero();
    binv_.bottomRows(m_ - m0).setZero();
    // Row t's entries on the old basic variables (logicals have none), times B^-1.
    for (int q = 0; q < m0; ++q) {
      const int v = head_[q];
      if (v >= n_) continue;
      for (int k = cols_->start[v]; k < cols_->start[v + 1]; ++k) {
        const int t = cols_->index[k];
        if (t >= m0) binv_.row(t).head(m0) += cols_->value[k] * fbinv.row(q);
      }
    }
    for (int t = m0; t < m_; ++t) binv_(t, t) = -1.0;
    // The appended rows' logicals are basic at cost 0, so y is the factor's padded with zeros
    // when the old basic variables cost what they did.
    bool same_costs = f.y.size() == m0 && f.cost_basic.size() == m0;
    for (int r = 0; r < m0 && same_costs; ++r) same_costs = cost_[head_[r]] == f.cost_basic[r];
    if (same_costs) {
      y_.setZero(m_);
      y_.head(m0) = f.y;
      reduced_costs();
    } else {
      compute_duals();
    }
    return logicals_dual_feasible();
  }

  // Installs a basis: exactly m basic variables, finite bounds on the nonbasic ones, and a
  // nonsingular B. Returns false otherwise.
  bool install(const Basis& b) {
    if (!set_statuses(b) || !factor()) return false;
    compute_duals();
    return logicals_dual_feasible();
  }

  // B^-1 from the block structure of the basis: with S the basic columns and R1 the rows whose
  // logical is nonbasic (|S| = |R1| = k), B z = b gives A[R1, S] z_S = b_R1 and, for a basic
  // logical of row t, z_t = A[t, S] z_S - b_t. Only the k x k block is factored (k is the
  // number of tight rows, usually far below m), and B^-1 is assembled from its inverse.
  bool factor() {
    seat_binv();
    if (m_ == 0) return true;
    sp_.clear();
    r1_.clear();
    logical_basic_.assign(m_, 0);
    for (int r = 0; r < m_; ++r) {
      if (head_[r] < n_)
        sp_.push_back(r);
      else
        logical_basic_[head_[r] - n_] = 1;
    }
    for (int t = 0; t < m_; ++t)
      if (!logical_basic_[t]) r1_.push_back(t);
    const int k = static_cast<int>(sp_.size());
    if (static_cast<int>(r1_.size()) != k) return false;
    // Columns of rows whose logical is nonbasic (r1_) are written whole below; the others are
    // zero but for the basic logicals' -1.
    for (int c = 0; c < m_; ++c)
      if (logical_basic_[c]) binv_.col(c).setZero();
    if (k > 0) {
      r1_pos_.assign(m_, -1);
      for (int q = 0; q < k; ++q) r1_pos_[r1_[q]] = q;
      a11_.setZero(k, k);
      a21_.clear();
      for (int p = 0; p < k; ++p) {
        const int v = head_[sp_[p]];
        for (int e = cols_->start[v]; e < cols_->start[v + 1]; ++e) {
          const int r = cols_->index[e];
          if (r1_pos_[r] >= 0)
            a11_(r1_pos_[r], p) += cols_->value[e];
          else
            a21_.push_back({r, p, cols_->value[e]});
        }
      }
      // Partial pivoting (as simplex codes factor bases): a near-singular block shows in the
      // condition estimate, NaN included (a zero pivot).
      lu_.compute(a11_);
      if (!(lu_.rcond() >= 1e-12)) return false;
      inv11_ = lu_.inverse();  // z_S = inv11_ * b_R1
      // Row t of a basic logical: A[t, S] A11^-1, from A[t, S]'s few entries.
      m21_.setZero(m_, k);
      for (int q = 0; q < k; ++q)
        for (const Entry& a : a21_) m21_(a.row, q) += a.value * inv11_(a.col, q);
      for (int p = 0; p < k; ++p)
        for (int q = 0; q < k; ++q) binv_(sp_[p], r1_[q]) = inv11_(p, q);
    }
    for (int r = 0; r < m_; ++r) {
      if (head_[r] < n_) continue;
      const int t = head_[r] - n_;
      for (int q = 0; q < k; ++q) binv_(r, r1_[q]) = m21_(t, q);
      binv_(r, t) = -1.0;
    }
    return true;
  }

  void compute_duals() {
    compute_y();
    reduced_costs();
  }

  // c_B and y = B^-T c_B.
  void compute_y() {
    cb_.resize(m_);
    for (int r = 0; r < m_; ++r) cb_[r] = cost_[head_[r]];
    y_.noalias() = binv_.transpose() * cb_;
  }

  // d = c - [A | -I]^T y on the nonbasic variables, 0 on the basic ones.
  void reduced_costs() {
    d_.assign(n_ + m_, 0.0);
    for (int j = 0; j < n_ + m_; ++j)
      if (status_[j] != VarStatus::kBasic) d_[j] = cost_[j] - column_dot(y_, j);
  }

  // Boxed nonbasic variables whose reduced cost has the wrong sign move to their other bound
  // (a bound flip keeps the basis dual feasible at no pivot). After a pivot this is rare (the
  // ratio test keeps the reduced costs within tolerance), so a flip just marks x_B stale. A
  // variable with one finite bound (a one-sided row's logical) cannot flip: its cost is shifted
  // instead (shift_cost).
  bool fix_dual_infeasibilities() {
    for (int j = 0; j < n_ + m_; ++j) {
      if (status_[j] == VarStatus::kBasic || !dual_infeasible(j)) continue;
      if (!flippable(j)) {
        if (!shift_cost(j)) return false;
        continue;
      }
      status_[j] = status_[j] == VarStatus::kAtLower ? VarStatus::kAtUpper : VarStatus::kAtLower;
      if (lo_[j] != hi_[j]) primal_valid_ = false;
    }
    return true;
  }

  // Shifts variable j's cost by -d_j, which makes its reduced cost 0, when |d_j| is within
  // max_cost_shift: the rounding of the updates and of a refactor after a small pivot leaves a
  // one-sided row's reduced cost a little past the dual tolerance, where no flip can mend it.
  // The solve goes on with the shifted cost; finish() gives the original costs' objective and
  // y. False for a larger d_j (the basis is not dual feasible: the solve fails).
  bool shift_cost(int j) {
    if (!(std::fabs(d_[j]) <= s_.max_cost_shift)) return false;
    cost_[j] -= d_[j];
    d_[j] = 0.0;
    shifted_ = true;
    return true;
  }

  void compute_primal() {
    primal_valid_ = true;
    Eigen::VectorXd& r = rhs_;
    r.setZero(m_);
    for (int j = 0; j < n_ + m_; ++j) {
      if (status_[j] == VarStatus::kBasic) continue;
      const double v = value(j);
      if (v == 0.0) continue;
      if (j < n_) {
        for (int k = cols_->start[j]; k < cols_->start[j + 1]; ++k)
          r[cols_->index[k]] -= cols_->value[k] * v;
      } else {
        r[j - n_] += v;
      }
    }
    xb_.noalias() = binv_ * r;
  }

  void finish(LpResult* res) {
    if (!primal_valid_) compute_primal();
    res->x.resize(n_);
    for (int j = 0; j < n_; ++j) res->x[j] = status_[j] == VarStatus::kBasic ? 0.0 : value(j);
    for (int r = 0; r < m_; ++r)
      if (head_[r] < n_) res->x[head_[r]] = xb_[r];
    res->objective = p_.cost.dot(res->x);
    if (shifted_) {  // y of the final basis under the original costs
      cost_.head(n_) = p_.cost;
      cost_.tail(m_).setZero();
      compute_y();
    }
    res->row_dual = y_;
    res->basis = status_;
  }

  // The final basis, B^-1 (its rows in head_'s order), c_B and y under the original costs
  // (after finish) into *out; B^-1's buffer is handed over, not copied. The last solve's
  // operation: binv_ is gone after it.
  void export_factor(int updates, BasisFactor* out) {
    out->basis = status_;
    out->rows = m_;
    out->head = head_;
    out->cost_basic.resize(m_);
    for (int r = 0; r < m_; ++r) out->cost_basic[r] = cost_[head_[r]];
    out->y = y_;
    out->updates = updates;
    hand_over_binv(out);
  }
  // B^-1's buffer to *out, a spare one (or none) to the workspace; out's old buffer (if any)
  // becomes a spare.
  void hand_over_binv(BasisFactor* out) {
    std::vector<double> old = std::move(out->binv_storage);
    out->binv_storage.swap(w_.binv);
    w_.binv = take_spare_buffer();
    give_spare_buffer(std::move(old));
  }

  const LpProblem& p_;
  const LpSettings& s_;
  PooledWorkspace pooled_;
  Workspace& w_ = pooled_.get();
  SparseColumns own_;                    // A by columns when the problem is dense
  const SparseColumns* cols_ = nullptr;  // A by columns
  int m_ = 0, n_ = 0;
  std::vector<double>&lo_ = w_.lo, &hi_ = w_.hi;
  Eigen::VectorXd cost_;
  Basis& status_ = w_.status;
  std::vector<int>& head_ = w_.head;
  // B^-1 (m x m, column-major) on the workspace's storage.
  Eigen::Map<Eigen::MatrixXd> binv_{nullptr, 0, 0};
  void seat_binv() {
    const size_t size = static_cast<size_t>(m_) * m_;
    if (w_.binv.size() < size) w_.binv.resize(size);
    new (&binv_) Eigen::Map<Eigen::MatrixXd>(w_.binv.data(), m_, m_);
  }
  Eigen::VectorXd y_, xb_;
  Eigen::VectorXd cb_, rhs_;  // compute_duals' c_B, compute_primal's right-hand side
  std::vector<double>&d_ = w_.d, &alpha_ = w_.alpha;
  std::vector<char>& stuck_ = w_.stuck;  // fixed basic variables no pivot can remove
  // x_B is that of the current basis and statuses once compute_primal has run (pivots update
  // it; a refactor or a bound flip clears it).
  bool primal_valid_ = false;
  bool shifted_ = false;  // some cost_ shifted (shift_cost)
  // factor(): positions of basic columns, rows of nonbasic logicals, the basic logicals' rows,
  // and the position of a row in r1_ (-1 if none).
  std::vector<int>&sp_ = w_.sp, &r1_ = w_.r1;
  std::vector<char>& logical_basic_ = w_.logical_basic;
  std::vector<int>& r1_pos_ = w_.r1_pos;
  // factor(): A[R1, S], its inverse, A's entries on S in the other rows, and those rows times
  // the inverse.
  struct Entry {
    int row, col;
    double value;
  };
  Eigen::MatrixXd a11_, inv11_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  std::vector<Entry> a21_;
  Eigen::MatrixXd m21_;
  Eigen::VectorXd rho_, aq_;
  Eigen::RowVectorXd prow_;
};

}  // namespace

BasisFactor::~BasisFactor() { give_spare_buffer(std::move(binv_storage)); }

LpResult solve_lp(const LpProblem& problem, const Basis* warm_start, const LpSettings& settings) {
  Solver solver(problem, settings);
  return solver.run(warm_start);
}

LpResult solve_lp(const LpProblem& problem, const Basis* warm_start, const LpSettings& settings,
                  const BasisFactor* factor, BasisFactor* final_factor) {
  Solver solver(problem, settings);
  return solver.run(warm_start, factor, final_factor);
}

bool factor_basis(const LpProblem& problem, const Basis& basis, const LpSettings& settings,
                  BasisFactor* out) {
  *out = BasisFactor{};
  if (static_cast<int>(basis.size()) != problem.num_cols() + problem.num_rows()) return false;
  Solver solver(problem, settings);
  return solver.factor_only(basis, out);
}

}  // namespace formbench::milp
