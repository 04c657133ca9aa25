// Ipopt model of the Euclidean polish (euclidean_polish.h) and the inscribed-K-gon relaxation.
#include "formbench/milp/euclidean_polish.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "model.h"

namespace formbench::milp {

std::string polish_status_name(PolishStatus status) {
  switch (status) {
    case PolishStatus::kPolished:
      return "polished";
    case PolishStatus::kNoMilpTargets:
      return "no_milp_targets";
    case PolishStatus::kNoRegion:
      return "no_region";
    case PolishStatus::kIpoptFailed:
      return "ipopt_failed";
    case PolishStatus::kNotVerified:
      return "not_verified";
  }
  return "unknown";
}

namespace {

using Ipopt::Index;
using Ipopt::Number;

// Which row of a convex ring is a slanted edge (axis-aligned edges are the box's bounds).
struct EdgeRow {
  int robot;
  double nx, ny, h;  // nx X + ny Y >= h
};

// Variables: x_i = i, y_i = N + i, u_i = 2N + i, w_i = 3N + i.
// Rows: 4N transport rows, then the slanted edge rows, then 2 centroid rows, then the pairs.
class PolishNlp : public Ipopt::TNLP {
 public:
  PolishNlp(const Instance& inst, std::vector<Box> boxes, std::vector<EdgeRow> edges,
            std::vector<Vec2> start)
      : inst_(inst), boxes_(std::move(boxes)), edges_(std::move(edges)), start_(std::move(start)) {
    n_ = static_cast<int>(inst.robots.size());
    for (int i = 0; i < n_; ++i)
      for (int j = i + 1; j < n_; ++j) pairs_.push_back({i, j});
  }

  std::vector<Vec2> solution;
  bool finished = false;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = 4 * n_;
    m = rows_pairs_begin() + static_cast<Index>(pairs_.size());
    nnz_jac_g = 4 * 2 * n_ + 2 * static_cast<Index>(edges_.size()) + 2 * n_ +
                4 * static_cast<Index>(pairs_.size());
    nnz_h_lag = 2 * n_ + 2 * static_cast<Index>(pairs_.size());
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    const double inf = 2e19;  // Ipopt's default nlp_upper_bound_inf is 1e19
    for (int i = 0; i < n_; ++i) {
      x_l[i] = boxes_[i].min.x;
      x_u[i] = boxes_[i].max.x;
      x_l[n_ + i] = boxes_[i].min.y;
      x_u[n_ + i] = boxes_[i].max.y;
      x_l[2 * n_ + i] = x_l[3 * n_ + i] = 0;
      x_u[2 * n_ + i] = x_u[3 * n_ + i] = inf;
    }
    (void)n;
    Index r = 0;
    for (int i = 0; i < n_; ++i) {
      const Vec2 p = inst_.robots[i];
      // u - x >= -X, u + x >= X, w - y >= -Y, w + y >= Y.
      const double lo[4] = {-p.x, p.x, -p.y, p.y};
      for (double v : lo) {
        g_l[r] = v;
        g_u[r++] = inf;
      }
    }
    for (const EdgeRow& e : edges_) {
      g_l[r] = e.h;
      g_u[r++] = inf;
    }
    g_l[r] = g_u[r] = n_ * inst_.com.x;
    ++r;
    g_l[r] = g_u[r] = n_ * inst_.com.y;
    ++r;
    for (size_t p = 0; p < pairs_.size(); ++p) {
      g_l[r] = inst_.spacing * inst_.spacing;
      g_u[r++] = inf;
    }
    return r == m;
  }

  bool get_starting_point(Index, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    for (int i = 0; i < n_; ++i) {
      x[i] = start_[i].x;
      x[n_ + i] = start_[i].y;
      x[2 * n_ + i] = std::fabs(start_[i].x - inst_.robots[i].x);
      x[3 * n_ + i] = std::fabs(start_[i].y - inst_.robots[i].y);
    }
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& obj) override {
    obj = 0;
    for (int i = 0; i < n_; ++i) obj += x[2 * n_ + i] + x[3 * n_ + i];
    return true;
  }

