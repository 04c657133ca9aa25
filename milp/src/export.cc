#include "formbench/milp/export.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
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

struct BigM {
  struct Var {
    std::string name;
    double lo, hi;
    bool binary;
    double cost;
  };
  struct Row {
    std::string name;
    std::vector<std::pair<int, double>> terms;
    char sense;  // 'E', 'G', 'L'
    double rhs;
  };
  std::vector<Var> vars;
  std::vector<Row> rows;
  int add_var(std::string name, double lo, double hi, bool bin, double cost) {
    vars.push_back({std::move(name), lo, hi, bin, cost});
    return static_cast<int>(vars.size()) - 1;
  }
};

BigM make_big_m(const Instance& inst, int k_facets) {
  const detail::Model m = detail::make_model(inst, k_facets);
  BigM b;
  const Box bb = m.bbox;
  std::vector<int> X(m.n), Y(m.n);
  for (int i = 0; i < m.n; ++i) {
    const std::string s = std::to_string(i);
    X[i] = b.add_var("X" + s, bb.min.x, bb.max.x, false, 0);
    Y[i] = b.add_var("Y" + s, bb.min.y, bb.max.y, false, 0);
    const Vec2 p = m.start[i];
    const int u = b.add_var(
        "u" + s, 0, std::max(std::fabs(p.x - bb.min.x), std::fabs(p.x - bb.max.x)), false, 1);
    const int v = b.add_var(
        "v" + s, 0, std::max(std::fabs(p.y - bb.min.y), std::fabs(p.y - bb.max.y)), false, 1);
    b.rows.push_back({"dxm" + s, {{u, 1}, {X[i], -1}}, 'G', -p.x});
    b.rows.push_back({"dxp" + s, {{u, 1}, {X[i], 1}}, 'G', p.x});
    b.rows.push_back({"dym" + s, {{v, 1}, {Y[i], -1}}, 'G', -p.y});
    b.rows.push_back({"dyp" + s, {{v, 1}, {Y[i], 1}}, 'G', p.y});
  }
  BigM::Row cx{"comx", {}, 'E', m.n * m.com.x}, cy{"comy", {}, 'E', m.n * m.com.y};
  for (int i = 0; i < m.n; ++i) {
    cx.terms.push_back({X[i], 1});
    cy.terms.push_back({Y[i], 1});
  }
  b.rows.push_back(cx);
  b.rows.push_back(cy);
  const int nreg = static_cast<int>(m.regions.size());
  for (int i = 0; i < m.n; ++i) {
    const std::string s = std::to_string(i);
    BigM::Row one{"reg" + s, {}, 'E', 1};
    for (int k = 0; k < nreg; ++k) {
      const detail::Region& r = m.regions[k];
      const std::string sk = s + "_" + std::to_string(k);
      const int z = b.add_var("z" + sk, 0, 1, true, 0);
      one.terms.push_back({z, 1});
      // X >= xmin_k - M (1 - z), M = xmin_k - bbox.xmin:  X - M z >= bbox.xmin.
      b.rows.push_back({"rxl" + sk, {{X[i], 1}, {z, -(r.box.min.x - bb.min.x)}}, 'G', bb.min.x});
      b.rows.push_back({"rxu" + sk, {{X[i], 1}, {z, bb.max.x - r.box.max.x}}, 'L', bb.max.x});
      b.rows.push_back({"ryl" + sk, {{Y[i], 1}, {z, -(r.box.min.y - bb.min.y)}}, 'G', bb.min.y});
      b.rows.push_back({"ryu" + sk, {{Y[i], 1}, {z, bb.max.y - r.box.max.y}}, 'L', bb.max.y});
      const size_t nv = r.ring.size();
      for (size_t e = 0; e < nv; ++e) {
        const Vec2 p = r.ring[e], q = r.ring[(e + 1) % nv];
        if (p.x == q.x || p.y == q.y) continue;
        const double nx = -(q.y - p.y), ny = q.x - p.x, h = nx * p.x + ny * p.y;
        // Smallest value of nx X + ny Y over the bounding box.
        const double low =
            std::min(nx * bb.min.x, nx * bb.max.x) + std::min(ny * bb.min.y, ny * bb.max.y);
        const double big = std::max(0.0, h - low);
        b.rows.push_back({"re" + sk + "_" + std::to_string(e),
                          {{X[i], nx}, {Y[i], ny}, {z, -big}},
                          'G',
                          h - big});
      }
    }
    b.rows.push_back(one);
  }
  const double s = m.spacing;
  for (int i = 0; i < m.n; ++i)
    for (int j = i + 1; j < m.n; ++j) {
      const std::string sij = std::to_string(i) + "_" + std::to_string(j);
      BigM::Row any{"sep" + sij, {}, 'G', 1};
      for (int d = 0; d < static_cast<int>(m.facets.size()); ++d) {
        const Vec2 nd = m.facets[d];
        const int w = b.add_var("w" + sij + "_" + std::to_string(d), 0, 1, true, 0);
        any.terms.push_back({w, 1});
        // n . (q_i - q_j) >= s - M (1 - w), M = s + the largest -n . (q_i - q_j) over the box.
        const double big = s + std::fabs(nd.x) * bb.width() + std::fabs(nd.y) * bb.height();
        b.rows.push_back({"s" + sij + "_" + std::to_string(d),
                          {{X[i], nd.x}, {X[j], -nd.x}, {Y[i], nd.y}, {Y[j], -nd.y}, {w, -big}},
                          'G',
                          s - big});
      }
      b.rows.push_back(any);
    }
  return b;
}

