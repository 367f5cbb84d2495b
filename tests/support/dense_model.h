// A scalable model for the size limits: n states coupled through their sum,
// so every Jacobian row is full and the unrolled LU meets its worst case.
#pragma once

#include <string>

inline std::string dense_model(int n) {
  std::string states, sum, equations;
  for (int i = 1; i <= n; ++i) {
    const std::string x = "x" + std::to_string(i);
    states += " " + x;
    sum += (i > 1 ? " + " : "") + x;
    equations += "der(" + x + ") = -" + std::to_string(1 + i) + "*" + x + " + 0.1*sin(s + " + std::to_string(i) + ") + u\n";
  }
  return "model dense" + std::to_string(n) + "\nstate" + states + "\ncontrol u\nlet s = " + sum + "\n" + equations;
}