  bool eval_grad_f(Index n, const Number*, bool, Number* grad) override {
    for (Index k = 0; k < n; ++k) grad[k] = k >= 2 * n_ ? 1.0 : 0.0;
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    Index r = 0;
    for (int i = 0; i < n_; ++i) {
      const double xi = x[i], yi = x[n_ + i], u = x[2 * n_ + i], w = x[3 * n_ + i];
      g[r++] = u - xi;
      g[r++] = u + xi;
      g[r++] = w - yi;
      g[r++] = w + yi;
    }
    for (const EdgeRow& e : edges_) g[r++] = e.nx * x[e.robot] + e.ny * x[n_ + e.robot];
    double sx = 0, sy = 0;
    for (int i = 0; i < n_; ++i) {
      sx += x[i];
      sy += x[n_ + i];
    }
    g[r++] = sx;
    g[r++] = sy;
    for (const auto& [i, j] : pairs_) {
      const double dx = x[i] - x[j], dy = x[n_ + i] - x[n_ + j];
      g[r++] = dx * dx + dy * dy;
    }
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* irow, Index* jcol,
                  Number* values) override {
    Index k = 0;
    auto put = [&](Index r, Index c, double v) {
      if (values == nullptr) {
        irow[k] = r;
        jcol[k] = c;
      } else {
        values[k] = v;
      }
      ++k;
    };
    Index r = 0;
    for (int i = 0; i < n_; ++i) {
      put(r, 2 * n_ + i, 1), put(r++, i, -1);
      put(r, 2 * n_ + i, 1), put(r++, i, 1);
      put(r, 3 * n_ + i, 1), put(r++, n_ + i, -1);
      put(r, 3 * n_ + i, 1), put(r++, n_ + i, 1);
    }
    for (const EdgeRow& e : edges_) put(r, e.robot, e.nx), put(r++, n_ + e.robot, e.ny);
    for (int i = 0; i < n_; ++i) put(r, i, 1);
    ++r;
    for (int i = 0; i < n_; ++i) put(r, n_ + i, 1);
    ++r;
    for (const auto& [i, j] : pairs_) {
      const double dx = values ? x[i] - x[j] : 0, dy = values ? x[n_ + i] - x[n_ + j] : 0;
      put(r, i, 2 * dx), put(r, j, -2 * dx), put(r, n_ + i, 2 * dy), put(r++, n_ + j, -2 * dy);
    }
    return true;
  }

  // Lower triangle of sum_p lambda_p * Hessian(||q_i - q_j||^2): 2 on the diagonals of x_i,
  // x_j, y_i, y_j and -2 on (x_j, x_i), (y_j, y_i). The objective and other rows are linear.
  bool eval_h(Index, const Number*, bool, Number, Index, const Number* lambda, bool, Index,
              Index* irow, Index* jcol, Number* values) override {
    if (values == nullptr) {
      Index k = 0;
      for (int i = 0; i < 2 * n_; ++i) irow[k] = jcol[k] = i, ++k;
      for (const auto& [i, j] : pairs_) {
        irow[k] = j, jcol[k++] = i;
        irow[k] = n_ + j, jcol[k++] = n_ + i;
      }
      return true;
    }
    std::fill(values, values + 2 * n_ + 2 * pairs_.size(), 0.0);
    Index k = 2 * n_;
    const Index r0 = rows_pairs_begin();
    for (size_t p = 0; p < pairs_.size(); ++p) {
      const auto [i, j] = pairs_[p];
      const double l = lambda[r0 + static_cast<Index>(p)];
      values[i] += 2 * l;
      values[j] += 2 * l;
      values[n_ + i] += 2 * l;
      values[n_ + j] += 2 * l;
      values[k++] = -2 * l;
      values[k++] = -2 * l;
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index, const Number* x, const Number*, const Number*,
                         Index, const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    solution.resize(n_);
    for (int i = 0; i < n_; ++i) solution[i] = {x[i], x[n_ + i]};
    finished = true;
  }

 private:
  Index rows_pairs_begin() const { return 4 * n_ + static_cast<Index>(edges_.size()) + 2; }

  const Instance& inst_;
  int n_ = 0;
  std::vector<Box> boxes_;
  std::vector<EdgeRow> edges_;
  std::vector<Vec2> start_;
  std::vector<std::pair<int, int>> pairs_;
};

std::string return_status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    default:
      return "Ipopt_status_" + std::to_string(static_cast<int>(s));
  }
}

