// Errors in a model file, reported as `file:line:col: error: message`.
#pragma once

#include <stdexcept>
#include <string>

namespace irkgen::model {

struct SourceLoc {
  int line = 1;
  int col = 1;
};

class ModelError : public std::runtime_error {
 public:
  ModelError(std::string file, SourceLoc loc, const std::string& message)
      : std::runtime_error(message), file_(std::move(file)), loc_(loc) {}

  const std::string& file() const { return file_; }
  SourceLoc loc() const { return loc_; }
  // The one-line form printed by the CLI.
  std::string formatted() const {
    return file_ + ":" + std::to_string(loc_.line) + ":" + std::to_string(loc_.col) +
           ": error: " + what();
  }

 private:
  std::string file_;
  SourceLoc loc_;
};

}  // namespace irkgen::model
