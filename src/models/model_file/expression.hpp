// One expression of a model file: its text, where it starts in the file, and its tree (nodes in an
// arena shared by the whole file, each with its byte offset in the text for messages). Parsed by
// model_file/grammar.cpp (Boost.Spirit X3). Internal to the model-file reader.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "text.hpp"

namespace stickslip::models::file_detail {

// ---- the expression tree -------------------------------------------------------------------

enum class Kind { number, name, call, neg, binary };
struct Node {
  Kind kind = Kind::number;
  char op = 0;             ///< + - * / ^ for binary
  double value = 0;        ///< number
  std::string name;        ///< name, call
  std::vector<int> args;   ///< call arguments; binary: {lhs, rhs}; neg: {operand}
  std::size_t offset = 0;  ///< byte offset in the expression text
};

struct Arena {
  std::vector<Node> nodes;
  int add(Node n) {
    nodes.push_back(std::move(n));
    return static_cast<int>(nodes.size() - 1);
  }
};

struct Expression {
  std::string text;
  Origin origin;  ///< of the first character of text
  int root = -1;
  Origin at_offset(std::size_t offset) const { return shifted(origin, text, offset); }
};

/// Parse e.text into arena (e.root: its root node). @throws InputError at the position of the
/// first syntax error, of a number out of the range of a double, or of nesting deeper than 256.
void parse_expression(Expression& e, Arena& arena);

}  // namespace stickslip::models::file_detail
