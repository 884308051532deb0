#pragma once
// The operator's token: read from a file, compared in constant time (the
// time taken does not tell how much of a guess was right).

#include <string>
#include <variant>

namespace mhm::dashboard {

struct TokenError {
  std::string message;
};

// The file's first line without surrounding blanks; refused when empty.
std::variant<std::string, TokenError> read_token(const std::string& path);
bool tokens_equal(const std::string& given, const std::string& expected);

}  // namespace mhm::dashboard
