#include "formbench/milp/export.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <ostream>
#include <sstream>
#include <vector>

#include "model.h"

namespace formbench::milp {
namespace {

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  // CoinMpsIO takes short all-integer lines for fixed-format MPS; a decimal point avoids that.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

// The big-M MILP, generated on the fly: rows in order (for LP), columns with their entries in
// row order (for MPS), so that nothing of size N^2 is ever held in memory (N = 2000 has ten
// million rows).
class BigM {
 public:
  struct Term {
    std::string var;
    double c;
  };
  struct Row {
    std::string name;
    std::vector<Term> terms;
    char sense;  // 'E', 'G', 'L'
    double rhs;
  };
  struct Var {
    std::string name;
    double lo, hi;
    bool binary;
    double cost;
  };
  // An entry of a column: row name and coefficient.
  using Entry = std::pair<std::string, double>;

  BigM(const Instance& inst, int k_facets) : m_(detail::make_model(inst, k_facets)) {
    const Box bb = m_.bbox;
    for (const detail::Region& r : m_.regions) {
      std::vector<RegionRow> rows;
      // X >= xmin_k - M (1 - z), M = xmin_k - bbox.xmin:  X - M z >= bbox.xmin.
      rows.push_back({"rxl", "", 1, 0, -(r.box.min.x - bb.min.x), 'G', bb.min.x});
      rows.push_back({"rxu", "", 1, 0, bb.max.x - r.box.max.x, 'L', bb.max.x});
      rows.push_back({"ryl", "", 0, 1, -(r.box.min.y - bb.min.y), 'G', bb.min.y});
      rows.push_back({"ryu", "", 0, 1, bb.max.y - r.box.max.y, 'L', bb.max.y});
      const size_t nv = r.ring.size();
      for (size_t e = 0; e < nv; ++e) {
        const Vec2 p = r.ring[e], q = r.ring[(e + 1) % nv];
        if (p.x == q.x || p.y == q.y) continue;
        const double nx = -(q.y - p.y), ny = q.x - p.x, h = nx * p.x + ny * p.y;
        // Smallest value of nx X + ny Y over the bounding box.
        const double low =
            std::min(nx * bb.min.x, nx * bb.max.x) + std::min(ny * bb.min.y, ny * bb.max.y);
        const double big = std::max(0.0, h - low);
        rows.push_back({"re", "_" + std::to_string(e), nx, ny, -big, 'G', h - big});
      }
      region_rows_.push_back(std::move(rows));
    }
    for (const Vec2& nd : m_.facets)
      // n . (q_i - q_j) >= s - M (1 - w), M = s + the largest -n . (q_i - q_j) over the box.
      facet_big_.push_back(m_.spacing + std::fabs(nd.x) * bb.width() +
                           std::fabs(nd.y) * bb.height());
  }

  // Variables in order: X, Y, u, v of each robot; then z_i_k; then w_i_j_d.
  // (continuous_only: X, Y, u, v alone.)
  template <class F>
  void for_each_var(F&& f, bool continuous_only = false) const {
    const Box bb = m_.bbox;
    for (int i = 0; i < m_.n; ++i) {
      const std::string s = std::to_string(i);
      const Vec2 p = m_.start[i];
      f(Var{"X" + s, bb.min.x, bb.max.x, false, 0});
      f(Var{"Y" + s, bb.min.y, bb.max.y, false, 0});
      f(Var{"u" + s, 0, std::max(std::fabs(p.x - bb.min.x), std::fabs(p.x - bb.max.x)), false, 1});
      f(Var{"v" + s, 0, std::max(std::fabs(p.y - bb.min.y), std::fabs(p.y - bb.max.y)), false, 1});
    }
    if (continuous_only) return;
    for (int i = 0; i < m_.n; ++i)
      for (size_t k = 0; k < m_.regions.size(); ++k)
        f(Var{"z" + std::to_string(i) + "_" + std::to_string(k), 0, 1, true, 0});
    for (int i = 0; i < m_.n; ++i)
      for (int j = i + 1; j < m_.n; ++j)
        for (size_t d = 0; d < m_.facets.size(); ++d)
          f(Var{"w" + pair_name(i, j) + "_" + std::to_string(d), 0, 1, true, 0});
  }

