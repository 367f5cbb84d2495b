// Unrolled code split into static functions of bounded size. Compilers'
// optimisation passes are superlinear in the size of a basic block (gcc's
// combiner and scheduler on a 6,000-line factorisation), so a long
// straight-line sequence compiles in linear time only as a chain of bounded
// functions: each takes its data through pointers (the memory struct, the
// matrix being factorised), so nothing but control passes between them.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "codegen/print/c_printer.h"
#include "codegen/print/code_writer.h"

namespace irkgen::codegen {

// The size a split measures: lines of 80 columns (a line of a long sum
// counts as several, so a function of a few long sums is bounded too).
int line_count(const std::string& text);

// Consecutive runs [first, last) of chunks, given their line counts, whose
// lines add up to at most max_lines each (a larger chunk makes a run of its
// own); one run when all fit. The bound is --max-function-lines
// (Options::max_function_lines).
std::vector<std::pair<std::size_t, std::size_t>> split_runs(const std::vector<int>& chunk_lines, int max_lines);
// The same over the chunks' texts.
std::vector<std::pair<std::size_t, std::size_t>> split_runs(const std::vector<std::string>& chunks, int max_lines);

// "fn_part<j+1>": the name of part j of function fn.
std::string part_name(const std::string& function, std::size_t j);
// Why a function is in parts, for its comment.
std::string split_note(int max_lines);

// static void NAME PARAMS { statements } under the comment `doc`, for
// statements that read and write nothing but the parameters (ARGS passes
// them on): longer than max_lines, the statements go to NAME_part<j>
// functions (CPrinter::separate()) that NAME calls in turn. `declarations`,
// when given, returns the declarations a function's statements need.
void emit_statement_function(const std::string& doc, const std::string& name, const std::string& params,
                             const std::string& args, const std::vector<std::string>& statements, int max_lines,
                             const CPrinter& pr, CodeWriter& out,
                             const std::function<std::string(const std::string&)>& declarations = {});

}  // namespace irkgen::codegen
