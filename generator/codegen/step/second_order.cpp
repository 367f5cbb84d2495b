#include "codegen/step/second_order.h"

#include <algorithm>
#include <utility>

namespace irkgen::codegen {

long emit_second_order_term(const EmitContext& ctx, const std::vector<SecondDerivatives::Entry>& entries,
                            const std::function<long double(int)>& coefficient,
                            const std::function<std::string(int)>& weight,
                            const std::function<std::string(int, int)>& derivative,
                            const std::function<std::string(int)>& second, const std::string& hess, CodeWriter& out) {
  if (entries.empty()) return 0;
  std::vector<int> used;  // the columns the entries differentiate, ascending
  for (const SecondDerivatives::Entry& e : entries) {
    used.push_back(e.a);
    used.push_back(e.b);
  }
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  // S's distinct entries (a, b), a >= b, in the order of their first row.
  std::vector<std::pair<int, int>> pairs;
  for (const SecondDerivatives::Entry& e : entries)
    if (std::find(pairs.begin(), pairs.end(), std::make_pair(e.a, e.b)) == pairs.end()) pairs.push_back({e.a, e.b});
  const int nw = ctx.nw(), columns = static_cast<int>(used.size());
  const std::string r = ctx.pr.real();
  long terms = 0;
  out.open("");
  out.line(r + " S[" + std::to_string(pairs.size()) + "];");
  out.line(r + " P[" + std::to_string(columns * nw) + "];");
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    LinearCombination sum(ctx);
    for (const SecondDerivatives::Entry& e : entries) {
      if (std::make_pair(e.a, e.b) != pairs[k]) continue;
      if (e.constant)
        sum.add(coefficient(e.row) * e.value, weight(e.row));
      else
        sum.add(coefficient(e.row), second(e.slot) + " * " + weight(e.row));
      ++terms;
    }
    out.line(element("S", static_cast<int>(k)) + " = " + sum.str() + ";");
  }
  // P_a = sum_b S_ab V_b over S's entries (a, b) and (b, a).
  std::vector<std::vector<bool>> p_nonzero(static_cast<std::size_t>(columns), std::vector<bool>(nw, false));
  for (int a = 0; a < columns; ++a) {
    const int c = used[static_cast<std::size_t>(a)];
    for (int w = 0; w < nw; ++w) {
      LinearCombination sum(ctx);
      bool any = false;
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        const auto [pa, pb] = pairs[k];
        if (pa != c && pb != c) continue;
        const std::string v = derivative(pa == c ? pb : pa, w);
        if (v.empty()) continue;
        const std::string s_k = element("S", static_cast<int>(k));
        sum.add(v == "1" ? s_k : s_k + " * " + v);
        any = true;
        ++terms;
      }
      if (!any) continue;
      p_nonzero[static_cast<std::size_t>(a)][static_cast<std::size_t>(w)] = true;
      out.line(element("P", a * nw + w) + " = " + sum.str() + ";");
    }
  }
  for (int w1 = 0; w1 < nw; ++w1)
    for (int w2 = 0; w2 <= w1; ++w2) {
      LinearCombination sum(ctx);
      bool any = false;
      for (int a = 0; a < columns; ++a) {
        if (!p_nonzero[static_cast<std::size_t>(a)][static_cast<std::size_t>(w2)]) continue;
        const std::string v = derivative(used[static_cast<std::size_t>(a)], w1);
        if (v.empty()) continue;
        const std::string p_a = element("P", a * nw + w2);
        sum.add(v == "1" ? p_a : v + " * " + p_a);
        any = true;
        ++terms;
      }
      if (any) out.line(element(hess, w1 * (w1 + 1) / 2 + w2) + " += " + sum.str() + ";");
    }
  out.close();
  return terms;
}

}  // namespace irkgen::codegen
