#include "token.hpp"

#include <fstream>

namespace mhm::dashboard {

std::variant<std::string, TokenError> read_token(const std::string& path) {
  std::ifstream in(path);
  if (!in) return TokenError{"token file " + path + " cannot be read"};
  std::string line;
  std::getline(in, line);
  const auto first = line.find_first_not_of(" \t\r\n");
  if (first == std::string::npos)
    return TokenError{"token file " + path + " is empty: write the token on its first line"};
  const auto last = line.find_last_not_of(" \t\r\n");
  return line.substr(first, last - first + 1);
}

bool tokens_equal(const std::string& given, const std::string& expected) {
  // Every byte of the expected token is compared whatever the guess's length.
  unsigned diff = given.size() == expected.size() ? 0U : 1U;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const unsigned char g = i < given.size() ? static_cast<unsigned char>(given[i]) : 0U;
    diff |= g ^ static_cast<unsigned char>(expected[i]);
  }
  return diff == 0;
}

}  // namespace mhm::dashboard
