#include "codegen/print/function_split.h"

#include <algorithm>
#include <regex>

namespace irkgen::codegen {

int line_count(const std::string& text) {
  constexpr std::size_t kColumns = 80;
  int lines = 0;
  for (std::size_t begin = 0; begin < text.size();) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    lines += static_cast<int>(std::max<std::size_t>(1, (end - begin + kColumns - 1) / kColumns));
    begin = end + 1;
  }
  return lines;
}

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

namespace {

// The names in an argument list "(a, b, c)".
std::vector<std::string> parameter_names(const std::string& args) {
  std::vector<std::string> names;
  std::string name;
  for (char c : args) {
    if (c == '(' || c == ' ') continue;
    if (c == ',' || c == ')') {
      if (!name.empty()) names.push_back(name);
      name.clear();
    } else {
      name += c;
    }
  }
  return names;
}

}  // namespace

void emit_statement_function(const std::string& doc, const std::string& name, const std::string& params,
                             const std::string& args, const std::vector<std::string>& statements, int max_lines,
                             const CPrinter& pr, CodeWriter& out,
                             const std::function<std::string(const std::string&)>& declarations) {
  const auto runs = split_runs(statements, max_lines);
  auto function = [&](const std::string& comment, const std::string& qualifiers, const std::string& fn) {
    out.comment(comment);
    out.line(qualifiers + " void " + fn + params);
    out.open("");
  };
  // The statements [first, last) with their declarations; a part casts the
  // parameters its statements do not read to void (-Wunused-parameter).
  auto body = [&](std::size_t first, std::size_t last, bool part) {
    std::string code;
    for (std::size_t i = first; i < last; ++i) code += statements[i];
    const std::string declared = declarations ? declarations(code) : std::string();
    out.block(declared);
    if (part) {
      std::string unused;
      for (const std::string& arg : parameter_names(args))
        if (!std::regex_search(declared + code, std::regex("\\b" + arg + "\\b"))) unused += "(void)" + arg + "; ";
      if (!unused.empty()) out.line(unused.substr(0, unused.size() - 1));
    }
    out.block(code);
  };
  if (runs.size() == 1) {
    function(doc, "static", name);
    body(0, statements.size(), false);
  } else {
    for (std::size_t j = 0; j < runs.size(); ++j) {
      function("Part " + std::to_string(j + 1) + " of " + name + " (" + split_note(max_lines) + ").",
               "static " + pr.separate(), part_name(name, j));
      body(runs[j].first, runs[j].second, true);
      out.close();
      out.line("");
    }
    function(doc + " In " + std::to_string(runs.size()) + " parts.", "static", name);
    for (std::size_t j = 0; j < runs.size(); ++j) out.line(part_name(name, j) + args + ";");
  }
  out.close();
  out.line("");
}

}  // namespace irkgen::codegen