void write_terms(std::ostringstream& o, const std::vector<std::pair<int, double>>& terms,
                 const BigM& b) {
  int count = 0;
  bool first = true;
  for (const auto& [v, c] : terms) {
    if (c == 0) continue;
    if (count > 0 && count % 6 == 0) o << "\n   ";
    o << (c < 0 ? (first ? "-" : " - ") : (first ? "" : " + ")) << num(std::fabs(c)) << " "
      << b.vars[v].name;
    first = false;
    ++count;
  }
  if (first) o << "0 " << b.vars[0].name;
}

}  // namespace

std::string milp_as_lp(const Instance& instance, int spacing_facets) {
  const BigM b = make_big_m(instance, spacing_facets);
  std::ostringstream o;
  o << "\\ formbench: L1-closest balanced formation, big-M MILP (SPEC 3)\n";
  o << "Minimize\n obj: ";
  std::vector<std::pair<int, double>> obj;
  for (size_t v = 0; v < b.vars.size(); ++v)
    if (b.vars[v].cost != 0) obj.push_back({static_cast<int>(v), b.vars[v].cost});
  write_terms(o, obj, b);
  o << "\nSubject To\n";
  for (const BigM::Row& r : b.rows) {
    o << " " << r.name << ": ";
    write_terms(o, r.terms, b);
    o << (r.sense == 'E' ? " = " : r.sense == 'G' ? " >= " : " <= ") << num(r.rhs) << "\n";
  }
  o << "Bounds\n";
  for (const BigM::Var& v : b.vars)
    if (!v.binary) o << " " << num(v.lo) << " <= " << v.name << " <= " << num(v.hi) << "\n";
  o << "Binaries\n";
  for (const BigM::Var& v : b.vars)
    if (v.binary) o << " " << v.name << "\n";
  o << "End\n";
  return o.str();
}

std::string milp_as_mps(const Instance& instance, int spacing_facets) {
  const BigM b = make_big_m(instance, spacing_facets);
  std::ostringstream o;
  o << "NAME formbench\nROWS\n N obj\n";
  for (const BigM::Row& r : b.rows) o << " " << r.sense << " " << r.name << "\n";
  // Column-wise coefficients.
  std::vector<std::vector<std::pair<int, double>>> cols(b.vars.size());
  for (size_t r = 0; r < b.rows.size(); ++r)
    for (const auto& [v, c] : b.rows[r].terms)
      if (c != 0) cols[v].push_back({static_cast<int>(r), c});
  o << "COLUMNS\n";
  bool in_int = false;
  for (size_t v = 0; v < b.vars.size(); ++v) {
    if (b.vars[v].binary != in_int) {
      o << " MARKER 'MARKER' " << (b.vars[v].binary ? "'INTORG'" : "'INTEND'") << "\n";
      in_int = b.vars[v].binary;
    }
    const std::string& name = b.vars[v].name;
    if (b.vars[v].cost != 0) o << " " << name << " obj " << num(b.vars[v].cost) << "\n";
    for (const auto& [r, c] : cols[v])
      o << " " << name << " " << b.rows[r].name << " " << num(c) << "\n";
    if (cols[v].empty() && b.vars[v].cost == 0) o << " " << name << " obj 0\n";
  }
  if (in_int) o << " MARKER 'MARKER' 'INTEND'\n";
  o << "RHS\n";
  for (const BigM::Row& r : b.rows)
    if (r.rhs != 0) o << " RHS " << r.name << " " << num(r.rhs) << "\n";
  o << "BOUNDS\n";
  for (const BigM::Var& v : b.vars) {
    if (v.binary) {
      o << " BV BND " << v.name << "\n";
    } else {
      o << " LO BND " << v.name << " " << num(v.lo) << "\n";
      o << " UP BND " << v.name << " " << num(v.hi) << "\n";
    }
  }
  o << "ENDATA\n";
  return o.str();
}

}  // namespace formbench::milp
