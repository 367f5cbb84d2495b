// Accumulates C source text with indentation; knows nothing about C itself.
#pragma once

#include <string>

namespace irkgen::codegen {

class CodeWriter {
 public:
  // One line at the current indentation (an empty string gives a blank line).
  CodeWriter& line(const std::string& text);
  // "head {" (or "{" alone for an empty head) and indent; close() dedents
  // and writes "}" + tail.
  CodeWriter& open(const std::string& head);
  CodeWriter& close(const std::string& tail = "");
  // A /* */ comment, wrapped at 80 columns at the current indentation.
  CodeWriter& comment(const std::string& text);
  // Raw text, indented line by line.
  CodeWriter& block(const std::string& text);

  const std::string& str() const { return out_; }

 private:
  std::string out_;
  int indent_ = 0;
};

// "array[i]"
inline std::string element(const std::string& array, int i) { return array + "[" + std::to_string(i) + "]"; }
// "array[index + offset]" for a C index expression ("array[index]" when offset is 0).
inline std::string element(const std::string& array, const std::string& index, int offset) {
  return array + "[" + index + (offset != 0 ? " + " + std::to_string(offset) : "") + "]";
}

}  // namespace irkgen::codegen
