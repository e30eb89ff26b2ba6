#pragma once
// Collecting input problems (one per issue, each naming file, JSON pointer and value) and the
// "did you mean" suggestion for misspelt keys.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/campaign.hpp"

namespace jamflow::campaign {

/// The closest candidate to `word` by edit distance, or "" when none is plausibly meant.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

/// Problems of one input file, gathered so that all of them are reported at once.
class ProblemList {
 public:
  explicit ProblemList(std::string file) : file_(std::move(file)) {}
  void add(const std::string& pointer, const nlohmann::json& value, const std::string& message);
  /// "unknown key" with a suggestion from `candidates` (and `hint` appended when given).
  void unknown_key(const std::string& pointer, const std::string& key, const nlohmann::json& value,
                   const std::vector<std::string>& candidates, const std::string& hint = "");
  bool empty() const { return problems_.empty(); }
  std::vector<Problem>& problems() { return problems_; }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::vector<Problem> problems_;
};

/// JSON pointer escaping of one reference token (RFC 6901: ~ -> ~0, / -> ~1).
std::string pointer_token(const std::string& key);

}  // namespace jamflow::campaign
