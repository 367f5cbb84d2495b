#include "codegen/function_split.h"

#include <algorithm>

namespace irkgen::codegen {

int line_count(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

std::vector<std::pair<std::size_t, std::size_t>> split_runs(const std::vector<int>& chunk_lines, int max_lines) {
  std::vector<std::pair<std::size_t, std::size_t>> runs;
  std::size_t first = 0;
  int lines = 0;
  for (std::size_t c = 0; c < chunk_lines.size(); ++c) {
    if (c > first && lines + chunk_lines[c] > max_lines) {
      runs.emplace_back(first, c);
      first = c;
      lines = 0;
    }
    lines += chunk_lines[c];
  }
  if (first < chunk_lines.size() || runs.empty()) runs.emplace_back(first, chunk_lines.size());
  return runs;
}

std::vector<std::pair<std::size_t, std::size_t>> split_runs(const std::vector<std::string>& chunks, int max_lines) {
  std::vector<int> lines;
  for (const std::string& chunk : chunks) lines.push_back(line_count(chunk));
  return split_runs(lines, max_lines);
}

std::string part_name(const std::string& function, std::size_t j) { return function + "_part" + std::to_string(j + 1); }

std::string split_note(int max_lines) {
  return "split for the compilers: one function of " + std::to_string(max_lines) + " lines at most";
}

}  // namespace irkgen::codegen