// Slack of q in region r (negative when outside): the smallest signed margin over the box
// sides and the slanted edges (edge normals scaled to unit length).
double region_slack(const detail::Region& r, Vec2 q) {
  double s = std::min({q.x - r.box.min.x, r.box.max.x - q.x, q.y - r.box.min.y, r.box.max.y - q.y});
  const size_t k = r.ring.size();
  for (size_t e = 0; e < k; ++e) {
    const Vec2 a = r.ring[e], b = r.ring[(e + 1) % k];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    if (len > 0) s = std::min(s, ((b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x)) / len);
  }
  return s;
}

double l1_transport(const Instance& inst, const std::vector<Vec2>& t) {
  double c = 0;
  for (size_t i = 0; i < t.size(); ++i)
    c += std::fabs(t[i].x - inst.robots[i].x) + std::fabs(t[i].y - inst.robots[i].y);
  return c;
}

}  // namespace

std::string euclidean_feasibility_problem(const Instance& inst, const std::vector<Vec2>& t,
                                          double tol) {
  if (t.size() != inst.robots.size()) return "wrong number of targets";
  Vec2 sum;
  for (size_t i = 0; i < t.size(); ++i) {
    if (!is_finite(t[i])) return "target " + std::to_string(i) + " is not finite";
    const double d = inst.footprint.distance(t[i]);
    if (d > tol) return "target " + std::to_string(i) + " is outside F by " + std::to_string(d);
    sum += t[i];
  }
  const Vec2 mean = sum / static_cast<double>(t.size());
  if (std::fabs(mean.x - inst.com.x) > tol || std::fabs(mean.y - inst.com.y) > tol)
    return "centroid misses the CoM by " +
           std::to_string(std::max(std::fabs(mean.x - inst.com.x), std::fabs(mean.y - inst.com.y)));
  for (size_t i = 0; i < t.size(); ++i)
    for (size_t j = i + 1; j < t.size(); ++j) {
      const double d = std::hypot(t[i].x - t[j].x, t[i].y - t[j].y);
      if (d < inst.spacing - tol)
        return "targets " + std::to_string(i) + "," + std::to_string(j) + " are " +
               std::to_string(d) + " apart, below the spacing";
    }
  return "";
}

FormationResult inscribed_polygon_relaxation(const Instance& instance, const Settings& settings) {
  Instance relaxed = instance;
  const double k = settings.spacing_facets;
  // Round down so that the relaxation stays a relaxation whatever cos's last-bit error.
  relaxed.spacing = std::nextafter(instance.spacing * std::cos(M_PI / k), 0.0);
  if (relaxed.spacing < 0 || instance.spacing == 0) relaxed.spacing = 0;
  return closest_balanced_formation(relaxed, settings);
}