  // Rows in order: deviations of each robot, centroid rows, region rows and the one-region row of
  // each robot, spacing rows and the one-facet row of each pair.
  template <class F>
  void for_each_row(F&& f) const {
    Row r;
    for (int i = 0; i < m_.n; ++i) {
      const std::string s = std::to_string(i);
      const Vec2 p = m_.start[i];
      f(set(r, "dxm" + s, {{"u" + s, 1}, {"X" + s, -1}}, 'G', -p.x));
      f(set(r, "dxp" + s, {{"u" + s, 1}, {"X" + s, 1}}, 'G', p.x));
      f(set(r, "dym" + s, {{"v" + s, 1}, {"Y" + s, -1}}, 'G', -p.y));
      f(set(r, "dyp" + s, {{"v" + s, 1}, {"Y" + s, 1}}, 'G', p.y));
    }
    for (int c = 0; c < 2; ++c) {
      r.name = c == 0 ? "comx" : "comy";
      r.terms.clear();
      for (int i = 0; i < m_.n; ++i)
        r.terms.push_back({(c == 0 ? "X" : "Y") + std::to_string(i), 1});
      r.sense = 'E';
      r.rhs = m_.n * (c == 0 ? m_.com.x : m_.com.y);
      f(r);
    }
    for (int i = 0; i < m_.n; ++i) {
      const std::string s = std::to_string(i);
      for (size_t k = 0; k < region_rows_.size(); ++k) {
        const std::string sk = s + "_" + std::to_string(k);
        for (const RegionRow& rr : region_rows_[k])
          f(set(r, rr.prefix + sk + rr.suffix,
                {{"X" + s, rr.cx}, {"Y" + s, rr.cy}, {"z" + sk, rr.cz}}, rr.sense, rr.rhs));
      }
      r.name = "reg" + s;
      r.terms.clear();
      for (size_t k = 0; k < region_rows_.size(); ++k)
        r.terms.push_back({"z" + s + "_" + std::to_string(k), 1});
      r.sense = 'E';
      r.rhs = 1;
      f(r);
    }
    for (int i = 0; i < m_.n; ++i)
      for (int j = i + 1; j < m_.n; ++j) {
        const std::string sij = pair_name(i, j), si = std::to_string(i), sj = std::to_string(j);
        for (size_t d = 0; d < m_.facets.size(); ++d) {
          const Vec2 nd = m_.facets[d];
          const std::string sd = std::to_string(d);
          f(set(r, "s" + sij + "_" + sd,
                {{"X" + si, nd.x},
                 {"X" + sj, -nd.x},
                 {"Y" + si, nd.y},
                 {"Y" + sj, -nd.y},
                 {"w" + sij + "_" + sd, -facet_big_[d]}},
                'G', m_.spacing - facet_big_[d]));
        }
        r.name = "sep" + sij;
        r.terms.clear();
        for (size_t d = 0; d < m_.facets.size(); ++d)
          r.terms.push_back({"w" + sij + "_" + std::to_string(d), 1});
        r.sense = 'G';
        r.rhs = 1;
        f(r);
      }
  }

  // Each variable (order of for_each_var) with its nonzero row entries in row order (the
  // transpose of for_each_row, written out per kind of variable).
  template <class F>
  void for_each_column(F&& f) const {
    std::vector<Entry> e;
    int v = 0;
    for_each_var([&](const Var& var) {
      e.clear();
      column_entries(v++, &e);
      f(var, e);
    });
  }

 private:
  struct RegionRow {
    std::string prefix, suffix;  // name = prefix + "i_k" + suffix
    double cx, cy, cz;           // coefficients of X_i, Y_i, z_i_k
    char sense;
    double rhs;
  };

  static std::string pair_name(int i, int j) { return std::to_string(i) + "_" + std::to_string(j); }

  static const Row& set(Row& r, std::string name, std::vector<Term> terms, char sense, double rhs) {
    r.name = std::move(name);
    r.terms = std::move(terms);
    r.sense = sense;
    r.rhs = rhs;
    return r;
  }

  static void add(std::vector<Entry>* e, std::string row, double c) {
    if (c != 0) e->push_back({std::move(row), c});
  }

  // Entries of variable number v in row order.
  void column_entries(int v, std::vector<Entry>* e) const {
    const int n = m_.n, nreg = static_cast<int>(m_.regions.size());
    const int nfac = static_cast<int>(m_.facets.size());
    if (v < 4 * n) {
      const int i = v / 4, kind = v % 4;  // X, Y, u, v
      const std::string s = std::to_string(i);
      if (kind >= 2) {
        const char* m = kind == 2 ? "dx" : "dy";
        add(e, std::string(m) + "m" + s, 1);
        add(e, std::string(m) + "p" + s, 1);
        return;
      }
      const char* m = kind == 0 ? "dx" : "dy";
      add(e, std::string(m) + "m" + s, -1);
      add(e, std::string(m) + "p" + s, 1);
      add(e, kind == 0 ? "comx" : "comy", 1);
      for (int k = 0; k < nreg; ++k) {
        const std::string sk = s + "_" + std::to_string(k);
        for (const RegionRow& rr : region_rows_[k])
          add(e, rr.prefix + sk + rr.suffix, kind == 0 ? rr.cx : rr.cy);
      }
      // Spacing rows of pairs (a, i), a < i, then (i, b), b > i (row order).
      for (int a = 0; a < n; ++a) {
        if (a == i) continue;
        const std::string sij = a < i ? pair_name(a, i) : pair_name(i, a);
        const double sign = a < i ? -1 : 1;
        for (int d = 0; d < nfac; ++d) {
          const Vec2 nd = m_.facets[d];
          add(e, "s" + sij + "_" + std::to_string(d), sign * (kind == 0 ? nd.x : nd.y));
        }
      }
      return;
    }
    v -= 4 * n;
    if (v < n * nreg) {
      const int i = v / nreg, k = v % nreg;
      const std::string s = std::to_string(i), sk = s + "_" + std::to_string(k);
      for (const RegionRow& rr : region_rows_[k]) add(e, rr.prefix + sk + rr.suffix, rr.cz);
      add(e, "reg" + s, 1);
      return;
    }
    v -= n * nreg;
    const int pair = v / nfac, d = v % nfac;
    int i = 0, left = pair;
    while (left >= n - 1 - i) {
      left -= n - 1 - i;
      ++i;
    }
    const int j = i + 1 + left;
    const std::string sij = pair_name(i, j);
    add(e, "s" + sij + "_" + std::to_string(d), -facet_big_[d]);
    add(e, "sep" + sij, 1);
  }

