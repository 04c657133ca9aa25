#include "exact_lp.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "formbench/lib/scratch_dir.h"

namespace formbench::milp::detail {

namespace {

// A rational with a power-of-two denominator (every LP datum is built from doubles by + - x)
// as an exact decimal, which esolver's LP reader takes exactly; false for any other.
bool exact_decimal(const mpq_class& v, std::string* out) {
  mpz_class num = v.get_num(), den = v.get_den();
  int k = 0;
  while (den > 1) {
    if (mpz_odd_p(den.get_mpz_t())) return false;
    den /= 2;
    ++k;
  }
  mpz_class five;
  mpz_ui_pow_ui(five.get_mpz_t(), 5, static_cast<unsigned long>(k));
  num *= five;  // v = num / 10^k
  const bool negative = num < 0;
  if (negative) num = -num;
  std::string digits = num.get_str();
  if (static_cast<int>(digits.size()) <= k) digits.insert(0, k + 1 - digits.size(), '0');
  if (k > 0) digits.insert(digits.size() - k, ".");
  *out = (negative ? "-" : "") + digits;
  return true;
}

// lp in CPLEX LP format (esolver -L): columns c0.., rows r0.. (a ranged row as two).
bool write_lp(const LpData<mpq_class>& lp, std::ostream& f) {
  std::string a, b;
  f << "Problem\n formbench\nMinimize\n obj:";
  for (int c = 0; c < lp.cols; ++c) {
    if (lp.col_cost[c] == 0) continue;
    if (!exact_decimal(lp.col_cost[c], &a)) return false;
    f << "\n + " << a << " c" << c;
  }
  f << "\nSubject To\n";
  int name = 0;
  auto row = [&](size_t r, const char* sense, const mpq_class& rhs) {
    f << " r" << name++ << ":";
    for (const auto& [c, v] : lp.rows[r]) {
      if (v == 0) continue;
      if (!exact_decimal(v, &a)) return false;
      f << "\n + " << a << " c" << c;
    }
    if (!exact_decimal(rhs, &b)) return false;
    f << "\n " << sense << " " << b << "\n";
    return true;
  };
  for (size_t r = 0; r < lp.rows.size(); ++r) {
    const bool lo = !lp.row_lo_inf[r], hi = !lp.row_hi_inf[r];
    if (lp.rows[r].empty()) {
      if ((lo && lp.row_lo[r] > 0) || (hi && lp.row_hi[r] < 0)) return false;
      continue;
    }
    if (lo && hi && lp.row_lo[r] == lp.row_hi[r]) {
      if (!row(r, "=", lp.row_lo[r])) return false;
      continue;
    }
    if (lo && !row(r, ">=", lp.row_lo[r])) return false;
    if (hi && !row(r, "<=", lp.row_hi[r])) return false;
  }
  f << "Bounds\n";
  for (int c = 0; c < lp.cols; ++c) {
    if (!exact_decimal(lp.col_lo[c], &a) || !exact_decimal(lp.col_hi[c], &b)) return false;
    f << " " << a << " <= c" << c << " <= " << b << "\n";
  }
  f << "End\n";
  return static_cast<bool>(f);
}

// esolver's solution file: "status OPTIMAL", then "VARS:" lines "cK = p/q" (columns at zero
// may be left out) up to the next section.
bool read_solution(std::istream& in, int cols, std::vector<mpq_class>* x) {
  std::string line;
  bool optimal = false, vars = false;
  x->assign(cols, mpq_class(0));
  while (std::getline(in, line)) {
    if (line.rfind("status", 0) == 0)
      optimal = optimal || line.find("OPTIMAL") != std::string::npos;
    if (line.find(':') != std::string::npos && line.find('=') == std::string::npos) {
      vars = line.rfind("VARS:", 0) == 0;
      continue;
    }
    if (!vars) continue;
    std::istringstream ls(line);
    std::string name, eq, value;
    if (!(ls >> name >> eq >> value) || eq != "=" || name.size() < 2 || name[0] != 'c')
      return false;
    const int c = std::atoi(name.c_str() + 1);
    if (c < 0 || c >= cols) return false;
    mpq_class q;
    if (q.set_str(value, 10) != 0) return false;
    q.canonicalize();
    (*x)[c] = q;
  }
  return optimal;
}

}  // namespace

bool solve_exact_lp(const LpData<mpq_class>& lp, std::vector<mpq_class>* x, double time_limit_s) {
  if (lp.empty) return false;
  const ScratchDir dir("formbench_exact_");
  if (!dir.ok()) return false;
  const std::string lp_file = dir.file("lp.lp"), sol = dir.file("lp.sol");
  bool ok = false;
  {
    std::ofstream f(lp_file);
    ok = write_lp(lp, f);
  }
  if (ok) {
    std::ostringstream cmd;
    cmd << "timeout -s KILL " << static_cast<long>(time_limit_s + 1) << " esolver -L -O " << sol
        << " " << lp_file << " > " << dir.file("log.txt") << " 2>&1";
    const int rc = std::system(cmd.str().c_str());
    std::ifstream in(sol);
    ok = rc == 0 && in && read_solution(in, lp.cols, x);
  }
  return ok;
}

}  // namespace formbench::milp::detail