PolishResult polish_euclidean(const Instance& inst, const FormationResult& milp_result,
                              const PolishSettings& settings) {
  PolishResult out;
  if (settings.compute_lower_bound) {
    const auto t0 = std::chrono::steady_clock::now();
    const FormationResult lb = inscribed_polygon_relaxation(inst, settings.milp);
    out.lower_bound_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.lower_bound_status = lb.call_ok ? status_name(lb.status) : "error: " + lb.call_error;
    if (lb.call_ok)
      out.lower_bound = lb.status == SolveStatus::kInfeasible ? HUGE_VAL
                        : std::isfinite(lb.bound)             ? lb.bound
                                                              : NAN;
  }
  const int n = static_cast<int>(inst.robots.size());
  if (milp_result.targets.size() != inst.robots.size()) {
    out.status = PolishStatus::kNoMilpTargets;
    return out;
  }
  out.start_objective = l1_transport(inst, milp_result.targets);

  // Each robot's region: the one of the MILP's disjuncts (same regions as the MILP model) with
  // the largest slack at its target, accepted when the target is inside up to 1e-9.
  const detail::Model model = detail::make_model(inst, 4);
  std::vector<Box> boxes;
  std::vector<EdgeRow> edges;
  for (int i = 0; i < n; ++i) {
    int best = -1;
    double best_slack = -HUGE_VAL;
    for (size_t r = 0; r < model.regions.size(); ++r) {
      const double s = region_slack(model.regions[r], milp_result.targets[i]);
      if (s > best_slack) best_slack = s, best = static_cast<int>(r);
    }
    if (best < 0 || best_slack < -1e-9) {
      out.status = PolishStatus::kNoRegion;
      out.message = "target " + std::to_string(i) + " lies in no region";
      return out;
    }
    out.regions.push_back(best);
    const detail::Region& reg = model.regions[best];
    boxes.push_back(reg.box);
    const size_t k = reg.ring.size();
    for (size_t e = 0; e < k; ++e) {
      const Vec2 p = reg.ring[e], q = reg.ring[(e + 1) % k];
      if (p.x == q.x || p.y == q.y) continue;  // a box side
      // Inside is to the left of p -> q; normalised so the row's residual is a distance.
      const double len = std::hypot(q.x - p.x, q.y - p.y);
      const double nx = -(q.y - p.y) / len, ny = (q.x - p.x) / len;
      edges.push_back({i, nx, ny, nx * p.x + ny * p.y});
    }
  }

  Ipopt::SmartPtr<PolishNlp> nlp = new PolishNlp(inst, boxes, edges, milp_result.targets);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", settings.ipopt_tol);
  app->Options()->SetNumericValue("constr_viol_tol", settings.ipopt_constr_viol_tol);
  app->Options()->SetIntegerValue("max_iter", settings.ipopt_max_iter);
  // No relaxation of the region bounds: the answer must lie in F, not 1e-8 outside.
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  app->Options()->SetStringValue("honor_original_bounds", "yes");
  const auto t0 = std::chrono::steady_clock::now();
  Ipopt::ApplicationReturnStatus st = app->Initialize();
  if (st == Ipopt::Solve_Succeeded) st = app->OptimizeTNLP(nlp);
  out.polish_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.ipopt_status = return_status_name(st);
  if (Ipopt::IsValid(app->Statistics())) out.ipopt_iterations = app->Statistics()->IterationCount();
  if ((st != Ipopt::Solve_Succeeded && st != Ipopt::Solved_To_Acceptable_Level) || !nlp->finished) {
    out.status = PolishStatus::kIpoptFailed;
    return out;
  }

  // Independent residuals and verdict.
  const std::vector<Vec2>& t = nlp->solution;
  out.max_outside = 0;
  Vec2 sum;
  for (const Vec2& q : t) {
    out.max_outside = std::max(out.max_outside, inst.footprint.distance(q));
    sum += q;
  }
  const Vec2 mean = sum / static_cast<double>(n);
  out.centroid_error = std::max(std::fabs(mean.x - inst.com.x), std::fabs(mean.y - inst.com.y));
  out.spacing_shortfall = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      out.spacing_shortfall = std::max(out.spacing_shortfall,
                                       inst.spacing - std::hypot(t[i].x - t[j].x, t[i].y - t[j].y));
  out.message = euclidean_feasibility_problem(inst, t, settings.verify_tolerance);
  if (!out.message.empty()) {
    out.status = PolishStatus::kNotVerified;
    return out;
  }
  out.status = PolishStatus::kPolished;
  out.targets = t;
  out.objective = l1_transport(inst, t);
  return out;
}

}  // namespace formbench::milp
