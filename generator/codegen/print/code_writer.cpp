#include "codegen/print/code_writer.h"

#include <sstream>
#include <vector>

namespace irkgen::codegen {

CodeWriter& CodeWriter::line(const std::string& text) {
  if (!text.empty()) out_ += std::string(static_cast<std::size_t>(4 * indent_), ' ') + text;
  out_ += '\n';
  return *this;
}

CodeWriter& CodeWriter::open(const std::string& head) {
  line(head.empty() ? "{" : head + " {");
  ++indent_;
  return *this;
}

CodeWriter& CodeWriter::close(const std::string& tail) {
  --indent_;
  return line("}" + tail);
}

CodeWriter& CodeWriter::comment(const std::string& text) {
  const std::size_t width = 80 - static_cast<std::size_t>(4 * indent_) - 3;
  std::istringstream words(text);
  std::vector<std::string> lines(1);
  std::string w;
  while (words >> w) {
    if (!lines.back().empty() && lines.back().size() + 1 + w.size() > width) lines.emplace_back();
    if (!lines.back().empty()) lines.back() += ' ';
    lines.back() += w;
  }
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::string l = (i == 0 ? "/* " : "   ") + lines[i];
    if (i + 1 == lines.size()) l += " */";
    line(l);
  }
  return *this;
}

CodeWriter& CodeWriter::block(const std::string& text) {
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l)) line(l);
  return *this;
}

}  // namespace irkgen::codegen