  detail::Model m_;
  std::vector<std::vector<RegionRow>> region_rows_;
  std::vector<double> facet_big_;
};

void write_terms(std::ostream& o, const std::vector<BigM::Term>& terms,
                 const std::string& first_var) {
  int count = 0;
  bool first = true;
  for (const BigM::Term& t : terms) {
    const double c = t.c;
    if (c == 0) continue;
    if (count > 0 && count % 6 == 0) o << "\n   ";
    o << (c < 0 ? (first ? "-" : " - ") : (first ? "" : " + ")) << num(std::fabs(c)) << " "
      << t.var;
    first = false;
    ++count;
  }
  if (first) o << "0 " << first_var;
}

}  // namespace

void write_milp_lp(std::ostream& o, const Instance& instance, int spacing_facets) {
  const BigM b(instance, spacing_facets);
  o << "\\ formbench: L1-closest balanced formation, big-M MILP (SPEC 3)\n";
  o << "Minimize\n obj: ";
  std::vector<BigM::Term> obj;
  std::string first_var;
  b.for_each_var(
      [&](const BigM::Var& v) {
        if (first_var.empty()) first_var = v.name;
        if (v.cost != 0) obj.push_back({v.name, v.cost});
      },
      true);
  write_terms(o, obj, first_var);
  o << "\nSubject To\n";
  b.for_each_row([&](const BigM::Row& r) {
    o << " " << r.name << ": ";
    write_terms(o, r.terms, first_var);
    o << (r.sense == 'E' ? " = " : r.sense == 'G' ? " >= " : " <= ") << num(r.rhs) << "\n";
  });
  o << "Bounds\n";
  b.for_each_var(
      [&](const BigM::Var& v) {
        if (!v.binary) o << " " << num(v.lo) << " <= " << v.name << " <= " << num(v.hi) << "\n";
      },
      true);
  o << "Binaries\n";
  b.for_each_var([&](const BigM::Var& v) {
    if (v.binary) o << " " << v.name << "\n";
  });
  o << "End\n";
}

void write_milp_mps(std::ostream& o, const Instance& instance, int spacing_facets) {
  const BigM b(instance, spacing_facets);
  o << "NAME formbench\nROWS\n N obj\n";
  b.for_each_row([&](const BigM::Row& r) { o << " " << r.sense << " " << r.name << "\n"; });
  o << "COLUMNS\n";
  bool in_int = false;
  b.for_each_column([&](const BigM::Var& v, const std::vector<BigM::Entry>& entries) {
    if (v.binary != in_int) {
      o << " MARKER 'MARKER' " << (v.binary ? "'INTORG'" : "'INTEND'") << "\n";
      in_int = v.binary;
    }
    if (v.cost != 0) o << " " << v.name << " obj " << num(v.cost) << "\n";
    for (const auto& [row, c] : entries) o << " " << v.name << " " << row << " " << num(c) << "\n";
    if (entries.empty() && v.cost == 0) o << " " << v.name << " obj 0\n";
  });
  if (in_int) o << " MARKER 'MARKER' 'INTEND'\n";
  o << "RHS\n";
  b.for_each_row([&](const BigM::Row& r) {
    if (r.rhs != 0) o << " RHS " << r.name << " " << num(r.rhs) << "\n";
  });
  o << "BOUNDS\n";
  b.for_each_var([&](const BigM::Var& v) {
    if (v.binary) {
      o << " BV BND " << v.name << "\n";
    } else {
      o << " LO BND " << v.name << " " << num(v.lo) << "\n";
      o << " UP BND " << v.name << " " << num(v.hi) << "\n";
    }
  });
  o << "ENDATA\n";
}

std::string milp_as_lp(const Instance& instance, int spacing_facets) {
  std::ostringstream o;
  write_milp_lp(o, instance, spacing_facets);
  return o.str();
}

std::string milp_as_mps(const Instance& instance, int spacing_facets) {
  std::ostringstream o;
  write_milp_mps(o, instance, spacing_facets);
  return o.str();
}

}  // namespace formbench::milp
