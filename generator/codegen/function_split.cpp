#include "codegen/function_split.h"

#include <algorithm>

namespace irkgen::codegen {

int line_count(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

std::vector<std::pair<std::size_t, std::size_t>> split_runs(const std::vector<std::string>& chunks, int max_lines) {
  std::vector<std::pair<std::size_t, std::size_t>> runs;
  std::size_t first = 0;
  int lines = 0;
  for (std::size_t c = 0; c < chunks.size(); ++c) {
    const int n = line_count(chunks[c]);
    if (c > first && lines + n > max_lines) {
      runs.emplace_back(first, c);
      first = c;
      lines = 0;
    }
    lines += n;
  }
  if (first < chunks.size() || runs.empty()) runs.emplace_back(first, chunks.size());
  return runs;
}

}  // namespace irkgen::codegen
